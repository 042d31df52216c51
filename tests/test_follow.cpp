// The closed loop of `edgetrack follow` (issue 5): a short follow must track
// the row, and a row that ends must bring the robot to a stop. Bounds are
// loose on purpose (perception is still being tuned): they catch a broken
// loop, not a 1 cm regression. Measured values are in README.md.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "common/bench_suite.hpp"
#include "common/controller_slot.hpp"
#include "common/follow_loop.hpp"
#include "edgetrack/control/config.hpp"
#include "edgetrack/data/robot_presets.hpp"

namespace edgetrack::apps {
namespace {

FollowConfig short_follow(const std::string& world, control::RobotKind kind, double length, unsigned seed = 3) {
  FollowConfig c;
  c.scenario = data::make_scenario(world, seed, std::nullopt, length);
  c.robot = data::robot_preset(kind);
  c.robot.controller.v_desired = 1.0;
  return c;
}

// True distance driven up to each step, m.
std::vector<double> true_travel(const std::vector<FollowStep>& log) {
  std::vector<double> out(log.size(), 0.0);
  for (std::size_t i = 1; i < log.size(); ++i) {
    const auto& p = log[i - 1].truth_pose;
    out[i] = out[i - 1] + std::hypot(log[i].truth_pose.x - p.x, log[i].truth_pose.y - p.y);
  }
  return out;
}

// True travel (m) to the last step with a true state (the row's last trunk;
// -1 if none) and to the last valid estimate (0 if none).
struct RowEndTravel {
  double structure_end = -1.0;
  double last_valid = 0.0;
};
RowEndTravel row_end_travel(const std::vector<FollowStep>& log) {
  const std::vector<double> travel = true_travel(log);
  RowEndTravel r;
  for (std::size_t i = 0; i < log.size(); ++i) {
    if (log[i].truth) r.structure_end = travel[i];
    if (log[i].estimate.valid) r.last_valid = travel[i];
  }
  return r;
}

void expect_finite_commands(const std::vector<FollowStep>& log) {
  for (const auto& f : log) {
    const auto& c = f.control.command;
    ASSERT_TRUE(std::isfinite(c.v) && std::isfinite(c.omega) && std::isfinite(c.delta_f) &&
                std::isfinite(c.delta_r))
        << "step " << f.index;
  }
}

struct Case {
  control::RobotKind kind;
  const char* name;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::string case_name(const ::testing::TestParamInfo<Case>& p) { return p.param.name; }

class FollowStraight : public ::testing::TestWithParam<Case> {};

TEST_P(FollowStraight, TracksTheRowAfterSettling) {
  const FollowConfig c = short_follow("rows-straight", GetParam().kind, 12.0);
  const auto log = run_follow(c);
  ASSERT_GT(log.size(), 100u);
  expect_finite_commands(log);
  const double settling = control::settling_from_gain(c.robot.controller.gains.k_y);
  const FollowSummary s = summarize(log, settling);
  RecordProperty("rms_ey_cm", std::to_string(100 * s.rms_ey));
  RecordProperty("valid_percent", std::to_string(100 * s.valid_fraction));
  EXPECT_GT(s.scored, 50u);
  EXPECT_LT(s.rms_ey, 0.15) << "true |e_y| RMS after " << settling << " m";
  EXPECT_LT(s.max_ey, 0.35);
  EXPECT_GT(s.valid_fraction, 0.8);
  EXPECT_GT(s.distance, 10.0) << "the robot must drive the row";
  EXPECT_EQ(s.final_status, FollowStatus::Tracking);
}

INSTANTIATE_TEST_SUITE_P(Robots, FollowStraight,
                         ::testing::Values(Case{control::RobotKind::FourWheelSteering, "fourws"},
                                           Case{control::RobotKind::SkidSteer, "skid"},
                                           Case{control::RobotKind::CarLike, "car"}),
                         case_name);

TEST(Follow, StopsAtTheEndOfTheRow) {
  FollowConfig c = short_follow("rows-end", control::RobotKind::FourWheelSteering, 10.0);
  const auto log = run_follow(c);
  ASSERT_FALSE(log.empty());
  expect_finite_commands(log);
  const FollowStep& last = log.back();
  EXPECT_TRUE(last.status == FollowStatus::Stopped || last.status == FollowStatus::RowEnd)
      << to_string(last.status);
  EXPECT_EQ(last.control.command.v, 0.0);
  EXPECT_LT(std::abs(last.actual.v), 0.05);
  // It never drives on a stale edge for more than the coasting distance: the
  // robot stops within coast distance + braking of the last accepted estimate.
  double last_accepted_x = 0.0;
  bool saw_row_end = false;
  for (const auto& f : log) {
    if (f.accepted) last_accepted_x = f.odom.x;
    saw_row_end = saw_row_end || f.status == FollowStatus::RowEnd;
  }
  EXPECT_TRUE(saw_row_end);
  EXPECT_LT(last.odom.x - last_accepted_x, c.safety.coast_distance + 1.5);
}

// The README's row end in closed loop: valid at most 1 m past the last tree,
// where the true state ends (rows-end has 10 m of headland after it). The
// robot stops within about 2 m, so the data is too short for
// row_end_validity's censoring rule; here the stop itself bounds it. In the
// normal build only: under clang -O1 the same run stays valid 2.7 m past the
// last trunk (a weed; README, closed loop).
TEST(Follow, ValidEndsWithinAMetreOfTheLastTrunk) {
  FollowConfig c = short_follow("rows-end", control::RobotKind::FourWheelSteering, 10.0);
  const auto log = run_follow(c);
  const auto [structure_end, last_valid] = row_end_travel(log);
  ASSERT_GE(structure_end, 0.0);
  ASSERT_FALSE(log.back().truth.has_value()) << "the run must pass the row's last trunk";
  EXPECT_GT(last_valid, structure_end - 1.0) << "it must have tracked the row up to its end";
  EXPECT_LT(last_valid - structure_end, 1.0);
}

// rows-straight seed 3's route ends 0.6 m past its last trunk, where the
// true state ends: the estimate goes invalid at that trunk (measured: no
// valid scan past it, the robot coasts). A dead-end retry from two points
// after the row was acquired kept it "tracking" a leftover trunk and a weed
// there to the route's end (docs/perception.md, "Session 9"). In the normal
// build only: under clang -O1 the same run stays valid to the route's end
// with either selection (scripts/test_sanitize.sh).
TEST(Follow, ARowsLastTrunkEndsTheEstimate) {
  FollowConfig c = short_follow("rows-straight", control::RobotKind::SkidSteer, 40.0, 3);
  const auto log = run_follow(c);
  const auto [structure_end, last_valid] = row_end_travel(log);
  ASSERT_GE(structure_end, 0.0);
  ASSERT_FALSE(log.back().truth.has_value()) << "the run must pass the row's last trunk";
  EXPECT_GT(last_valid, structure_end - 1.0) << "it must have tracked the row up to its end";
  EXPECT_LT(last_valid - structure_end, 0.25);
  EXPECT_FALSE(log.back().estimate.valid) << log.back().estimate.status;
}

// rows-arc seed 3 ends in weeds: a missing tree, then the last trunk with
// weeds 0.3-0.5 m beside the row around it. With the selection of session 5
// (6 m back, the chain's bend from the end point) a weed's quadratic could
// outvote the two trunks left; scored up to the last trunk that run gives
// 2.2 cm RMS, 7.0 cm max, 1.1 deg (it left the row by 25 cm without the
// consensus' angle gate). Now: 1.8 cm, 3.5 cm, 0.4 deg. The route ends
// 0.5 m past the last trunk; the row end itself is StopsAtTheEndOfTheRow's.
TEST(Follow, WeedsAtTheRowEndDoNotTurnTheEdge) {
  FollowConfig c = short_follow("rows-arc", control::RobotKind::FourWheelSteering, 40.0);
  const auto log = run_follow(c);
  expect_finite_commands(log);
  const double settling = control::settling_from_gain(c.robot.controller.gains.k_y);
  const FollowSummary s = summarize(log, settling);
  EXPECT_LT(s.rms_ey, 0.03);
  EXPECT_LT(s.max_ey, 0.06);
  EXPECT_LT(s.rms_theta, control::deg2rad(1.0));
}

// rows-arc seed 1 starts the skid 0.4 m off its offset, 2.5-3.5 m before
// the first tree, with three trunks in view. Turning to reach the offset,
// the robot looked 10 deg off the row; a one-trunk chain stepped along the
// robot's heading, missed the next trunk, and the robot stopped before the
// row (valid 7 % of the run). Short chains now step along the previous Γ.
TEST(Follow, ARobotTurningAtTheRowStartKeepsTheRow) {
  FollowConfig c = short_follow("rows-arc", control::RobotKind::SkidSteer, 40.0, 1);
  c.max_time = 10.0;  // s: the first 10 m
  const auto log = run_follow(c);
  ASSERT_FALSE(log.empty());
  std::size_t valid = 0;
  for (const auto& f : log) valid += f.estimate.valid;
  EXPECT_GT(static_cast<double>(valid) / static_cast<double>(log.size()), 0.9);
  EXPECT_GT(true_travel(log).back(), 8.0);  // it drove on along the row
}

// rows-arc seed 1, --length 12: the robot stands 1.1 m from a trunk abeam, a weed
// 0.4 m in front of the row line stands 2.8 m ahead and the next trunk 5.3 m
// (a gap); the trunks behind are outside the scanner's 270 deg. The chain of
// the trunk and the weed pointed 0.4 m off the next trunk and stopped at two
// points: "no structure found" on every scan, the robot never moved and was
// stopped after 5 s. Before the row is first acquired, the dead-end retry
// now works from two points (docs/perception.md, "Session 9").
TEST(Follow, AStandingStartBesideAGapAndAWeedStarts) {
  FollowConfig c = short_follow("rows-arc", control::RobotKind::FourWheelSteering, 12.0, 1);
  const auto log = run_follow(c);
  ASSERT_FALSE(log.empty());
  expect_finite_commands(log);
  const std::vector<double> travel = true_travel(log);
  EXPECT_GT(travel.back(), 8.0);  // measured: 10.0 m of row, then the row's end
  // The start itself, the first 3 m driven: measured 82 of 87 scans valid,
  // 77 of 92 in the sanitizer build (whose rounding differs; it goes astray
  // later, near the row's end, 16 cm RMS). The old rule: 0 m driven.
  std::size_t n = 0, valid = 0;
  for (std::size_t i = 0; i < log.size() && travel[i] <= 3.0; ++i, ++n) {
    valid += log[i].estimate.valid;
  }
  EXPECT_GT(static_cast<double>(valid) / static_cast<double>(n), 0.75) << valid << " of " << n;
}

TEST(Follow, RejectsAYdWhoseSignDisagreesWithTheWorld) {
  FollowConfig c = short_follow("rows-straight", control::RobotKind::SkidSteer, 12.0);
  c.y_d = +1.5;  // rows-straight follows a row on the left: y_d < 0
  try {
    FollowLoop loop(c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--y-d"), std::string::npos) << e.what();
  }
}

// The bench's indoor course: the skid-steer 1 m from the structures.
LoopCase indoor_skid(const std::string& name) {
  LoopCase c;
  c.name = name;
  c.world = "indoor";
  c.kind = control::RobotKind::SkidSteer;
  c.y_d = 1.0;
  return c;
}

// --true-state: the controller alone on the indoor course (side switches,
// the door block's rounded corner, the circle of shelf legs) must go round
// it without touching anything, whatever perception sees.
TEST(Follow, TrueStateGoesRoundTheIndoorCourse) {
  LoopCase c = indoor_skid("indoor-truestate");
  c.true_state = true;
  const LoopResult r = run_loop(c, perception::TrackerConfig{}, nullptr);
  EXPECT_EQ(r.summary.final_status, FollowStatus::Tracking);
  EXPECT_GT(r.summary.distance, 20.0) << "the course is about 25 m";
  EXPECT_LT(r.summary.max_ey, 0.05);
  EXPECT_GT(r.min_clearance, 0.3) << "closest obstacle at s = " << r.min_clearance_s;
}

// With perception and the indoor profile the skid-steer goes round the
// course (boxes, side switches, the door block, the circle of shelf legs)
// without touching anything. Two things keep it off the structures: the
// profile's ray per hit (with the row profile's thinned rays the legs were
// lost and the edge went wrong there) and the obstacle stop (without it,
// that wrong edge drove the robot 10 cm into a leg).
TEST(Follow, IndoorCourseWithPerceptionNeverTouchesAStructure) {
  LoopCase c = indoor_skid("indoor");
  c.indoor_profile = true;
  const LoopResult r = run_loop(c, perception::TrackerConfig{}, nullptr);
  EXPECT_GT(r.min_clearance, 0.2) << "closest obstacle at s = " << r.min_clearance_s;
  EXPECT_GT(r.summary.distance, 24.0) << "the course is about 25 m";
  EXPECT_EQ(r.summary.final_status, FollowStatus::Tracking);
  EXPECT_LT(r.summary.rms_ey, 0.2);
}

// The supervisor's controller follows the set point: the side switch's y_d
// and the coasting speed rebuild it, with the robot's other settings kept.
TEST(ControllerSlot, RebuildsForANewOffsetOrSpeedOnly) {
  const control::ControllerConfig base = data::robot_preset(control::RobotKind::SkidSteer).controller;
  ControllerSlot slot(base);
  EXPECT_THROW(slot.at_speed(0.5), std::logic_error);
  const control::Controller& a = slot.for_offset(1.0);
  EXPECT_TRUE(slot.has_offset(1.0));
  EXPECT_EQ(a.config().v_desired, base.v_desired);
  const control::Controller& slow = slot.at_speed(0.25 * base.v_desired);
  EXPECT_DOUBLE_EQ(slow.config().v_desired, 0.25 * base.v_desired);
  EXPECT_DOUBLE_EQ(slow.config().y_d, 1.0);
  const control::Controller& left = slot.for_offset(-1.0);  // a side switch: the base speed again
  EXPECT_DOUBLE_EQ(left.config().y_d, -1.0);
  EXPECT_DOUBLE_EQ(left.config().v_desired, base.v_desired);
  EXPECT_FALSE(slot.has_offset(1.0));
  EXPECT_THROW(slot.for_offset(0.0), std::invalid_argument);  // y_d 0 says no side
}

// An invalid set point is reported by its first invalid field, on one line
// (follow and replay print it after "invalid option: "), and the current
// controller stays.
TEST(ControllerSlot, AnInvalidOffsetNamesItsFieldAndKeepsTheController) {
  ControllerSlot slot(data::robot_preset(control::RobotKind::CarLike).controller);
  slot.for_offset(-1.5);
  for (const double y_d : {0.0, std::nan("")}) {
    std::string message;
    try {
      slot.for_offset(y_d);
    } catch (const std::invalid_argument& e) {
      message = e.what();
    }
    EXPECT_EQ(message.rfind("y_d must ", 0), 0U) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_TRUE(slot.has_offset(-1.5)) << y_d;
    EXPECT_DOUBLE_EQ(slot.at_speed(0.5).config().y_d, -1.5) << y_d;
  }
}

// The same set point keeps the controller and its memory of the previous
// command (the steering rate limit goes on from it); a new one starts from
// the measured actuators.
TEST(ControllerSlot, KeepsTheControllerForTheSameOffset) {
  ControllerSlot slot(data::robot_preset(control::RobotKind::FourWheelSteering).controller);
  const control::FrenetState far{0.0, 1.0, 0.0, 0.0};  // 2.5 m from y_d -1.5: full steering wanted
  const control::Command still{};                    // the actuators have not moved
  const double dt = 0.04;
  const double first = slot.for_offset(-1.5).step(far, still, dt).command.delta_f;
  const double second = slot.for_offset(-1.5).step(far, still, dt).command.delta_f;
  EXPECT_GT(std::abs(first), 1e-3);
  EXPECT_NEAR(std::abs(second), 2.0 * std::abs(first), 1e-9);  // one more rate step from the last command
  const double rebuilt = slot.for_offset(-1.4).step(far, still, dt).command.delta_f;
  EXPECT_NEAR(std::abs(rebuilt), std::abs(first), 1e-9);  // from the measured actuators again
}

}  // namespace
}  // namespace edgetrack::apps
