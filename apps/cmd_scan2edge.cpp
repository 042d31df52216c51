// edgetrack scan2edge: a dataset in the public format -> per-scan edge and
// Frenet state (CSV), and, when ground truth is there, an accuracy report.
// The estimate never reads groundtruth.csv, truth_poses.csv or truth_edge.csv.
#include <spdlog/spdlog.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <optional>

#include "commands.hpp"
#include "common/accuracy.hpp"
#include "common/birdseye.hpp"
#include "common/plot.hpp"
#include "common/progress.hpp"
#include "common/tracker_config.hpp"
#include "edgetrack/control/config.hpp"
#include "edgetrack/data/dataset.hpp"

namespace edgetrack::apps {
namespace {

namespace fs = std::filesystem;
using perception::EdgeEstimate;
using perception::Method;

struct Options {
  std::string dataset;
  std::string out;
  std::string config;
  std::string method = "edgetrack";
  std::string report;
  double skip = 2.0;
  int snapshot_every = 0;
  std::string snapshot_dir;
};

// A bird's-eye picture of one scan's estimate (odom frame, around the robot).
void snapshot(const std::string& file, const EdgeEstimate& e, const data::Pose3& base) {
  const Eigen::Vector2d c(base.x, base.y);
  BirdsEye view(c - Eigen::Vector2d(12, 12), c + Eigen::Vector2d(12, 12), 800);
  view.points(e.map_points, cv::Scalar(150, 150, 150), 1);
  if (e.has_curve) view.polyline(e.curve.points(), cv::Scalar(40, 40, 220), 2);
  view.points(e.candidates, cv::Scalar(0, 140, 255), 3);
  view.points(e.edge_points, cv::Scalar(40, 160, 40), 4);
  view.robot(c, base.yaw, cv::Scalar(200, 90, 30));
  view.legend({{"map points (occupied voxels)", cv::Scalar(150, 150, 150)},
               {"structure candidates", cv::Scalar(0, 140, 255)},
               {"edge points", cv::Scalar(40, 160, 40)},
               {"fitted edge", cv::Scalar(40, 40, 220)}},
              e.status + (e.valid ? cv::format("  y %.3f m  theta %.2f deg", e.state.y, control::rad2deg(e.state.theta))
                                  : std::string()));
  view.scale_bar();
  view.save_png(file);
}

struct MethodRun {
  Method method = Method::EdgeTrack;
  std::vector<EdgeEstimate> estimates;
  std::size_t valid = 0;       // scans with valid = 1
  Percentiles time{};          // ms per scan, in memory, one thread
  std::optional<Score> score;  // with ground truth only
};

// Where the report's files go: DIR/ with --report DIR, else next to the CSV
// and named after it (runs writing a.csv and b.csv into one directory keep
// a report each).
std::string output_prefix(const Options& o) {
  const std::string dir = o.report.empty() ? fs::path(o.out).parent_path().string() : o.report;
  if (!dir.empty()) fs::create_directories(dir);
  return (dir.empty() ? "" : dir + "/") +
         (o.report.empty() ? fs::path(o.out).stem().string() + "_" : "");
}

// A score's figures as the report and the summary print them: scored,
// valid %, y RMS, y max (cm), theta RMS (deg), c RMS (1/m). Empty where
// nothing is behind one (no scored scan: no valid fraction; no valid scan:
// no errors), never a made-up zero.
std::array<std::string, 6> score_cells(const Score& s) {
  std::array<std::string, 6> c{std::to_string(s.scored)};
  if (s.scored) c[1] = fmt::format("{:.2f}", 100 * s.valid_fraction);
  if (s.valid) {
    c[2] = fmt::format("{:.2f}", 100 * s.rms_y);
    c[3] = fmt::format("{:.2f}", 100 * s.max_y);
    c[4] = fmt::format("{:.3f}", control::rad2deg(s.rms_theta));
    c[5] = fmt::format("{:.4f}", s.rms_curvature);
  }
  return c;
}

// One row per method, for scripts: the report's figures and the timing,
// accuracy fields empty without ground truth (never a made-up number).
void write_summary(const std::string& file, const std::vector<MethodRun>& runs) {
  std::ofstream os(file);
  if (!os) throw std::runtime_error("cannot write " + file);
  os << "method,scans,valid_scans,scored,valid_pct,y_rms_cm,y_max_cm,theta_rms_deg,c_rms_per_m,"
        "past_end_m,past_end_at_data_end,time_median_ms,time_p95_ms,time_p99_ms\n";
  for (const auto& r : runs) {
    os << to_string(r.method) << ',' << r.estimates.size() << ',' << r.valid << ',';
    if (r.score) {
      const Score& s = *r.score;
      for (const std::string& cell : score_cells(s)) os << cell << ',';
      // Still valid where the data ends: past_end_m is then only a lower bound.
      os << (s.row_end.found ? fmt::format("{:.2f},{}", s.row_end.valid_past_end,
                                           s.row_end.valid_at_data_end ? 1 : 0)
                             : std::string(","));
    } else {
      os << ",,,,,,,";
    }
    os << fmt::format(",{:.3f},{:.3f},{:.3f}\n", r.time.median, r.time.p95, r.time.p99);
  }
  os.close();  // flushes: a full disk shows here, not after the check
  if (!os) throw std::runtime_error("error while writing " + file);
}

void write_csv(const std::string& file, const std::vector<EdgeEstimate>& est) {
  std::ofstream os(file);
  if (!os) throw std::runtime_error("cannot write " + file);
  os.precision(10);
  os << "stamp,valid,s,y,theta,curvature,confidence\n";
  for (const auto& e : est) {
    os << std::setprecision(16) << e.stamp << std::setprecision(10) << ',' << (e.valid ? 1 : 0) << ',';  // epoch stamps
    if (e.valid) {
      os << e.state.s << ',' << e.state.y << ',' << e.state.theta << ',' << e.state.curvature << ','
         << e.confidence << '\n';
    } else {
      os << ",,,,\n";  // never a made-up number
    }
  }
  os.close();
  if (!os) throw std::runtime_error("error while writing " + file);
}

// Estimates, side by side with the truth (the truth is read only here).
// prefix: output_prefix(o).
void write_report(const Options& o, const data::Dataset& d, const std::vector<MethodRun>& runs,
                  const std::string& prefix) {
  std::ofstream md(prefix + "report.md");
  md << "# scan2edge accuracy: " << d.dir << "\n\nScans after the first " << o.skip
     << " m of true travel where a structure exists; RMS over valid scans.\n\n"
     << "Past end: where the ground truth ends (a row end) and the data goes on, the travel from there to the "
        "last valid estimate.\n\n"
     << "| method | scored | valid % | y RMS [cm] | y max [cm] | θ RMS [deg] | c RMS [1/m] | past end [m] |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  LinePlot plot{"Lateral error vs true s", "s (ground truth) [m]", "y_est - y_true [cm]", {}};
  const char* colours[] = {"blue", "orange", "green"};
  int k = 0;
  for (const auto& r : runs) {
    const Score& s = *r.score;
    const std::string past_end = format_past_end(s.row_end);
    const std::string row_end =
        s.row_end.found ? fmt::format("  valid {} m past the row end", past_end) : "";
    if (s.valid) {
      spdlog::info(
          "{:>9}: scored {:4}  valid {:6.2f} %  y RMS {:6.2f} cm  max {:6.2f} cm  "
          "theta RMS {:5.2f} deg  c RMS {:.4f} 1/m{}",
          to_string(r.method), s.scored, 100 * s.valid_fraction, 100 * s.rms_y, 100 * s.max_y,
          control::rad2deg(s.rms_theta), s.rms_curvature, row_end);
    } else {  // no error to report, and no made-up zero
      spdlog::info("{:>9}: scored {:4}  no valid scan among them{}", to_string(r.method), s.scored,
                   row_end);
    }
    md << "| " << to_string(r.method);
    for (const std::string& cell : score_cells(s)) md << " | " << (cell.empty() ? "—" : cell);
    md << " | " << past_end << " |\n";
    std::vector<double> xs, ys;
    for (std::size_t i = 0; i < r.estimates.size() && i < d.groundtruth.size(); ++i) {
      const auto& t = d.groundtruth[i].state;
      if (!t) continue;
      xs.push_back(t->s);
      ys.push_back(r.estimates[i].valid ? 100.0 * (r.estimates[i].state.y - t->y) : std::nan(""));
    }
    plot.series.push_back(make_series(to_string(r.method), xs, ys, colours[k++ % 3]));
  }
  save_plot(plot, prefix + "error_y.png");
  spdlog::info("report: {}report.md, {}error_y.png", prefix, prefix);
}

void run(Options o) {
  if (o.snapshot_dir.empty()) o.snapshot_dir = (fs::path(o.out).parent_path() / "snapshots").string();
  const data::Dataset d = data::read_dataset(o.dataset);
  perception::TrackerConfig config = o.config.empty() ? perception::TrackerConfig{} : load_tracker_config(o.config);
  if (!d.meta.odometry) config.accumulate = false;  // unknown motion: scan by scan
  std::vector<Method> methods;
  if (o.method == "all") {
    methods = {Method::EdgeTrack, Method::Poly2, Method::Line};
  } else {
    methods = {perception::method_from_string(o.method)};
  }

  std::vector<std::vector<Eigen::Vector3f>> scans(d.size());
  {
    Progress progress("loading scans", d.size());
    for (std::size_t i = 0; i < d.size(); ++i) {
      scans[i] = data::read_scan(d.scan_path(i));
      progress.update(i + 1);
    }
  }
  const bool is_3d = d.meta.sensor == data::SensorKind::Lidar3D;
  spdlog::info("scan2edge: {} scans ({}), side {}, y_d {:+.2f} m{}", d.size(), data::to_string(d.meta.sensor),
               control::to_string(d.meta.side), d.meta.y_d, d.meta.odometry ? "" : ", no odometry: scan by scan");

  std::vector<MethodRun> runs;
  for (Method m : methods) {
    perception::TrackerConfig c = config;
    c.method = m;
    perception::EdgeTracker tracker(c, d.meta.sensor_pose, is_3d);
    MethodRun r;
    r.method = m;
    r.estimates.reserve(d.size());
    Progress progress(std::string("scan2edge ") + to_string(m), d.size());
    std::vector<double> total, t_map, t_cluster, t_model, t_select, t_fit, t_ground;
    for (std::size_t i = 0; i < d.size(); ++i) {
      const data::SideChange side = data::side_at(d.meta, d.poses[i].stamp);
      perception::ScanInput in{d.poses[i].stamp, &scans[i], d.poses[i].pose, side.side, side.y_d};
      r.estimates.push_back(tracker.process(in));
      if (o.snapshot_every > 0 && i % static_cast<std::size_t>(o.snapshot_every) == 0 && runs.empty()) {
        fs::create_directories(o.snapshot_dir);
        snapshot(o.snapshot_dir + cv::format("/scan_%06zu.png", i), r.estimates.back(), d.poses[i].pose);
      }
      const auto& t = r.estimates.back().times;
      total.push_back(t.total);
      t_ground.push_back(t.ground);
      t_map.push_back(t.map);
      t_cluster.push_back(t.cluster);
      t_model.push_back(t.model);
      t_fit.push_back(t.fit);
      t_select.push_back(t.select);
      progress.update(i + 1);
    }
    progress.finish();
    r.time = percentiles(total);
    std::map<std::string, std::size_t> reasons;
    for (const auto& e : r.estimates) {
      r.valid += e.valid;
      if (!e.valid) ++reasons[e.status];
    }
    for (const auto& [why, n] : reasons) spdlog::info("{:>9}  invalid: {} x '{}'", "", n, why);
    spdlog::info(
        "{:>9}: {}/{} valid; per-scan time (in memory, one thread) median {:.3f} ms, "
        "p95 {:.3f} ms, p99 {:.3f} ms",
        to_string(m), r.valid, d.size(), r.time.median, r.time.p95, r.time.p99);
    spdlog::info("{:>9}  stage medians [ms]: ground {:.3f}, map {:.3f}, cluster {:.3f}, models {:.3f}, select {:.3f}, fit {:.3f}",
                 "", percentiles(t_ground).median, percentiles(t_map).median, percentiles(t_cluster).median,
                 percentiles(t_model).median, percentiles(t_select).median, percentiles(t_fit).median);
    runs.push_back(std::move(r));
  }
  const fs::path out(o.out);
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  write_csv(o.out, runs.front().estimates);
  spdlog::info("wrote {} ({} rows, method {})", o.out, d.size(), to_string(runs.front().method));
  const std::string prefix = output_prefix(o);
  if (!d.groundtruth.empty()) {
    const auto travel = travel_distance(d);
    for (auto& r : runs) r.score = score(r.estimates, d.groundtruth, travel, o.skip);
    write_report(o, d, runs, prefix);
  }
  const std::string summary = prefix + "summary.csv";
  write_summary(summary, runs);
  spdlog::info("summary: {}", summary);
}

}  // namespace

void register_scan2edge(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "scan2edge",
      "Estimate the followed edge and the Frenet state (s, y, theta, curvature) at every scan\n"
      "of a dataset in the public format (../shared/ARCHITECTURE.md). Writes\n"
      "stamp,valid,s,y,theta,curvature,confidence, one row per scan; invalid scans have empty\n"
      "fields. With groundtruth.csv present, also prints and writes an accuracy report.");
  cmd->add_option("dataset", o->dataset, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o->out, "Output CSV file")->required();
  cmd->add_option("--config", o->config, "Perception YAML (see config/perception.yaml)")->check(CLI::ExistingFile);
  cmd->add_option("--method", o->method, "edgetrack | poly2 | line | all (the CSV then holds edgetrack's rows)")
      ->check(CLI::IsMember({"edgetrack", "poly2", "line", "all"}))
      ->capture_default_str();
  cmd->add_option("--report", o->report,
                  "Report directory: DIR/report.md, DIR/error_y.png and DIR/summary.csv\n"
                  "(default: next to the CSV, named after it: FILE_report.md, FILE_error_y.png,\n"
                  "FILE_summary.csv). summary.csv: one row per method (scans, valid scans, the\n"
                  "report's figures, per-scan time median/p95/p99 in ms), written with or without\n"
                  "ground truth (accuracy fields then empty)");
  cmd->add_option("--snapshot-every", o->snapshot_every, "Write a bird's-eye PNG of every K-th scan's estimate");
  cmd->add_option("--snapshot-dir", o->snapshot_dir, "Where the snapshots go (default: next to the CSV)");
  cmd->add_option("--skip", o->skip, "Metres of true travel not scored at the start")->capture_default_str();
  cmd->callback([o]() { run(*o); });
}

}  // namespace edgetrack::apps
