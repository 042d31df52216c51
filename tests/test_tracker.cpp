// EdgeTracker: accuracy on a short simulated row (loose bounds, so a
// regression fails CI) and a defined outcome for each kind of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "edgetrack/control/laws.hpp"
#include "edgetrack/data/lidar.hpp"
#include "edgetrack/data/raycaster.hpp"
#include "edgetrack/data/scenario.hpp"
#include "edgetrack/perception/edge_tracker.hpp"

namespace ed = edgetrack::data;
namespace ep = edgetrack::perception;
namespace ec = edgetrack::control;

namespace {

struct Side {
  ec::Side side = ec::Side::Left;
  double y_d = -1.5;
};

struct Recorded {
  ed::Scenario scenario;
  std::vector<ed::Frame> frames;  // frame.piece is not valid here (the world is gone)
  std::vector<Side> sides;
};

// The first max_frames scans only, when given.
Recorded record(const ed::Scenario& scenario, std::size_t max_frames = SIZE_MAX) {
  Recorded r{scenario, {}, {}};
  ed::SequenceGenerator gen(r.scenario);
  while (!gen.done() && r.frames.size() < max_frames) {
    r.frames.push_back(gen.next());
    r.sides.push_back({r.frames.back().piece->side, r.frames.back().piece->y_d});
    r.frames.back().piece = nullptr;
  }
  return r;
}

Recorded record(const std::string& world, double length, unsigned seed = 11) {
  return record(ed::make_scenario(world, seed, std::nullopt, length));
}

Recorded suite_entry(const std::string& name) {
  for (const auto& e : ed::benchmark_suite()) {
    if (e.name == name) return record(e.scenario);
  }
  throw std::runtime_error("no suite entry " + name);
}

const Recorded& straight_row() {
  static const Recorded r = record("rows-straight", 20.0);
  return r;
}

ep::ScanInput input(const ed::Frame& f, const std::vector<Eigen::Vector3f>* points, ec::Side side, double y_d) {
  return {f.stamp, points, f.odom, side, y_d};
}

struct Errors {
  double rms_y = 0, rms_theta = 0, valid_fraction = 0;
  double valid_past_end = 0;  // m travelled past the last frame with a structure while still valid
  double jitter_y = 0;        // RMS change of the y error between consecutive valid scans
  double mean_y = 0;          // mean y error (bias)
  double max_y = 0;           // largest |y error| over the valid scans
};

Errors run(const Recorded& rec, ep::Method method, const ep::TrackerConfig& config = {}) {
  ep::TrackerConfig c = config;
  c.method = method;
  ep::EdgeTracker tracker(c, rec.scenario.sensor_pose, rec.scenario.lidar.kind == ed::SensorKind::Lidar3D);
  const Side piece = rec.sides.front();
  double sy = 0, st = 0, travel = 0, structure_end = -1.0, last_valid = 0.0, sj = 0;
  int scored = 0, valid = 0, steps = 0;
  std::optional<double> last_error;
  double out_mean = 0.0, max_abs = 0.0;
  for (std::size_t i = 0; i < rec.frames.size(); ++i) {
    const auto& f = rec.frames[i];
    if (i > 0) travel += std::hypot(f.truth.x - rec.frames[i - 1].truth.x, f.truth.y - rec.frames[i - 1].truth.y);
    const auto e = tracker.process(input(f, &f.points, piece.side, piece.y_d));
    if (f.frenet) structure_end = travel;
    if (e.valid) last_valid = travel;
    if (travel < 2.0 || !f.frenet) {
      last_error.reset();
      continue;
    }
    ++scored;
    if (!e.valid) {
      last_error.reset();
      continue;
    }
    ++valid;
    const double error = e.state.y - f.frenet->y;
    if (last_error) {
      sj += std::pow(error - *last_error, 2);
      ++steps;
    }
    last_error = error;
    max_abs = std::max(max_abs, std::abs(error));
    out_mean += error;
    sy += error * error;
    st += std::pow(ec::wrap_angle(e.state.theta - f.frenet->theta), 2);
  }
  Errors out;
  out.valid_past_end = std::max(0.0, last_valid - structure_end);
  out.valid_fraction = scored ? static_cast<double>(valid) / scored : 0.0;
  if (valid) {
    out.rms_y = std::sqrt(sy / valid);
    out.rms_theta = std::sqrt(st / valid);
    out.mean_y = out_mean / valid;
  }
  if (steps) out.jitter_y = std::sqrt(sj / steps);
  out.max_y = max_abs;
  return out;
}

}  // namespace

// The README's targets on straight rows: y RMS <= 2 cm, theta RMS <= 0.5 deg,
// valid >= 98 %. CI asserts about twice that on this short run.
TEST(EdgeTracker, FollowsAStraightRowWithinLooseBounds) {
  const Errors e = run(straight_row(), ep::Method::EdgeTrack);
  EXPECT_GE(e.valid_fraction, 0.95);
  EXPECT_LE(e.rms_y, 0.04);
  EXPECT_LE(e.rms_theta, ec::deg2rad(1.0));
}

// The suite's gaps-2d (several missing trees in a row): the README's bound
// is valid >= 98 %, y RMS <= 4 cm; twice that here.
TEST(EdgeTrackerSuite, GapsOfMissingTreesWithinLooseBounds) {
  const Errors e = run(suite_entry("gaps-2d"), ep::Method::EdgeTrack);
  EXPECT_GE(e.valid_fraction, 0.96);
  EXPECT_LE(e.rms_y, 0.08);
}

// The suite's arc-2d (R 25 m): y RMS <= 3 cm, theta RMS <= 1 deg; twice that.
TEST(EdgeTrackerSuite, CurvedRowWithinLooseBounds) {
  const Errors e = run(suite_entry("arc-2d"), ep::Method::EdgeTrack);
  EXPECT_GE(e.valid_fraction, 0.96);
  EXPECT_LE(e.rms_y, 0.06);
  EXPECT_LE(e.rms_theta, ec::deg2rad(2.0));
}

// The suite's scurve-2d (R 20 m left then right): y RMS <= 3 cm, theta RMS
// <= 1 deg is the README's target; this bound is twice it.
// The S-curve's arcs are R 20 m, the tightest row expected. With the
// consensus quadratic bounded at exactly that curvature (0.05 1/m), noise
// bending it a little further cut the row's own trunks: 4.97 cm / 1.91 deg;
// with the 1.2x margin 3.58 cm / 1.36 deg. With today's whole gate: 2.97 cm
// / 1.09 deg, and 4.29 cm / 1.83 deg with the bound at 0.05 (README). Since
// session 8's edge fit (initial fits down to 2 m, Tukey weights) the cut
// trunks cost less: 2.01 cm here, 2.13 cm with the bound at 0.05. Since
// session 10's bent search side (more of the S-curve's far trunks) the bound
// at 0.05 costs θ̃, not y: 2.03 cm / 0.68 deg against 2.07 cm / 0.54 deg
// (and held-out rows-scurve seed 13's valid fraction, 99.3 -> 96.6 %).
TEST(EdgeTrackerSuite, SCurveWithinLooseBounds) {
  const Recorded rec = suite_entry("scurve-2d");
  const Errors e = run(rec, ep::Method::EdgeTrack);
  EXPECT_GE(e.valid_fraction, 0.96);
  EXPECT_LE(e.rms_y, 0.06);
  EXPECT_LE(e.rms_theta, ec::deg2rad(2.0));
  ep::TrackerConfig at_the_row;
  at_the_row.validity.consensus_max_curvature = 0.05;
  EXPECT_GT(run(rec, ep::Method::EdgeTrack, at_the_row).rms_theta, 1.15 * e.rms_theta);
}

// A 3D LiDAR on the suite's vineyard slope (8 % x 4 %, 5 cm roughness,
// R 40 m), 12 m of it. The height band used to reach into the canopy
// (0.25-1.1 m): every tree's cluster was a canopy blob, its centre 10-25 cm
// off the trunk, and this run gave 59 cm. With the trunk-zone band: 3.1 cm,
// 100 % valid (docs/perception.md); about twice that here, and the old
// band must stay clearly worse, so the test says why the band is where it is.
TEST(EdgeTrackerSuite, SlopedVineyardIn3DWithinLooseBounds) {
  const Recorded rec = record(ed::make_scenario("rows-slope", 111, ed::SensorKind::Lidar3D, 12.0));
  ASSERT_EQ(rec.scenario.lidar.kind, ed::SensorKind::Lidar3D);
  const Errors e = run(rec, ep::Method::EdgeTrack);
  EXPECT_GE(e.valid_fraction, 0.95);
  EXPECT_LE(e.rms_y, 0.06);
  EXPECT_LE(e.rms_theta, ec::deg2rad(2.0));
  ep::TrackerConfig canopy_band;
  canopy_band.ground.band_min = 0.25;
  canopy_band.ground.band_max = 1.1;
  EXPECT_GT(run(rec, ep::Method::EdgeTrack, canopy_band).rms_y, 2.0 * e.rms_y);
}

// The README's row end: valid drops to 0 within 1 m after the last tree.
// rows-end seed 2 has a weed on the row line 2.1 m past its last tree. When
// the selection looked 6 m back, only two trunks were left there and the
// weed outvoted them in the consensus: valid 2.4 m past the last tree. With
// 10 m: 0.57 m (rows-end seeds 1-8: 0.44-0.57 m, docs/perception.md). The
// 6 m setting is not asserted worse here: under clang -O1 (the sanitizer
// build) its run happens to end at 0.58 m.
TEST(EdgeTracker, ValidEndsWithinAMetreOfTheLastTreeDespiteAWeedPastIt) {
  const Recorded rec = record("rows-end", 30.0, 2);
  ASSERT_FALSE(rec.frames.back().frenet.has_value()) << "the run must pass the row's end";
  const Errors e = run(rec, ep::Method::EdgeTrack);
  EXPECT_GE(e.valid_fraction, 0.96);
  EXPECT_LE(e.valid_past_end, 1.0);
}

// The same row end. With the canopy rim (session 16) the weed and the far
// trunks behind the robot tie in the consensus's votes: the trunks'
// quadratic holds five points, the weed's four (it drops the trunk 3.4 m
// back), within 1 % of each other's votes. By votes alone the weed won:
// valid 2.54 m past the end; the tie rule (validity.consensus_tie_votes)
// takes the set with more points: 0.65 m. Not in the sanitizer build:
// under clang -O1 the generator's ray casting rounds differently and the
// scans of this seed hold no such tie (votes alone: 0.61 m), so the case
// is gone (scripts/test_sanitize.sh).
TEST(EdgeTracker, AtARowEndTheTieRuleKeepsTheTrunksOverAWeed) {
  const Recorded rec = record("rows-end", 30.0, 2);
  ep::TrackerConfig votes_alone;
  votes_alone.validity.consensus_tie_votes = 0.0;
  ASSERT_GT(run(rec, ep::Method::EdgeTrack, votes_alone).valid_past_end, 1.0)
      << "the weed no longer ties with the trunks: the case is gone";
  EXPECT_LE(run(rec, ep::Method::EdgeTrack).valid_past_end, 1.0);
}

// A straight row of trunks every 2.5 m on the left, 1.5 m from the robot's
// line, its last trunk at x = 20; a stake 0.1 m across stands 3.75 m past
// it, 0.1 m off the line: a step and a half, which the chain takes for the
// next tree, as it took a weed on held-out rows-end seed 13 (valid 4.1 m
// past the end). The robot drives along y = 0 at 1 m/s with exact odometry. Returns
// how far past the last trunk the estimate stays valid, and the valid
// fraction while a trunk is beside or ahead of the sensor.
// A vertical trunk (or stake) of radius r standing at (x, y).
void add_trunk(ed::World& world, double x, double y, double r) {
  ed::Primitive p;
  p.a = {x, y, -0.1};
  p.b = {x, y, 2.0};
  p.radius = r;
  world.primitives.push_back(p);
}

// The 2D scanner of the row worlds (LMS1xx-like, 0.9 m ahead of the
// reference point, 0.6 m up) in a hand-built world; a fixed seed.
struct ScannerRig {
  explicit ScannerRig(const ed::World& world) : caster(world) {}
  std::vector<Eigen::Vector3f> scan(const ed::Pose3& base) {
    return simulate_scan(caster, base.isometry() * mount.isometry(), lidar, rng);
  }
  const ed::RayCaster caster;
  const ed::LidarConfig lidar = ed::lms1xx();
  const ed::Pose3 mount{0.9, 0.0, 0.6, 0.0, 0.0, 0.0};
  std::mt19937_64 rng{7};
};

// The base driven along +x at 1 m/s from x0 (stamp 0 there), one scan per
// LiDAR period, following the row on the left at y_d = -1.5.
struct DriveAlongX {
  ScannerRig& rig;
  ep::EdgeTracker& tracker;
  double x0 = 0.0;
  int step = 0;  // scans so far
  // Scans on up to and including x_end; the last estimate.
  ep::EdgeEstimate to(double x_end) {
    ep::EdgeEstimate e;
    for (; step / rig.lidar.rate_hz <= x_end - x0 + 1e-9; ++step) {
      const double t = step / rig.lidar.rate_hz;
      const ed::Pose3 base{x0 + t, 0.0, 0.0, 0.0, 0.0, 0.0};
      const auto points = rig.scan(base);
      e = tracker.process({t, &points, base, ec::Side::Left, -1.5});
    }
    return e;
  }
};

struct RowEndRun {
  double valid_past_end = 0.0;
  double valid_fraction = 0.0;
};

RowEndRun run_row_ending_in_a_weed(const ep::TrackerConfig& config) {
  constexpr double kSpacing = 2.5, kLastTrunk = 20.0, kRowY = 1.5;
  ed::World world;
  for (double x = -10.0; x <= kLastTrunk + 1e-9; x += kSpacing) add_trunk(world, x, kRowY, 0.08);
  add_trunk(world, kLastTrunk + 1.5 * kSpacing, kRowY - 0.1, 0.05);
  ScannerRig rig(world);
  ep::EdgeTracker tracker(config, rig.mount, false);
  RowEndRun out;
  int beside = 0, valid_beside = 0;
  for (int i = 0;; ++i) {
    const double t = i / rig.lidar.rate_hz;
    const ed::Pose3 base{-2.0 + t, 0.0, 0.0, 0.0, 0.0, 0.0};
    if (base.x > kLastTrunk + 8.0) break;
    const auto points = rig.scan(base);
    const auto e = tracker.process({t, &points, base, ec::Side::Left, -kRowY});
    if (base.x <= kLastTrunk) {
      ++beside;
      valid_beside += e.valid ? 1 : 0;
    } else if (e.valid) {
      out.valid_past_end = base.x - kLastTrunk;
    }
  }
  out.valid_fraction = static_cast<double>(valid_beside) / beside;
  return out;
}

// The end of the structure from sorted arc lengths: a last step between one
// and two median steps, off both, after steps that keep the rhythm, is cut.
TEST(StructureEnd, CutsOnlyALastStepBetweenOneAndTwoTreeSteps) {
  using ep::detail::structure_end;
  const std::vector<double> row{0.0, 2.5, 5.0, 7.5};
  auto with_last = [&](double steps) {
    std::vector<double> s = row;
    s.push_back(7.5 + steps * 2.5);
    return s;
  };
  EXPECT_TRUE(std::isnan(structure_end({}, 0.3)));
  EXPECT_DOUBLE_EQ(structure_end({0.0, 2.5, 6.25}, 0.3), 6.25);  // two steps: no rhythm to judge
  EXPECT_DOUBLE_EQ(structure_end(with_last(1.5), 0.3), 7.5);     // a weed a step and a half on
  EXPECT_DOUBLE_EQ(structure_end(with_last(1.31), 0.3), 7.5);
  EXPECT_DOUBLE_EQ(structure_end(with_last(1.69), 0.3), 7.5);
  EXPECT_DOUBLE_EQ(structure_end(with_last(1.29), 0.3), with_last(1.29).back());  // a jittered tree
  EXPECT_DOUBLE_EQ(structure_end(with_last(1.71), 0.3), with_last(1.71).back());  // one missing
  EXPECT_DOUBLE_EQ(structure_end(with_last(2.0), 0.3), 12.5);
  EXPECT_DOUBLE_EQ(structure_end(with_last(3.7), 0.3), with_last(3.7).back());  // a gap's jitter
  EXPECT_DOUBLE_EQ(structure_end(with_last(0.5), 0.3), with_last(0.5).back());  // a post
  EXPECT_DOUBLE_EQ(structure_end(with_last(1.5), 0.0), with_last(1.5).back());  // off
  // A post's half step before the end breaks the rhythm: nothing is judged.
  EXPECT_DOUBLE_EQ(structure_end({0.0, 2.5, 3.75, 6.25, 10.0}, 0.3), 10.0);
  // Gaps of missing trees keep the rhythm.
  EXPECT_DOUBLE_EQ(structure_end({0.0, 2.5, 7.5, 10.0, 13.75}, 0.3), 10.0);
  // Repeated arc lengths (a median step of 0) judge nothing.
  EXPECT_DOUBLE_EQ(structure_end({1.0, 1.0, 1.0, 1.0, 5.0}, 0.3), 5.0);
}

// Γ at the robot: runs with the travel, on the followed side, no sharper
// than a row; the first failure named.
TEST(ImplausibleEdge, BackwardsWrongSideOrTooSharpAreNamed) {
  using ep::detail::implausible_edge;
  auto at = [](double y, double theta, double c) {
    ec::FrenetState s;
    s.y = y;
    s.theta = theta;
    s.curvature = c;
    return s;
  };
  const auto L = ec::Side::Left, R = ec::Side::Right;
  EXPECT_EQ(implausible_edge(at(-1.5, 0.1, 0.01), L, 0.1), nullptr);
  EXPECT_EQ(implausible_edge(at(1.5, -0.1, -0.01), R, 0.1), nullptr);
  EXPECT_EQ(implausible_edge(at(1.5, 1.5, 0.0), R, 0.1), nullptr);  // 86°: steep, still forward
  EXPECT_STREQ(implausible_edge(at(-0.1, ec::deg2rad(175.0), 0.0), L, 0.1),
               "edge runs against the travel direction");
  EXPECT_STREQ(implausible_edge(at(-0.1, ec::deg2rad(-91.0), 0.0), L, 0.1),
               "edge runs against the travel direction");
  EXPECT_STREQ(implausible_edge(at(4.33, -0.79, 0.0), L, 0.1),
               "edge on the wrong side of the robot");
  EXPECT_STREQ(implausible_edge(at(-1.0, 0.0, 0.0), R, 0.1), "edge on the wrong side of the robot");
  EXPECT_STREQ(implausible_edge(at(0.0, 0.0, 0.0), R, 0.1),
               "edge on the wrong side of the robot");  // on Γ
  EXPECT_STREQ(implausible_edge(at(-1.5, 0.0, 0.17), L, 0.1), "implausible curvature at the robot");
  EXPECT_EQ(implausible_edge(at(-1.5, 0.0, 0.17), L, 0.0), nullptr);  // no limit
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(implausible_edge(at(nan, 0.0, 0.0), L, 0.0), nullptr);
  EXPECT_NE(implausible_edge(at(-1.5, nan, 0.0), L, 0.0), nullptr);
  EXPECT_NE(implausible_edge(at(-1.5, 0.0, nan), L, 0.1), nullptr);
  EXPECT_NE(implausible_edge(at(-1.5, 0.0, nan), L, 0.0), nullptr);  // with no limit too
}

// The canopy rim is a 2D scan's: a 3D band stacks canopy sections of
// different radii (arc-3d 5.71 -> 12.43 cm with it), so a 3D tracker turns
// it off whatever the configuration says. So is the straightness test of
// a segment: the band's merged canopy bases are nearer the row as faces.
TEST(EdgeTracker, TheCanopyRimAndTheStraightSegmentAreForTwoDimensionalScansOnly) {
  ep::TrackerConfig config;
  config.model.canopy_envelope_bin_deg = 20.0;
  EXPECT_DOUBLE_EQ(ep::EdgeTracker(config, {}, false).config().model.canopy_envelope_bin_deg, 20.0);
  EXPECT_DOUBLE_EQ(ep::EdgeTracker(config, {}, true).config().model.canopy_envelope_bin_deg, 0.0);
  // Likewise the straightness test of a segment (model.segment_min_inliers).
  EXPECT_DOUBLE_EQ(ep::EdgeTracker(config, {}, false).config().model.segment_min_inliers, 0.5);
  EXPECT_DOUBLE_EQ(ep::EdgeTracker(config, {}, true).config().model.segment_min_inliers, 0.0);
}

// validity.end_step_tolerance: where the points keep the row's rhythm, a
// last step between one and two spacings, off both, does not extend the
// structure. Measured: valid 4.2 m past the last trunk without the rule,
// under 0.6 m with it.
TEST(EdgeTracker, AnObjectAStepAndAHalfPastTheLastTrunkDoesNotExtendTheRow) {
  ep::TrackerConfig off;
  off.validity.end_step_tolerance = 0.0;
  const RowEndRun before = run_row_ending_in_a_weed(off);
  ASSERT_GT(before.valid_past_end, 3.0) << "the chain no longer takes the stem: the case is gone";
  const RowEndRun e = run_row_ending_in_a_weed(ep::TrackerConfig{});
  EXPECT_LE(e.valid_past_end, 1.0);
  EXPECT_GE(e.valid_fraction, 0.98);
}

// validity.back_margin_span: the robot drives up to 2.5 m before the first
// trunk of what it sees on the left. Three trunks over 3 m are not
// extrapolated back that far (1.8 m at most); a row of trunks every 2.5 m
// is (back_margin, 4 m: a robot nearing a row's start). Trunks 0.4 m thick:
// a thin one seen from one side fills fewer map columns than a cluster
// needs (docs/perception.md, "Session 11").
TEST(EdgeTracker, AFewTrunksAheadAreNotExtrapolatedBackToTheRobot) {
  auto valid_at_the_end = [](const std::vector<double>& trunks, const ep::TrackerConfig& config) {
    ed::World world;
    for (double x : trunks) add_trunk(world, x, 1.5, 0.2);
    ScannerRig rig(world);
    ep::EdgeTracker tracker(config, rig.mount, false);
    // Driving up: one viewpoint fills too few map columns of a trunk.
    return DriveAlongX{rig, tracker, trunks.front() - 7.5}.to(trunks.front() - 2.5);
  };
  const std::vector<double> few{10.0, 11.5, 13.0};
  std::vector<double> row;
  for (double x = 10.0; x <= 30.0; x += 2.5) row.push_back(x);
  ep::TrackerConfig off;
  off.validity.back_margin_span = 0.0;
  EXPECT_TRUE(valid_at_the_end(few, off).valid) << "without the limit the case is gone";
  const ep::EdgeEstimate e = valid_at_the_end(few, ep::TrackerConfig{});
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.status, "structure not reached yet");
  const ep::EdgeEstimate r = valid_at_the_end(row, ep::TrackerConfig{});
  EXPECT_TRUE(r.valid) << r.status;
  EXPECT_NEAR(r.state.y, -1.5, 0.03);
}

// Γ is extended only fit.extrapolate (3 m) before its first point; a robot
// further back used to project onto that end, s stopped there, and the
// back margins passed whenever they allowed 3 m or more. Four trunks over
// 6 m allow 0.6 x 6 = 3.6 m (validity.back_margin_span): 4.5 m before the
// first is not reached yet, 3.3 and 2.5 m before it are (docs/perception.md,
// "Session 14").
TEST(EdgeTracker, TheBackMarginHoldsBeyondTheExtendedEdge) {
  ed::World world;
  for (double x = 10.0; x <= 16.0; x += 2.0) add_trunk(world, x, 1.5, 0.2);
  ScannerRig rig(world);
  ep::EdgeTracker tracker(ep::TrackerConfig{}, rig.mount, false);
  DriveAlongX drive{rig, tracker};
  const ep::EdgeEstimate far = drive.to(5.5);  // 4.5 m before the first trunk
  EXPECT_FALSE(far.valid) << "y " << far.state.y;
  EXPECT_EQ(far.status, "structure not reached yet");
  // 3.3 m before it the robot is still behind Γ's extension, and valid; s
  // advances with the travel there too (it used to wait for the extension).
  const ep::EdgeEstimate behind = drive.to(6.7);
  EXPECT_TRUE(behind.valid) << behind.status;
  const ep::EdgeEstimate near = drive.to(7.5);  // 2.5 m before it
  EXPECT_TRUE(near.valid) << near.status;
  EXPECT_NEAR(near.state.y, -1.5, 0.03);
  EXPECT_NEAR(near.state.s - behind.state.s, 0.8, 0.05);
}

// Rows of trunks about 2.5 m apart on circles round the origin; the robot
// drives the circle of radius `path` at 1 m/s for 20 m with exact odometry,
// clockwise or not, following the row of radius `followed` on `side`.
struct CircleCourse {
  double path = 18.5;
  bool clockwise = true;
  double followed = 20.0;
  std::vector<double> rows{20.0};
  ec::Side side = ec::Side::Left;
  int every = 1;  // every n-th trunk stands (2: every other one is missing)
};

struct CircleRun {
  int max_across = 0;        // most edge points of one scan across the heading line
  double max_off_row = 0.0;  // m: farthest edge point from the followed circle
  double rms_y = 0.0;        // over the valid scans after the first 2 m
  double valid_fraction = 0.0;
};

CircleRun run_circle(const CircleCourse& course, const ep::TrackerConfig& config) {
  constexpr double kPi = 3.14159265358979323846;
  ed::World world;
  for (double radius : course.rows) {
    const int n = static_cast<int>(std::lround(2.0 * kPi * radius / 2.5));
    for (int k = 0; k < n; k += course.every) {
      const double a = 2.0 * kPi * k / n;
      add_trunk(world, radius * std::cos(a), radius * std::sin(a), 0.08);
    }
  }
  ScannerRig rig(world);
  ep::EdgeTracker tracker(config, rig.mount, false);
  const double y_d = course.side == ec::Side::Left ? -std::abs(course.followed - course.path)
                                                   : std::abs(course.followed - course.path);
  const double turn = course.clockwise ? -1.0 : 1.0;
  CircleRun out;
  int scored = 0, valid = 0;
  double sum = 0.0;
  const int scans = static_cast<int>(20.0 * rig.lidar.rate_hz);
  for (int i = 0; i < scans; ++i) {
    const double t = i / rig.lidar.rate_hz;
    const double phi = turn * t / course.path;
    const ed::Pose3 base{course.path * std::cos(phi), course.path * std::sin(phi), 0.0, 0.0, 0.0,
                         phi + turn * 0.5 * kPi};
    const auto points = rig.scan(base);
    const auto e = tracker.process({t, &points, base, course.side, y_d});
    const double sign = course.side == ec::Side::Left ? 1.0 : -1.0;
    int across = 0;
    for (const auto& q : e.edge_points) {
      const double left =
          -std::sin(base.yaw) * (q.x() - base.x) + std::cos(base.yaw) * (q.y() - base.y);
      across += sign * left < 0.0 ? 1 : 0;
      out.max_off_row = std::max(out.max_off_row, std::abs(q.norm() - course.followed));
    }
    out.max_across = std::max(out.max_across, across);
    if (t < 2.0) continue;  // the map fills first
    ++scored;
    if (!e.valid) continue;
    ++valid;
    sum += (e.state.y - y_d) * (e.state.y - y_d);
  }
  out.rms_y = valid > 0 ? std::sqrt(sum / valid) : 0.0;
  out.valid_fraction = static_cast<double>(valid) / scored;
  return out;
}

// selection.stretch_follows_bend: the searched side ends at the heading line
// bent like an R 40 m row, so the trunks of a tight row seen from the inside
// of its curve stay candidates where the row crosses the line (7.6 m ahead
// and behind, 1.5 m inside an R 20 m row), on either side. Measured (left):
// up to 4 edge points across the line, none with the straight line; y RMS
// 4.6 -> 4.4 mm.
TEST(EdgeTracker, ARowSeenFromInsideItsCurveKeepsTheTrunksAcrossTheHeadingLine) {
  ep::TrackerConfig straight;
  straight.selection.stretch_follows_bend = false;
  CircleCourse right_side;
  right_side.clockwise = false;  // the outer row is on the robot's right
  right_side.side = ec::Side::Right;
  for (const CircleCourse& course : {CircleCourse{}, right_side}) {
    const std::string name = course.side == ec::Side::Left ? "left" : "right";
    EXPECT_EQ(run_circle(course, straight).max_across, 0) << name;
    const CircleRun e = run_circle(course, ep::TrackerConfig{});
    EXPECT_GE(e.max_across, 1) << name;
    EXPECT_LE(e.max_off_row, 0.15) << name;
    EXPECT_GE(e.valid_fraction, 0.98) << name;
    EXPECT_LE(e.rms_y, 0.03) << name;
  }
}

// The bent side lets more of the far side in: following the inner row of a
// left turn (R 20 m, the robot 1.5 m outside it), the row across the alley
// (R 24 m, 2.5 m to the right) curves towards the heading line and enters
// the searched stretch 8 m ahead. It must never join the edge, nor cost
// what the run without it gets (measured: 97.8 % valid with it, 97.1 %
// without; 5.0 mm y RMS).
TEST(EdgeTracker, TheFarRowAcrossTheHeadingLineNeverJoinsTheEdge) {
  CircleCourse inner;
  inner.path = 21.5;
  inner.clockwise = false;  // turning left: the inner row on the left
  const CircleRun alone = run_circle(inner, ep::TrackerConfig{});
  inner.rows = {20.0, 24.0};
  const CircleRun e = run_circle(inner, ep::TrackerConfig{});
  EXPECT_LE(e.max_off_row, 0.15);
  EXPECT_GE(e.valid_fraction, alone.valid_fraction - 0.01);
  EXPECT_LE(e.rms_y, alone.rms_y + 0.005);
  EXPECT_LE(e.rms_y, 0.03);
}

// selection.chain_prior_tolerance: seen from the inside of an R 20 m row
// whose every other tree is missing (trunks 5 m apart), a chain of the trunk
// beside the robot and the next one ahead points more than row_gap off the
// trunk behind, and two points are no estimate; the previous Γ holds that
// trunk. Measured: valid on 1.6 % of the scans without, 85 % with (the
// first 4 s are lost: acquiring has no previous Γ); y RMS 6.9 mm.
TEST(EdgeTracker, ThePreviousEdgeCarriesTheChainBackRoundATightBend) {
  CircleCourse sparse;
  sparse.every = 2;
  ep::TrackerConfig off;
  off.selection.chain_prior_tolerance = 0.0;
  EXPECT_LE(run_circle(sparse, off).valid_fraction, 0.2)
      << "the chain reaches back without it: the case is gone";
  const CircleRun e = run_circle(sparse, ep::TrackerConfig{});
  EXPECT_GE(e.valid_fraction, 0.75);
  EXPECT_LE(e.max_off_row, 0.15);
  EXPECT_LE(e.rms_y, 0.03);
}

// rows-arc seed 22: beside the robot 2-6 m into the run, weeds 0.6 m behind
// the trunks (small solid circles at the scan height; the trunks are rings
// of low canopy) outvote the trunks' quadratic by a few per cent of the
// votes, and the majority rule moved Γ onto them for 4 m. A jump that far
// between two scans is now held back for up to 2 m of travel or 2 s
// (validity.consensus_jump_hold, _time).
TEST(EdgeTracker, WeedsBehindTheRowDoNotPullTheEdgeOffTheTrunks) {
  // The row's length is part of the world's random draws: 40 m (the
  // held-out dataset), of which the first 300 scans (12 m) hold the case.
  const Recorded rec = record(ed::make_scenario("rows-arc", 22, std::nullopt, 40.0), 300);
  ep::TrackerConfig at_once;
  at_once.validity.consensus_jump_hold = 0.0;
  const Errors jumped = run(rec, ep::Method::EdgeTrack, at_once);
  ASSERT_GE(jumped.max_y, 0.4) << "the weeds no longer win the vote: the case is gone";
  const Errors e = run(rec, ep::Method::EdgeTrack);
  // Measured: taken at once, max 70.5 cm, RMS 44.5 cm; held, 12.5 and 4.9 cm
  // (what is left is a 10 cm episode at the start, before the hold), valid
  // 100 %. Not in the sanitizer build: under clang -O1 the weeds win 2 m
  // later, when the trunk beside the robot has just passed behind it, and
  // a prior with no point ahead holds nothing (49 cm max;
  // scripts/test_sanitize.sh).
  EXPECT_GE(e.valid_fraction, 0.98);
  EXPECT_LE(e.max_y, 0.25);
  EXPECT_LE(e.rms_y, 0.08);
}

// rows-scurve seed 22: 3.8 s in, no quadratic holds half the votes: the
// previous Γ's three trunks beside the robot against three weeds 0.6 m
// behind them and two trunks ahead, where the S-curve bends. The points then
// went to the fit as they were, weeds too; the next scan's fit failed and,
// with no previous Γ left, the weeds' quadratic started a new track (48 cm
// RMS, 73 cm max over these 12 m, with the canopy rim). Without a majority,
// points more than validity.consensus_fallback_gate (0.4 m) off the
// previous Γ now stay out of the fit. Not in the sanitizer build: under
// clang -O1 the generator writes sibling scans of this seed, on which the
// weeds win another way, gate or not (31 cm RMS, 51 cm max;
// scripts/test_sanitize.sh, docs/perception.md "Session 16").
TEST(EdgeTracker, WithoutAMajorityPointsFarOffThePreviousEdgeStayOutOfTheFit) {
  const Recorded rec = record(ed::make_scenario("rows-scurve", 22, std::nullopt, 40.0), 300);
  ep::TrackerConfig all_points;
  all_points.validity.consensus_fallback_gate = 0.0;
  const Errors taken = run(rec, ep::Method::EdgeTrack, all_points);
  ASSERT_GE(taken.max_y, 0.4) << "the weeds no longer reach the fit: the case is gone";
  const Errors e = run(rec, ep::Method::EdgeTrack);
  // Measured: 3.1 cm RMS, 8.2 cm max, valid 100 %.
  EXPECT_GE(e.valid_fraction, 0.98);
  EXPECT_LE(e.max_y, 0.2);
  EXPECT_LE(e.rms_y, 0.06);
}

// rows-foliage: canopies from 0.3 m, 1.5 m apart, merge into clusters whose
// long, thin, wavy near face was taken for a segment (a hedge's or a
// wall's), its edge points a canopy's radius towards the robot. A line
// explains few of such a face's points: model.segment_min_inliers makes it
// a blob.
TEST(EdgeTracker, MergedCanopiesDoNotBecomeAFaceOfTheRow) {
  const Recorded rec = record("rows-foliage", 20.0);
  ep::TrackerConfig faces;
  faces.model.segment_min_inliers = 0.0;
  const Errors before = run(rec, ep::Method::EdgeTrack, faces);
  ASSERT_GE(before.max_y, 0.25) << "no face pulls the edge any more: the case is gone";
  const Errors e = run(rec, ep::Method::EdgeTrack);
  // Measured on these 20 m: as faces 20.3 cm RMS, 47.4 cm max, mean +16.1
  // cm (towards the robot); as blobs 10.9, 24.8, +9.9 cm; valid 99.6 %
  // both. Under clang -O1 (sibling scans, scripts/test_sanitize.sh) 16.9 /
  // 31.3 cm as faces, 9.2 / 16.6 cm as blobs. The rest is the canopies'
  // own bias (README: heavy foliage).
  EXPECT_GE(e.valid_fraction, 0.98);
  EXPECT_LE(e.rms_y, 0.15);
  EXPECT_LE(e.max_y, 0.35);
  EXPECT_LT(e.mean_y, before.mean_y - 0.03);
}

// The row is static in odom: blending the previous state, carried along the
// new Γ, into each estimate (StateFilterConfig) damps the jumps between
// near-tied selections and biases nothing (the robot's motion is exact).
TEST(EdgeTracker, TheStateFilterDampsScanToScanJumpsWithoutBias) {
  const Recorded rec = record("rows-noisy", 15.0);
  ep::TrackerConfig off;
  off.filter.length = 0.0;
  const Errors raw = run(rec, ep::Method::EdgeTrack, off);
  const Errors filtered = run(rec, ep::Method::EdgeTrack);
  // Measured: jitter 5.5 -> 0.9 mm, y RMS 1.15 -> 0.99 cm.
  EXPECT_LT(filtered.jitter_y, 0.7 * raw.jitter_y);
  EXPECT_LT(filtered.rms_y, raw.rms_y + 0.002);
  EXPECT_NEAR(filtered.mean_y, raw.mean_y, 0.003);
  EXPECT_GE(filtered.valid_fraction, raw.valid_fraction);
}

// rows-arc seed 2 starts beside a missing tree on the clothoid: the next
// trunk is 4.8 m on, 0.9 m off the line through the first two. Chaining
// with a straight-line tolerance never found the row, so the robot never
// started (README, closed loop).
TEST(EdgeTracker, FindsACurvedRowAcrossAMissingTreeFromTheFirstScan) {
  const ed::Scenario sc = ed::make_scenario("rows-arc", 2, std::nullopt, 40.0);
  ed::SequenceGenerator gen(sc);
  ep::EdgeTracker tracker(ep::TrackerConfig{}, sc.sensor_pose, false);
  for (int i = 0; i < 5 && !gen.done(); ++i) {
    const ed::Frame f = gen.next();
    const auto e = tracker.process(input(f, &f.points, f.piece->side, f.piece->y_d));
    ASSERT_TRUE(e.valid) << "scan " << i << ": " << e.status;
    ASSERT_TRUE(f.frenet.has_value());
    // One scan of each trunk: its centre is a few cm off, so is the edge.
    EXPECT_NEAR(e.state.y, f.frenet->y, 0.15) << "scan " << i;
  }
}

TEST(EdgeTracker, BaselinesRunThroughTheSameCodePath) {
  for (auto m : {ep::Method::Poly2, ep::Method::Line}) {
    const Errors e = run(straight_row(), m);
    EXPECT_GE(e.valid_fraction, 0.9) << ep::to_string(m);
    EXPECT_LE(e.rms_y, 0.06) << ep::to_string(m);
  }
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    rec_ = &straight_row();
    piece_ = &rec_->sides.front();
  }
  // Feeds the first n frames normally.
  void warm_up(ep::EdgeTracker& t, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto& f = rec_->frames[i];
      last_ = t.process(input(f, &f.points, piece_->side, piece_->y_d));
    }
  }
  const Recorded* rec_ = nullptr;
  const Side* piece_ = nullptr;
  ep::EdgeEstimate last_;
};

TEST_F(BadInput, EmptyScanIsInvalidNotACrash) {
  ep::EdgeTracker t({}, rec_->scenario.sensor_pose, false);
  const std::vector<Eigen::Vector3f> empty;
  const auto e = t.process(input(rec_->frames[0], &empty, piece_->side, piece_->y_d));
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.status.find("no structure"), std::string::npos) << e.status;
  const auto none = t.process(input(rec_->frames[1], nullptr, piece_->side, piece_->y_d));
  EXPECT_FALSE(none.valid);
}

TEST_F(BadInput, NanAndInfPointsAreDroppedWithoutChangingTheResult) {
  ep::EdgeTracker clean({}, rec_->scenario.sensor_pose, false);
  ep::EdgeTracker dirty({}, rec_->scenario.sensor_pose, false);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  ep::EdgeEstimate a, b;
  for (std::size_t i = 0; i < 60; ++i) {
    const auto& f = rec_->frames[i];
    auto pts = f.points;
    pts.insert(pts.begin(), {Eigen::Vector3f(nan, 0, 0), Eigen::Vector3f(1, inf, 0), Eigen::Vector3f(0, 0, -inf)});
    a = clean.process(input(f, &f.points, piece_->side, piece_->y_d));
    b = dirty.process(input(f, &pts, piece_->side, piece_->y_d));
  }
  ASSERT_TRUE(a.valid);
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_DOUBLE_EQ(a.state.y, b.state.y);
  EXPECT_DOUBLE_EQ(a.state.theta, b.state.theta);
}

TEST_F(BadInput, OnlyFarRowPointsNeverGiveAnEstimate) {
  // Keep only what lies more than |y_d| + 2 m to the left of the robot: the
  // row behind the followed one. Fresh tracker, and after tracking.
  auto far_only = [&](const ed::Frame& f) {
    std::vector<Eigen::Vector3f> out;
    const Eigen::Isometry3d s = rec_->scenario.sensor_pose.isometry();
    for (const auto& p : f.points) {
      const Eigen::Vector3d b = s * p.cast<double>();
      if (b.y() > std::abs(piece_->y_d) + 2.0) out.push_back(p);
    }
    return out;
  };
  ep::EdgeTracker fresh({}, rec_->scenario.sensor_pose, false);
  for (std::size_t i = 0; i < 40; ++i) {
    const auto& f = rec_->frames[i];
    const auto pts = far_only(f);
    EXPECT_FALSE(fresh.process(input(f, &pts, piece_->side, piece_->y_d)).valid) << i;
  }
}

TEST_F(BadInput, TimeGoingBackwardsIsRejectedAndTrackingGoesOn) {
  ep::EdgeTracker t({}, rec_->scenario.sensor_pose, false);
  warm_up(t, 80);
  ASSERT_TRUE(last_.valid);
  const auto& old = rec_->frames[50];
  const auto e = t.process(input(old, &old.points, piece_->side, piece_->y_d));
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.status.find("backwards"), std::string::npos);
  const auto& next = rec_->frames[80];
  EXPECT_TRUE(t.process(input(next, &next.points, piece_->side, piece_->y_d)).valid);
}

TEST_F(BadInput, PoseJumpResetsTheMapAndRecovers) {
  ep::EdgeTracker t({}, rec_->scenario.sensor_pose, false);
  warm_up(t, 80);
  auto f = rec_->frames[80];
  f.odom.x += 50.0;  // odometry jumps 50 m
  const auto e = t.process(input(f, &f.points, piece_->side, piece_->y_d));
  EXPECT_NE(e.status.find("pose jump"), std::string::npos) << e.status;
  bool recovered = false;
  for (std::size_t i = 81; i < 120; ++i) {
    auto g = rec_->frames[i];
    g.odom.x += 50.0;
    recovered = recovered || t.process(input(g, &g.points, piece_->side, piece_->y_d)).valid;
  }
  EXPECT_TRUE(recovered);
}

TEST_F(BadInput, SensorPoseThatPutsEveryPointBehindTheRobotGivesNoEstimate) {
  ed::Pose3 behind = rec_->scenario.sensor_pose;
  behind.x = -40.0;  // a mounting error: the sensor 40 m behind the robot
  ep::EdgeTracker t({}, behind, false);
  for (std::size_t i = 0; i < 30; ++i) {
    const auto& f = rec_->frames[i];
    const auto e = t.process(input(f, &f.points, piece_->side, piece_->y_d));
    EXPECT_FALSE(e.valid);
    EXPECT_TRUE(e.edge_points.empty());
  }
}

TEST_F(BadInput, NonFinitePoseOrStampIsInvalid) {
  ep::EdgeTracker t({}, rec_->scenario.sensor_pose, false);
  auto f = rec_->frames[0];
  f.odom.yaw = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(t.process(input(f, &f.points, piece_->side, piece_->y_d)).valid);
  auto g = rec_->frames[1];
  g.stamp = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(t.process(input(g, &g.points, piece_->side, piece_->y_d)).valid);
}

// Structures that are not tree rows, built directly (no dataset): a wall
// with a corner, a row with branches across the alley, a side switch. A 2D
// LiDAR at the reference point (270°, 0.5°, exact ranges) ray-casts faces
// (line segments) and trunks (circles).
namespace {

struct Scene {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> faces;
  std::vector<std::pair<Eigen::Vector2d, double>> trunks;

  std::vector<Eigen::Vector3f> scan(const ed::Pose2& robot) const {
    std::vector<Eigen::Vector3f> out;
    const Eigen::Vector2d o(robot.x, robot.y);
    for (double a = -0.75 * M_PI; a <= 0.75 * M_PI; a += M_PI / 360.0) {
      const Eigen::Vector2d d(std::cos(robot.yaw + a), std::sin(robot.yaw + a));
      double best = 20.0;
      for (const auto& [p, q] : faces) {
        const Eigen::Vector2d e = q - p, w = p - o;
        const double den = d.x() * e.y() - d.y() * e.x();
        if (std::abs(den) < 1e-12) continue;
        const double t = (w.x() * e.y() - w.y() * e.x()) / den, u = (w.x() * d.y() - w.y() * d.x()) / den;
        if (t > 0.05 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
      }
      for (const auto& [c, r] : trunks) {
        const Eigen::Vector2d w = o - c;
        const double b = w.dot(d), disc = b * b - (w.squaredNorm() - r * r);
        if (disc >= 0.0 && -b - std::sqrt(disc) > 0.05) best = std::min(best, -b - std::sqrt(disc));
      }
      if (best < 20.0) out.emplace_back(static_cast<float>(best * std::cos(a)), static_cast<float>(best * std::sin(a)), 0.0f);
    }
    return out;
  }
};

struct Step {
  ed::Pose2 pose;
  ec::Side side;
  double y_d;
};

ep::EdgeEstimate feed(ep::EdgeTracker& t, const Scene& scene, const Step& s, double stamp) {
  const auto pts = scene.scan(s.pose);
  return t.process({stamp, &pts, ed::Pose3{s.pose.x, s.pose.y, 0.0, 0.0, 0.0, s.pose.yaw}, s.side, s.y_d});
}

// The estimate after ten scans of a robot standing at the origin.
ep::EdgeEstimate standing(ep::EdgeTracker& t, const Scene& scene, ec::Side side, double y_d) {
  ep::EdgeEstimate e;
  for (int i = 0; i < 10; ++i) e = feed(t, scene, {{0.0, 0.0, 0.0}, side, y_d}, 0.04 * i);
  return e;
}

// The robot 1 m outside a wall's 90° corner (wall on its right): along y = -1
// to x = 5, round the corner on a circle of 1 m about (5, -1), down x = 6.
std::vector<Step> round_the_corner() {
  std::vector<Step> path;
  for (double x = 0.0; x < 5.0; x += 0.04) path.push_back({{x, 0.0, 0.0}, ec::Side::Right, 1.0});
  for (double phi = 0.0; phi < 0.5 * M_PI; phi += 0.04) {
    path.push_back({{5.0 + std::sin(phi), -1.0 + std::cos(phi), -phi}, ec::Side::Right, 1.0});
  }
  for (double y = -1.0; y > -4.5; y -= 0.04) path.push_back({{6.0, y, -0.5 * M_PI}, ec::Side::Right, 1.0});
  return path;
}

}  // namespace

TEST(EdgeTrackerStructures, FollowsAWallRoundA90DegreeCorner) {
  Scene scene;
  scene.faces = {{{-3.0, -1.0}, {5.0, -1.0}}, {{5.0, -1.0}, {5.0, -6.0}}};
  // The row profile: corners are split and turned in both profiles. At the
  // apex a few scans' Γ curves harder than validity.max_curvature (0.1 1/m)
  // and is invalid, by design; hence 85 % valid on the arc, not all.
  ep::EdgeTracker t({}, ed::Pose3{}, false);
  const auto path = round_the_corner();
  int arc = 0, arc_valid = 0, after = 0, after_valid = 0;
  double arc_sq = 0.0;
  bool sees_the_turn_ahead = false;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const ed::Pose2& p = path[i].pose;
    const auto e = feed(t, scene, path[i], 0.04 * static_cast<double>(i));
    const bool on_arc = p.yaw < 0.0 && p.yaw > -0.5 * M_PI + 1e-9;
    if (on_arc && p.yaw > -0.6) {
      // Starting the turn (the face after the corner comes into view only
      // past it): that face is already part of the edge.
      for (const auto& q : e.edge_points) sees_the_turn_ahead = sees_the_turn_ahead || q.y() < -1.5;
    }
    if (on_arc) {
      ++arc;
      arc_valid += e.valid;
      // The distance to a sharp corner is 1 m all round; Γ (C2) rounds the
      // corner, so y is off by tens of cm at worst, never metres.
      if (e.valid) {
        EXPECT_NEAR(e.state.y, 1.0, 0.45) << "phi " << -p.yaw;
        arc_sq += std::pow(e.state.y - 1.0, 2);
      }
    }
    if (p.y < -2.5) {  // 1.5 m past the corner, along the second face
      ++after;
      after_valid += e.valid;
      if (e.valid) {
        EXPECT_NEAR(e.state.y, 1.0, 0.05) << p.y;
        EXPECT_NEAR(e.state.theta, 0.0, ec::deg2rad(3.0)) << p.y;
      }
    }
  }
  EXPECT_TRUE(sees_the_turn_ahead);
  ASSERT_GT(arc, 30);
  EXPECT_GE(arc_valid, 0.85 * arc);
  EXPECT_LT(std::sqrt(arc_sq / std::max(arc_valid, 1)), 0.2);
  ASSERT_GT(after, 30);
  EXPECT_EQ(after_valid, after);
}

// A branch across the alley (from a trunk towards the robot) is a thin
// segment across the row: it is seen, and never chained into the edge.
TEST(EdgeTrackerStructures, BranchAcrossATreeRowIsStillRejected) {
  Scene scene;
  for (int k = 0; k <= 8; ++k) scene.trunks.push_back({{2.5 * k, 1.5}, 0.1});
  // 1.2 m long: a segment (a shorter one, or the tip of one half hidden, is
  // a blob: the consensus gate's business, not this test's). Across the
  // beams, so it hides little of the row: the trunk ahead of it still chains.
  scene.faces = {{{10.0, 1.4}, {10.05, 0.2}}};
  ep::EdgeTracker t({}, ed::Pose3{}, false);
  int n = 0, valid = 0;
  bool branch_seen = false;
  for (double x = 0.0; x <= 8.0; x += 0.04, ++n) {
    const auto e = feed(t, scene, {{x, 0.0, 0.0}, ec::Side::Left, -1.5}, 0.04 * n);
    for (const auto& q : e.candidates) branch_seen = branch_seen || (q.y() > 0.5 && q.y() < 1.2);
    for (const auto& q : e.edge_points) EXPECT_GT(q.y(), 1.3) << "x " << x;

    if (!e.valid) continue;
    ++valid;
    EXPECT_NEAR(e.state.y, -1.5, 0.05) << "x " << x;
    EXPECT_NEAR(e.state.theta, 0.0, ec::deg2rad(2.0)) << "x " << x;
  }
  EXPECT_TRUE(branch_seen);  // the branch is a structure candidate, rejected by the selection
  EXPECT_GE(valid, 0.9 * n);  // small trunks far ahead fill < 3 voxel columns
}

// The side switches mid-run (a dataset's side_schedule): the structure on
// the new side is acquired within a few scans.
TEST(EdgeTrackerStructures, SideSwitchReacquiresTheStructureOnTheNewSide) {
  Scene scene;
  scene.faces = {{{-5.0, -1.0}, {14.0, -1.0}}, {{2.0, 1.2}, {14.0, 1.2}}};
  ep::EdgeTracker t({}, ed::Pose3{}, false);
  int n = 0, late = 0;
  for (double x = 0.0; x <= 7.0; x += 0.04, ++n) {
    const bool left = x >= 3.0;
    const auto e = feed(t, scene, {{x, 0.0, 0.0}, left ? ec::Side::Left : ec::Side::Right, left ? -1.2 : 1.0},
                        0.04 * n);
    if (x < 1.0 || (left && x < 3.2)) continue;  // acquisition; 5 scans after the switch
    if (!e.valid) {
      ++late;
      continue;
    }
    EXPECT_NEAR(e.state.y, left ? -1.2 : 1.0, 0.03) << "x " << x;
    EXPECT_NEAR(e.state.theta, 0.0, ec::deg2rad(1.0)) << "x " << x;
  }
  EXPECT_EQ(late, 0);
}

// A wall that crosses the robot's heading line 1.5 m ahead, at 34° (a room's
// far wall seen past a corner): only its part on the left is a candidate,
// and the line through it, extended back, has the robot on its left. Γ lies
// on the followed side by definition, so the scan is invalid with its reason.
// Without the check: valid, y = +0.85 m for a structure on the left (as
// laser-line JSON scan 5 was at y = +4.3 m, docs/real_data.md).
TEST(EdgeTrackerStructures, AnEdgeThatPutsTheRobotOnTheWrongSideIsInvalid) {
  Scene scene;
  const Eigen::Vector2d at(1.5, 0.0), dir(std::cos(0.6), std::sin(0.6));
  scene.faces = {{at - 4.0 * dir, at + 6.0 * dir}};
  ep::EdgeTracker t({}, ed::Pose3{}, false);
  const ep::EdgeEstimate e = standing(t, scene, ec::Side::Left, -1.5);
  ASSERT_TRUE(e.has_curve) << e.status;        // an edge was fitted through the wall's left part...
  EXPECT_FALSE(e.valid) << "y " << e.state.y;  // ...and refused
  EXPECT_NE(e.status.find("wrong side"), std::string::npos) << e.status;
}

// A chair 1 m to the right, a wall 2.85 m to the right behind it (the static
// scans_demo.bag robot): the chair is the laterally nearest seed, its chain
// holds one point, and the wall, 1.85 m further (past row_gap), was never
// tried: "no structure found" on most real scans. With the fallback the
// next seed group, the wall, gives the edge.
TEST(EdgeTracker, AChairBeforeTheWallDoesNotHideTheWall) {
  Scene scene;
  scene.faces = {{{-3.0, -2.85}, {8.0, -2.85}}};
  scene.trunks = {{{0.6, -1.0}, 0.2}};
  ep::TrackerConfig nearest_only;
  nearest_only.selection.seed_fallback_groups = 0;
  ep::EdgeTracker with({}, ed::Pose3{}, false), without(nearest_only, ed::Pose3{}, false);
  const ep::EdgeEstimate a = standing(with, scene, ec::Side::Right, 2.8);
  const ep::EdgeEstimate b = standing(without, scene, ec::Side::Right, 2.8);
  ASSERT_TRUE(a.valid) << a.status;
  EXPECT_NEAR(a.state.y, 2.85, 0.03);
  EXPECT_NEAR(a.state.theta, 0.0, ec::deg2rad(1.0));
  EXPECT_FALSE(b.valid);
  EXPECT_NE(b.status.find("no structure"), std::string::npos) << b.status;
}

// A fallback skips whole groups, not seeds: two chairs 0.4 m apart across
// (one group, a chain of their two points), the wall 1.45 m beyond the far
// one. One fallback must reach the wall; skipping only the nearer chair
// seeds the other and finds no structure.
TEST(EdgeTracker, OneFallbackSkipsAWholeGroupOfNearerObjects) {
  Scene scene;
  scene.faces = {{{-3.0, -2.85}, {8.0, -2.85}}};
  scene.trunks = {{{0.6, -1.0}, 0.2}, {{-1.0, -1.4}, 0.2}};
  ep::TrackerConfig one;
  one.selection.seed_fallback_groups = 1;
  ep::EdgeTracker t(one, ed::Pose3{}, false);
  const ep::EdgeEstimate e = standing(t, scene, ec::Side::Right, 2.8);
  ASSERT_TRUE(e.valid) << e.status;
  EXPECT_NEAR(e.state.y, 2.85, 0.03);
}

// Posts on a 6 m radius (c = 0.17 1/m), much tighter than any tree row: the
// default profile says invalid, with its reason, rather than follow it; with
// the limit off (as in the indoor profile) the same posts give a valid edge.
TEST(EdgeTrackerStructures, CurvatureNoRowHasIsInvalidUnlessTheLimitIsOff) {
  Scene scene;
  const double r = 6.0;
  for (double s = -3.0; s <= 9.0; s += 1.5) {
    scene.trunks.push_back({{r * std::sin(s / r), 1.5 + 0.2 + r - r * std::cos(s / r)}, 0.2});
  }
  ep::TrackerConfig no_limit;
  no_limit.validity.max_curvature = 0.0;
  ep::EdgeTracker limited({}, ed::Pose3{}, false), unlimited(no_limit, ed::Pose3{}, false);
  ep::EdgeEstimate a, b;
  for (int i = 0; i < 10; ++i) {
    const Step at_start{{0.0, 0.0, 0.0}, ec::Side::Left, -1.5};
    a = feed(limited, scene, at_start, 0.04 * i);
    b = feed(unlimited, scene, at_start, 0.04 * i);
  }
  EXPECT_FALSE(a.valid);
  EXPECT_NE(a.status.find("implausible curvature"), std::string::npos) << a.status;
  ASSERT_TRUE(b.valid) << b.status;
  EXPECT_NEAR(b.state.y, -1.7, 0.05);  // the trunk centres
  EXPECT_GT(b.state.curvature, 0.1);
}
