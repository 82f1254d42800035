#!/usr/bin/env bash
# The test command: installs what is missing, builds, runs every test with ctest.
#   bash scripts/test.sh              Release build, all tests
#   bash scripts/test.sh --sanitize   the same tests under AddressSanitizer + UBSan
# Exits non-zero on any failure; the last lines are ctest's summary.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
flavour=release
if [ "${1:-}" = "--sanitize" ]; then flavour=asan; shift; fi
bash "$root/scripts/setup.sh"
dir="$(bash "$root/scripts/build.sh" "$flavour" "$@" | tail -n 1)"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
ctest --test-dir "$dir" --output-on-failure -j "${FIRE_LIVWO_JOBS:-$(nproc)}" --timeout 900
