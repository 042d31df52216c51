#!/usr/bin/env bash
# The main job, for now: installs what is missing, builds edgetrack and runs
# the closed-loop controller demo (paper's 4WS robot):
#   out/demo/straight/  row on the left at y_d = -1.5 m, starting 0.5 m off
#   out/demo/corner/    the row closes in ahead (R = 5 m) at y_d = -0.9 m:
#                       the collision bound of Eq. (25)-(27) takes over
# Each folder: log.csv, error_y.png, heading.png, theta2.png
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/build.sh"
out=${1:-out/demo}
./build/bin/edgetrack control-sim --robot 4ws --path straight --y-d -1.5 --y0 -2.0 --out "$out/straight"
./build/bin/edgetrack control-sim --robot 4ws --path corner --y-d -0.9 --y0 -1.4 --out "$out/corner"
echo "demo: outputs in $out/straight/ and $out/corner/ (log.csv, error_y.png, heading.png, theta2.png)"
