// `edgetrack replay`'s open loop (issue 5): perception + controller over
// recorded frames. Known answers: a robot held at a known lateral offset must
// be told to steer back (the sign of omega / delta_F), invalid scans must be
// answered with v = 0, and it must work scan by scan without odometry.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>

#include "common/replay.hpp"
#include "edgetrack/data/scenario.hpp"

namespace edgetrack::apps {
namespace {

struct Recording {
  data::DatasetMeta meta;
  std::vector<data::Frame> frames;
};

// rows-straight (row on the left, y_d = -1.5), driven at a constant lateral
// offset (positive: to the left, i.e. towards the row) with no wobble.
Recording record(double offset, double length = 10.0) {
  data::Scenario sc = data::make_scenario("rows-straight", 4, std::nullopt, length);
  sc.drive.initial_offset = offset;
  sc.drive.offset_decay = 1e6;  // the offset stays
  sc.drive.wobble_amplitude = 0.0;
  sc.drive.speed_min = sc.drive.speed_max = 1.0;
  data::SequenceGenerator gen(sc);
  Recording r;
  r.meta.sensor = sc.lidar.kind;
  r.meta.sensor_pose = sc.sensor_pose;
  r.meta.side = control::Side::Left;
  r.meta.y_d = -1.5;
  while (!gen.done()) r.frames.push_back(gen.next());
  return r;
}

ReplayConfig config(control::RobotKind kind) {
  ReplayConfig c;
  c.robot = data::robot_preset(kind);
  return c;
}

bool finite(const control::Command& c) {
  return std::isfinite(c.v) && std::isfinite(c.omega) && std::isfinite(c.delta_f) && std::isfinite(c.delta_r);
}

struct Case {
  control::RobotKind kind;
  double offset;  // m
  const char* name;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class ReplaySign : public ::testing::TestWithParam<Case> {};

// e_y = offset: the law asks to turn away from the row when too close (right,
// omega < 0 / delta_F < 0) and towards it when too far.
TEST_P(ReplaySign, SteersBackTowardsTheDesiredOffset) {
  const Case& k = GetParam();
  const Recording rec = record(k.offset);
  Replayer replay(config(k.kind), rec.meta);
  std::size_t tracking = 0, right_sign = 0;
  double sum_ey = 0.0;
  for (const auto& f : rec.frames) {
    const ReplayStep& r = replay.step(f.stamp, f.odom, f.points);
    ASSERT_TRUE(finite(r.control.command)) << "scan " << f.index;
    if (r.status != ReplayStatus::Tracking) {
      EXPECT_EQ(r.control.command.v, 0.0) << "scan " << f.index << ": " << r.estimate.status;
      continue;
    }
    if (f.stamp < 1.0) continue;  // the steering is still slewing from 0
    ++tracking;
    sum_ey += r.estimate.state.y - r.y_d;
    EXPECT_GT(r.control.command.v, 0.0);
    // Skid: the yaw rate; car: the front wheels; 4WS: the rear wheels, whose
    // angle is the direction the reference point moves in (it crabs back,
    // Eq. (22) gives delta_R ~ theta_d here; the front law mostly holds the
    // body parallel and so reacts to the heading noise).
    const auto& cmd = r.control.command;
    const double turn = k.kind == control::RobotKind::SkidSteer ? cmd.omega
                        : k.kind == control::RobotKind::CarLike ? cmd.delta_f
                                                                : cmd.delta_r;
    right_sign += (turn < 0.0) == (k.offset > 0.0);
  }
  ASSERT_GT(tracking, 100u);
  EXPECT_NEAR(sum_ey / static_cast<double>(tracking), k.offset, 0.1) << "estimated e_y";
  EXPECT_GT(static_cast<double>(right_sign) / static_cast<double>(tracking), 0.95);
}

INSTANTIATE_TEST_SUITE_P(
    Robots, ReplaySign,
    ::testing::Values(Case{control::RobotKind::SkidSteer, 0.4, "skid_near"},
                      Case{control::RobotKind::SkidSteer, -0.4, "skid_far"},
                      Case{control::RobotKind::CarLike, 0.4, "car_near"},
                      Case{control::RobotKind::CarLike, -0.4, "car_far"},
                      Case{control::RobotKind::FourWheelSteering, 0.4, "fourws_near"},
                      Case{control::RobotKind::FourWheelSteering, -0.4, "fourws_far"}),
    [](const ::testing::TestParamInfo<Case>& p) { return std::string(p.param.name); });

TEST(Replay, InvalidScansCommandAStop) {
  const Recording rec = record(0.2);
  Replayer replay(config(control::RobotKind::CarLike), rec.meta);
  bool moving_before = false;
  for (const auto& f : rec.frames) {
    data::Pose3 pose = f.odom;
    double stamp = f.stamp;
    const bool broken = f.index >= 150 && f.index < 160;
    if (f.index >= 150 && f.index < 155) pose.x = std::nan("");  // a corrupt pose
    if (f.index >= 155 && f.index < 160) stamp = rec.frames[100].stamp;  // time going backwards
    const ReplayStep& r = replay.step(stamp, pose, f.points);
    ASSERT_TRUE(finite(r.control.command)) << "scan " << f.index;
    if (f.index == 149) moving_before = r.status == ReplayStatus::Tracking && r.control.command.v > 0.0;
    if (broken) {
      EXPECT_FALSE(r.estimate.valid) << "scan " << f.index;
      EXPECT_EQ(r.status, ReplayStatus::Lost) << "scan " << f.index;
      EXPECT_EQ(r.control.command.v, 0.0) << "scan " << f.index;
      EXPECT_EQ(r.control.command.omega, 0.0) << "scan " << f.index;
    }
    if (!r.estimate.valid) {
      EXPECT_EQ(r.control.command.v, 0.0) << "scan " << f.index;
    }
  }
  EXPECT_TRUE(moving_before) << "the scans before the broken ones must be tracked";
}

TEST(Replay, WorksScanByScanWithoutOdometry) {
  Recording rec = record(0.4);
  rec.meta.odometry = false;
  const data::Pose3 still = rec.frames.front().odom;
  Replayer replay(config(control::RobotKind::SkidSteer), rec.meta);
  EXPECT_FALSE(replay.accumulates());
  std::size_t valid = 0, right_sign = 0;
  for (const auto& f : rec.frames) {
    const ReplayStep& r = replay.step(f.stamp, still, f.points);  // the poses are constant
    ASSERT_TRUE(finite(r.control.command)) << "scan " << f.index;
    if (!r.estimate.valid) {
      EXPECT_EQ(r.control.command.v, 0.0);
      continue;
    }
    ++valid;
    right_sign += r.control.command.omega < 0.0;
  }
  // Scan by scan the tracker is weak (a known open point of issue 4): about
  // half of these scans are valid, 0.46 with clang -O1 and a little more with
  // GCC -O3. The bound catches a mode that stops working altogether.
  EXPECT_GT(static_cast<double>(valid) / static_cast<double>(rec.frames.size()), 0.3);
  EXPECT_GT(static_cast<double>(right_sign) / static_cast<double>(std::max<std::size_t>(1, valid)), 0.9);
}

TEST(Replay, RejectsADesiredOffsetOnTheWrongSide) {
  const Recording rec = record(0.0, 10.0);
  ReplayConfig c = config(control::RobotKind::SkidSteer);
  c.y_d = 1.5;  // structure on the right, but the dataset says left
  EXPECT_THROW(Replayer(c, rec.meta), std::invalid_argument);
  c.y_d = 0.0;
  EXPECT_THROW(Replayer(c, rec.meta), std::invalid_argument);
  c.y_d = -1.0;
  EXPECT_NO_THROW(Replayer(c, rec.meta));
}

}  // namespace
}  // namespace edgetrack::apps
