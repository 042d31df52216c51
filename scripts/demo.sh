#!/usr/bin/env bash
# The main job: installs what is missing, builds edgetrack and runs the demos.
#   out/demo/follow/    edge following in closed loop: a noisy curved tree row
#                       (rows-arc) seen by a simulated 2D LiDAR, the paper's 4WS
#                       robot 1.5 m from the row; run.mp4, log.csv, plots
#   out/demo/straight/  the controller alone (exact Frenet state): 4WS, y_d = -1.5 m,
#                       starting 0.5 m off
#   out/demo/corner/    the row closes in ahead (R = 5 m) at y_d = -0.9 m: the
#                       collision bound of Eq. (25)-(27) takes over
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/build.sh"
out=${1:-out/demo}
./build/bin/edgetrack follow --world rows-arc --robot 4ws --no-window --out "$out/follow"
./build/bin/edgetrack control-sim --robot 4ws --path straight --y-d -1.5 --y0 -2.0 --out "$out/straight"
./build/bin/edgetrack control-sim --robot 4ws --path corner --y-d -0.9 --y0 -1.4 --out "$out/corner"
echo "demo: video and plots of the closed loop in $out/follow/ (run.mp4, error_y.png, heading.png,"
echo "      theta2.png, log.csv); controller alone in $out/straight/ and $out/corner/"
