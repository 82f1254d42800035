// The paths of test_paths.hpp (the only test source compiled with absolute paths).
#include "support/test_paths.hpp"

namespace fire_livwo::test_paths {

const char* source_dir() { return FIRE_LIVWO_TEST_SOURCE_DIR; }
const char* shared_dir() { return FIRE_LIVWO_TEST_SHARED_DIR; }

}  // namespace fire_livwo::test_paths
