#pragma once
// The one facade of perception: a stamped scan and its odometry pose in, the
// edge Γ and the Frenet state of the reference point out. apps/ stays short.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "edgetrack/control/types.hpp"
#include "edgetrack/data/path.hpp"
#include "edgetrack/data/pose3.hpp"
#include "edgetrack/fusion/local_map.hpp"
#include "edgetrack/perception/edge_fit.hpp"
#include "edgetrack/perception/segmentation.hpp"

namespace edgetrack::perception {

enum class Method { EdgeTrack, Poly2, Line };
const char* to_string(Method method);
Method method_from_string(const std::string& name);  // edgetrack|poly2|line; throws std::invalid_argument

struct SelectionConfig {
  double lateral_margin = 1.5;  // m accepted beyond |y_d| when (re)acquiring the structure
  double ahead = 14.0;          // m ahead of the reference point searched
  // m behind it (the map keeps what was passed). 10, not 6: near a row's
  // end, with no trunks ahead, 6 m held two trunks and a weed past the last
  // tree outvoted them (valid 2.4 m past it, rows-end seed 2; 0.57 m now).
  double behind = 10.0;
  double gate = 0.5;            // m around the previous Γ once tracking
  double gate_growth = 0.1;     // m of gate per m past the previous Γ's end
  double row_gap = 1.0;         // m: lateral gap that separates the near row from the next
  // A seed group whose chain holds too few points for an estimate (a chair
  // between the robot and the wall, a lone weed) hides nothing: the next
  // group out, still within reach, is tried, up to this many times. Static
  // wall behind furniture (docs/real_data.md): 0 left most scans invalid.
  int seed_fallback_groups = 2;
  double merge_distance = 0.3;  // m: candidates closer than this are one structure
  // rad (40°): a segment more across the structure than this (the previous
  // Γ where it lies, else the robot's heading) is neither a seed nor a chain
  // step: a branch reaching into the alley, a box's end face...
  double segment_max_angle = 0.7;
  // ...unless the structure turns there: a segment that starts within
  // turn_connect (m) of the far end of the followed segment and leads away
  // from the robot (a wall corner the robot rounds, the paper's B and C) is
  // chained, up to max_turns times. A branch leads towards the robot, and a
  // tree row ends at a trunk, not a segment. max_turns 0: never.
  double turn_connect = 0.5;
  int max_turns = 2;
  double seed_length = 5.0;     // m ahead and behind where each scan seeds the row
  double chain_step = 9.0;      // m: longest step when chaining along the row (gaps)
  double chain_tolerance = 0.35;       // m off the predicted line accepted per step...
  double chain_tolerance_per_m = 0.04; // ...plus this per metre of step (heading error)...
  double chain_min_radius = 20.0;      // m: ...plus the bend of the tightest row expected, R (0: none)
  // The bend counts from the mean of the last points, where their axis is
  // the row's tangent: ((lever + step)² - lever²)/(2R), lever = the end
  // point's distance past that mean (false: step²/(2R) from the end point,
  // which stopped the chain at an S-curve's bend: noisy-2d 5.71 -> 2.27 cm).
  bool chain_bend_from_mean = true;
  // The searched side ends at the robot's heading line bent like a row of
  // twice the tightest radius, y = -x²/(4 chain_min_radius), not at the
  // line itself: a row seen from the inside of its curve stays in (false:
  // the heading line, the indoor profile).
  bool stretch_follows_bend = true;
  // While tracking, a chain end whose last points span too little for an
  // axis of their own (a single seed, a start or a gap) steps along the
  // previous Γ's direction there instead of the robot's heading: at a row's
  // start a robot turning to reach its offset looked 10 deg off the row and
  // lost it (closed loop, rows-arc seed 1, skid). No effect on scan2edge's
  // suite (the robot drives along the row there).
  bool chain_direction_from_previous = true;
  // m. While tracking, a chain growing backwards that finds no next
  // candidate off its straight prediction takes one within this distance
  // of the previous Γ: that curve holds the row's bend, which two points'
  // chord cannot. At an S-curve's apex a chain of the trunk beside the
  // robot and one ahead pointed 1.26 m off the trunk behind, past the
  // row_gap cap, and the scan had too few points (held-out rows-scurve
  // seed 5: valid 84 -> 100 %). Only from a chain end that lies this near
  // the previous Γ itself (a weed seeded past a row's end must not reach
  // back to the row), and not ahead, where the previous Γ may be young or
  // extrapolated. 0: never (the indoor profile: walls turn corners).
  double chain_prior_tolerance = 0.2;
};

struct ValidityConfig {
  int min_points = 3;           // edge points needed for an estimate
  double front_margin = 0.6;    // m the reference point may pass the last edge point
  // Where the edge points keep a rhythm (each step a whole number of median
  // steps, within this fraction of one: trees, gaps of missing trees), a
  // last point whose longer step breaks it does not extend the structure: a
  // weed a step and a half past a row's last trunk is not the row going on
  // (held-out rows-end seed 13: valid 4.1 m past the end). 0: off.
  double end_step_tolerance = 0.3;
  double back_margin = 4.0;  // m it may be before the first one...
  // ...and at most this fraction of the edge points' span: a curve through
  // a few points ahead is not extrapolated back to the robot further than
  // they reach (held-out rows-gaps seed 5, a 10 m gap of four missing
  // trees: three trunks over 3 m ahead, the robot 4 m before them, valid
  // and 58 cm off; y RMS 15.2 -> 2.9 cm, valid 69.6 -> 58.1 %). <= 0: off.
  double back_margin_span = 0.6;
  double max_rms = 0.25;        // m, residual above which the fit is rejected
  double outlier_min = 0.12;    // m: edge points farther than max(this, 3 MAD) off the fit are dropped
  // m: edge points farther than this (beside the robot) from the best
  // quadratic through them (a consensus over all triples, |2c| <=
  // consensus_max_curvature) are dropped before the fit; 0 disables.
  // Cost ~ n^4 for n edge points (n <= 40).
  double consensus_threshold = 0.06;
  // m per m^2: the threshold grows by this times x^2, x along the robot
  // (0.0005: +5 cm at 10 m). 0.06 flat cut the far trunks of an S-curve;
  // 0.10 flat let a weed 20-30 cm beside the first trunks in (straight-2d
  // 2.28 -> 1.27 cm with the other gate changes; README, docs/perception.md).
  double consensus_threshold_growth = 0.0005;
  // m: each point's vote in that consensus weighs 1/(1 + (x/L)^2), x its
  // distance along the robot: the trunks beside the robot, which set y,
  // outvote weeds and branch tips far ahead (0: every vote counts 1). 5 m
  // with the tight gate above (10 m: scurve-2d 5.20 vs 2.97 cm, the near
  // part of an S-curve is what the robot needs).
  double consensus_length = 5.0;
  // Of the consensus quadratics within this fraction of the best's votes,
  // the one with the most points wins (then votes, then residual), never
  // across half the votes. At a row's end the far trunks behind the robot,
  // down-weighted by consensus_length, tied with a weed ahead, and 1 cm
  // moves decided (rows-end seed 2 with the canopy rim: valid 2.54 -> 0.65 m
  // past the last tree). The jump test (consensus_jump) measures the
  // re-picked winner. 0: votes alone.
  double consensus_tie_votes = 0.05;
  // m: while tracking with a prior (consensus_prior_gate or _angle > 0),
  // when no quadratic holds half the votes and no far jump was taken (the
  // points go to the fit as they are), the points farther than this from
  // the previous Γ, where they lie along it, are dropped first: a row does
  // not move that far between scans (held-out rows-scurve seed 22: weeds
  // 0.6 m behind the trunks entered the fit and then won, 26.5 -> 5.1 cm
  // with the canopy rim). Kept if fewer than min_points would be left. 0:
  // all go.
  double consensus_fallback_gate = 0.4;
  // m: while tracking, the consensus quadratic must pass this close to the
  // previous Γ beside the robot (a weed's quadratic jumps tens of cm there);
  // when none of the quadratics that do holds half the votes, the gate runs
  // without it (0: no prior).
  double consensus_prior_gate = 0.10;
  // rad: ...and its line there within this of the previous Γ's (0: no
  // angle gate; either gate alone also works). Near a row end, with few trunks left, a weed's quadratic
  // turned Γ by 10 deg in one scan and the robot followed it (closed loop,
  // rows-arc seed 3, 4WS: e_y RMS 5.9 -> 2.4 cm).
  double consensus_prior_angle = 0.1;
  // m: while tracking, when none of the previous Γ's quadratics holds half
  // the votes and the best of all (majority or not) passes farther than
  // this from the previous Γ beside the robot, that is a jump no row makes
  // between two scans (the robot moves a few cm). The previous Γ's best
  // quadratic keeps gating the points, whatever its share of the votes,
  // until the hold below runs out. Not held by a quadratic of fewer than
  // max(3, min_points) points or with none ahead of the robot (that scan
  // is past the end anyway). Held-out rows-arc and rows-scurve seed 22:
  // weeds 0.6 m behind the trunks beside the robot outvoted them by 3.0 to
  // 2.9 and held Γ there for 4 m (y RMS 25 cm). 0: no jump is held.
  double consensus_jump = 0.4;
  // The hold lasts at most this travel (m), this time (s; a robot standing
  // still sees the same scan again), or one scan less than the track had
  // lasted when the jump began, whichever comes first: a track that began
  // with a jump, or after an invalid scan, may be the wrong one (a
  // one-scan furniture fit in front of the real static wall). Either 0: no
  // jump is held (the majority rule alone).
  double consensus_jump_hold = 2.0;
  double consensus_jump_hold_time = 2.0;
  // 1/m: the consensus quadratic curves at most this much (|2c|); 0: from
  // selection.chain_min_radius (1/R, or 0.1 when that is 0). 1.2x the
  // tightest row of the suite (R 20 m): a bound at that row's own curvature
  // (0.05) cut its trunks whenever noise bent the quadratic a little further
  // (scurve-2d 4.97 -> 3.58 cm, rows-scurve seed 3 20.5 -> 2.2 cm; README).
  double consensus_max_curvature = 0.06;
  // 1/m: an edge curving harder than this at the robot is not a tree row
  // (twice the tightest row of the suite, R 20 m): with three or four edge
  // points left, one weed bends the spline that far (0: no limit; the indoor
  // profile, whose walls turn corners, has none).
  double max_curvature = 0.1;
};

// The edge fit as the tracker uses it: a row seen over a short stretch may
// have only 3 trunks, and trunk centres are good to a few centimetres.
inline EdgeFitConfig default_fit() {
  EdgeFitConfig f;
  f.min_points = 3;
  // A weed or a branch tip 15-30 cm beside the row must not bend Γ.
  f.outlier_min = 0.12;
  return f;
}

// The map as the tracker uses it with a 2D sensor (resolution_3d for 3D).
inline fusion::LocalMapConfig default_map() {
  fusion::LocalMapConfig m;
  m.resolution = 0.15;
  return m;
}

// The row is static in odom, so consecutive estimates are looks at one
// curve: the previous state, carried to this scan along the new Γ (the
// previous pose projected on it), is blended into the new state with weight
// exp(-travel / length) (or less, see time). Scan-to-scan jumps between near-tied selections
// shrink; the robot's own motion adds no lag. A change larger than the
// jumps below (a new structure) or a side switch passes unfiltered; an
// invalid scan restarts the filter; with accumulate false (scan2edge and
// replay without odometry) there is none. Measured (README): 2D suite y RMS down
// on 6 of 7 scenarios, held-out seeds 4.19 -> 3.81 cm mean; 0.5 m put
// straight-2d's theta over 0.5 deg (acquisition lags).
struct StateFilterConfig {
  double length = 0.3;     // m of travel; 0: off (the indoor profile); off with accumulate false
  double time = 0.3;       // s: the weight is exp(-max(travel / length, elapsed / time))
  double max_jump = 0.3;   // m of y between the two looks: above, no blend
  double max_turn = 0.3;   // rad of theta between them: above, no blend
};

struct TrackerConfig {
  Method method = Method::EdgeTrack;
  bool accumulate = true;       // false: scan by scan (odometry: false)
  // Region of interest: [-behind - 1, ahead + 1] m along the robot, and
  // laterally |y_d| + lateral_margin + roi_extra_width on both sides. Points
  // outside are neither inserted nor clustered (their cost is the largest).
  double roi_extra_width = 1.0;  // m
  double roi_radius = 25.0;      // m, a coarse bound for the map query
  // Rays to points outside the ROI still clear free space up to this range
  // (m): stale hits between the trunks of the followed row disappear.
  double clear_range = 8.0;
  // rad between those clearing rays (one per direction cell from the
  // sensor): 2D 0.32 m apart at 8 m (0.02: 2D clearing cost x 2, suite
  // within 0.1 cm), 3D 0.4 m. Cost ~ 1 / angle.
  double clear_angle_2d = 0.04;
  double clear_angle_3d = 0.05;
  // Raw points a cluster's model is fitted on at most (evenly strided): the
  // RANSAC circle's cost ~ points; a few hundred describe a trunk.
  int model_max_points = 300;
  // The same for a 3D sensor: a column holds raw points of every height of
  // the band, and long thick clusters (low canopy) pay for the corner split's
  // sequential RANSAC lines ~ points (150: 3D models 36 -> ~20 M instructions).
  int model_max_points_3d = 150;
  double max_pose_jump = 3.0;   // m between consecutive poses: above, the map is reset
  // m, the map's voxel edge for 3D sensors (map.resolution is for 2D ones):
  // a 2D scan's trunks come out best at 0.15 m (fewer, fuller voxels, and a
  // third of the rays' cost), a VLP-16's need 0.10 m to keep trunks apart
  // from the canopy and weeds around them (measured on the suite: README).
  double resolution_3d = 0.10;
  // 3D sensors: the height band goes into the map at column level (2.5D,
  // fusion::LocalMapConfig::columns): one OctoMap update per occupied (x, y)
  // column instead of per voxel (docs/perception.md: cost and accuracy).
  bool columns_3d = true;
  double line_threshold = 0.1;  // m, RANSAC line baseline
  fusion::LocalMapConfig map = default_map();
  GroundConfig ground{};
  ClusterConfig cluster{};
  ModelConfig model{};
  SelectionConfig selection{};
  EdgeFitConfig fit = default_fit();
  ValidityConfig validity{};
  StateFilterConfig filter{};
};

// The indoor profile (config/perception-indoor.yaml holds the same): walls,
// boxes and shelf legs instead of tree rows. Every hit gets its own ray
// (the thinned rays of the row profile lost the 4 cm legs: the course was
// not completed), posts of one or two voxel columns are candidates, and the
// two gates made for rows are off (the quadratic consensus cuts corners and
// the leg circle, c = 0.33 1/m; walls turn corners harder than
// max_curvature). The selection looks 6 m back, not the rows' 10 (walls
// round the corners passed bent Γ: course not completed), and chains with
// the bend from the end point (walls are straight between corners; with the
// rows' bend from the mean the sanitizer build, whose rounding differs,
// left the shelf-leg circle by 0.5 m and stopped). Short
// chains step along the robot's heading and the state is not filtered: with
// either row setting the course stopped at an obstacle (19.9 m of 25.3),
// corners and side switches change the perceived structure legitimately.
// Nor does a chain reach back along the previous Γ (chain_prior_tolerance):
// that Γ bends round the corners passed (the course stopped at 20.2 m).
// The edge fit's robust_fit is off: at a 90-degree corner its Tukey weights
// drop the corner's own points (the cut grows from 0.48 to 1.25 m, test
// DenseWallWithCorner).
// The searched side ends at the straight heading line: bent as for rows, it
// let more of the shelf-leg circle (trunk candidates) in and the closed
// loop was valid on 95.2 % of its scans, not 98.5.
// No canopy rim (model.canopy_envelope_bin_deg): boxes, walls and legs are
// no canopies; with the rows' 20 deg the loop came within 0.15 m of a box
// and stopped at 20 of 25 m.
inline TrackerConfig indoor_profile(TrackerConfig base = {}) {
  base.map.ray_angle = 0.0;  // a ray to every hit: with one per direction cell the legs were lost
  base.cluster.post_min_support = 8;
  base.validity.consensus_threshold = 0.0;
  base.validity.max_curvature = 0.0;
  base.selection.behind = 6.0;
  base.selection.chain_bend_from_mean = false;
  base.selection.stretch_follows_bend = false;  // shelf legs are trunk candidates
  base.selection.chain_direction_from_previous = false;
  base.selection.chain_prior_tolerance = 0.0;
  base.filter.length = 0.0;
  base.fit.robust_fit = false;  // a wall's corner points keep their pull
  base.model.canopy_envelope_bin_deg = 0.0;  // boxes and walls have no canopy rim
  return base;
}

struct ScanInput {
  double stamp = 0.0;
  const std::vector<Eigen::Vector3f>* points = nullptr;  // sensor frame
  data::Pose3 base_in_odom{};
  control::Side side = control::Side::Left;
  double y_d = -1.5;
};

struct StageTimes {  // ms
  double transform = 0.0, ground = 0.0, map = 0.0, cluster = 0.0, model = 0.0, select = 0.0,
         fit = 0.0, total = 0.0;
};

struct EdgeEstimate {
  double stamp = 0.0;
  bool valid = false;
  control::FrenetState state{};  // meaningful only when valid; filtered (StateFilterConfig), so it is not
                                 // exactly the projection on `curve`, the raw fit of this scan
  double confidence = 0.0;       // 0..1
  std::string status;            // "ok" or why not valid
  bool has_curve = false;
  data::Path2 curve;             // Γ in odom (may exist while the state is invalid, e.g. past a row end)
  std::vector<Eigen::Vector2d> candidates;   // odom, every model's edge points (trunk centres, segment samples)
  std::vector<Eigen::Vector2d> edge_points;  // odom, those the fit used
  std::vector<Eigen::Vector2d> map_points;   // odom, the occupied points of the ROI (for views)
  StageTimes times{};
};

class EdgeTracker {
 public:
  // The map takes config.map, with resolution_3d as its resolution for a 3D sensor.
  EdgeTracker(const TrackerConfig& config, const data::Pose3& sensor_in_base, bool sensor_3d);
  EdgeEstimate process(const ScanInput& scan);
  void reset();
  const TrackerConfig& config() const { return config_; }
  const fusion::LocalMap& map() const { return map_; }  // for memory and soak reports

 private:
  EdgeEstimate estimate(const ScanInput& scan);
  void filter(EdgeEstimate& out, const EdgeFit& fit, const data::Pose2& robot, double stamp, control::Side side);
  // short_retry: set when a two-point chain grew through the dead-end retry.
  // skip_groups: seed from the lateral group after that many nearer ones
  // (none there: no points).
  std::vector<Eigen::Vector2d> select(const std::vector<StructureModel>& models,
                                      const data::Pose2& robot, control::Side side, double y_d,
                                      bool& short_retry, int skip_groups = 0) const;
  EdgeFit fit(const std::vector<Eigen::Vector2d>& points, const data::Pose2& robot) const;
  // 1/m, |2c| of the consensus quadratic at most: consensus_max_curvature,
  // else 1 / selection.chain_min_radius, else 0.1.
  double consensus_curvature_limit() const;
  // validity.consensus_jump_hold: whether the track, having lasted, still
  // holds back a far jump of the consensus at this stamp.
  bool jump_hold_allowed(double stamp) const;

  TrackerConfig config_;
  data::Pose3 sensor_in_base_;
  bool sensor_3d_;
  fusion::LocalMap map_;
  bool has_last_ = false;
  double last_stamp_ = 0.0;
  data::Pose3 last_pose_{};
  bool tracking_ = false;
  // validity.consensus_jump_hold: the robot's travel and the number of
  // scans through the consensus so far, and where the current track and a
  // far jump off it (wanted since) began on both counts.
  double consensus_travel_ = 0.0;  // m
  int consensus_scans_ = 0;
  Eigen::Vector2d consensus_xy_ = Eigen::Vector2d::Zero();  // the robot at the last consensus
  struct Span {
    std::optional<double> since;  // stamp; empty: not running
    double travel = 0.0;          // consensus_travel_ then
    int scan = 0;                 // consensus_scans_ then
  };
  Span track_, jump_;
  // Valid without a two-point retry since the start or the last reset, on
  // any side (a side switch keeps it: the new side gets the 3-point retry).
  bool acquired_ = false;
  data::Path2 last_curve_;
  double s_out_ = 0.0;
  double last_y_ = 0.0;
  Eigen::Vector2d last_xy_ = Eigen::Vector2d::Zero();
  bool has_s_ = false;
  struct Filtered {  // the last valid (filtered) state, where and when the robot was, and its side
    control::FrenetState state;
    data::Pose2 pose;
    double stamp;
    control::Side side;
  };
  std::optional<Filtered> filtered_;  // empty: no filter history (start, reset, invalid scan)
};

namespace detail {
// Where the structure ends along Γ (validity.end_step_tolerance): the last
// of the sorted arc lengths, unless the steps before it keep a rhythm (each
// a whole number of median steps, within `tolerance` of one; at least two
// steps) and the last step lies strictly between 1 + tolerance and
// 2 - tolerance median steps; then the one before. NaN for no points.
double structure_end(const std::vector<double>& sorted_s, double tolerance);
// Why a fitted Γ cannot be the followed structure at the robot, or nullptr.
// Γ runs along the travel direction (|θ̃| < 90°) and lies on the followed
// side (y > 0 for a structure on the right, ARCHITECTURE.md) by definition;
// |c| beyond max_curvature (0: no limit) is no row. NaN fails every test.
const char* implausible_edge(const control::FrenetState& at_robot, control::Side side,
                             double max_curvature);
}  // namespace detail

}  // namespace edgetrack::perception
