// edgetrack replay: perception and the controller open-loop over a recorded
// dataset (public format): the bird's-eye view of follow (window when a
// display exists, DIR/run.mp4) and the commands the robot would have been
// sent (DIR/commands.csv). The estimate never reads the ground truth; the
// view draws the true edge when the dataset has one.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "run_options.hpp"
#include "common/accuracy.hpp"
#include "common/edge_view.hpp"
#include "common/progress.hpp"
#include "common/replay.hpp"
#include "common/robot_config.hpp"
#include "common/tracker_config.hpp"
#include "edgetrack/control/config.hpp"

namespace edgetrack::apps {
namespace {

namespace fs = std::filesystem;

struct ReplayOptions : RunOptions {
  std::string dataset;
  std::optional<double> y_d;
};

// The public per-scan format first (stamp,valid,s,y,theta,curvature: the
// estimate, empty when invalid, as scan2edge writes it), then the command.
void write_header(std::ostream& os) {
  os << "stamp,valid,s,y,theta,curvature,confidence,y_d,v,omega,delta_f,delta_r,theta_d,theta_col_left,"
        "theta_col_right,clamp,status,tracker_status,t_total_ms\n";
}

void write_row(std::ostream& os, const ReplayStep& r) {
  const auto& e = r.estimate;
  os << r.stamp << ',' << (e.valid ? 1 : 0) << ',';
  if (e.valid) {
    os << e.state.s << ',' << e.state.y << ',' << e.state.theta << ',' << e.state.curvature << ',' << e.confidence;
  } else {
    os << ",,,,";  // never a made-up number
  }
  const auto& c = r.control.command;
  const auto& d = r.control.diagnostics;
  std::string why = e.status;
  for (char& ch : why) if (ch == ',' || ch == '\n') ch = ';';
  os << ',' << r.y_d << ',' << c.v << ',' << c.omega << ',' << c.delta_f << ',' << c.delta_r << ',' << d.theta_d
     << ',' << d.theta_col_left << ',' << d.theta_col_right << ',' << d.clamp << ',' << to_string(r.status) << ','
     << why << ',' << e.times.total << '\n';
}

double median_period(const data::Dataset& d) {
  std::vector<double> dt;
  for (std::size_t i = 1; i < d.size(); ++i) dt.push_back(d.poses[i].stamp - d.poses[i - 1].stamp);
  const double p = percentiles(dt).median;
  return p > 0.0 ? p : 0.04;
}

ViewFrame view_frame(const data::Dataset& d, const ReplayStep& r, const data::Pose3& odom,
                     const std::vector<Eigen::Vector3f>& scan) {
  ViewFrame v;
  v.t = r.stamp - d.poses.front().stamp;
  v.odom = odom;
  v.scan = &scan;
  v.estimate = &r.estimate;
  v.y_d = r.y_d;
  v.status = to_string(r.status);
  v.level = r.status == ReplayStatus::Tracking ? StatusLevel::Ok : StatusLevel::Stop;
  v.command = r.control.command;
  const std::size_t i = r.index;
  if (i < d.groundtruth.size() && d.groundtruth[i].state) v.true_e_y = d.groundtruth[i].state->y - r.y_d;
  if (i < d.truth_poses.size() && !d.truth_edge.empty()) {
    const data::Pose3& t = d.truth_poses[i].pose;
    v.true_edge = world_to_odom(d.truth_edge, {t.x, t.y, t.yaw}, odom, 16.0, 1);
  }
  return v;
}

void run(const ReplayOptions& o) {
  const data::Dataset d = data::read_dataset(o.dataset);
  if (d.size() == 0) throw std::runtime_error(o.dataset + ": the dataset has no scans");
  ReplayConfig cfg;
  cfg.robot = robot_model(o);
  const control::RobotKind kind = cfg.robot.controller.kind;
  if (!o.config.empty()) cfg.tracker = load_tracker_config(o.config);
  cfg.y_d = o.y_d;
  const double period = median_period(d);
  cfg.first_dt = period;
  std::unique_ptr<Replayer> replayer;
  try {
    replayer = std::make_unique<Replayer>(cfg, d.meta);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("invalid option: ") + e.what());
  }
  fs::create_directories(o.out);
  spdlog::info("replay: {} scans ({}, {:.0f} Hz) from {}, {} robot, side {}, y_d {:+.2f} m{}", d.size(),
               data::to_string(d.meta.sensor), 1.0 / period, o.dataset, control::to_string(kind),
               control::to_string(d.meta.side), o.y_d ? std::copysign(std::abs(*o.y_d), d.meta.y_d) : d.meta.y_d,
               replayer->accumulates() ? "" : ", no odometry: scan by scan");

  ViewOutput view(view_output_config(o, "edgetrack replay", 1.0 / period));
  const ViewSetup setup{d.meta.sensor_pose, d.meta.sensor == data::SensorKind::Lidar3D, kind,
                        cfg.robot.controller.geometry};

  const std::string file = o.out + "/commands.csv";
  std::ofstream csv(file);
  if (!csv) throw std::runtime_error("cannot write " + file);
  csv.precision(9);
  write_header(csv);
  std::map<std::string, std::size_t> status_count;
  std::vector<double> times;
  Progress progress("replay", d.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    const std::vector<Eigen::Vector3f> scan = data::read_scan(d.scan_path(i));
    const ReplayStep& r = replayer->step(d.poses[i].stamp, d.poses[i].pose, scan);
    write_row(csv, r);
    ++status_count[to_string(r.status)];
    times.push_back(r.estimate.times.total);
    if (view.wants(i)) view.show(draw_edge_view(setup, view_frame(d, r, d.poses[i].pose, scan)), i);
    progress.update(i + 1);
  }
  progress.finish();
  view.close();
  if (!csv) throw std::runtime_error("error while writing " + file);
  const Percentiles p = percentiles(times);
  std::string counts;
  for (const auto& [status, n] : status_count) counts += fmt::format(" {} {:.1f} %,", status, 100.0 * static_cast<double>(n) / static_cast<double>(d.size()));
  counts.pop_back();
  spdlog::info("replay: status{}; perception per scan median {:.2f} ms, p95 {:.2f} ms, p99 {:.2f} ms", counts,
               p.median, p.p95, p.p99);
  spdlog::info("wrote {}{}", file, o.no_video ? "" : ", " + o.out + "/run.mp4");
}

}  // namespace

void register_replay(CLI::App& app) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Perception and the controller open-loop over a recorded dataset (public format,\n"
      "../shared/ARCHITECTURE.md): the bird's-eye view of `follow` (window when DISPLAY is set,\n"
      "DIR/run.mp4) and the commands the robot would have been sent, DIR/commands.csv:\n"
      "stamp,valid,s,y,theta,curvature (the estimate; empty when invalid), confidence, y_d,\n"
      "v,omega,delta_f,delta_r, controller diagnostics, status (tracking | row_end | lost;\n"
      "v = 0 whenever the edge is invalid), tracker_status, t_total_ms. Works without ground\n"
      "truth and with `odometry: false` (then scan by scan).");
  cmd->add_option("dataset", o->dataset, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  add_robot_options(*cmd, *o);
  cmd->add_option("--y-d", o->y_d,
                  "Desired offset, m; its sign must match the dataset's side (> 0: structure on the right). "
                  "Default: meta.yaml's y_d (and side_schedule)");
  add_view_options(*cmd, *o);
  cmd->callback([o]() { run(*o); });
}

}  // namespace edgetrack::apps
