#!/usr/bin/env bash
# The main job on the built-in default: installs what is missing, builds (Release) and runs the
# odometry on the simulated mine (the paper's three tunnels, smoke and degenerate corridor),
# simulated in-process once and fanned out to every available mode (full, base, lio, livw, livr,
# livrw, rio, all; without the vision module the camera modes are left out), then prints each
# mode's scores and the comparison table (the paper's Table II analogue).
#   bash scripts/main.sh [--out DIR] [more `fire_livwo run` options]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/out/main"
if [ "${1:-}" = "--out" ] && [ -n "${2:-}" ]; then out="$2"; shift 2; fi
bash "$root/scripts/setup.sh"
dir="$(bash "$root/scripts/build.sh" release | tail -n 1)"
mkdir -p "$out"
"$dir/bin/fire_livwo" run --scenario mine --all-modes --out "$out" "$@"
echo "main: outputs in $out (modes.md, modes.csv; per mode <mode>/trajectory.tum, map.pcd, frames.csv, summary.json)"
