format: edgetrack-dataset-1
sensor: 3d
sensor_pose: {x: 0.6, y: 0, z: 1.1, roll: 0, pitch: 0, yaw: 0}
side: left
y_d: -1.5
odometry: true
description: "synthetic: world=rows-straight seed=5 sensor=3d rate=2 Hz step=0.4 deg sigma=30 mm length=10 m; straight orchard row on the left, y_d = -1.5 m (paper's outdoor test)"
