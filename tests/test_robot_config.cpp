// Robot YAML files: the shipped presets, defaults for missing fields, and
// errors that name the field.
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/robot_config.hpp"

namespace ea = edgetrack::apps;
namespace ec = edgetrack::control;
using ::testing::HasSubstr;
using ec::RobotKind;

namespace {

std::string error_of(const std::string& yaml, std::optional<RobotKind> kind = RobotKind::CarLike) {
  try {
    ea::parse_robot_config(yaml, "user.yaml", kind);
  } catch (const ea::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

class ShippedPreset : public ::testing::TestWithParam<const char*> {};
TEST_P(ShippedPreset, FileIsCompleteAndEqualsTheBuiltInPreset) {
  const std::string name = GetParam();
  const std::string path = std::string(EDGETRACK_SOURCE_DIR) + "/config/robots/" + name + ".yaml";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream text;
  text << in.rdbuf();
  const auto kind = ea::robot_kind_from_string(name);
  const auto model = ea::parse_robot_config(text.str(), path);
  EXPECT_EQ(model.controller.kind, kind);
  // to_yaml writes every field: equal text means equal models.
  EXPECT_EQ(ea::to_yaml(model), ea::to_yaml(edgetrack::data::robot_preset(kind)));
  EXPECT_EQ(text.str(), ea::to_yaml(model)) << "regenerate with: edgetrack robot-config --robot " << name;
}
INSTANTIATE_TEST_SUITE_P(Robots, ShippedPreset, ::testing::Values("skid", "car", "4ws"));

TEST(RobotConfig, PresetsMatchThePaper) {
  const auto skid = edgetrack::data::robot_preset(RobotKind::SkidSteer).controller;
  EXPECT_DOUBLE_EQ(skid.geometry.wheelbase, 0.6);
  EXPECT_DOUBLE_EQ(skid.geometry.half_track, 0.25);
  EXPECT_DOUBLE_EQ(skid.geometry.front_length, 0.5);
  const auto fws = edgetrack::data::robot_preset(RobotKind::FourWheelSteering);
  EXPECT_DOUBLE_EQ(fws.controller.geometry.wheelbase, 1.2);
  EXPECT_DOUBLE_EQ(fws.controller.geometry.half_track, 0.6);
  EXPECT_DOUBLE_EQ(fws.controller.y_d, -1.5);  // row on the left at 1.5 m
  EXPECT_DOUBLE_EQ(fws.lags.steer_settling, 0.2);
  EXPECT_NEAR(fws.controller.limits.steer_max_front, ec::deg2rad(30), 1e-12);
  const auto car = edgetrack::data::robot_preset(RobotKind::CarLike).controller;
  EXPECT_DOUBLE_EQ(car.geometry.wheelbase, 1.0);
  EXPECT_NEAR(car.limits.steer_max_front, ec::deg2rad(35), 1e-12);
  for (const auto& c : {skid, fws.controller, car}) {
    EXPECT_DOUBLE_EQ(c.gains.k_y, -0.5);
    EXPECT_DOUBLE_EQ(c.gains.k_theta, 10 * c.gains.k_y);
    EXPECT_DOUBLE_EQ(c.gains.k_r, -3.0);
  }
}

TEST(RobotConfig, MissingFieldsTakeThePresetOfTheKind) {
  const auto m = ea::parse_robot_config("robot: car\ngains:\n  k_y: -1.0\n", "user.yaml");
  auto expected = edgetrack::data::robot_preset(RobotKind::CarLike);
  expected.controller.gains.k_y = -1.0;
  EXPECT_EQ(ea::to_yaml(m), ea::to_yaml(expected));
  // An empty file is the preset of the requested kind.
  EXPECT_EQ(ea::to_yaml(ea::parse_robot_config("", "empty.yaml", RobotKind::SkidSteer)),
            ea::to_yaml(edgetrack::data::robot_preset(RobotKind::SkidSteer)));
}

TEST(RobotConfig, GainsAsSettlingDistancesAndTimes) {
  const auto car = ea::parse_robot_config(
      "robot: car\ngains: {settling_distance_y: 3.0, settling_distance_theta: 0.5}\n", "u.yaml");
  EXPECT_DOUBLE_EQ(car.controller.gains.k_y, -1.0);
  EXPECT_DOUBLE_EQ(car.controller.gains.k_theta, -6.0);
  const auto skid = ea::parse_robot_config("robot: skid\ngains: {settling_time_theta: 0.3}\n", "u.yaml");
  EXPECT_DOUBLE_EQ(skid.controller.gains.k_theta, -10.0);
}

TEST(RobotConfig, ErrorsNameTheFileLineAndField) {
  EXPECT_THAT(error_of("gains:\n  k_y: 0.5\n"), HasSubstr("user.yaml:2: gains.k_y: must be negative"));
  EXPECT_THAT(error_of("geometry: {wheelbase: -1.0}\n"), HasSubstr("geometry.wheelbase must be > 0"));
  EXPECT_THAT(error_of("gains: {k_y: -1, settling_distance_y: 2}\n"), HasSubstr("not both"));
  EXPECT_THAT(error_of("geometry:\n  wheel_base: 1.0\n"),
              HasSubstr("user.yaml:2: geometry.wheel_base: unknown key"));
  EXPECT_THAT(error_of("speed: 1.0\n"), HasSubstr("speed: unknown key"));
  EXPECT_THAT(error_of("limits: {v_max: fast}\n"), HasSubstr("limits.v_max: expected a number"));
  EXPECT_THAT(error_of("limits: {v_max: .nan}\n"), HasSubstr("limits.v_max: must be finite"));
  EXPECT_THAT(error_of("gains: [1, 2]\n"), HasSubstr("gains: expected a mapping"));
  EXPECT_THAT(error_of("gains: {settling_time_theta: 1}\n"), HasSubstr("gains.settling_time_theta: does not apply"));
  EXPECT_THAT(error_of("robot: skid\n"), HasSubstr("the file is for 'skid' but 'car' was asked for"));
  EXPECT_THAT(error_of("robot: tank\n"), HasSubstr("unknown robot kind 'tank'"));
  EXPECT_THAT(error_of("y_d: 0\n"), HasSubstr("y_d must not be 0"));
  EXPECT_THAT(error_of("y_d: -0.005\n"), HasSubstr("y_d must be at least 0.01 m from the structure (got -0.005 m)"));
  EXPECT_THAT(error_of("y_d: -1e-320\n"), HasSubstr("y_d must be at least 0.01 m from the structure (got -9.99989e-321"));
  EXPECT_THAT(error_of("gains: {k_y: -1\n"), HasSubstr("malformed YAML"));
  EXPECT_THAT(error_of("y_d: 1\n", std::nullopt), HasSubstr("robot: missing"));
}

TEST(RobotConfig, MissingFileIsAClearError) {
  EXPECT_THROW(ea::load_robot_config("/nonexistent/robot.yaml"), ea::ConfigError);
}
