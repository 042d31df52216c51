# written by tests/data/make_foreign_dataset.py, not by edgetrack
format: edgetrack-dataset-1
description: foreign writer, straight wall on the right
odometry: true
y_d: 1.5
side: right
sensor: 2d
sensor_pose: {yaw: 0, pitch: 0, roll: 0, z: 0.4, y: 0, x: 0.5}
