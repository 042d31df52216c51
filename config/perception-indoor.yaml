# edgetrack perception configuration for indoor structures (boxes, walls,
# shelf legs: the paper's indoor course), scan2edge/follow --config. It is
# config/perception.yaml (the defaults) with twelve changes, all for what tree
# rows do not have (docs/perception.md, "Indoor profile"); perception::
# indoor_profile() is the same, and bench and `follow --world indoor` use it
# when no --config is given:
#  - cluster.post_min_support 8: shelf legs (4 cm, one voxel column) are kept;
#  - validity.consensus_threshold 0: no quadratic consensus gate (it holds
#    |2c| <= 0.05 1/m and cuts corners and the R 3 m circle of legs; it is
#    there for weeds and branch tips beside tree rows);
#  - validity.max_curvature 0: walls turn corners;
#  - map.ray_angle 0: a ray to every hit (one ray per direction cell lost the
#    4 cm legs: the course was not completed; costs insertion time);
#  - selection.behind 6 m: walls and boxes 6-10 m behind, round the corners
#    the robot has passed, bent Γ (the course was not completed: 19.8 of
#    25.3 m); the rows' 10 m is for the few trunks left near a row's end;
#  - selection.chain_bend_from_mean false: walls are straight between
#    corners; with the rows' setting the sanitizer build (other rounding)
#    left the circle of shelf legs by 0.5 m and stopped;
#  - selection.stretch_follows_bend false: the searched side ends at the
#    robot's heading line, as up to session 9 (bent as for rows, it let
#    more of the shelf-leg circle in: the closed loop 95 % valid, not 98.5);
#  - selection.chain_direction_from_previous false and filter.length 0:
#    corners and side switches change the perceived structure for real;
#    with either row setting the course stopped at an obstacle (19.9 m);
#  - selection.chain_prior_tolerance 0: a chain does not reach back along
#    the previous Γ, which bends round the corners passed (with the rows'
#    0.2 m the course stopped at an obstacle, 20.2 m);
#  - fit.robust_fit false: at a wall's 90-degree corner Tukey weights
#    drop the corner's own points and the curve cuts it by 1.25 m, not 0.48
#    (false is the edge fit up to session 7);
#  - model.canopy_envelope_bin_deg 0: boxes, walls and legs have no canopy
#    rim (with the rows' 20 deg the loop came within 0.15 m of a box and
#    stopped at 20 of 25 m).
# Every key not written here takes its default (config/perception.yaml).
cluster:
  post_min_support: 8    # raw points that keep a cluster of < min_points columns (posts, legs)
validity:
  consensus_threshold: 0.0  # no quadratic consensus gate
  max_curvature: 0.0        # walls turn corners
map:
  ray_angle: 0.0          # a ray to every hit
selection:
  behind: 6.0            # structures round the corners passed stay out
  chain_bend_from_mean: false  # the chain's bend allowance from the end point
  stretch_follows_bend: false  # the side ends at the heading line (shelf legs are trunk candidates)
  chain_direction_from_previous: false  # short chains step along the robot's heading
  chain_prior_tolerance: 0.0  # no reaching back along the previous edge
filter:
  length: 0.0            # no state filter
fit:
  robust_fit: false      # corner points keep their pull
model:
  canopy_envelope_bin_deg: 0.0  # no canopy rim
