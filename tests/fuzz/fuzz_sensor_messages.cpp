// libFuzzer entry point of the 'sensor_messages' target (fuzz_targets.hpp).
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fire_livwo::fuzz::sensor_messages(data, size);
  return 0;
}
