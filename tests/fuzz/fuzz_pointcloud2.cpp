// libFuzzer entry point of the 'pointcloud2' target (fuzz_targets.hpp).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fire_livwo::fuzz::pointcloud2(data, size);
  return 0;
}
