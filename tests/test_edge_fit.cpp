// Edge fitting (perception/edge_fit.hpp) on points the test generates with a
// fixed seed around a known edge: errors of the Frenet state of a robot pose
// against the same pose projected onto the true edge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "edgetrack/data/path.hpp"
#include "edgetrack/perception/edge_fit.hpp"

namespace ed = edgetrack::data;
namespace ep = edgetrack::perception;

namespace {

constexpr double kDeg = M_PI / 180.0;

ed::Path2 straight() { return ed::Path2::from_segments({0, 0, 0.3}, {{100.0, 0.0, 0.0}}); }
ed::Path2 arc(double curvature) {
  return ed::Path2::from_segments({0, 0, 0}, {{80.0, curvature, curvature}});
}
// Left bend into right bend through clothoids, |c| up to 1/25 1/m.
ed::Path2 s_curve() {
  const double c = 1.0 / 25.0;
  return ed::Path2::from_segments({0, 0, 0},
                                  {{10, 0, 0}, {15, 0, c}, {15, c, -c}, {15, -c, 0}, {15, 0, 0}});
}

struct Row {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> s;  // true arc length of each point
};

// Trunk centres from s0 to s1, spacing uniform in [lo, hi], isotropic
// Gaussian noise sigma; trees whose index is in [miss0, miss1) are missing.
Row trees(const ed::Path2& path, double s0, double s1, double lo, double hi, double sigma,
          std::mt19937& rng, int miss0 = -1, int miss1 = -1) {
  std::uniform_real_distribution<double> spacing(lo, hi);
  std::normal_distribution<double> noise(0.0, sigma);
  Row row;
  int k = 0;
  for (double s = s0; s <= s1; s += spacing(rng), ++k) {
    if (k >= miss0 && k < miss1) continue;
    row.points.push_back(path.point(s) + Eigen::Vector2d(noise(rng), noise(rng)));
    row.s.push_back(s);
  }
  return row;
}

Eigen::Vector2d travel_of(const ed::Path2& path, double s) {
  const double h = path.heading(s);
  return {std::cos(h), std::sin(h)};
}

struct Errors {
  double y = 0.0, theta = 0.0, c = 0.0;
};

// Robot at arc length s on the true edge, 1.5 m to its right (structure on
// the left, y_d = -1.5), heading 3 degrees off the tangent.
Errors errors_at(const ed::Path2& truth, const ed::Path2& fitted, double s) {
  const ed::Pose2 robot = truth.pose_at(s, -1.5, 3.0 * kDeg);
  const auto t = truth.project(robot).state;
  const auto f = fitted.project(robot).state;
  return {f.y - t.y, std::remainder(f.theta - t.theta, 2.0 * M_PI), f.curvature - t.curvature};
}

struct Rms {
  double sy = 0, st = 0, sc = 0;
  int n = 0;
  void add(const Errors& e) {
    sy += e.y * e.y;
    st += e.theta * e.theta;
    sc += e.c * e.c;
    ++n;
  }
  double y() const { return std::sqrt(sy / n); }
  double theta() const { return std::sqrt(st / n); }
  double c() const { return std::sqrt(sc / n); }
};

ep::EdgeFitConfig config_for(double sigma) {
  ep::EdgeFitConfig c;
  c.noise_sigma = sigma;
  return c;
}

// The fit section of config/perception.yaml (σ 3 cm, gate from 12 cm), with
// or without the robust fit.
ep::EdgeFitConfig row_fit(bool robust_fit) {
  ep::EdgeFitConfig c = config_for(0.03);
  c.outlier_min = 0.12;
  c.robust_fit = robust_fit;
  return c;
}

}  // namespace

// Straight row, σ 2 cm, trunks 2-4 m apart over 40 m; robot 10 m past the
// first trunk. RMS over 20 seeds.
TEST(EdgeFit, StraightRowCentimetreAndSubDegree) {
  const ed::Path2 truth = straight();
  Rms rms;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    const Row row = trees(truth, 10.0, 50.0, 2.0, 4.0, 0.02, rng);
    const auto fit = ep::fit_edge_curve(row.points, travel_of(truth, 20.0), config_for(0.02));
    ASSERT_TRUE(fit.valid) << fit.reason;
    const Errors e = errors_at(truth, fit.curve, 20.0);
    EXPECT_LT(std::abs(e.y), 0.025) << "seed " << seed;
    rms.add(e);
  }
  EXPECT_LE(rms.y(), 0.010);
  EXPECT_LE(rms.theta(), 0.3 * kDeg);
  EXPECT_LE(rms.c(), 0.002);
}

class EdgeFitArc : public ::testing::TestWithParam<double> {};

// Arcs R = 20 m and 50 m (and 10 m), both turning directions, σ 3 cm, 40 m
// of trunks.
TEST_P(EdgeFitArc, CurvatureAndLateralError) {
  const double c = GetParam();
  const ed::Path2 truth = arc(c);
  Rms rms;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(100 + seed);
    const Row row = trees(truth, 5.0, 45.0, 2.0, 4.0, 0.03, rng);
    const auto fit = ep::fit_edge_curve(row.points, travel_of(truth, 5.0), config_for(0.03));
    ASSERT_TRUE(fit.valid) << fit.reason;
    for (double s : {10.0, 20.0, 30.0}) rms.add(errors_at(truth, fit.curve, s));
  }
  EXPECT_LE(rms.c(), 0.005);
  EXPECT_LE(rms.y(), 0.02);
  EXPECT_LE(rms.theta(), 0.5 * kDeg);
}
// R = 10 m bends by 229 degrees over the 40 m: also checks the orientation.
INSTANTIATE_TEST_SUITE_P(Radii, EdgeFitArc,
                         ::testing::Values(1.0 / 20, -1.0 / 20, 1.0 / 50, -1.0 / 50, 1.0 / 10,
                                           -1.0 / 10));

TEST(EdgeFit, SCurveFollowsBothBends) {
  const ed::Path2 truth = s_curve();
  Rms rms;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(200 + seed);
    const Row row = trees(truth, 0.0, truth.length(), 2.0, 3.0, 0.02, rng);
    const auto fit = ep::fit_edge_curve(row.points, travel_of(truth, 0.0), config_for(0.02));
    ASSERT_TRUE(fit.valid) << fit.reason;
    for (double s = 8.0; s <= 62.0; s += 6.0) rms.add(errors_at(truth, fit.curve, s));
  }
  EXPECT_LE(rms.y(), 0.04);
  EXPECT_LE(rms.theta(), 1.0 * kDeg);
  EXPECT_LE(rms.c(), 0.01);
}

// Three missing trees at 3.5 m spacing (a 14 m hole) on an R = 50 m arc: one
// curve through the gap, the robot in the middle of it.
TEST(EdgeFit, BridgesThreeMissingTrees) {
  const ed::Path2 truth = arc(1.0 / 50);
  Rms rms;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(300 + seed);
    const Row row =
        trees(truth, 5.0, 45.0, 3.5, 3.5, 0.03, rng, 5, 8);  // trees at 22.5..29.5 m missing
    const auto fit = ep::fit_edge_curve(row.points, travel_of(truth, 5.0), config_for(0.03));
    ASSERT_TRUE(fit.valid) << fit.reason;
    EXPECT_EQ(fit.points_used, row.points.size());
    rms.add(errors_at(truth, fit.curve, 26.0));  // the middle of the hole: the worst place
  }
  EXPECT_LE(rms.y(), 0.05);
  EXPECT_LE(rms.theta(), 1.0 * kDeg);
}

// A gap wider than max_gap splits: the first piece along travel is fitted.
TEST(EdgeFit, WideGapKeepsThePieceAhead) {
  const ed::Path2 truth = straight();
  std::mt19937 rng(7);
  Row a = trees(truth, 0.0, 20.0, 3.0, 3.0, 0.02, rng);
  const Row b = trees(truth, 50.0, 70.0, 3.0, 3.0, 0.02, rng);
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  const auto fit = ep::fit_edge_curve(a.points, travel_of(truth, 0.0), config_for(0.02));
  ASSERT_TRUE(fit.valid) << fit.reason;
  EXPECT_EQ(fit.points_used, a.points.size() - b.points.size());
  EXPECT_LT(fit.curve.length(), 30.0);
}

TEST(EdgeFit, ShuffledInputGivesTheSameCurve) {
  const ed::Path2 truth = arc(1.0 / 20);
  std::mt19937 rng(400);
  const Row row = trees(truth, 5.0, 45.0, 2.0, 4.0, 0.03, rng);
  std::vector<Eigen::Vector2d> shuffled = row.points;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const auto a = ep::fit_edge_curve(row.points, travel_of(truth, 5.0));
  const auto b = ep::fit_edge_curve(shuffled, travel_of(truth, 5.0));
  ASSERT_TRUE(a.valid && b.valid);
  for (double s : {10.0, 25.0}) {
    const Errors ea = errors_at(truth, a.curve, s), eb = errors_at(truth, b.curve, s);
    EXPECT_NEAR(ea.y, eb.y, 1e-6);
    EXPECT_NEAR(ea.c, eb.c, 1e-6);
    EXPECT_LT(std::abs(ea.y), 0.03);
  }
}

// A few far-row trunks (3.5 m beyond Γ and 3 m across the robot's side) mixed
// in: rejected, the near row fitted as if they were not there.
TEST(EdgeFit, RejectsFarRowPoints) {
  const ed::Path2 truth = arc(1.0 / 50);
  Rms rms;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(500 + seed);
    Row row = trees(truth, 5.0, 45.0, 2.0, 4.0, 0.03, rng);
    const std::size_t n_true = row.points.size();
    std::uniform_real_distribution<double> along(8.0, 42.0);
    for (double lateral : {3.5, 3.5, -3.0, -3.0}) {
      const ed::Pose2 q = truth.pose_at(along(rng), lateral);
      row.points.emplace_back(q.x, q.y);
    }
    std::shuffle(row.points.begin(), row.points.end(), rng);
    const auto fit = ep::fit_edge_curve(row.points, travel_of(truth, 5.0), config_for(0.03));
    ASSERT_TRUE(fit.valid) << fit.reason;
    EXPECT_EQ(fit.points_used, n_true) << "seed " << seed;
    for (double s : {10.0, 25.0}) rms.add(errors_at(truth, fit.curve, s));
  }
  EXPECT_LE(rms.y(), 0.02);
  EXPECT_LE(rms.theta(), 0.5 * kDeg);
}

// Dense points along a wall with a 90-degree corner (indoor box course),
// σ 1 cm every 5 cm. The C2 spline cannot turn 90 degrees on the spot: it
// rounds the corner over about min_bandwidth and rings for a few metres
// (known weakness, docs/edge_fit.md). Asserted: the faces 5.5 m or more from
// the corner are accurate, the curve stays within 0.6 m of the wall
// everywhere (it cuts the vertex by ~0.5 m), and turns by the full 90 degrees.
// With robust_fit (the row default) the corner's points, which the C2 curve
// cannot reach, lose their pull and the cut grows to 1.25 m: walls with
// corners want it off (the indoor profile).
TEST(EdgeFit, DenseWallWithCorner) {
  const ed::Path2 truth = ed::Path2::from_segments(
      {0, 0, 0}, {{12.0, 0, 0}, {0.8, M_PI / 1.6, M_PI / 1.6}, {12.0, 0, 0}});
  std::mt19937 rng(600);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector2d> pts;
  for (double s = 0.0; s <= truth.length(); s += 0.05) {
    pts.push_back(truth.point(s) + Eigen::Vector2d(noise(rng), noise(rng)));
  }
  std::shuffle(pts.begin(), pts.end(), rng);
  ep::EdgeFitConfig config = config_for(0.01);
  config.robust_fit = false;
  const auto fit = ep::fit_edge_curve(pts, {1.0, 0.0}, config);
  ASSERT_TRUE(fit.valid) << fit.reason;
  config.robust_fit = true;
  const auto weighted = ep::fit_edge_curve(pts, {1.0, 0.0}, config);
  ASSERT_TRUE(weighted.valid) << weighted.reason;
  double cut = 0.0, weighted_cut = 0.0;
  for (double s = 0.0; s <= truth.length(); s += 0.1) {
    const Eigen::Vector2d q = truth.point(s);
    const ed::Pose2 on_wall{q.x(), q.y(), 0.0};
    cut = std::max(cut, std::abs(fit.curve.project(on_wall).state.y));
    weighted_cut = std::max(weighted_cut, std::abs(weighted.curve.project(on_wall).state.y));
  }
  EXPECT_GT(weighted_cut, 1.3 * cut) << "robust_fit drops the corner's own points";
  for (double s : {2.0, 6.5, 19.0, 22.0}) {
    const Errors e = errors_at(truth, fit.curve, s);
    EXPECT_LT(std::abs(e.y), 0.02) << "s " << s;
    EXPECT_LT(std::abs(e.theta), 1.0 * kDeg) << "s " << s;
  }
  for (double s = 0.0; s <= truth.length(); s += 0.1) {
    const Eigen::Vector2d q = truth.point(s);
    EXPECT_LT(std::abs(fit.curve.project({q.x(), q.y(), 0.0}).state.y), 0.6) << "s " << s;
  }
  EXPECT_NEAR(fit.curve.heading(fit.curve.length()) - fit.curve.heading(0.0), M_PI / 2, 2.0 * kDeg);
}

// Heavy foliage: hedge envelope points every 10 cm with σ 6 cm.
TEST(EdgeFit, NoisyHedge) {
  const ed::Path2 truth = arc(-1.0 / 30);
  Rms rms;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(700 + seed);
    std::normal_distribution<double> noise(0.0, 0.06);
    std::vector<Eigen::Vector2d> pts;
    for (double s = 2.0; s <= 32.0; s += 0.1)
      pts.push_back(truth.point(s) + Eigen::Vector2d(noise(rng), noise(rng)));
    const auto fit = ep::fit_edge_curve(pts, travel_of(truth, 2.0), config_for(0.06));
    ASSERT_TRUE(fit.valid) << fit.reason;
    for (double s : {6.0, 16.0, 26.0}) rms.add(errors_at(truth, fit.curve, s));
  }
  EXPECT_LE(rms.y(), 0.03);
  EXPECT_LE(rms.theta(), 1.0 * kDeg);
  EXPECT_LE(rms.c(), 0.01);
}

// Curvature is continuous: no jump between consecutive samples beyond what
// the curvature rate of an S-curve allows, including at the extensions.
TEST(EdgeFit, CurvatureIsContinuous) {
  const ed::Path2 truth = s_curve();
  std::mt19937 rng(800);
  const Row row = trees(truth, 0.0, truth.length(), 2.0, 3.0, 0.03, rng);
  const auto fit = ep::fit_edge_curve(row.points, travel_of(truth, 0.0));
  ASSERT_TRUE(fit.valid) << fit.reason;
  double worst = 0.0, prev = fit.curve.curvature(0.0);
  for (double s = 0.01; s <= fit.curve.length(); s += 0.01) {
    const double c = fit.curve.curvature(s);
    worst = std::max(worst, std::abs(c - prev));
    prev = c;
  }
  EXPECT_LT(worst, 2e-4);  // per cm: at most 0.02 1/m^2 of curvature rate
}

// Oriented along the travel direction; the robot behind the first trunk
// still projects inside (extrapolation).
TEST(EdgeFit, OrientationAndExtrapolation) {
  const ed::Path2 truth = arc(1.0 / 50);
  std::mt19937 rng(900);
  const Row row = trees(truth, 5.0, 45.0, 2.0, 4.0, 0.02, rng);
  const auto fwd = ep::fit_edge_curve(row.points, travel_of(truth, 5.0));
  const auto back = ep::fit_edge_curve(row.points, -travel_of(truth, 5.0));
  ASSERT_TRUE(fwd.valid && back.valid);
  const ed::Pose2 robot = truth.pose_at(row.s.front() - 1.0, -1.5, 0.0);
  const auto pf = fwd.curve.project(robot);
  EXPECT_TRUE(pf.inside);
  EXPECT_NEAR(pf.state.y, -1.5, 0.05);  // 1 m beyond the data: the weakest place of a spline
  EXPECT_NEAR(pf.state.curvature, 1.0 / 50, 0.005);
  EXPECT_GT(fwd.curve.curvature(fwd.first_s + 1.0), 0.0);
  const auto pb = back.curve.project({robot.x, robot.y, robot.yaw + M_PI});
  EXPECT_NEAR(pb.state.y, 1.5, 0.05);
  EXPECT_NEAR(pb.state.curvature, -1.0 / 50, 0.005);
  EXPECT_NEAR(fwd.first_s, 3.0, 0.01);
  EXPECT_NEAR(fwd.curve.length() - fwd.last_s, 3.0, 0.01);
}

TEST(EdgeFit, DegenerateInputsAreInvalidNotCurves) {
  const Eigen::Vector2d x(1.0, 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::vector<Eigen::Vector2d>> cases = {
      {},
      {{1.0, 2.0}},
      {{1.0, 2.0}, {3.0, 2.0}},
      std::vector<Eigen::Vector2d>(10, Eigen::Vector2d(4.0, -1.0)),  // all identical
      std::vector<Eigen::Vector2d>(10, Eigen::Vector2d(nan, 1.0)),
      {{nan, nan}, {inf, 0.0}, {0.0, -inf}, {1.0, 0.0}, {2.0, 0.0}},  // two finite left
      {{0.0, 0.0}, {0.05, 0.0}, {0.1, 0.01}, {0.12, 0.0}},            // spans 12 cm
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto e = ep::fit_edge_curve(cases[i], x);
    EXPECT_FALSE(e.valid) << "case " << i;
    EXPECT_FALSE(e.reason.empty()) << "case " << i;
    EXPECT_FALSE(ep::fit_poly2(cases[i], {0, 0, 0}).valid) << "case " << i;
    if (i != 5 && i != 6) {
      EXPECT_FALSE(ep::fit_line(cases[i], {0, 0, 0}).valid) << "case " << i;
    }
  }
  // A zero travel direction is invalid; a bad config names its field.
  std::vector<Eigen::Vector2d> ok;
  for (int i = 0; i < 10; ++i) ok.emplace_back(i, 0.0);
  EXPECT_FALSE(ep::fit_edge_curve(ok, Eigen::Vector2d::Zero()).valid);
  EXPECT_FALSE(ep::fit_edge_curve(ok, Eigen::Vector2d(nan, 0.0)).valid);
  ep::EdgeFitConfig bad;
  bad.noise_sigma = 0.0;
  EXPECT_THROW(ep::fit_edge_curve(ok, x, bad), std::invalid_argument);
  bad = {};
  bad.sample_step = -1.0;
  EXPECT_THROW(ep::fit_edge_curve(ok, x, bad), std::invalid_argument);
}

TEST(EdgeFit, NonFinitePointsAreDropped) {
  const ed::Path2 truth = arc(1.0 / 20);
  std::mt19937 rng(1000);
  const Row row = trees(truth, 5.0, 45.0, 2.0, 4.0, 0.03, rng);
  std::vector<Eigen::Vector2d> dirty = row.points;
  dirty.insert(dirty.begin() + 3, Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 1.0));
  dirty.emplace_back(std::numeric_limits<double>::infinity(), 0.0);
  const auto a = ep::fit_edge_curve(row.points, travel_of(truth, 5.0));
  const auto b = ep::fit_edge_curve(dirty, travel_of(truth, 5.0));
  ASSERT_TRUE(a.valid && b.valid) << b.reason;
  EXPECT_EQ(a.points_used, b.points_used);
  EXPECT_NEAR(errors_at(truth, a.curve, 20.0).y, errors_at(truth, b.curve, 20.0).y, 1e-9);
}

// The baselines on the same data: exact-ish on a straight row, and beaten by
// edgetrack on an arc in y RMS and θ̃ RMS.
TEST(EdgeFit, BaselinesOnAStraightRow) {
  const ed::Path2 truth = straight();
  std::mt19937 rng(1100);
  const Row row = trees(truth, 10.0, 50.0, 2.0, 4.0, 0.02, rng);
  const ed::Pose2 robot = truth.pose_at(12.0, -1.5, 0.05);
  for (const auto& fit : {ep::fit_poly2(row.points, robot), ep::fit_line(row.points, robot)}) {
    ASSERT_TRUE(fit.valid) << fit.reason;
    const auto p = fit.curve.project(robot);
    EXPECT_TRUE(p.inside);
    EXPECT_NEAR(p.state.y, -1.5, 0.03);
    EXPECT_NEAR(p.state.theta, 0.05, 0.5 * kDeg);
    EXPECT_NEAR(p.state.curvature, 0.0, 0.005);
  }
}

TEST(EdgeFit, BeatsBothBaselinesOnAnArc) {
  const ed::Path2 truth = arc(1.0 / 20);
  Rms et, p2, ln;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(1200 + seed);
    const Row row = trees(truth, 5.0, 45.0, 2.0, 4.0, 0.03, rng);
    for (double s : {8.0, 20.0, 30.0}) {
      // What one scan sees: trunks from 3 m behind to 20 m ahead of the robot.
      std::vector<Eigen::Vector2d> seen;
      for (std::size_t i = 0; i < row.points.size(); ++i) {
        if (row.s[i] > s - 3.0 && row.s[i] < s + 20.0) seen.push_back(row.points[i]);
      }
      const ed::Pose2 robot = truth.pose_at(s, -1.5, 3.0 * kDeg);
      const auto a = ep::fit_edge_curve(seen, travel_of(truth, s));
      const auto b = ep::fit_poly2(seen, robot);
      const auto c = ep::fit_line(seen, robot);
      ASSERT_TRUE(a.valid && b.valid && c.valid);
      et.add(errors_at(truth, a.curve, s));
      p2.add(errors_at(truth, b.curve, s));
      ln.add(errors_at(truth, c.curve, s));
    }
  }
  EXPECT_LT(et.y(), p2.y());
  EXPECT_LT(et.y(), ln.y());
  EXPECT_LT(et.theta(), p2.theta());
  EXPECT_LT(et.theta(), ln.theta());
  EXPECT_LE(et.y(), 0.03);
  RecordProperty("y_rms_mm_edgetrack_poly2_line", std::to_string(1e3 * et.y()) + " " +
                                                      std::to_string(1e3 * p2.y()) + " " +
                                                      std::to_string(1e3 * ln.y()));
  RecordProperty("theta_rms_deg_edgetrack_poly2_line", std::to_string(et.theta() / kDeg) + " " +
                                                           std::to_string(p2.theta() / kDeg) + " " +
                                                           std::to_string(ln.theta() / kDeg));
  RecordProperty(
      "c_rms_edgetrack_poly2_line",
      std::to_string(et.c()) + " " + std::to_string(p2.c()) + " " + std::to_string(ln.c()));
}

// Unstructured input (random clouds, clusters, duplicates): never a crash or
// an exception; when valid, a finite curve.
TEST(EdgeFit, RandomCloudsNeverCrash) {
  std::mt19937 rng(1300);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::uniform_int_distribution<int> count(0, 60);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Eigen::Vector2d> pts;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      pts.emplace_back(u(rng), trial % 3 == 0 ? 0.1 * u(rng) : u(rng));
      if (i % 7 == 0) pts.push_back(pts.back());  // duplicates
    }
    const Eigen::Vector2d dir(std::cos(trial), std::sin(trial));
    ep::EdgeFit fits[3];
    ASSERT_NO_THROW(fits[0] = ep::fit_edge_curve(pts, dir)) << "trial " << trial;
    ASSERT_NO_THROW(fits[1] = ep::fit_poly2(pts, {0, 0, trial * 0.1})) << "trial " << trial;
    ASSERT_NO_THROW(fits[2] = ep::fit_line(pts, {0, 0, trial * 0.1})) << "trial " << trial;
    for (const auto& f : fits) {
      if (!f.valid) {
        EXPECT_FALSE(f.reason.empty());
        continue;
      }
      EXPECT_TRUE(std::isfinite(f.curve.length()) && f.curve.length() > 0.0);
      for (double s = 0.0; s <= f.curve.length(); s += 0.5) {
        EXPECT_TRUE(std::isfinite(f.curve.curvature(s)) && f.curve.point(s).allFinite());
      }
    }
  }
}

// Weeds inside the outlier gate (10 cm off the row, toward the robot, beside
// it) among trunks of 1 cm scatter. With unit weights they raise the residual
// sum Reinsch's rule must reach, so the rule makes the curve flexible enough
// to bend towards them at the robot; Tukey weights count each as a fraction
// of a point in both sums, and the curve stays on the trunks.
TEST(EdgeFit, WeedsBesideTheRobotDoNotBuyTheCurveFlexibility) {
  const ed::Path2 truth = arc(1.0 / 50.0);
  Rms unit, robust;
  for (unsigned seed = 0; seed < 10; ++seed) {
    std::mt19937 rng(700 + seed);
    Row row = trees(truth, 0.0, 30.0, 2.3, 2.7, 0.01, rng);
    for (double s : {14.2, 15.9}) {
      const double h = truth.heading(s);
      row.points.push_back(truth.point(s) + 0.10 * Eigen::Vector2d(std::sin(h), -std::cos(h)));
    }
    for (bool robust_fit : {false, true}) {
      const auto fit = ep::fit_edge_curve(row.points, travel_of(truth, 15.0), row_fit(robust_fit));
      ASSERT_TRUE(fit.valid) << fit.reason;
      (robust_fit ? robust : unit).add(errors_at(truth, fit.curve, 15.0));
    }
  }
  EXPECT_LE(robust.y(), 0.02);
  EXPECT_LT(robust.y(), 0.5 * unit.y());
}

// The ten edge points of scurve-2d scan 291 in the robot's frame (cm
// rounded): seven trunks of an S-curve bending 20 degrees each way over 20 m,
// and three weeds 0.1-0.45 m off the row within 1.7 m of the robot. The true
// row passes 1.463 m to the robot's left. Without robust_fit the stiff (8 m)
// initial curve missed the S-curve's far trunks by 0.3 m; the robust scale
// took that for noise, the gate opened to 1.6 m and the final curve bent
// 17 cm towards the weeds. With it the initial fits end at 2 m.
TEST(EdgeFit, WeedsOnAnSCurveDoNotBendTheCurveAtTheRobot) {
  const std::vector<Eigen::Vector2d> pts{{-7.59, 3.28}, {-5.31, 2.40}, {-2.72, 1.76}, {-1.66, 1.30},
                                         {-0.29, 1.58}, {0.81, 1.02},  {2.14, 1.49},  {4.68, 1.84},
                                         {9.34, 2.72},  {12.12, 3.03}};
  double error[2] = {0.0, 0.0};
  for (bool robust : {false, true}) {
    const auto fit = ep::fit_edge_curve(pts, {1.0, 0.0}, row_fit(robust));
    ASSERT_TRUE(fit.valid) << fit.reason;
    error[robust] = std::abs(fit.curve.project({0.0, 0.0, 0.0}).state.y) - 1.463;
  }
  EXPECT_LT(std::abs(error[1]), 0.02);
  EXPECT_GT(std::abs(error[0]), 0.1);
}
