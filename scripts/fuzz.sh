#!/usr/bin/env bash
# Bounded fuzzing of the decoders that read bytes from strangers (docs/fuzzing.md).
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]    (default 60 s; all targets:
#   pointcloud2 message bag config sensor_messages)
# Configures build/fuzz with clang (libFuzzer + AddressSanitizer + UBSan), builds the fuzzers,
# writes the seed corpora (the library's own bags and messages, the real TI bag's first messages
# when ../shared/data/real is present) and runs each target for the given time. The corpora grow
# in build/fuzz/corpus/<target> across runs. Exits non-zero when a target crashed; the crashing
# input is kept as build/fuzz/crashes/<target>/crash-* (copy it to tests/fuzz/regressions/<target>/
# once fixed, so that the regular test suite replays it).
# Environment: FIRE_LIVWO_JOBS (build jobs, default 2), FUZZ_NICE (nice level, default 10),
# FUZZ_BUILD_DIR (the build directory, default build/fuzz).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
shift || true
targets=("$@")
if ((${#targets[@]} == 0)); then targets=(pointcloud2 message bag config sensor_messages); fi
dir="${FUZZ_BUILD_DIR:-$root/build/fuzz}"
nice_level="${FUZZ_NICE:-10}"
jobs="${FIRE_LIVWO_JOBS:-2}"
ti_bag="$root/../shared/data/real/ti_mmwave_radar_imu/demo_ti_mmwave_rospkg_format.bag"

bash "$root/scripts/setup.sh"
for cc in clang-14 clang; do
  if command -v "$cc" >/dev/null 2>&1; then c_compiler="$(command -v "$cc")"; break; fi
done
cxx_compiler="${c_compiler/clang/clang++}"
if [ -z "${c_compiler:-}" ] || [ ! -x "$cxx_compiler" ]; then
  echo "fuzz.sh: clang (clang-14) not found: see scripts/debian-packages.txt" >&2
  exit 2
fi
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER="$c_compiler" -DCMAKE_CXX_COMPILER="$cxx_compiler" \
  -DPython3_EXECUTABLE=/usr/bin/python3 -DFIRE_LIVWO_FUZZ=ON \
  -DFIRE_LIVWO_BUILD_TESTS=OFF -DFIRE_LIVWO_BUILD_TESTING_HELPERS=OFF \
  -DFIRE_LIVWO_BUILD_BENCHMARKS=OFF -DFIRE_LIVWO_BUILD_EXAMPLES=OFF \
  "${launcher[@]}" >/dev/null
build_targets=(fuzz_make_seeds)
for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
nice -n "$nice_level" cmake --build "$dir" -j "$jobs" --target "${build_targets[@]}"

seeds="$dir/seeds"
rm -rf "$seeds"
"$dir/tests/fuzz/fuzz_make_seeds" "$seeds" "$ti_bag"
for f in "$root"/config/radar/*.yaml; do  # the radar presets: selector byte 0 = radar config
  { printf '\0'; cat "$f"; } >"$seeds/config/$(basename "$f" .yaml).bin"
done

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
for t in "${targets[@]}"; do
  corpus="$dir/corpus/$t"
  crashes="$dir/crashes/$t"
  mkdir -p "$corpus" "$crashes"
  max_len=65536
  if [ "$t" = bag ]; then max_len=262144; fi
  dict=()
  if [ -f "$root/tests/fuzz/$t.dict" ]; then dict=(-dict="$root/tests/fuzz/$t.dict"); fi
  echo "fuzz.sh: $t for ${seconds} s (corpus $corpus)"
  if ! nice -n "$nice_level" "$dir/tests/fuzz/fuzz_$t" "$corpus" "$seeds/$t" "${dict[@]}" \
      -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$crashes/" -print_final_stats=1 2>"$dir/fuzz_$t.log"; then
    echo "fuzz.sh: $t FAILED; input kept in $crashes/ (log $dir/fuzz_$t.log):" >&2
    ls "$crashes" >&2
    grep -m 3 -E "ERROR|runtime error|SUMMARY" "$dir/fuzz_$t.log" >&2 || true
    status=1
  else
    grep -E "^stat::(number_of_executed_units|peak_rss_mb)|^#[0-9]+ +DONE" "$dir/fuzz_$t.log" |
      sed "s/^/fuzz.sh: $t: /" || true
  fi
done
exit "$status"
