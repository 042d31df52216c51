# `edgetrack regress` cases (docs/real_data.md). Paths are relative to this
# file's directory. `dataset:` is read in place; `import:` is a recording
# imported on the fly into a temporary directory (never copied here), with the
# import options of `edgetrack import` (scan_topic, odom_topic, side, y_d,
# sensor, sensor_pose [x, y, z, roll, pitch, yaw] in m/rad, min_range,
# max_range). Goldens: golden/<name>.csv, rewritten by `edgetrack regress --update`.
tolerances:              # defaults; a case may override any of them
  valid_flips: 1         # scans whose valid flag may change...
  valid_flip_fraction: 0.01  # ...or this fraction of the scans, whichever is larger
  y_m: 0.005             # |dy| on scans valid in both
  theta_deg: 0.2         # |dtheta|
  curvature: 0.01        # |dc|, 1/m
  ds_m: 0.005            # |d(ds)|: s increments between consecutive scans
cases:
  # Synthetic, small, in the repository (make_foreign_dataset.py; edgetrack generate).
  - name: synth-rows-arc-2d       # edgetrack generate --world rows-arc --length 12 --rate 5 --seed 3
    dataset: synthetic/rows-arc-2d
  - name: synth-rows-straight-3d  # edgetrack generate --world rows-straight --sensor 3d --length 10 --rate 2 --azimuth-step-deg 0.4 --seed 5
    dataset: synthetic/rows-straight-3d
  - name: foreign-wall-2d         # python3 make_foreign_dataset.py (not our writer)
    dataset: synthetic/foreign-wall-2d
  # Real recordings, read in place from ../shared/data/real/.
  - name: real-scans-demo-front   # static robot, wall ~2.85 m on the right
    import: ../../../shared/data/real/ros-bags/scans_demo.bag
    scan_topic: /front_scan
    side: right
    y_d: 2.8
  - name: real-scans-demo-rear    # the same robot's rear scanner: wall ~2.7 m on the left
    import: ../../../shared/data/real/ros-bags/scans_demo.bag
    scan_topic: /rear_scan
    side: left
    y_d: -2.7
  - name: real-room-demo          # scanner moving and turning in a small room, no odometry
    import: ../../../shared/data/real/ros-bags/room_demo.bag
    scan_topic: /scan
    side: right
    y_d: 1.0
  - name: real-orchard-right      # two Ouster OS1-128 frames; ground ~0.85 m below the sensor
    import: ../../../shared/data/real/orchard-ouster
    side: right
    y_d: 3.5
    min_range: 1.5                # the carrying vehicle around the sensor (360 deg frame)
    sensor_pose: [0, 0, 0.85, 0, 0, 0]
  - name: real-laser-line-json    # six unrelated single scans of rooms and corridors
    import: ../../../shared/data/real/laser-line-extraction
    side: left
    y_d: -1.5
    min_range: 0.15               # self-hits (README of the data)
