#include "robot_config.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "yaml_reader.hpp"

namespace edgetrack::apps {
namespace {

using control::deg2rad;
using control::rad2deg;
using control::RobotKind;

// A gain given either directly (negative) or as a settling distance / time.
void read_gain(const Reader& r, const YAML::Node& gains, const std::string& gain_key,
               const std::string& settling_key, const std::string& wrong_key, double& out) {
  const bool has_gain = static_cast<bool>(gains[gain_key]);
  const bool has_settling = static_cast<bool>(gains[settling_key]);
  if (gains[wrong_key]) {
    r.fail(gains[wrong_key], "gains." + wrong_key,
           "does not apply to this robot kind (use gains." + settling_key + ")");
  }
  if (has_gain && has_settling) {
    r.fail(gains[settling_key], "gains." + settling_key, "give either " + gain_key + " or " + settling_key + ", not both");
  }
  if (has_gain) {
    r.number(gains, "gains", gain_key, out);
    if (!(out < 0.0)) r.fail(gains[gain_key], "gains." + gain_key, "must be negative (the paper's convention: k = -3/settling)");
  }
  if (has_settling) {
    double d = 0.0;
    r.number(gains, "gains", settling_key, d);
    if (!(d > 0.0)) r.fail(gains[settling_key], "gains." + settling_key, "must be > 0");
    out = control::gain_from_settling(d);
  }
}

}  // namespace

RobotKind robot_kind_from_string(const std::string& name) {
  if (name == "skid") return RobotKind::SkidSteer;
  if (name == "car") return RobotKind::CarLike;
  if (name == "4ws") return RobotKind::FourWheelSteering;
  throw ConfigError("unknown robot kind '" + name + "' (skid|car|4ws)");
}

data::RobotModel parse_robot_config(const std::string& yaml_text, const std::string& source,
                                    std::optional<RobotKind> kind) {
  Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);  // empty file: the preset
  r.check_keys(root, "", {"robot", "y_d", "v_desired", "geometry", "limits", "gains",
                          "speed_profile", "rear_switch", "guards", "actuators"});
  if (root["robot"]) {
    RobotKind file_kind{};
    try {
      file_kind = robot_kind_from_string(root["robot"].as<std::string>());
    } catch (const std::exception& e) {
      r.fail(root["robot"], "robot", e.what());
    }
    if (kind && *kind != file_kind) {
      r.fail(root["robot"], "robot", std::string("the file is for '") + control::to_string(file_kind) +
                                         "' but '" + control::to_string(*kind) + "' was asked for");
    }
    kind = file_kind;
  }
  if (!kind) r.fail(root, "robot", "missing: say skid, car or 4ws");

  data::RobotModel m = data::robot_preset(*kind);
  control::ControllerConfig& c = m.controller;
  r.number(root, "", "y_d", c.y_d);
  r.number(root, "", "v_desired", c.v_desired);
  if (const YAML::Node g = root["geometry"]) {
    r.check_keys(g, "geometry", {"wheelbase", "half_track", "front_length", "safety_margin"});
    r.number(g, "geometry", "wheelbase", c.geometry.wheelbase);
    r.number(g, "geometry", "half_track", c.geometry.half_track);
    r.number(g, "geometry", "front_length", c.geometry.front_length);
    r.number(g, "geometry", "safety_margin", c.geometry.safety_margin);
  }
  if (const YAML::Node l = root["limits"]) {
    r.check_keys(l, "limits", {"v_max", "omega_max", "steer_max_front_deg", "steer_max_rear_deg",
                               "steer_rate_max_front_deg", "steer_rate_max_rear_deg"});
    r.number(l, "limits", "v_max", c.limits.v_max);
    r.number(l, "limits", "omega_max", c.limits.omega_max);
    r.number(l, "limits", "steer_max_front_deg", c.limits.steer_max_front, deg2rad(1.0));
    r.number(l, "limits", "steer_max_rear_deg", c.limits.steer_max_rear, deg2rad(1.0));
    r.number(l, "limits", "steer_rate_max_front_deg", c.limits.steer_rate_max_front, deg2rad(1.0));
    r.number(l, "limits", "steer_rate_max_rear_deg", c.limits.steer_rate_max_rear, deg2rad(1.0));
  }
  if (const YAML::Node g = root["gains"]) {
    const bool skid = *kind == RobotKind::SkidSteer;
    r.check_keys(g, "gains", {"k_y", "k_theta", "k_r", "settling_distance_y", "settling_distance_theta",
                              "settling_time_theta", "settling_distance_r"});
    read_gain(r, g, "k_y", "settling_distance_y", "-", c.gains.k_y);
    read_gain(r, g, "k_theta", skid ? "settling_time_theta" : "settling_distance_theta",
              skid ? "settling_distance_theta" : "settling_time_theta", c.gains.k_theta);
    read_gain(r, g, "k_r", "settling_distance_r", "-", c.gains.k_r);
  }
  if (const YAML::Node p = root["speed_profile"]) {
    r.check_keys(p, "speed_profile", {"threshold_deg", "plateau"});
    r.number(p, "speed_profile", "threshold_deg", c.speed_profile.threshold, deg2rad(1.0));
    r.number(p, "speed_profile", "plateau", c.speed_profile.plateau);
  }
  if (const YAML::Node s = root["rear_switch"]) {
    r.check_keys(s, "rear_switch", {"threshold_deg", "smooth", "smooth_width_deg"});
    r.number(s, "rear_switch", "threshold_deg", c.rear_switch.threshold, deg2rad(1.0));
    r.boolean(s, "rear_switch", "smooth", c.rear_switch.smooth);
    r.number(s, "rear_switch", "smooth_width_deg", c.rear_switch.smooth_width, deg2rad(1.0));
  }
  if (const YAML::Node g = root["guards"]) {
    r.check_keys(g, "guards", {"alpha_min", "theta_d_max_deg", "fallback_start_deg", "fallback_end_deg"});
    r.number(g, "guards", "alpha_min", c.guards.alpha_min);
    r.number(g, "guards", "theta_d_max_deg", c.guards.theta_d_max, deg2rad(1.0));
    r.number(g, "guards", "fallback_start_deg", c.guards.fallback_start, deg2rad(1.0));
    r.number(g, "guards", "fallback_end_deg", c.guards.fallback_end, deg2rad(1.0));
  }
  if (const YAML::Node a = root["actuators"]) {
    r.check_keys(a, "actuators", {"v_settling_time", "omega_settling_time", "steer_settling_time"});
    r.number(a, "actuators", "v_settling_time", m.lags.v_settling);
    r.number(a, "actuators", "omega_settling_time", m.lags.omega_settling);
    r.number(a, "actuators", "steer_settling_time", m.lags.steer_settling);
    if (m.lags.v_settling < 0 || m.lags.omega_settling < 0 || m.lags.steer_settling < 0) {
      r.fail(a, "actuators", "settling times must be >= 0");
    }
  }
  const auto errors = control::validate(c);
  if (!errors.empty()) {
    std::string msg = source + ": invalid configuration:";
    for (const auto& e : errors) msg += "\n  " + e;
    throw ConfigError(msg);
  }
  return m;
}

data::RobotModel load_robot_config(const std::string& path, std::optional<RobotKind> kind) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the robot configuration");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_robot_config(ss.str(), path, kind);
}

std::string to_yaml(const data::RobotModel& m) {
  const control::ControllerConfig& c = m.controller;
  const bool skid = c.kind == RobotKind::SkidSteer;
  std::ostringstream os;
  os.precision(10);
  os << "# edgetrack robot configuration. Units: m, s, rad unless the key ends in _deg.\n"
     << "# Every field is optional in a user's file: a missing one takes this preset's value.\n"
     << "robot: " << control::to_string(c.kind) << "      # skid | car | 4ws\n"
     << "y_d: " << c.y_d << "          # m, desired lateral offset; > 0: structure on the right\n"
     << "v_desired: " << c.v_desired << "   # m/s\n"
     << "geometry:\n"
     << "  wheelbase: " << c.geometry.wheelbase << "      # L, m\n"
     << "  half_track: " << c.geometry.half_track << "     # T, m\n"
     << "  front_length: " << c.geometry.front_length << "   # L1, m, reference point to the front\n"
     << "  safety_margin: " << c.geometry.safety_margin << "  # m, added to T in the collision bound (trunk radius, canopy)\n"
     << "limits:\n"
     << "  v_max: " << c.limits.v_max << "\n"
     << "  omega_max: " << c.limits.omega_max << "\n"
     << "  steer_max_front_deg: " << rad2deg(c.limits.steer_max_front) << "\n"
     << "  steer_max_rear_deg: " << rad2deg(c.limits.steer_max_rear) << "\n"
     << "  steer_rate_max_front_deg: " << rad2deg(c.limits.steer_rate_max_front) << "   # deg/s\n"
     << "  steer_rate_max_rear_deg: " << rad2deg(c.limits.steer_rate_max_rear) << "    # deg/s\n"
     << "gains:              # negative; or give settling_distance_y / "
     << (skid ? "settling_time_theta" : "settling_distance_theta") << " / settling_distance_r (k = -3/d)\n"
     << "  k_y: " << c.gains.k_y << "         # 1/m\n"
     << "  k_theta: " << c.gains.k_theta << (skid ? "     # 1/s (Eq. 10, time domain)\n" : "     # 1/m (Eq. 17)\n")
     << "  k_r: " << c.gains.k_r << "         # 1/m (Eq. 22, 4WS only)\n"
     << "speed_profile:      # skid-steer only (section 4.2)\n"
     << "  threshold_deg: " << rad2deg(c.speed_profile.threshold) << "   # v = 0 beyond this heading error\n"
     << "  plateau: " << c.speed_profile.plateau << "         # full speed below plateau * threshold\n"
     << "rear_switch:        # 4WS only, Eq. (24)\n"
     << "  threshold_deg: " << rad2deg(c.rear_switch.threshold) << "\n"
     << "  smooth: " << (c.rear_switch.smooth ? "true" : "false") << "\n"
     << "  smooth_width_deg: " << rad2deg(c.rear_switch.smooth_width) << "\n"
     << "guards:             # singularities, see docs/control.md\n"
     << "  alpha_min: " << c.guards.alpha_min << "\n"
     << "  theta_d_max_deg: " << rad2deg(c.guards.theta_d_max) << "\n"
     << "  fallback_start_deg: " << rad2deg(c.guards.fallback_start) << "\n"
     << "  fallback_end_deg: " << rad2deg(c.guards.fallback_end) << "\n"
     << "actuators:          # 95 % settling times of the first-order lags (simulation)\n"
     << "  v_settling_time: " << m.lags.v_settling << "\n"
     << "  omega_settling_time: " << m.lags.omega_settling << "\n"
     << "  steer_settling_time: " << m.lags.steer_settling << "\n";
  return os.str();
}

}  // namespace edgetrack::apps
