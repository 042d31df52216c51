#include "common/bench_suite.hpp"

#include <cmath>
#include <limits>

#include "common/clearance.hpp"
#include "edgetrack/data/closed_loop.hpp"
#include "edgetrack/control/config.hpp"

namespace edgetrack::apps {

void StageSamples::add(const perception::StageTimes& t) {
  transform.push_back(t.transform);
  ground.push_back(t.ground);
  map.push_back(t.map);
  cluster.push_back(t.cluster);
  model.push_back(t.model);
  select.push_back(t.select);
  fit.push_back(t.fit);
  total.push_back(t.total);
}

void StageSamples::append(const StageSamples& o) {
  const auto cat = [](std::vector<double>& a, const std::vector<double>& b) { a.insert(a.end(), b.begin(), b.end()); };
  cat(transform, o.transform);
  cat(ground, o.ground);
  cat(map, o.map);
  cat(cluster, o.cluster);
  cat(model, o.model);
  cat(select, o.select);
  cat(fit, o.fit);
  cat(total, o.total);
}

namespace {

perception::EdgeEstimate light(perception::EdgeEstimate e) {
  e.curve = data::Path2{};
  e.candidates = {};
  e.edge_points = {};
  e.map_points = {};
  return e;
}

}  // namespace

ScenarioAccuracy run_accuracy(const data::SuiteEntry& entry, const std::vector<perception::Method>& methods,
                              const perception::TrackerConfig& tracker, double skip, const ProgressFn& progress) {
  const data::Scenario& sc = entry.scenario;
  data::SequenceGenerator gen(sc);
  ScenarioAccuracy out;
  out.name = entry.name;
  out.sensor = sc.lidar.kind;
  const bool is_3d = sc.lidar.kind == data::SensorKind::Lidar3D;
  std::vector<perception::EdgeTracker> trackers;
  std::vector<std::vector<perception::EdgeEstimate>> estimates(methods.size());
  for (perception::Method m : methods) {
    perception::TrackerConfig c = tracker;
    c.method = m;
    trackers.emplace_back(c, sc.sensor_pose, is_3d);
    out.methods.push_back(MethodAccuracy{m, {}, {}, {}, {}});
  }
  // The truth the scoring needs, in the dataset's shape (score() and
  // travel_distance() are scan2edge's).
  data::Dataset d;
  const std::size_t total = gen.size();
  while (!gen.done()) {
    const data::Frame f = gen.next();
    d.poses.push_back({f.stamp, f.odom});
    d.truth_poses.push_back({f.stamp, f.truth});
    d.groundtruth.push_back({f.stamp, f.frenet});
    const perception::ScanInput in{f.stamp, &f.points, f.odom, f.piece->side, f.piece->y_d};
    for (std::size_t k = 0; k < trackers.size(); ++k) {
      estimates[k].push_back(light(trackers[k].process(in)));
      out.methods[k].times.add(estimates[k].back().times);
    }
    if (progress) progress(d.poses.size(), total);
  }
  out.scans = d.size();
  const std::vector<double> travel = travel_distance(d);
  for (std::size_t k = 0; k < methods.size(); ++k) {
    MethodAccuracy& m = out.methods[k];
    m.score = score(estimates[k], d.groundtruth, travel, skip);
    for (std::size_t i = 0; i < d.size(); ++i) {
      const auto& t = d.groundtruth[i].state;
      if (!t) continue;
      m.s_true.push_back(t->s);
      m.y_error_cm.push_back(estimates[k][i].valid ? 100.0 * (estimates[k][i].state.y - t->y) : std::nan(""));
    }
  }
  return out;
}

LoopResult run_loop(const LoopCase& c, const perception::TrackerConfig& tracker, const ProgressFn& progress) {
  FollowConfig cfg;
  cfg.scenario = data::make_scenario(c.world, c.seed, std::nullopt, c.length);
  cfg.robot = data::robot_preset(c.kind);
  cfg.robot.controller.v_desired = c.speed;
  cfg.y_d = c.y_d;
  cfg.tracker = c.indoor_profile ? perception::indoor_profile(tracker) : tracker;
  cfg.safety.obstacle_stop = c.indoor_profile;  // rigid structures: never drive into what the map shows
  cfg.true_state = c.true_state;
  FollowLoop loop(cfg);
  LoopResult r;
  r.c = c;
  r.settling = control::settling_from_gain(cfg.robot.controller.gains.k_y);
  r.min_clearance = std::numeric_limits<double>::infinity();
  r.traces.s_label = "s (true) [m]";
  const control::Geometry& g = cfg.robot.controller.geometry;
  std::vector<FollowStep> log;
  while (!loop.done()) {
    FollowStep f = loop.step();
    const Clearance cl = footprint_clearance(loop.world(), c.kind, g, f.truth_pose);
    if (cl.distance < r.min_clearance) {
      r.min_clearance = cl.distance;
      r.min_clearance_s = f.truth ? f.truth->s : f.t;
    }
    const auto& d = f.control.diagnostics;
    r.clamp_steps += d.clamp != 0;
    r.times.add(f.estimate.times);
    if (f.truth) {
      r.traces.add(f.truth->s, f.truth->y - f.y_d, f.truth->theta, d.theta_d, d.theta_col_left, d.theta_col_right,
                   f.truth->theta + f.actual.delta_r);
      r.traces.ey_estimate.push_back(f.estimate.valid ? 100.0 * (f.estimate.state.y - f.y_d) : std::nan(""));
      r.bound_active_side_deg.push_back(control::rad2deg(f.y_d > 0.0 ? d.theta_col_right : d.theta_col_left));
      r.clearance.push_back(cl.distance);
    }
    f.scan = {};
    f.estimate = light(std::move(f.estimate));
    log.push_back(std::move(f));
    if (progress) progress(std::min(log.size(), loop.expected_steps()), loop.expected_steps());
  }
  r.steps = log.size();
  r.summary = summarize(log, r.settling);
  return r;
}

CornerResult run_corner(control::RobotKind kind, double y_d, double radius) {
  CornerResult r;
  r.kind = kind;
  r.y_d = y_d;
  r.radius = radius;
  r.name = std::string("corner-") + control::to_string(kind);
  data::RobotModel model = data::robot_preset(kind);
  model.controller.y_d = y_d;
  model.controller.v_desired = 1.0;
  const control::Side side = control::structure_side(y_d);
  data::PathOptions po;
  po.radius = radius;
  const data::Path2 path = data::reference_path(data::PathKind::Corner, side, po);
  data::ClosedLoopOptions loop;
  loop.y0 = y_d + std::copysign(0.5, y_d);  // control-sim's default start
  const auto log = data::run_closed_loop(path, model, data::sim_config(model), loop);
  r.steps = log.size();
  r.min_clearance = std::numeric_limits<double>::infinity();
  r.traces.s_label = "s [m]";
  for (std::size_t i = 0; i < log.size(); ++i) {
    const auto& l = log[i];
    const auto& d = l.diagnostics;
    r.traces.add(l.truth.s, l.truth.y - y_d, l.truth.theta, d.theta_d, d.theta_col_left, d.theta_col_right, d.theta2);
    r.bound_deg.push_back(control::rad2deg(y_d > 0.0 ? d.theta_col_right : d.theta_col_left));
    r.min_clearance = std::min(r.min_clearance, l.clearance);
    if (d.clamp != 0) {
      ++r.clamp_steps;
      if (i > 0) r.clamp_distance += l.truth.s - log[i - 1].truth.s;
    }
  }
  return r;
}

}  // namespace edgetrack::apps
