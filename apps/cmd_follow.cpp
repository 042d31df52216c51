// edgetrack follow: the live closed loop (simulated world + LiDAR -> perception
// -> control -> simulated robot), shown as a bird's-eye view (window when a
// display exists, always DIR/run.mp4), logged to DIR/log.csv and plotted as
// the paper's figures. The loop is common/follow_loop.*, the view
// common/edge_view.* (shared with replay).
#include <filesystem>
#include <fstream>
#include <optional>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "run_options.hpp"
#include "common/edge_view.hpp"
#include "common/follow_loop.hpp"
#include "common/paper_plots.hpp"
#include "common/progress.hpp"
#include "common/robot_config.hpp"
#include "common/tracker_config.hpp"
#include "edgetrack/control/config.hpp"

namespace edgetrack::apps {
namespace {

using control::rad2deg;

struct FollowOptions : RunOptions {
  std::string world = "rows-arc";
  std::optional<std::string> sensor;
  double speed = 1.0;  // m/s
  std::optional<double> y_d;
  unsigned seed = 1;
  std::optional<double> length;
  double coast_distance = 1.5;
  bool obstacle_stop = false;
  bool true_state = false;
};

// ---- log.csv ---------------------------------------------------------------

void write_header(std::ostream& os) {
  os << "t,s_true,y_true,theta_true,curvature_true,e_y_true,y_d,valid,accepted,s_est,y_est,theta_est,curvature_est,"
        "confidence,v,omega,delta_f,delta_r,v_actual,omega_actual,delta_f_actual,delta_r_actual,"
        "theta_d,theta_col_left,theta_col_right,theta2,clamp,x_world,y_world,yaw_world,x_odom,y_odom,"
        "yaw_odom,status,tracker_status,t_transform_ms,t_ground_ms,t_map_ms,t_cluster_ms,t_model_ms,"
        "t_select_ms,t_fit_ms,t_total_ms,n_scan,n_map,n_candidates,n_edge_points\n";
}

void write_row(std::ostream& os, const FollowStep& f) {
  os << f.t << ',';
  if (f.truth) {
    os << f.truth->s << ',' << f.truth->y << ',' << f.truth->theta << ',' << f.truth->curvature << ','
       << f.truth->y - f.y_d << ',';
  } else {
    os << ",,,,,";  // no structure beside the robot: never a made-up number
  }
  const auto& e = f.estimate;
  os << f.y_d << ',' << (e.valid ? 1 : 0) << ',' << (f.accepted ? 1 : 0) << ',';
  if (e.valid) {
    os << e.state.s << ',' << e.state.y << ',' << e.state.theta << ',' << e.state.curvature << ',';
  } else {
    os << ",,,,";
  }
  const auto& c = f.control.command;
  const auto& d = f.control.diagnostics;
  std::string why = e.status;
  for (char& ch : why) if (ch == ',' || ch == '\n') ch = ';';
  os << e.confidence << ',' << c.v << ',' << c.omega << ',' << c.delta_f << ',' << c.delta_r << ','
     << f.actual.v << ',' << f.actual.omega << ',' << f.actual.delta_f << ',' << f.actual.delta_r << ','
     << d.theta_d << ',' << d.theta_col_left << ',' << d.theta_col_right << ',' << d.theta2 << ','
     << d.clamp << ',' << f.truth_pose.x << ',' << f.truth_pose.y << ',' << f.truth_pose.yaw << ','
     << f.odom.x << ',' << f.odom.y << ',' << f.odom.yaw << ',' << to_string(f.status) << ',' << why;
  const auto& t = e.times;
  os << ',' << t.transform << ',' << t.ground << ',' << t.map << ',' << t.cluster << ',' << t.model << ','
     << t.select << ',' << t.fit << ',' << t.total << ',' << f.scan.size() << ',' << e.map_points.size() << ','
     << e.candidates.size() << ',' << e.edge_points.size() << '\n';
}

// ---- the live view (common/edge_view) ------------------------------------

ViewFrame view_frame(const FollowStep& f, const std::vector<Eigen::Vector2d>& true_edge) {
  ViewFrame v;
  v.t = f.t;
  v.odom = f.odom;
  v.scan = &f.scan;
  v.estimate = &f.estimate;
  v.y_d = f.y_d;
  v.status = to_string(f.status);
  v.level = f.status == FollowStatus::Tracking   ? StatusLevel::Ok
            : f.status == FollowStatus::Coasting ? StatusLevel::Warning
                                                 : StatusLevel::Stop;
  v.command = f.control.command;
  if (f.truth) v.true_e_y = f.truth->y - f.y_d;
  v.true_edge = world_to_odom(true_edge, f.truth_pose, f.odom, 16.0, 5);
  return v;
}

// ---- plots -----------------------------------------------------------------

void write_plots(const std::string& dir, const std::vector<FollowStep>& log, control::RobotKind kind) {
  PaperTraces t;
  t.s_label = "s (true) [m]";
  bool right_side = false;
  for (const auto& f : log) {
    if (!f.truth) continue;
    right_side = f.y_d > 0.0;
    const auto& d = f.control.diagnostics;
    t.add(f.truth->s, f.truth->y - f.y_d, f.truth->theta, d.theta_d, d.theta_col_left, d.theta_col_right,
          f.truth->theta + f.actual.delta_r);
    t.ey_estimate.push_back(f.estimate.valid ? 100.0 * (f.estimate.state.y - f.y_d) : std::nan(""));
  }
  save_paper_plots(dir, t, right_side, kind == control::RobotKind::FourWheelSteering);
}

// ---- run -------------------------------------------------------------------

FollowConfig make_config(const FollowOptions& o) {
  FollowConfig cfg;
  std::optional<data::SensorKind> sensor;
  if (o.sensor) sensor = data::sensor_kind_from_string(*o.sensor);
  cfg.scenario = data::make_scenario(o.world, o.seed, sensor, o.length);
  cfg.robot = robot_model(o);
  // The closed-loop results are at 1 m/s for every robot (the skid
  // preset's own v_desired is 0.5 m/s); --speed overrides the robot file too.
  if (!(o.speed > 0.0)) throw ConfigError("--speed must be > 0");
  cfg.robot.controller.v_desired = o.speed;
  if (!(o.coast_distance >= 0.0)) throw ConfigError("--coast-distance must be >= 0");
  cfg.safety.coast_distance = o.coast_distance;
  cfg.y_d = o.y_d;
  cfg.true_state = o.true_state;
  // Rigid structures indoors: never drive into what the map shows.
  cfg.safety.obstacle_stop = o.obstacle_stop || o.world == "indoor";
  if (!o.config.empty()) {
    cfg.tracker = load_tracker_config(o.config);
  } else if (o.world == "indoor") {
    // Walls and shelf legs, not tree rows: the row-only gates would drop the
    // corners (docs/perception.md, indoor profile).
    cfg.tracker = perception::indoor_profile();
    spdlog::info("follow: world 'indoor' without --config: the indoor perception profile "
                 "(config/perception-indoor.yaml)");
  }
  return cfg;
}

void run(const FollowOptions& o) {
  const FollowConfig cfg = make_config(o);
  const control::RobotKind kind = cfg.robot.controller.kind;
  std::unique_ptr<FollowLoop> loop;
  try {
    loop = std::make_unique<FollowLoop>(cfg);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("invalid option: ") + e.what());
  }
  std::filesystem::create_directories(o.out);
  spdlog::info("follow: world '{}' ({} LiDAR, {:.0f} Hz), {} robot, y_d {:+.2f} m, v {:.2f} m/s, seed {}",
               o.world, data::to_string(cfg.scenario.lidar.kind), cfg.scenario.lidar.rate_hz,
               control::to_string(kind), loop->y_d(), cfg.robot.controller.v_desired, o.seed);
  if (cfg.true_state) spdlog::info("follow: --true-state: the controller is fed the TRUE Frenet state");

  ViewOutput view(view_output_config(o, "edgetrack follow", 1.0 / loop->scan_period()));
  const ViewSetup setup{cfg.scenario.sensor_pose, cfg.scenario.lidar.kind == data::SensorKind::Lidar3D, kind,
                        cfg.robot.controller.geometry};
  const std::vector<Eigen::Vector2d> true_edge = true_edge_polyline(loop->world());
  std::ofstream csv(o.out + "/log.csv");
  if (!csv) throw std::runtime_error("cannot write " + o.out + "/log.csv");
  csv.precision(9);
  write_header(csv);

  std::vector<FollowStep> log;
  Progress progress("follow", loop->expected_steps());
  while (!loop->done()) {
    const FollowStep& f = loop->step();
    write_row(csv, f);
    if (view.wants(f.index)) view.show(draw_edge_view(setup, view_frame(f, true_edge)), f.index);
    FollowStep light = f;  // keep what the plots and the summary need
    light.scan = {};
    light.estimate.map_points = {};
    light.estimate.candidates = {};
    light.estimate.edge_points = {};
    light.estimate.curve = data::Path2{};
    log.push_back(std::move(light));
    progress.update(std::min(log.size(), loop->expected_steps()));
  }
  progress.finish();
  if (!csv) throw std::runtime_error("error while writing " + o.out + "/log.csv");
  view.close();
  write_plots(o.out, log, kind);

  const double settling = control::settling_from_gain(cfg.robot.controller.gains.k_y);
  const FollowSummary s = summarize(log, settling);
  spdlog::info("follow: {} steps ({:.1f} s), {:.1f} m of row; true |e_y| RMS after {:.1f} m: {:.2f} cm "
               "(max {:.2f} cm, {} steps), |theta| RMS {:.2f} deg; valid {:.1f} % (accepted {:.1f} %); final status {}, v {:.2f} m/s",
               s.steps, log.empty() ? 0.0 : log.back().t, s.distance, settling, 100 * s.rms_ey, 100 * s.max_ey,
               s.scored, rad2deg(s.rms_theta), 100 * s.valid_fraction, 100 * s.accepted_fraction, to_string(s.final_status), s.final_v);
  spdlog::info("wrote {}/log.csv{}, error_y.png, heading.png{}", o.out, o.no_video ? "" : ", run.mp4",
               kind == control::RobotKind::FourWheelSteering ? ", theta2.png" : "");
}

}  // namespace

void register_follow(CLI::App& app) {
  auto o = std::make_shared<FollowOptions>();
  CLI::App* cmd = app.add_subcommand(
      "follow",
      "The closed loop at the LiDAR rate: simulated world and LiDAR -> perception -> control ->\n"
      "simulated robot (actuator lag, drifting odometry). Shows a bird's-eye view (window when\n"
      "DISPLAY is set), writes DIR/run.mp4, DIR/log.csv (status per step: tracking, coasting,\n"
      "row_end, lost, stopped) and the paper's plots (error_y.png, heading.png, theta2.png).");
  cmd->add_option("--world", o->world, "World (see `edgetrack generate --list`)")->capture_default_str();
  add_robot_options(*cmd, *o);
  cmd->add_option("--sensor", o->sensor, "2d | 3d (default: the world's)")->check(CLI::IsMember({"2d", "3d"}));
  cmd->add_option("--speed", o->speed, "Desired speed, m/s (replaces the robot file's v_desired)")
      ->capture_default_str();
  cmd->add_option("--y-d", o->y_d,
                  "Desired offset y_d, m; its sign must match the world's side (> 0: structure on the right). "
                  "Default: the world's");
  cmd->add_option("--seed", o->seed, "Random seed (world, LiDAR noise, odometry)")->capture_default_str();
  cmd->add_option("--length", o->length, "Row length after the lead-in, m (default: the world's, 40)");
  cmd->add_option("--coast-distance", o->coast_distance,
                  "m driven on the last valid edge after the estimate becomes invalid, then stop")
      ->capture_default_str();
  cmd->add_flag("--obstacle-stop", o->obstacle_stop,
                "Stop (status obstacle) when an occupied map point is inside the footprint or up to 0.3 m "
                "ahead of it, whatever the edge says (always on for --world indoor; off in rows, where "
                "branches reach into the alley)");
  cmd->add_flag("--true-state", o->true_state,
                "Feed the controller the true Frenet state (perception still runs and is logged): "
                "tells control failures from perception failures");
  add_view_options(*cmd, *o);
  cmd->callback([o]() { run(*o); });
}

}  // namespace edgetrack::apps
