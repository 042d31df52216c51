#!/usr/bin/env bash
# The main job: builds edgetrack and runs the closed-loop controller demo
# (paper's 4WS robot, straight row at y_d = 1.5 m, starting 0.5 m off).
# Outputs: out/demo/log.csv, out/demo/error_y.png, out/demo/heading.png
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/build.sh"
out=${1:-out/demo}
./build/bin/edgetrack control-sim --robot 4ws --path corner --y-d -1.5 --y0 -2.0 --out "$out"
echo "demo: outputs in $out/ (log.csv, error_y.png, heading.png)"
