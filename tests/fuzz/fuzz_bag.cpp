// libFuzzer entry point of the 'bag' target (fuzz_targets.hpp).
#include <cstddef>
#include <cstdint>
#include <string>

#include <dlfcn.h>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  // rosbag::Bag loads its encryption plugin library (pluginlib) at every open and unloads it at
  // close, which costs most of an execution under AddressSanitizer: pin it in memory once.
  // Speed only; a missing library changes nothing.
  dlopen("/usr/lib/x86_64-linux-gnu/ros/librosbag_default_encryption_plugins.so",
         RTLD_NOW | RTLD_NODELETE);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = fire_livwo::fuzz::scratch_file_removed_at_exit("bag");
  fire_livwo::fuzz::bag(data, size, path);
  return 0;
}
