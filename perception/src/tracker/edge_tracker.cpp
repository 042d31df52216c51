#include "edgetrack/perception/edge_tracker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace edgetrack::perception {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

bool finite(const data::Pose3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.roll) &&
         std::isfinite(p.pitch) && std::isfinite(p.yaw);
}

// Robot-frame coordinates (x forward, y left) of an odom point.
Eigen::Vector2d to_robot(const Eigen::Vector2d& p, const data::Pose2& robot) {
  const double c = std::cos(robot.yaw), s = std::sin(robot.yaw);
  const Eigen::Vector2d d = p - Eigen::Vector2d(robot.x, robot.y);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

}  // namespace

const char* to_string(Method m) {
  switch (m) {
    case Method::EdgeTrack: return "edgetrack";
    case Method::Poly2: return "poly2";
    case Method::Line: return "line";
  }
  return "?";
}

Method method_from_string(const std::string& name) {
  if (name == "edgetrack") return Method::EdgeTrack;
  if (name == "poly2") return Method::Poly2;
  if (name == "line") return Method::Line;
  throw std::invalid_argument("unknown method '" + name + "' (edgetrack|poly2|line)");
}

EdgeTracker::EdgeTracker(const TrackerConfig& config, const data::Pose3& sensor_in_base, bool sensor_3d)
    : config_(config), sensor_in_base_(sensor_in_base), sensor_3d_(sensor_3d), map_(config.map) {}

void EdgeTracker::reset() {
  map_.clear();
  has_last_ = tracking_ = has_s_ = false;
}

EdgeFit EdgeTracker::fit(const std::vector<Eigen::Vector2d>& points, const data::Pose2& robot) const {
  switch (config_.method) {
    case Method::Poly2: return fit_poly2(points, robot, config_.fit);
    case Method::Line: return fit_line(points, robot, config_.line_threshold, config_.fit);
    case Method::EdgeTrack: break;
  }
  return fit_edge_curve(points, Eigen::Vector2d(std::cos(robot.yaw), std::sin(robot.yaw)), config_.fit);
}

std::vector<Eigen::Vector2d> EdgeTracker::select(const std::vector<Eigen::Vector2d>& candidates,
                                                 const data::Pose2& robot, control::Side side,
                                                 double y_d) const {
  const SelectionConfig& c = config_.selection;
  const double sign = side == control::Side::Left ? 1.0 : -1.0;
  std::vector<Eigen::Vector2d> out;
  if (tracking_) {
    // Continuity: only what lies near the previous Γ (extended past its end
    // with a growing gate), so the far row or a passing object is not taken.
    const Eigen::Vector2d end = last_curve_.point(last_curve_.length());
    const double h = last_curve_.heading(last_curve_.length());
    const Eigen::Vector2d t(std::cos(h), std::sin(h));
    for (const auto& p : candidates) {
      const Eigen::Vector2d r = to_robot(p, robot);
      if (r.x() < -c.behind || r.x() > c.ahead || sign * r.y() <= 0.0) continue;
      const auto proj = last_curve_.project({p.x(), p.y(), 0.0});
      const double beyond = std::max(0.0, (p - end).dot(t));
      if (std::abs(proj.state.y) <= c.gate + c.gate_growth * beyond) out.push_back(p);
    }
    if (static_cast<int>(out.size()) >= config_.validity.min_points) return out;
    out.clear();
  }
  // (Re)acquisition. Seed: the nearest group of candidates on the side,
  // laterally within |y_d| + margin, over a short stretch where even a curved
  // row is nearly parallel to the robot. Then chain along the row, ahead and
  // behind, each step predicted from the last two points, so a curved row is
  // followed and the next row (>= row_gap further) is not taken.
  struct Cand {
    Eigen::Vector2d r;  // robot frame
    Eigen::Vector2d p;  // odom
  };
  std::vector<Cand> all;
  for (const auto& p : candidates) {
    const Eigen::Vector2d r = to_robot(p, robot);
    if (r.x() < -c.behind || r.x() > c.ahead || sign * r.y() <= 0.0) continue;
    all.push_back({r, p});
  }
  std::vector<const Cand*> seeds;
  for (const auto& k : all) {
    if (std::abs(k.r.x()) <= c.seed_length && sign * k.r.y() <= std::abs(y_d) + c.lateral_margin) seeds.push_back(&k);
  }
  std::sort(seeds.begin(), seeds.end(),
            [&](const Cand* a, const Cand* b) { return sign * a->r.y() < sign * b->r.y(); });
  std::vector<const Cand*> chain;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    if (i > 0 && sign * (seeds[i]->r.y() - seeds[i - 1]->r.y()) > c.row_gap) break;
    chain.push_back(seeds[i]);
  }
  if (chain.empty()) return out;
  std::sort(chain.begin(), chain.end(), [](const Cand* a, const Cand* b) { return a->r.x() < b->r.x(); });
  auto grow = [&](bool forward) {
    for (;;) {
      const Cand* end_pt = forward ? chain.back() : chain.front();
      Eigen::Vector2d dir(forward ? 1.0 : -1.0, 0.0);
      if (chain.size() >= 2) {
        const Cand* prev = forward ? chain[chain.size() - 2] : chain[1];
        if ((end_pt->r - prev->r).norm() > 0.3) dir = (end_pt->r - prev->r).normalized();
      }
      const Cand* best = nullptr;
      double best_cost = 1e9;
      for (const auto& k : all) {
        const Eigen::Vector2d d = k.r - end_pt->r;
        const double along = d.dot(dir);
        if (along <= 0.2 || along > c.chain_step) continue;
        const double off = std::abs(dir.x() * d.y() - dir.y() * d.x());
        if (off > c.chain_tolerance + c.chain_tolerance_per_m * along) continue;
        const double cost = along + 4.0 * off;
        if (cost < best_cost) {
          best_cost = cost;
          best = &k;
        }
      }
      if (!best) return;
      if (forward) {
        chain.push_back(best);
      } else {
        chain.insert(chain.begin(), best);
      }
    }
  };
  grow(true);
  grow(false);
  for (const Cand* k : chain) out.push_back(k->p);
  return out;
}

EdgeEstimate EdgeTracker::process(const ScanInput& in) {
  EdgeEstimate out;
  out.stamp = in.stamp;
  auto clock = Clock::now();
  const auto start = clock;
  if (!in.points || !std::isfinite(in.stamp) || !finite(in.base_in_odom)) {
    out.status = "invalid input (no scan, or a non-finite stamp or pose)";
    return out;
  }
  if (has_last_ && !(in.stamp > last_stamp_)) {
    out.status = "time went backwards: scan ignored";
    return out;
  }
  const data::Pose3& base = in.base_in_odom;
  std::string note;
  if (has_last_ && std::hypot(base.x - last_pose_.x, base.y - last_pose_.y) > config_.max_pose_jump) {
    reset();
    note = "pose jump: map reset; ";
  }
  has_last_ = true;
  last_stamp_ = in.stamp;
  last_pose_ = base;
  const data::Pose2 robot{base.x, base.y, base.yaw};

  // Scan -> base (ground removal happens there: z is up) -> odom.
  const Eigen::Isometry3d t_bs = sensor_in_base_.isometry();
  const Eigen::Isometry3d t_ob = base.isometry();
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(in.points->size());
  const Eigen::Matrix3f r_bs = t_bs.linear().cast<float>();
  const Eigen::Vector3f o_bs = t_bs.translation().cast<float>();
  for (const auto& p : *in.points) {
    if (p.allFinite()) pts.push_back(r_bs * p + o_bs);
  }
  out.times.transform = ms_since(clock);
  if (sensor_3d_) pts = remove_ground(pts, config_.ground).kept;
  out.times.ground = ms_since(clock);
  const Eigen::Matrix3f r_ob = t_ob.linear().cast<float>();
  const Eigen::Vector3f o_ob = t_ob.translation().cast<float>();
  for (auto& p : pts) p = r_ob * p + o_ob;
  const Eigen::Vector3d origin = t_ob * t_bs.translation();

  // Cluster on one point per voxel (cheap), fit models on the raw points of
  // each cluster's voxels (a circle on a 10 cm trunk needs them).
  std::vector<Eigen::Vector2d> xy;                    // what is clustered
  std::vector<std::vector<Eigen::Vector2d>> members;  // raw points behind each xy
  const Eigen::Vector3d robot_xyz(base.x, base.y, base.z);
  if (config_.accumulate) {
    map_.insert(pts, origin);
    for (const auto& v : map_.occupied_voxels(robot_xyz, config_.roi_radius)) {
      xy.emplace_back(v.mean.x(), v.mean.y());
      std::vector<Eigen::Vector2d> raw;
      raw.reserve(v.raw.size());
      for (const auto& p : v.raw) raw.emplace_back(p.x(), p.y());
      members.push_back(std::move(raw));
    }
  } else {
    const double r2 = config_.roi_radius * config_.roi_radius;
    for (const auto& p : pts) {
      const Eigen::Vector2d q(p.x(), p.y());
      if ((q - Eigen::Vector2d(base.x, base.y)).squaredNorm() > r2) continue;
      xy.push_back(q);
      members.push_back({q});
    }
  }
  out.times.map = ms_since(clock);

  const auto clusters = euclidean_clusters(xy, config_.cluster);
  out.times.cluster = ms_since(clock);
  std::vector<Eigen::Vector2d> candidates;
  std::vector<Eigen::Vector2d> cluster_pts;
  for (const auto& idx : clusters) {
    cluster_pts.clear();
    for (int i : idx) {
      const auto& m = members[static_cast<std::size_t>(i)];
      cluster_pts.insert(cluster_pts.end(), m.begin(), m.end());
    }
    const StructureModel m = fit_structure(cluster_pts, origin.head<2>(), config_.model);
    candidates.insert(candidates.end(), m.edge_points.begin(), m.edge_points.end());
  }
  out.map_points = std::move(xy);
  out.times.model = ms_since(clock);

  out.edge_points = select(candidates, robot, in.side, in.y_d);
  out.candidates = std::move(candidates);
  out.times.select = ms_since(clock);
  if (static_cast<int>(out.edge_points.size()) < config_.validity.min_points) {
    tracking_ = false;
    out.status = note + "no structure found on the " + control::to_string(in.side);
    out.times.total = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return out;
  }
  const EdgeFit f = fit(out.edge_points, robot);
  out.times.fit = ms_since(clock);
  if (!f.valid || f.rms_residual > config_.validity.max_rms) {
    tracking_ = false;
    out.status = note + (f.valid ? "edge fit residual too large" : "edge fit failed: " + f.reason);
    out.times.total = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return out;
  }
  out.curve = f.curve;
  out.has_curve = true;
  tracking_ = true;
  last_curve_ = f.curve;

  const auto proj = f.curve.project({robot.x, robot.y, robot.yaw});
  double s_first = f.curve.length(), s_last = 0.0;
  for (const auto& p : out.edge_points) {
    const double s = f.curve.project({p.x(), p.y(), 0.0}).state.s;
    s_first = std::min(s_first, s);
    s_last = std::max(s_last, s);
  }
  const double s = proj.state.s;
  // s continues across scans although each Γ has its own origin.
  if (has_s_) {
    const double prev = f.curve.project({last_xy_.x(), last_xy_.y(), robot.yaw}).state.s;
    s_out_ += s - prev;
  } else {
    s_out_ = 0.0;
    has_s_ = true;
  }
  last_xy_ = {robot.x, robot.y};
  if (s > s_last + config_.validity.front_margin) {
    out.status = note + "past the end of the structure";
  } else if (s < s_first - config_.validity.back_margin) {
    out.status = note + "structure not reached yet";
  } else {
    out.valid = true;
    out.state = proj.state;
    out.state.s = s_out_;
    out.status = note + "ok";
    const double n = static_cast<double>(out.edge_points.size());
    const double spread = config_.fit.noise_sigma > 0 ? f.rms_residual / (3.0 * config_.fit.noise_sigma) : 0.0;
    out.confidence = std::min(1.0, n / 8.0) * std::exp(-spread * spread);
  }
  out.times.total = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return out;
}

}  // namespace edgetrack::perception
