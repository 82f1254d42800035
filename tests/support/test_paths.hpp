#pragma once
/// @file Where the tests find the repository's files and the shared real recordings.
///
/// The two paths are compiled into one small translation unit (test_paths.cpp), not into every
/// test through a -D on its command line: a test's compilation then holds no absolute path, so
/// ccache (CCACHE_BASEDIR, scripts/build.sh) reuses its object from another clone of the
/// repository — CI builds a fresh clone.

namespace fire_livwo::test_paths {

/// The repository root (no trailing slash).
const char* source_dir();
/// The folder holding data/real (CMake cache variable FIRE_LIVWO_SHARED_DIR, default
/// <repository>/../shared).
const char* shared_dir();

}  // namespace fire_livwo::test_paths

/// The repository root, as a C string.
#define FIRE_LIVWO_SOURCE_DIR (::fire_livwo::test_paths::source_dir())
/// The shared recordings' folder, as a C string.
#define FIRE_LIVWO_SHARED_DIR (::fire_livwo::test_paths::shared_dir())
