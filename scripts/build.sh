#!/usr/bin/env bash
# Configures and builds one flavour of the project with ninja (and ccache when present).
#   scripts/build.sh release   → build/release   (Release)
#   scripts/build.sh asan      → build/asan      (RelWithDebInfo, AddressSanitizer + UBSan)
# Extra arguments go to cmake's configure step. Prints the build directory on the last line.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
flavour="${1:-release}"
shift || true
case "$flavour" in
  release) build_type=Release; extra=() ;;
  asan) build_type=RelWithDebInfo; extra=(-DFIRE_LIVWO_SANITIZE=address,undefined) ;;
  *) echo "build.sh: unknown flavour '$flavour' (release|asan)" >&2; exit 2 ;;
esac
dir="$root/build/$flavour"
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  # Paths under the repository are hashed relative to the build directory, so a fresh clone
  # elsewhere (CI) reuses the objects of this one (no command line holds another absolute path
  # into the repository: tests/support/test_paths.hpp).
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
fi
cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" \
  -DPython3_EXECUTABLE=/usr/bin/python3 -DFIRE_LIVWO_WERROR=ON \
  "${launcher[@]}" "${extra[@]}" "$@" >&2
cmake --build "$dir" -j "${FIRE_LIVWO_JOBS:-$(nproc)}" >&2
echo "$dir"
