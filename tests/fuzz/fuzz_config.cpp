// libFuzzer entry point of the 'config' target (fuzz_targets.hpp).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = fire_livwo::fuzz::scratch_file_removed_at_exit("config");
  fire_livwo::fuzz::config(data, size, path);
  return 0;
}
