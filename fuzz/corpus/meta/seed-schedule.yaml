format: edgetrack-dataset-1
sensor: 3d
sensor_pose: {x: 0.6, y: 0.0, z: 1.1, roll: 0.01, pitch: -0.02, yaw: 0.0}
side: right
y_d: 1
odometry: false
description: "indoor: the side switches"
side_schedule:
  - {stamp: 0, side: right, y_d: 1}
  - {stamp: 12.5, side: left, y_d: -1, s: 9.75}
  - {stamp: 30, side: right, y_d: 1.0}
