#!/usr/bin/env bash
# The main job on the built-in default: installs what is missing, builds (Release) and runs the
# odometry on the simulated mine (the paper's three tunnels, smoke and degenerate corridor),
# simulated in-process, then prints the scores.
#   bash scripts/main.sh [--out DIR] [more `fire_livwo run` options]
# Today the pipeline is the LiDAR-inertial slice (--mode lio); the command stays the same when the
# radar, wheel and vision modes land.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/out/main"
if [ "${1:-}" = "--out" ] && [ -n "${2:-}" ]; then out="$2"; shift 2; fi
bash "$root/scripts/setup.sh"
dir="$(bash "$root/scripts/build.sh" release | tail -n 1)"
mkdir -p "$out"
"$dir/bin/fire_livwo" run --scenario mine --mode lio --out "$out" "$@"
echo "main: outputs in $out (trajectory.tum, map.pcd, summary.json)"
