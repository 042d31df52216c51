// edgetrack control-sim: the controller in closed loop with a kinematic robot
// on an analytic path; writes log.csv and the paper's plots.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "common/paper_plots.hpp"
#include "common/robot_config.hpp"
#include "edgetrack/control/config.hpp"
#include "edgetrack/data/closed_loop.hpp"

namespace edgetrack::apps {
namespace {


struct ControlSimOptions {
  std::string robot = "4ws";
  std::string path = "straight";
  std::string config;
  std::optional<double> y0;
  std::optional<double> y_d;
  std::optional<double> speed;
  std::optional<double> radius;
  double theta0_deg = 0.0;
  double rate = 50.0;
  double slip_rear_deg = 0.0;
  double slip_front_deg = 0.0;
  std::string out;
};

void write_log(const std::string& file, const std::vector<data::LoopSample>& log, double y_d) {
  std::ofstream os(file);
  if (!os) throw std::runtime_error("cannot write " + file);
  os << "t,s,y,theta,curvature,theta_d,theta_col_left,theta_col_right,v,omega,delta_f,delta_r,"
        "x_world,y_world,yaw,e_y,theta2,theta_d_raw,theta_r,clamp,fallback_weight,speed_factor,"
        "v_actual,omega_actual,delta_f_actual,delta_r_actual,clearance\n";
  os.precision(9);
  for (const auto& r : log) {
    const auto& d = r.diagnostics;
    os << r.t << ',' << r.truth.s << ',' << r.truth.y << ',' << r.truth.theta << ','
       << r.truth.curvature << ',' << d.theta_d << ',' << d.theta_col_left << ','
       << d.theta_col_right << ',' << r.command.v << ',' << r.command.omega << ','
       << r.command.delta_f << ',' << r.command.delta_r << ',' << r.pose.x << ',' << r.pose.y
       << ',' << r.pose.yaw << ',' << r.truth.y - y_d << ',' << d.theta2 << ',' << d.theta_d_raw
       << ',' << d.theta_r << ',' << d.clamp << ',' << d.fallback_weight << ','
       << d.speed_factor << ',' << r.actual.v << ',' << r.actual.omega << ',' << r.actual.delta_f
       << ',' << r.actual.delta_r << ',' << r.clearance << '\n';
  }
}

void write_plots(const std::string& dir, const std::vector<data::LoopSample>& log, double y_d,
                 control::RobotKind kind) {
  PaperTraces t;
  for (const auto& r : log) {
    const auto& d = r.diagnostics;
    t.add(r.truth.s, r.truth.y - y_d, r.truth.theta, d.theta_d, d.theta_col_left, d.theta_col_right, d.theta2);
  }
  save_paper_plots(dir, t, y_d > 0.0, kind == control::RobotKind::FourWheelSteering);
}

void run(const ControlSimOptions& o) {
  const control::RobotKind kind = robot_kind_from_string(o.robot);
  data::RobotModel model =
      o.config.empty() ? data::robot_preset(kind) : load_robot_config(o.config, kind);
  if (o.y_d) model.controller.y_d = *o.y_d;
  if (o.speed) model.controller.v_desired = *o.speed;
  if (const auto errors = control::validate(model.controller); !errors.empty()) {
    throw ConfigError("invalid option: " + errors.front());
  }
  const double y_d = model.controller.y_d;
  const control::Side side = control::structure_side(y_d);

  data::PathOptions path_options;
  const data::PathKind path_kind = data::path_kind_from_string(o.path);
  if (path_kind == data::PathKind::Corner || path_kind == data::PathKind::CornerConvex) {
    path_options.radius = 5.0;
  }
  if (o.radius) path_options.radius = *o.radius;
  if (!(path_options.radius > 0.0)) throw ConfigError("--radius must be > 0");
  // Circles turn towards the structure's side so the robot is on the outside.
  path_options.turn = side == control::Side::Right ? -1 : +1;
  const data::Path2 path = data::reference_path(path_kind, side, path_options);

  data::RobotSimConfig sim = data::sim_config(model);
  sim.slip_front = control::deg2rad(o.slip_front_deg);
  sim.slip_rear = control::deg2rad(o.slip_rear_deg);
  data::ClosedLoopOptions loop;
  loop.y0 = o.y0.value_or(y_d + std::copysign(0.5, y_d));
  loop.theta0 = control::deg2rad(o.theta0_deg);
  if (!(o.rate > 0.0)) throw ConfigError("--rate must be > 0");
  loop.control_rate = o.rate;

  spdlog::info("control-sim: {} robot on '{}' path ({:.1f} m), y_d = {:.2f} m, y0 = {:.2f} m, v = {:.2f} m/s",
               control::to_string(kind), o.path, path.length(), y_d, loop.y0, model.controller.v_desired);
  const auto log = data::run_closed_loop(path, model, sim, loop);
  if (log.empty()) throw std::runtime_error("the closed loop produced no step");

  std::filesystem::create_directories(o.out);
  write_log(o.out + "/log.csv", log, y_d);
  write_plots(o.out, log, y_d, kind);

  const double predicted = control::settling_from_gain(model.controller.gains.k_y);
  const data::Convergence c = data::convergence(log, y_d, 2.0 * predicted);
  double min_clear = 1e9;
  int clamped = 0;
  for (const auto& r : log) {
    min_clear = std::min(min_clear, r.clearance);
    clamped += r.diagnostics.clamp != 0;
  }
  spdlog::info("e_y: {:+.3f} m -> settled within 5 % after {:.2f} m (3/|k_y| = {:.2f} m), "
               "overshoot {:.1f} cm, steady RMS {:.2f} cm, max {:.2f} cm",
               c.initial_error, c.settling_distance, predicted, 100 * c.overshoot,
               100 * c.steady_rms, 100 * c.steady_max);
  spdlog::info("collision bound active on {} of {} steps; min footprint clearance {:.2f} m",
               clamped, log.size(), min_clear);
  spdlog::info("wrote {}/log.csv, error_y.png, heading.png{}", o.out,
               kind == control::RobotKind::FourWheelSteering ? ", theta2.png" : "");
}

}  // namespace

void register_control_sim(CLI::App& app) {
  auto o = std::make_shared<ControlSimOptions>();
  CLI::App* cmd = app.add_subcommand(
      "control-sim",
      "Closed loop of the controller and a kinematic robot (actuator lag, rate limits,\n"
      "saturation) on an analytic path, with the exact Frenet state. Writes DIR/log.csv\n"
      "and PNG plots of e_y(s) and of theta, theta_d and the collision bound vs s.");
  cmd->add_option("--robot", o->robot, "Robot kind: skid | car | 4ws (preset in config/robots/)")
      ->check(CLI::IsMember({"skid", "car", "4ws"}))
      ->capture_default_str();
  cmd->add_option("--path", o->path, "Path: straight | circle | scurve | corner (turns across the robot's way,\n"
                 "the structure closes in ahead) | corner-convex (turns round the structure)")
      ->check(CLI::IsMember({"straight", "circle", "scurve", "corner", "corner-convex"}))
      ->capture_default_str();
  cmd->add_option("--config", o->config, "Robot YAML file (missing fields: the preset's values)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--y0", o->y0, "Initial lateral offset y, m (default: y_d + 0.5 m away from the structure)");
  cmd->add_option("--y-d", o->y_d, "Desired offset y_d, m; > 0: structure on the right (default: preset)");
  cmd->add_option("--speed", o->speed, "Desired speed, m/s (default: preset)");
  cmd->add_option("--radius", o->radius, "Circle / S-curve radius, corner radius, m (default 20, corners 5)");
  cmd->add_option("--theta0-deg", o->theta0_deg, "Initial heading error, deg")->capture_default_str();
  cmd->add_option("--rate", o->rate, "Control rate, Hz")->capture_default_str();
  cmd->add_option("--slip-front-deg", o->slip_front_deg, "Constant front sideslip, deg")->capture_default_str();
  cmd->add_option("--slip-rear-deg", o->slip_rear_deg, "Constant rear sideslip, deg")->capture_default_str();
  cmd->add_option("--out", o->out, "Output directory")->required();
  cmd->callback([o]() { run(*o); });
}

}  // namespace edgetrack::apps
