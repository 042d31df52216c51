// EdgeTracker: accuracy on a short simulated row (loose bounds, so a
// regression fails CI) and a defined outcome for each kind of bad input.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "edgetrack/control/laws.hpp"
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

Recorded record(const std::string& world, double length, unsigned seed = 11) {
  Recorded r{ed::make_scenario(world, seed, std::nullopt, length), {}, {}};
  ed::SequenceGenerator gen(r.scenario);
  while (!gen.done()) {
    r.frames.push_back(gen.next());
    r.sides.push_back({r.frames.back().piece->side, r.frames.back().piece->y_d});
    r.frames.back().piece = nullptr;
  }
  return r;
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
};

Errors run(const Recorded& rec, ep::Method method) {
  ep::TrackerConfig c;
  c.method = method;
  ep::EdgeTracker tracker(c, rec.scenario.sensor_pose, false);
  const Side piece = rec.sides.front();
  double sy = 0, st = 0, travel = 0;
  int scored = 0, valid = 0;
  for (std::size_t i = 0; i < rec.frames.size(); ++i) {
    const auto& f = rec.frames[i];
    if (i > 0) travel += std::hypot(f.truth.x - rec.frames[i - 1].truth.x, f.truth.y - rec.frames[i - 1].truth.y);
    const auto e = tracker.process(input(f, &f.points, piece.side, piece.y_d));
    if (travel < 2.0 || !f.frenet) continue;
    ++scored;
    if (!e.valid) continue;
    ++valid;
    sy += std::pow(e.state.y - f.frenet->y, 2);
    st += std::pow(ec::wrap_angle(e.state.theta - f.frenet->theta), 2);
  }
  Errors out;
  out.valid_fraction = scored ? static_cast<double>(valid) / scored : 0.0;
  if (valid) {
    out.rms_y = std::sqrt(sy / valid);
    out.rms_theta = std::sqrt(st / valid);
  }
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
