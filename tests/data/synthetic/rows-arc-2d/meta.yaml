format: edgetrack-dataset-1
sensor: 2d
sensor_pose: {x: 0.9, y: 0, z: 0.6, roll: 0, pitch: 0, yaw: 0}
side: left
y_d: -1.5
odometry: true
description: "synthetic: world=rows-arc seed=3 sensor=2d rate=5 Hz step=0.5 deg sigma=15 mm length=12 m; row on an arc R = 25 m turning left (clothoid entry 5 m), row on the left"
