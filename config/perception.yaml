# edgetrack perception configuration (scan2edge --config, follow --config).
# Every key is optional: a missing one takes the default written here; an
# unknown key or a bad value is an error naming the file, line and field.
# What each knob buys and costs: docs/perception.md and docs/edge_fit.md.
method: edgetrack        # edgetrack | poly2 | line
accumulate: true         # false: scan by scan (forced when meta.yaml says odometry: false)
roi_extra_width: 1.0     # m beyond |y_d| + selection.lateral_margin, both sides
roi_radius: 25.0         # m, coarse bound of the map query
clear_range: 8.0         # m: rays to points outside the ROI clear free space this far
clear_angle_2d: 0.04     # rad between those rays, 2D sensors
clear_angle_3d: 0.05     # rad, 3D sensors
model_max_points: 300    # raw points a cluster's model is fitted on at most (2D sensors)
model_max_points_3d: 150 # the same for 3D sensors
max_pose_jump: 3.0       # m between consecutive poses; more resets the map
resolution_3d: 0.10      # m: map.resolution for 3D sensors
columns_3d: true         # 3D sensors: the height band goes into the map per (x, y) column (2.5D)
line_threshold: 0.1      # m, RANSAC line baseline
map:
  resolution: 0.15       # m (2D sensors; 3D: resolution_3d)
  max_range: 20.0        # m
  window: 12.0           # m kept around the robot
  forget_every: 20       # insertions between forgetting sweeps (each rebuilds the tree)
  ray_cast: true
  ray_angle: 0.02        # rad: one ray per direction cell, the other hits without a ray
  prob_hit: 0.7
  prob_miss: 0.4
  occupancy_threshold: 0.5
  raw_points_per_voxel: 8
ground:                  # 3D only
  distance: 0.08         # m, RANSAC plane inlier distance
  iterations: 100
  max_slope_deg: 25.0
  voxel: 0.15            # m, thinning before RANSAC
  max_points: 2000       # of the thinned points (evenly strided) at most go to RANSAC; 0: all
  band_min: 0.35         # m above the plane: kept band, the trunk zone (above grass, below the canopy)
  band_max: 0.8
cluster:
  tolerance: 0.25        # m
  cell: 0.0              # m: voxel columns merged into cells of this size before clustering (0: none)
  min_points: 3
  max_points: 100000
  post_min_support: 0    # raw points that keep a cluster of < min_points columns (posts, legs); 0: never
  post_max_extent: 0.15  # m, such a cluster's largest extent
  kd_tree: false         # true: PCL's FLANN kd-tree instead of the grid search (same clusters, slower)
model:
  trunk_max_extent: 1.0  # m: longer (and thin) clusters are segments
  segment_max_thickness_ratio: 0.2
  radius_min: 0.02       # m, RANSAC circle
  radius_max: 0.3
  canopy_radius_max: 1.2 # m, Kasa arc taken as a canopy around a trunk
  circle_threshold: 0.02 # m
  canopy_robust_iterations: 0   # >0: Tukey-reweighted Kasa on canopy blobs (a merged weed loses its pull; 5 measured, off: docs/perception.md); 0: plain Kasa
  canopy_robust_max_radius: 0.3 # m: larger blobs keep the plain Kasa fit
  canopy_envelope_bin_deg: 20.0 # deg, > 0: canopy circle through the outermost hit of each sector (its rim, not the crescent of hits inside it: foliage-2d 13.39 -> 11.47 cm); 0: off; 2D sensors only
  canopy_envelope_min_radius: 0.0 # m: smaller blobs keep their first circle (0.3: only dense canopies)
  canopy_slice_3d: 0.0   # m, > 0 (3D): a canopy blob's circles share one centre, one radius per slice this tall; 0: off (measured mixed, docs/perception.md "Session 17")
  line_threshold: 0.05   # m
  segment_min_inliers: 0.5  # fraction of a long thin cluster within line_threshold of its line for a segment; below, a blob (merged canopies: foliage-2d 11.47 -> 8.97 cm); 0: every one; 2D sensors only
  segment_sample: 0.15   # m between edge points along a segment
  split_max_segments: 4  # corners: a long cluster of straight faces (L, U) -> one segment per face; 0: off
  split_min_length: 0.8  # m, shortest face kept
  split_max_gap: 0.3     # m along a line that breaks it into two faces
  split_min_explained: 0.8  # fraction of the cluster's points the faces must hold, else one model
selection:
  lateral_margin: 1.5    # m beyond |y_d|
  ahead: 14.0            # m searched ahead of the reference point
  behind: 10.0           # m behind it (6: a weed past a row's last tree outvoted the two trunks left)
  gate: 0.5              # m around the previous edge (gaps of missing trees)
  gate_growth: 0.1       # m per m past its end
  row_gap: 1.0           # m between the near row and the next
  seed_fallback_groups: 2  # a nearer seed group with too few points for an edge (a chair before the wall) is skipped, up to this many (0: never)
  merge_distance: 0.3    # m: closer candidates are one structure
  segment_max_angle: 0.7 # rad: segments more across the structure are dropped...
  turn_connect: 0.5      # m: ...unless they start this close to the followed segment's end and lead away (corners)
  max_turns: 2           # corners chained per scan; 0: never
  seed_length: 5.0       # m along the robot where each scan seeds the row
  chain_step: 9.0        # m, longest step along the row
  chain_tolerance: 0.35  # m off the predicted line...
  chain_tolerance_per_m: 0.04  # ...plus this per metre of step...
  chain_min_radius: 20.0 # m: ...plus the bend of a row of this radius, the tightest expected (0: none)
  chain_bend_from_mean: true  # ((lever+step)^2 - lever^2)/(2R), lever = end point past the last points' mean (false: step^2/(2R))
  stretch_follows_bend: true  # the side ends at the heading line bent as a row of R = 2 x chain_min_radius (a row seen from inside its curve); false: at the line
  chain_direction_from_previous: true  # a short chain steps along the previous edge, not the robot's heading
  chain_prior_tolerance: 0.2  # m: while tracking, a chain end with no next candidate off its line takes one this near the previous edge (0: never)
fit:
  noise_sigma: 0.03      # m, scatter of edge points across the edge: sets the stiffness
  smoothing: -1.0        # < 0: from noise_sigma (docs/edge_fit.md)
  min_bandwidth: 1.0     # m
  max_bandwidth: 40.0    # m
  knot_spacing: 0.5      # m
  sample_step: 0.1       # m
  max_gap: 18.0          # m, longest gap bridged
  extrapolate: 3.0       # m past the first/last point
  outlier_k: 4.0
  outlier_min: 0.12      # m
  robust_fit: true       # initial fits down to 2 m, Tukey weights inside the gate: weeds cannot buy the curve flexibility (walls with corners: false)
  min_points: 3
validity:
  min_points: 3
  front_margin: 0.6      # m past the last edge point: then invalid (row end)
  end_step_tolerance: 0.3  # of a median step: where the points keep a rhythm, a longer last step off it (a weed past the end) does not extend the row; 0: off
  back_margin: 4.0       # m before the first one
  back_margin_span: 0.6  # ...and at most this fraction of the edge points' span (no long extrapolation from a few points); <= 0: off
  max_rms: 0.25          # m
  outlier_min: 0.12      # m
  consensus_threshold: 0.06  # m beside the robot; 0 disables the quadratic consensus gate
  consensus_threshold_growth: 0.0005  # m per m^2: the threshold grows by this times x^2 along the robot (+5 cm at 10 m)
  max_curvature: 0.1     # 1/m: harder at the robot is no row: invalid (0: no limit)
  consensus_prior_gate: 0.10  # m: while tracking, the gate's quadratic passes this close to the previous edge at the robot (0: no prior)
  consensus_prior_angle: 0.1  # rad: ...and turns by at most this from it there (0: no angle gate)
  consensus_jump: 0.4    # m: a consensus that would move the edge beside the robot farther than this off the previous one is held back... (0: never)
  consensus_jump_hold: 2.0  # m of travel: ...for at most this long (0: never held)
  consensus_jump_hold_time: 2.0  # s: ...or this long, or one scan less than the track had lasted, whichever comes first
  consensus_length: 5.0  # m: a vote weighs 1/(1+(x/L)^2), x along the robot: near trunks outvote far weeds (0: equal)
  consensus_tie_votes: 0.05  # of quadratics within this fraction of the best's votes, the one with the most points (far trunks behind vs a weed ahead at a row end); 0: votes alone
  consensus_fallback_gate: 0.4  # m: with no majority, points this far off the previous edge do not go to the fit (0: all do)
  consensus_max_curvature: 0.06  # 1/m: |2c| of the gate's quadratic at most (1.2x the tightest row, R 20 m; 0: 1/chain_min_radius)
filter:                  # the row is static in odom: the previous state, carried along the new edge, is blended in
  length: 0.3            # m of travel: weight exp(-travel/length) per scan (0: off; none with accumulate false: no odometry)
  time: 0.3              # s: ...or exp(-elapsed/time) if smaller (a standing robot follows its scans)
  max_jump: 0.3          # m of y between the two: above, no blend (a new structure)
  max_turn: 0.3          # rad of theta between them: above, no blend
