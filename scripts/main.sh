#!/usr/bin/env bash
# The main job on the built-in default: installs what is missing, builds (Release) and runs.
#   bash scripts/main.sh [--out DIR]
# Today the most complete end-to-end program is the core demo (IMU + position-fix fusion on the
# 18-DoF iterated ESKF). When the simulated-mine pipeline lands this command will run
# `fire_livwo run --scenario mine` instead; the command itself stays the same.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/out/main"
if [ "${1:-}" = "--out" ] && [ -n "${2:-}" ]; then out="$2"; fi
bash "$root/scripts/setup.sh"
dir="$(bash "$root/scripts/build.sh" release | tail -n 1)"
mkdir -p "$out"
echo "main: the simulated-mine pipeline (fire_livwo run --scenario mine) is not built yet;"
echo "main: running the most complete end-to-end program that exists: the core fusion demo."
"$dir/examples/imu_position_fusion" --out "$out"
