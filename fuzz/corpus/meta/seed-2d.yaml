format: edgetrack-dataset-1
sensor: 2d
sensor_pose: {x: 0.9, y: 0, z: 0.6, roll: 0, pitch: 0, yaw: 0}
side: left
y_d: -1.5
odometry: true
description: straight orchard row on the left
