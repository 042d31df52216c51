// edgetrack follow: the live closed loop (simulated world + LiDAR -> perception
// -> control -> simulated robot), shown as a bird's-eye view (window when a
// display exists, always DIR/run.mp4), logged to DIR/log.csv and plotted as
// the paper's figures. The loop itself is common/follow_loop.*.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>

#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "common/birdseye.hpp"
#include "common/follow_loop.hpp"
#include "common/paper_plots.hpp"
#include "common/progress.hpp"
#include "common/robot_config.hpp"
#include "common/tracker_config.hpp"
#include "edgetrack/control/config.hpp"

namespace edgetrack::apps {
namespace {

using control::rad2deg;

struct FollowOptions {
  std::string world = "rows-arc";
  std::string robot = "4ws";
  std::optional<std::string> sensor;
  double speed = 1.0;  // m/s
  std::optional<double> y_d;
  unsigned seed = 1;
  std::string config;        // perception YAML
  std::string robot_config;  // robot YAML
  std::optional<double> length;
  double coast_distance = 1.5;
  bool no_window = false;
  bool no_video = false;
  int snapshot_every = 0;  // also write every K-th view frame as PNG
  std::string out;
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

// ---- the live view ---------------------------------------------------------

const cv::Scalar kScan(160, 110, 40), kMap(205, 205, 205), kCand(0, 140, 255), kEdgePts(40, 160, 40),
    kFit(40, 40, 220), kTruth(20, 20, 20), kDesired(200, 0, 200), kRobot(200, 90, 30);

// Everything is drawn in the odom frame around the robot; the true edge is
// brought there through the current world -> odom offset (odometry drift).
cv::Mat draw_frame(const FollowStep& f, const data::World& world, const data::Pose3& sensor, bool sensor_3d,
                   const control::Geometry& g, control::RobotKind kind) {
  const Eigen::Vector2d c(f.odom.x, f.odom.y);
  const Eigen::Vector2d fw(std::cos(f.odom.yaw), std::sin(f.odom.yaw)), lf(-fw.y(), fw.x());
  const Eigen::Vector2d centre = c + 4.0 * fw;  // the robot looks ahead: show more of that
  BirdsEye view(centre - Eigen::Vector2d(10, 10), centre + Eigen::Vector2d(10, 10), 800);
  view.points(f.estimate.map_points, kMap, 2);
  std::vector<Eigen::Vector2d> scan;
  const Eigen::Isometry3d T = f.odom.isometry() * sensor.isometry();
  scan.reserve(f.scan.size());
  const Eigen::Isometry3d T_bs = sensor.isometry();
  for (const auto& p : f.scan) {
    const Eigen::Vector3d q = p.cast<double>();
    if (sensor_3d && (T_bs * q).z() < 0.15) continue;  // 3D: the ground rings hide everything else
    scan.push_back((T * q).head<2>());
  }
  view.points(scan, kScan, 1);
  // world -> odom: odom_T_base * (world_T_base)^-1, planar.
  const double dyaw = f.odom.yaw - f.truth_pose.yaw;
  const Eigen::Rotation2Dd R(dyaw);
  const Eigen::Vector2d tw(f.truth_pose.x, f.truth_pose.y);
  std::vector<Eigen::Vector2d> truth;
  for (const auto& piece : world.pieces) {
    const auto& pts = piece.edge.points();
    for (std::size_t i = 0; i < pts.size(); i += 5) {
      if ((pts[i] - tw).norm() < 16.0) truth.push_back(c + R * (pts[i] - tw));
    }
  }
  view.polyline(truth, kTruth, 1, true);
  if (f.estimate.has_curve) {
    view.polyline(f.estimate.curve.points(), kFit, 2);
    std::vector<Eigen::Vector2d> desired;
    const auto& curve = f.estimate.curve;
    for (double s = 0.0; s <= curve.length(); s += 0.2) {
      const data::Pose2 p = curve.pose_at(s, f.y_d);
      desired.emplace_back(p.x, p.y);
    }
    view.polyline(desired, kDesired, 1, true);
  }
  view.points(f.estimate.candidates, kCand, 3);
  view.points(f.estimate.edge_points, kEdgePts, 4);
  // Footprint: reference point (rear axle / centre) to L1 ahead, ±T.
  const double back = kind == control::RobotKind::SkidSteer ? g.wheelbase / 2 : 0.3;
  const std::vector<cv::Point> fp = {
      view.px(c - back * fw + g.half_track * lf), view.px(c + g.front_length * fw + g.half_track * lf),
      view.px(c + g.front_length * fw - g.half_track * lf), view.px(c - back * fw - g.half_track * lf)};
  cv::polylines(view.image(), fp, true, kRobot, 2, cv::LINE_AA);  // BirdsEye::polyline skips long edges
  view.robot(c, f.odom.yaw, kRobot);
  const auto& cmd = f.control.command;
  char line[200];
  if (kind == control::RobotKind::SkidSteer) {
    std::snprintf(line, sizeof line, "t %.1f s  %s  v %.2f m/s  omega %+.2f rad/s", f.t, to_string(f.status),
                  cmd.v, cmd.omega);
  } else {
    std::snprintf(line, sizeof line, "t %.1f s  %s  v %.2f m/s  dF %+.1f deg  dR %+.1f deg", f.t,
                  to_string(f.status), cmd.v, rad2deg(cmd.delta_f), rad2deg(cmd.delta_r));
  }
  view.legend({{"scan", kScan},
               {"map points", kMap},
               {"structure candidates", kCand},
               {"edge points", kEdgePts},
               {"fitted edge", kFit},
               {"desired path (y_d)", kDesired},
               {"true edge", kTruth},
               {"robot footprint", kRobot}},
              line);
  std::string est = f.estimate.valid ? cv::format("estimate y %+.3f m  theta %+.2f deg", f.estimate.state.y,
                                                  rad2deg(f.estimate.state.theta))
                                     : "estimate invalid: " + f.estimate.status;
  if (f.truth) est += cv::format("   true e_y %+.3f m", f.truth->y - f.y_d);
  cv::putText(view.image(), est, {10, view.image().rows - 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {20, 20, 20}, 1,
              cv::LINE_AA);
  const cv::Scalar status_colour =
      f.status == FollowStatus::Tracking ? cv::Scalar(40, 160, 40)
      : f.status == FollowStatus::Coasting ? cv::Scalar(0, 160, 230) : cv::Scalar(30, 30, 220);
  cv::putText(view.image(), to_string(f.status), {view.image().cols - 170, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.9,
              status_colour, 2, cv::LINE_AA);
  view.scale_bar();
  return view.image();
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
  const control::RobotKind kind = robot_kind_from_string(o.robot);
  FollowConfig cfg;
  std::optional<data::SensorKind> sensor;
  if (o.sensor) sensor = data::sensor_kind_from_string(*o.sensor);
  cfg.scenario = data::make_scenario(o.world, o.seed, sensor, o.length);
  cfg.robot = o.robot_config.empty() ? data::robot_preset(kind) : load_robot_config(o.robot_config, kind);
  // The closed-loop results are at 1 m/s for every robot (the skid
  // preset's own v_desired is 0.5 m/s); --speed overrides the robot file too.
  if (!(o.speed > 0.0)) throw ConfigError("--speed must be > 0");
  cfg.robot.controller.v_desired = o.speed;
  if (!(o.coast_distance >= 0.0)) throw ConfigError("--coast-distance must be >= 0");
  cfg.safety.coast_distance = o.coast_distance;
  cfg.y_d = o.y_d;
  if (!o.config.empty()) cfg.tracker = load_tracker_config(o.config);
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

  const bool window = !o.no_window && std::getenv("DISPLAY") != nullptr && *std::getenv("DISPLAY") != '\0';
  cv::VideoWriter video;
  const std::string video_path = o.out + "/run.mp4";
  std::ofstream csv(o.out + "/log.csv");
  if (!csv) throw std::runtime_error("cannot write " + o.out + "/log.csv");
  csv.precision(9);
  write_header(csv);

  std::vector<FollowStep> log;
  Progress progress("follow", loop->expected_steps());
  while (!loop->done()) {
    const FollowStep& f = loop->step();
    write_row(csv, f);
    const bool snap = o.snapshot_every > 0 && f.index % static_cast<std::size_t>(o.snapshot_every) == 0;
    if (!o.no_video || window || snap) {
      const cv::Mat frame = draw_frame(f, loop->world(), cfg.scenario.sensor_pose,
                                   cfg.scenario.lidar.kind == data::SensorKind::Lidar3D,
                                   cfg.robot.controller.geometry, kind);
      if (!o.no_video) {
        if (!video.isOpened()) {
          video.open(video_path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 1.0 / loop->scan_period(),
                     frame.size());
          if (!video.isOpened()) throw std::runtime_error("cannot open video writer for " + video_path);
        }
        video.write(frame);
      }
      if (snap) {
        std::filesystem::create_directories(o.out + "/frames");
        cv::imwrite(o.out + cv::format("/frames/frame_%06zu.png", f.index), frame);
      }
      if (window) {
        cv::imshow("edgetrack follow", frame);
        cv::waitKey(1);
      }
    }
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
  video.release();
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
  cmd->add_option("--robot", o->robot, "Robot kind: skid | car | 4ws")
      ->check(CLI::IsMember({"skid", "car", "4ws"}))
      ->capture_default_str();
  cmd->add_option("--sensor", o->sensor, "2d | 3d (default: the world's)")->check(CLI::IsMember({"2d", "3d"}));
  cmd->add_option("--speed", o->speed, "Desired speed, m/s (replaces the robot file's v_desired)")
      ->capture_default_str();
  cmd->add_option("--y-d", o->y_d,
                  "Desired offset y_d, m; its sign must match the world's side (> 0: structure on the right). "
                  "Default: the world's");
  cmd->add_option("--seed", o->seed, "Random seed (world, LiDAR noise, odometry)")->capture_default_str();
  cmd->add_option("--config", o->config, "Perception YAML (see config/perception.yaml)")->check(CLI::ExistingFile);
  cmd->add_option("--robot-config", o->robot_config, "Robot YAML (missing fields: the preset's values)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--length", o->length, "Row length after the lead-in, m (default: the world's, 40)");
  cmd->add_option("--coast-distance", o->coast_distance,
                  "m driven on the last valid edge after the estimate becomes invalid, then stop")
      ->capture_default_str();
  cmd->add_flag("--no-window", o->no_window, "Never open a window");
  cmd->add_flag("--no-video", o->no_video, "Do not write run.mp4 (faster)");
  cmd->add_option("--snapshot-every", o->snapshot_every, "Also write every K-th frame as DIR/frames/frame_NNNNNN.png");
  cmd->add_option("--out", o->out, "Output directory")->required();
  cmd->callback([o]() { run(*o); });
}

}  // namespace edgetrack::apps
