#include "common/bench_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#include "common/plot.hpp"
#include "edgetrack/control/config.hpp"

namespace edgetrack::apps {
namespace {

namespace fs = std::filesystem;
using control::rad2deg;

const char* kColours[] = {"blue", "orange", "green", "magenta", "purple", "grey"};

std::string fmt2(double v, int decimals = 2) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "nan";  // never hidden: the CI test looks for them
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::ofstream open(const std::string& file) {
  std::ofstream os(file);
  if (!os) throw std::runtime_error("cannot write " + file);
  return os;
}

void check(std::ofstream& os, const std::string& file) {
  os.flush();
  if (!os) throw std::runtime_error("error while writing " + file);
}

bool is_straight(const LoopCase& c) { return c.world == "rows-straight"; }
bool is_indoor(const LoopCase& c) { return c.world == "indoor"; }

// ---- accuracy ---------------------------------------------------------------

void accuracy_section(std::ostream& md, const std::string& dir, const BenchRun& run) {
  md << "## Perception accuracy and per-scan time\n\n"
     << "Every method on every scenario (frames streamed from the generator; one thread). Scored: scans after the "
        "first 2 m of true travel where a structure exists; RMS over the valid ones (— when none is valid); "
        "times are EdgeEstimate::times.total. Past end: where the truth ends (a row end), the travel from there "
        "to the last valid estimate (target: under 1 m).\n\n"
     << "| scenario | method | scored | valid % | y RMS [cm] | y max [cm] | θ̃ RMS [deg] | c RMS [1/m] | "
        "past end [m] | median / p95 / p99 [ms] |\n|---|---|---|---|---|---|---|---|---|---|\n";
  std::ofstream csv = open(dir + "/accuracy.csv");
  csv << "scenario,sensor,method,scans,scored,valid_fraction,y_rms_m,y_max_m,theta_rms_rad,curvature_rms,"
         "valid_past_end_m,t_median_ms,t_p95_ms,t_p99_ms\n";
  for (const auto& sa : run.accuracy) {
    LinePlot plot{"Lateral error vs true s: " + sa.name, "s (ground truth) [m]", "y_est - y_true [cm]", {}};
    bool first = true;
    int k = 0;
    for (const auto& m : sa.methods) {
      const Score& s = m.score;
      const Percentiles p = percentiles(m.times.total);
      const bool any = s.valid > 0;
      md << "| " << (first ? sa.name : "") << " | " << to_string(m.method) << " | " << s.scored << " | "
         << fmt2(100 * s.valid_fraction) << " | " << (any ? fmt2(100 * s.rms_y) : "—") << " | "
         << (any ? fmt2(100 * s.max_y) : "—") << " | " << (any ? fmt2(rad2deg(s.rms_theta)) : "—") << " | "
         << (any ? fmt2(s.rms_curvature, 4) : "—") << " | " << format_past_end(s.row_end)
         << " | " << fmt2(p.median) << " / " << fmt2(p.p95) << " / "
         << fmt2(p.p99) << " |\n";
      csv << sa.name << ',' << data::to_string(sa.sensor) << ',' << to_string(m.method) << ',' << sa.scans << ','
          << s.scored << ',' << s.valid_fraction << ',';
      if (any) {
        csv << s.rms_y << ',' << s.max_y << ',' << s.rms_theta << ',' << s.rms_curvature;
      } else {
        csv << ",,,";  // no valid scan: no number
      }
      csv << ',';
      if (s.row_end.found) csv << s.row_end.valid_past_end;  // empty: no row end (the report marks a lower bound ">")
      csv << ',' << p.median << ',' << p.p95 << ',' << p.p99 << '\n';
      plot.series.push_back(make_series(to_string(m.method), m.s_true, m.y_error_cm, kColours[k++ % 6]));
      first = false;
    }
    const std::string png = "accuracy_" + sa.name + ".png";
    save_plot(plot, dir + "/" + png);
  }
  check(csv, dir + "/accuracy.csv");
  md << "\nLateral error along each scenario: ";
  for (const auto& sa : run.accuracy) md << "[" << sa.name << "](accuracy_" << sa.name << ".png) ";
  md << "\n\n";
  if (!run.accuracy.empty()) md << "![lateral error, " << run.accuracy.front().name << "](accuracy_" << run.accuracy.front().name << ".png)\n\n";
}

// ---- timing -------------------------------------------------------------------

struct StageRow {
  const char* name;
  const std::vector<double>* values;
};

void timing_section(std::ostream& md, const std::string& dir, const BenchRun& run) {
  md << "## Per-stage timing\n\n"
     << "Per scan, all scenarios of a sensor together, in ms (median / p95 / p99). Stages as in "
        "docs/perception.md: transform (scan into odom), ground (3D only), map (OctoMap insertion and ROI "
        "query), cluster, model (circles, segments), select (the followed row), fit (the edge curve).\n\n";
  std::ofstream csv = open(dir + "/timing.csv");
  csv << "sensor,method,stage,samples,median_ms,p95_ms,p99_ms\n";
  for (data::SensorKind sensor : {data::SensorKind::Lidar2D, data::SensorKind::Lidar3D}) {
    std::map<perception::Method, StageSamples> by_method;
    for (const auto& sa : run.accuracy) {
      if (sa.sensor != sensor) continue;
      for (const auto& m : sa.methods) by_method[m.method].append(m.times);
    }
    if (by_method.empty()) continue;
    md << "### " << data::to_string(sensor) << "\n\n| stage |";
    for (const auto& [m, t] : by_method) md << ' ' << to_string(m) << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < by_method.size(); ++i) md << "---|";
    md << '\n';
    LinePlot cdf{std::string("Per-scan perception time, ") + data::to_string(sensor) + " (sorted)",
                 "fraction of scans", "time [ms]", {}};
    int k = 0;
    for (const char* stage : {"transform", "ground", "map", "cluster", "model", "select", "fit", "total"}) {
      md << "| " << stage << " |";
      for (const auto& [m, t] : by_method) {
        const std::map<std::string, const std::vector<double>*> stages = {
            {"transform", &t.transform}, {"ground", &t.ground}, {"map", &t.map},     {"cluster", &t.cluster},
            {"model", &t.model},         {"select", &t.select}, {"fit", &t.fit},     {"total", &t.total}};
        const std::vector<double>& v = *stages.at(stage);
        const Percentiles p = percentiles(v);
        md << ' ' << fmt2(p.median, 3) << " / " << fmt2(p.p95, 3) << " / " << fmt2(p.p99, 3) << " |";
        csv << data::to_string(sensor) << ',' << to_string(m) << ',' << stage << ',' << v.size() << ',' << p.median
            << ',' << p.p95 << ',' << p.p99 << '\n';
      }
      md << '\n';
    }
    for (const auto& [m, t] : by_method) {
      std::vector<double> y = t.total;
      std::sort(y.begin(), y.end());
      std::vector<double> x(y.size());
      for (std::size_t i = 0; i < y.size(); ++i) x[i] = static_cast<double>(i + 1) / static_cast<double>(y.size());
      cdf.series.push_back(make_series(to_string(m), x, y, kColours[k++ % 6]));
    }
    const std::string png = std::string("timing_") + data::to_string(sensor) + ".png";
    save_plot(cdf, dir + "/" + png);
    md << "\n![per-scan time " << data::to_string(sensor) << "](" << png << ")\n\n";
  }
  check(csv, dir + "/timing.csv");
}

// ---- closed loop ----------------------------------------------------------------

void indoor_plots(const std::string& dir, const LoopResult& r) {
  const PaperTraces& t = r.traces;
  LinePlot head{"Indoor course, skid-steer: headings and the collision bound (paper Fig. 10)", t.s_label,
                "angle [deg]", {}};
  head.series.push_back(make_series("theta", t.s, t.theta, "blue"));
  head.series.push_back(make_series("theta_d (clamped)", t.s, t.theta_d, "magenta"));
  head.series.push_back(make_series("theta_col, structure side", t.s, r.bound_active_side_deg, "red"));
  save_plot(head, dir + "/" + r.c.name + "_heading.png");
  std::vector<double> cm;
  for (double c : r.clearance) cm.push_back(std::isfinite(c) ? 100.0 * c : std::nan(""));
  LinePlot clear{"Indoor course, skid-steer: footprint clearance to the nearest obstacle", t.s_label,
                 "clearance [cm]", {}};
  clear.series.push_back(make_series("clearance", t.s, cm, "blue"));
  clear.series.push_back(make_series("true e_y", t.s, t.ey, "grey", true));
  save_plot(clear, dir + "/" + r.c.name + "_clearance.png");
}

void loop_section(std::ostream& md, const std::string& dir, const BenchRun& run) {
  md << "## Closed loop (`edgetrack follow`), true errors\n\n"
     << "Simulated world and 2D LiDAR → perception → supervisor → controller → robot with actuator lag and "
        "drifting odometry, presets, 1 m/s, 0.4 m initial error. Scored: steps with a structure beside the robot "
        "after the settling distance 3/|k_y| of true travel. Clearance: smallest distance of the footprint "
        "(reference point − rear to L1, ±T) to any solid obstacle over the whole run; bound active: steps where "
        "Eq. (27) clamps θ̃_d.\n\n"
     << "| run | world | robot | seed | scored | \\|e_y\\| RMS [cm] | \\|e_y\\| max [cm] | \\|θ̃\\| RMS [deg] | "
        "valid % | min clearance [cm] | bound active | final status | targets |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::ofstream csv = open(dir + "/closed_loop.csv");
  csv << "run,world,robot,seed,steps,scored,distance_m,rms_ey_m,max_ey_m,rms_theta_rad,valid_fraction,"
         "accepted_fraction,min_clearance_m,clamp_steps,final_status,targets_met\n";
  for (const auto& r : run.loops) {
    const FollowSummary& s = r.summary;
    const auto targets = loop_targets(r);
    std::string tcell;
    bool all = true;
    for (const auto& t : targets) {
      tcell += (tcell.empty() ? "" : "; ") + t.what + (t.met ? " ✔" : " ✘");
      all = all && t.met;
    }
    const bool scored = s.scored > 0;
    md << "| " << r.c.name << " | " << r.c.world << " | " << control::to_string(r.c.kind) << " | " << r.c.seed
       << " | " << s.scored << " | " << (scored ? fmt2(100 * s.rms_ey) : "—") << " | "
       << (scored ? fmt2(100 * s.max_ey) : "—") << " | " << (scored ? fmt2(rad2deg(s.rms_theta)) : "—") << " | "
       << fmt2(100 * s.valid_fraction, 1) << " | "
       << (std::isfinite(r.min_clearance) ? fmt2(100 * r.min_clearance, 1) : "none near") << " | " << r.clamp_steps
       << " | " << to_string(s.final_status) << " | " << tcell << " |\n";
    csv << r.c.name << ',' << r.c.world << ',' << control::to_string(r.c.kind) << ',' << r.c.seed << ',' << r.steps
        << ',' << s.scored << ',' << s.distance << ',';
    if (scored) {
      csv << s.rms_ey << ',' << s.max_ey << ',' << s.rms_theta;
    } else {
      csv << ",,";
    }
    csv << ',' << s.valid_fraction << ',' << s.accepted_fraction << ',';
    if (std::isfinite(r.min_clearance)) csv << r.min_clearance;
    csv << ',' << r.clamp_steps << ',' << to_string(s.final_status) << ',' << (all ? 1 : 0) << '\n';
    const std::string sub = dir + "/loop_" + r.c.name;
    fs::create_directories(sub);
    save_paper_plots(sub, r.traces, r.c.y_d.value_or(-1.0) > 0.0,
                     r.c.kind == control::RobotKind::FourWheelSteering);
    if (is_indoor(r.c)) indoor_plots(dir, r);
  }
  check(csv, dir + "/closed_loop.csv");
  md << "\nPlots per run (error_y.png = Fig. 9/12, heading.png = Fig. 10/13, theta2.png = Fig. 14) in "
        "`loop_<run>/`.\n\n";
  for (const auto& r : run.loops) {
    if (!is_indoor(r.c)) continue;
    md << "Indoor course, skid-steer at y_d = " << fmt2(std::abs(r.c.y_d.value_or(1.0)), 1) << " m"
       << (r.c.true_state ? ", controller fed the TRUE state (perception bypassed)" : ", with perception")
       << ": θ̃, θ̃_d and the collision bound on the structure's side (Fig. 10), and the footprint clearance:\n\n"
       << "![" << r.c.name << " heading](" << r.c.name << "_heading.png)\n\n![" << r.c.name << " clearance]("
       << r.c.name << "_clearance.png)\n\n";
  }
  for (const auto& r : run.loops) {
    if (r.c.kind == control::RobotKind::FourWheelSteering && !is_straight(r.c) && !is_indoor(r.c)) {
      md << "4WS on " << r.c.world << " (seed " << r.c.seed << "): θ̃₂ and θ̃ (Fig. 14), and the tracking error "
         << "(Fig. 12):\n\n![theta2](loop_" << r.c.name << "/theta2.png)\n\n![error](loop_" << r.c.name
         << "/error_y.png)\n\n";
      break;
    }
  }
}

void corner_section(std::ostream& md, const std::string& dir, const BenchRun& run) {
  if (run.corners.empty()) return;
  md << "## The collision bound at an inside corner (controller alone, exact state)\n\n"
     << "control-sim's `corner` path (a 90° turn that closes in ahead of the robot), 1 m/s, start 0.5 m "
        "further out than y_d. Clearance: footprint corners (front at L1, rear axle, ±T) to Γ.\n\n"
     << "| run | y_d [m] | corner radius [m] | bound active [steps / m] | min clearance [cm] |\n|---|---|---|---|---|\n";
  for (const auto& c : run.corners) {
    md << "| " << c.name << " | " << fmt2(c.y_d) << " | " << fmt2(c.radius, 1) << " | " << c.clamp_steps << " / "
       << fmt2(c.clamp_distance, 1) << " | " << fmt2(100 * c.min_clearance, 1) << " |\n";
    LinePlot head{"Inside corner, " + std::string(control::to_string(c.kind)) +
                      ": headings and the collision bound (paper Fig. 10)",
                  c.traces.s_label, "angle [deg]", {}};
    head.series.push_back(make_series("theta", c.traces.s, c.traces.theta, "blue"));
    head.series.push_back(make_series("theta_d (clamped)", c.traces.s, c.traces.theta_d, "magenta"));
    head.series.push_back(make_series("theta_col, structure side", c.traces.s, c.bound_deg, "red"));
    save_plot(head, dir + "/" + c.name + "_heading.png");
  }
  for (const auto& c : run.corners) md << "\n![" << c.name << "](" << c.name << "_heading.png)\n";
  md << '\n';
}

}  // namespace

std::vector<LoopTarget> loop_targets(const LoopResult& r) {
  std::vector<LoopTarget> out;
  const FollowSummary& s = r.summary;
  const bool scored = s.scored > 0;
  if (is_indoor(r.c)) {
    out.push_back({"no collision", std::isfinite(r.min_clearance) ? r.min_clearance > 0.0 : true});
    out.push_back({"bound active", r.clamp_steps > 0});
    out.push_back({"course completed", s.final_status == FollowStatus::Tracking});
    return out;
  }
  const double limit = is_straight(r.c) ? 0.03 : 0.05;
  out.push_back({is_straight(r.c) ? "e_y ≤ 3 cm" : "e_y ≤ 5 cm", scored && s.rms_ey <= limit});
  if (r.c.kind == control::RobotKind::FourWheelSteering) {
    out.push_back({"θ̃ ≤ 1°", scored && s.rms_theta <= control::deg2rad(1.0)});
  }
  return out;
}

std::string machine_description() {
  std::string model = "unknown CPU";
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 2);
      break;
    }
  }
  return model + ", " + std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " cores online (nproc)";
}

void write_bench_report(const std::string& dir, const BenchRun& run) {
  const std::string file = dir + "/report.md";
  std::ofstream md = open(file);
  md << "# edgetrack bench" << (run.quick ? " --quick" : "") << "\n\n"
     << "- date: " << run.date << "\n- machine: " << run.machine << "\n- build: "
#ifdef NDEBUG
     << "optimised (NDEBUG)"
#else
     << "debug (assertions on: times are not representative)"
#endif
     << "\n- wall time of the bench: " << fmt2(run.wall_seconds, 1) << " s\n"
     << (run.quick ? "- quick: a short version (few scenarios, 12 m rows): a smoke test, not the results\n" : "")
     << "\n";
  // Targets first: what a reader wants to know.
  md << "## Closed-loop targets (issue 5)\n\n";
  for (const auto& r : run.loops) {
    for (const auto& t : loop_targets(r)) md << "- " << r.c.name << ": " << t.what << (t.met ? ": met" : ": NOT met") << '\n';
  }
  md << '\n';
  loop_section(md, dir, run);
  corner_section(md, dir, run);
  accuracy_section(md, dir, run);
  timing_section(md, dir, run);
  check(md, file);
}

}  // namespace edgetrack::apps
