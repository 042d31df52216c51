// The closed loop of `edgetrack follow`. The world, LiDAR, odometry and truth
// are the dataset generator's (data/), so a live run and a recorded dataset
// of the same world see the same scans and the same ground truth.
#include "common/follow_loop.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include "common/controller_slot.hpp"
#include "common/footprint.hpp"
#include "edgetrack/control/laws.hpp"
#include "edgetrack/data/raycaster.hpp"
#include "edgetrack/data/truth.hpp"

namespace edgetrack::apps {

const char* to_string(FollowStatus s) {
  switch (s) {
    case FollowStatus::Tracking: return "tracking";
    case FollowStatus::Coasting: return "coasting";
    case FollowStatus::RowEnd: return "row_end";
    case FollowStatus::Lost: return "lost";
    case FollowStatus::Stopped: return "stopped";
    case FollowStatus::Obstacle: return "obstacle";
  }
  return "?";
}

namespace {

bool is_row_end(const std::string& tracker_status) {
  return tracker_status.find("past the end") != std::string::npos;
}

// An accepted edge kept as its tangent line at the robot's foot point (odom
// frame): a spline near its last edge point can bend, a line over the
// <= coast_distance it is used for cannot (on R 25 m it is off by
// 1.5^2 / 50 = 4.5 cm at the end of a 1.5 m coast).
struct EdgeLine {
  Eigen::Vector2d foot = Eigen::Vector2d::Zero();
  double heading = 0.0;
  double s = 0.0;  // the estimate's s at the foot
};

// Frenet state of `robot` with respect to the line (curvature 0).
control::FrenetState on_line(const EdgeLine& l, const data::Pose2& robot) {
  const Eigen::Vector2d t(std::cos(l.heading), std::sin(l.heading));
  const Eigen::Vector2d d = Eigen::Vector2d(robot.x, robot.y) - l.foot;
  return {l.s + d.dot(t), t.x() * d.y() - t.y() * d.x(), control::wrap_angle(robot.yaw - l.heading), 0.0};
}

// The true edge's tangent line at the robot, in odom: the robot sits at y on
// the left normal of a line of heading yaw - theta.
EdgeLine true_line(const control::FrenetState& truth, const data::Pose2& robot) {
  const double h = robot.yaw - truth.theta;
  const Eigen::Vector2d n(-std::sin(h), std::cos(h));
  return {Eigen::Vector2d(robot.x, robot.y) - truth.y * n, h, truth.s};
}

// From the estimate's state, not its curve: the state is filtered
// (perception::StateFilterConfig) and is what the controller is fed, so
// coasting on the line continues it without a jump.
EdgeLine line_of(const perception::EdgeEstimate& e, const data::Pose2& robot) {
  return true_line(e.state, robot);
}

// Occupied map points (odom) in the stop zone: the footprint (from `back`
// behind the reference point to L1 ahead, ±T), extended by the lookahead
// ahead and the margin on both sides.
bool obstacle_ahead(const std::vector<Eigen::Vector2d>& points, const data::Pose2& robot, control::RobotKind kind,
                    const control::Geometry& g, const SafetyConfig& s) {
  const double back = footprint_back(kind, g);
  const double c = std::cos(robot.yaw), sn = std::sin(robot.yaw);
  for (const auto& p : points) {
    const double dx = p.x() - robot.x, dy = p.y() - robot.y;
    const double x = c * dx + sn * dy, y = -sn * dx + c * dy;
    if (x >= -back && x <= g.front_length + s.obstacle_lookahead && std::abs(y) <= g.half_track + s.obstacle_margin) {
      return true;
    }
  }
  return false;
}

bool agrees(const control::FrenetState& a, const control::FrenetState& b, const SafetyConfig& c) {
  return std::abs(a.y - b.y) <= c.max_jump && std::abs(control::wrap_angle(a.theta - b.theta)) <= c.max_heading_jump;
}

}  // namespace

struct FollowLoop::Impl {
  FollowConfig cfg;
  data::World world;
  std::unique_ptr<data::RayCaster> caster;
  std::optional<data::FrenetTruth> truth;
  std::optional<data::OdometrySim> odo;
  std::optional<data::RobotSimulator> robot;
  std::optional<perception::EdgeTracker> tracker;
  std::optional<ControllerSlot> controller;
  double dt = 0.04;
  std::size_t k = 0;
  data::Pose3 prev_truth3{};
  double prev_distance = 0.0;
  // Safety supervisor state.
  bool has_valid = false;
  bool ever_valid = false;        // a stop before the first estimate is a wait, not the end
  EdgeLine last;                  // the last accepted edge (valid when has_valid)
  std::optional<EdgeLine> rival;  // a self-consistent run of rejected estimates...
  int rival_count = 0;            // ...and its length
  double coasted = 0.0;           // m driven (odometry) since the last valid estimate
  data::Pose3 prev_odom{};
  bool row_end_seen = false;      // the tracker said "past the end" since the last valid estimate
  double stopped_since = -1.0;    // s; < 0: not stopped
  double route_distance = 0.0;
  bool finished = false;
  FollowStep current;

  // y_d for a piece: its own, or the option's magnitude on the piece's side
  // (the indoor course switches side; the option sets the distance).
  double y_d_for(const data::EdgePiece& piece) const {
    if (!cfg.y_d) return piece.y_d;
    return std::copysign(std::abs(*cfg.y_d), piece.y_d);
  }

};

FollowLoop::FollowLoop(const FollowConfig& config) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.cfg = config;
  data::validate(config.scenario.lidar);
  m.world = data::build_world(config.scenario);
  const data::EdgePiece& first = m.world.pieces.front();
  if (config.y_d && (*config.y_d == 0.0 || (*config.y_d > 0.0) != (first.y_d > 0.0))) {
    throw std::invalid_argument("--y-d " + format_offset(*config.y_d) + " disagrees with the world's side '" +
                                control::to_string(first.side) +
                                "' (y_d > 0 means the structure is on the right)");
  }
  m.caster = std::make_unique<data::RayCaster>(m.world);
  m.truth.emplace(m.world);
  m.dt = 1.0 / config.scenario.lidar.rate_hz;
  // Start as the dataset generator does: on the route with its initial
  // lateral error (shifted when y_d is not the world's own).
  const double y_d0 = m.y_d_for(first);
  const double offset = config.scenario.drive.initial_offset + (y_d0 - first.y_d);
  const data::Pose2 start = m.world.route.pose_at(m.world.route_start, offset);
  m.robot.emplace(data::sim_config(config.robot), start);
  m.prev_truth3 = data::pose_on_ground(m.world.ground, start);
  m.odo.emplace(config.scenario.odometry, m.prev_truth3, config.scenario.seed * 7919U + 17U);
  m.prev_odom = m.odo->pose();
  m.tracker.emplace(config.tracker, config.scenario.sensor_pose,
                    config.scenario.lidar.kind == data::SensorKind::Lidar3D);
  m.controller.emplace(config.robot.controller);
  m.controller->for_offset(y_d0);
  m.route_distance = m.world.route_start;
}

FollowLoop::~FollowLoop() = default;

const data::World& FollowLoop::world() const { return impl_->world; }
double FollowLoop::scan_period() const { return impl_->dt; }
double FollowLoop::y_d() const { return impl_->y_d_for(impl_->world.pieces.front()); }
bool FollowLoop::done() const { return impl_->finished; }

std::size_t FollowLoop::expected_steps() const {
  const Impl& m = *impl_;
  const double len = m.world.route_end - m.world.route_start;
  return static_cast<std::size_t>(len / std::max(0.1, m.cfg.robot.controller.v_desired) / m.dt) + 1;
}

const FollowStep& FollowLoop::step() {
  Impl& m = *impl_;
  if (m.finished) throw std::out_of_range("FollowLoop: the run is over");
  FollowStep& f = m.current;
  f = FollowStep{};
  f.index = m.k;
  f.t = static_cast<double>(m.k) * m.dt;  // stamps without accumulated rounding

  // Truth and odometry at the scan's pose.
  const data::Pose2 pose = m.robot->pose();
  f.truth_pose = pose;
  const data::Pose3 truth3 = data::pose_on_ground(m.world.ground, pose);
  if (m.k == 0) {
    f.odom = m.odo->pose();  // odom and world coincide at the first scan
  } else {
    const double pitch_mid = 0.5 * (truth3.pitch + m.prev_truth3.pitch);
    const double v = (m.robot->distance() - m.prev_distance) / m.dt / std::cos(pitch_mid);
    const double w = control::wrap_angle(truth3.yaw - m.prev_truth3.yaw) / m.dt;
    f.odom = m.odo->step(v, w, m.dt, truth3.roll, truth3.pitch);
  }
  m.prev_truth3 = truth3;
  m.prev_distance = m.robot->distance();
  const data::TruthSample ts = m.truth->at(pose);
  m.route_distance = ts.route_distance;
  f.truth = ts.frenet;
  f.y_d = m.y_d_for(*ts.piece);
  const double route_len = std::max(1e-9, m.world.route_end - m.world.route_start);
  f.route_fraction = std::clamp((ts.route_distance - m.world.route_start) / route_len, 0.0, 1.0);

  // The scan, seeded per step as the dataset generator does.
  std::mt19937_64 rng(static_cast<std::uint64_t>(m.cfg.scenario.seed) * 1000003ULL + m.k);
  const Eigen::Isometry3d T = truth3.isometry() * m.cfg.scenario.sensor_pose.isometry();
  f.scan = data::simulate_scan(*m.caster, T, m.cfg.scenario.lidar, rng);

  // Perception. The side comes from the mission (the active piece), as a
  // dataset's side_schedule gives it to scan2edge.
  perception::ScanInput in{f.t, &f.scan, f.odom, control::structure_side(f.y_d), f.y_d};
  f.estimate = m.tracker->process(in);
  // A new edge piece (the side switches): the old edge says nothing about it.
  if (!m.controller->has_offset(f.y_d)) m.has_valid = false;
  control::Controller* controller = &m.controller->for_offset(f.y_d);

  // Safety supervisor: follow the estimate, else coast on the last valid
  // edge for at most coast_distance, else stop.
  const double step_odom = std::hypot(f.odom.x - m.prev_odom.x, f.odom.y - m.prev_odom.y);
  m.prev_odom = f.odom;
  const control::Command measured = m.robot->actuators();
  const data::Pose2 odom2{f.odom.x, f.odom.y, f.odom.yaw};
  bool drive = false;
  double speed_factor = 1.0;
  // The last accepted edge, re-projected at the current odometry pose: the
  // prediction the gate and the coasting use.
  std::optional<control::FrenetState> predicted;
  if (m.has_valid) predicted = on_line(m.last, odom2);
  const SafetyConfig& safety = m.cfg.safety;
  const bool plausible = f.estimate.valid && f.estimate.has_curve &&
                         std::abs(f.estimate.state.theta) <= safety.max_heading;
  f.accepted = plausible && predicted && agrees(f.estimate.state, *predicted, safety);
  if (plausible && !f.accepted) {
    // No prior yet (acquisition), or a jump: an outlier, or the tracker
    // corrected itself. Accept the new edge once reanchor_scans estimates in
    // a row agree with each other.
    if (m.rival && agrees(f.estimate.state, on_line(*m.rival, odom2), safety)) {
      ++m.rival_count;
    } else {
      m.rival_count = 1;
    }
    m.rival = line_of(f.estimate, odom2);
    f.accepted = m.rival_count >= safety.reanchor_scans;
  }
  if (m.cfg.true_state) {
    f.accepted = f.truth.has_value();
  }
  if (f.accepted && m.cfg.true_state) {
    f.status = FollowStatus::Tracking;
    f.fed = *f.truth;
    m.has_valid = true;
    m.ever_valid = true;
    m.last = true_line(*f.truth, odom2);
    m.coasted = 0.0;
    m.row_end_seen = false;
    drive = true;
  } else if (f.accepted) {
    f.status = FollowStatus::Tracking;
    f.fed = f.estimate.state;
    m.has_valid = true;
    m.ever_valid = true;
    m.last = line_of(f.estimate, odom2);
    m.rival.reset();
    m.rival_count = 0;
    m.coasted = 0.0;
    m.row_end_seen = false;
    drive = true;
  } else {
    m.coasted += step_odom;
    m.row_end_seen = m.row_end_seen || is_row_end(f.estimate.status);
    if (predicted && m.coasted <= m.cfg.safety.coast_distance) {
      f.status = FollowStatus::Coasting;
      f.fed = *predicted;
      speed_factor = m.cfg.safety.coast_speed_factor;
      drive = true;
    }
    if (!drive) f.status = m.row_end_seen ? FollowStatus::RowEnd : FollowStatus::Lost;
  }

  if (drive && safety.obstacle_stop &&
      obstacle_ahead(f.estimate.map_points, odom2, m.cfg.robot.controller.kind, m.cfg.robot.controller.geometry, safety)) {
    drive = false;
    f.status = FollowStatus::Obstacle;
  }
  if (drive) {
    // The coasting speed goes through the controller's own v_desired so its
    // saturations and speed profile still apply.
    controller = &m.controller->at_speed(m.cfg.robot.controller.v_desired * speed_factor);
    f.control = controller->step(f.fed, measured, m.dt);
  } else {
    f.control = controller->stop(measured, m.dt);
    // Stopped for an obstacle stays "obstacle" in the log (the run ends the same way).
    if (std::abs(measured.v) < m.cfg.safety.stopped_speed && f.status != FollowStatus::Obstacle) {
      f.status = FollowStatus::Stopped;
    }
  }

  m.robot->advance(f.control.command, m.dt);
  f.actual = m.robot->actuators();

  // End of the run.
  if (f.status == FollowStatus::Stopped ||
      (f.status == FollowStatus::Obstacle && std::abs(measured.v) < m.cfg.safety.stopped_speed)) {
    if (m.stopped_since < 0.0) m.stopped_since = f.t;
  } else {
    m.stopped_since = -1.0;
  }
  ++m.k;
  const double t_next = static_cast<double>(m.k) * m.dt;
  m.finished = ts.route_distance >= m.world.route_end || t_next > m.cfg.max_time ||
               (m.stopped_since >= 0.0 && m.ever_valid && f.t - m.stopped_since >= m.cfg.safety.stop_hold) ||
               (!m.ever_valid && f.t >= m.cfg.safety.acquire_timeout) ||
               (f.truth && std::abs(f.truth->y - f.y_d) > 10.0);  // diverged: let the caller see it
  return f;
}

FollowSummary summarize(const std::vector<FollowStep>& log, double settling) {
  FollowSummary s;
  s.steps = log.size();
  s.settling = settling;
  if (log.empty()) return s;
  std::optional<double> s0;
  double sum2 = 0.0, sumt2 = 0.0;
  std::size_t with_structure = 0, valid = 0, accepted = 0;
  for (const auto& f : log) {
    if (!f.truth) continue;
    if (!s0) s0 = f.truth->s;
    ++with_structure;
    valid += f.estimate.valid;
    accepted += f.accepted;
    s.distance = f.truth->s - *s0;
    if (f.truth->s - *s0 < settling) continue;
    const double e = f.truth->y - f.y_d;
    sum2 += e * e;
    sumt2 += f.truth->theta * f.truth->theta;
    s.max_ey = std::max(s.max_ey, std::abs(e));
    ++s.scored;
  }
  if (s.scored) {
    s.rms_ey = std::sqrt(sum2 / static_cast<double>(s.scored));
    s.rms_theta = std::sqrt(sumt2 / static_cast<double>(s.scored));
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, with_structure));
  s.valid_fraction = static_cast<double>(valid) / n;
  s.accepted_fraction = static_cast<double>(accepted) / n;
  s.final_status = log.back().status;
  s.final_v = log.back().control.command.v;
  return s;
}

std::vector<FollowStep> run_follow(const FollowConfig& config) {
  FollowLoop loop(config);
  std::vector<FollowStep> log;
  log.reserve(loop.expected_steps());
  while (!loop.done()) {
    FollowStep f = loop.step();
    f.scan = {};
    f.estimate.map_points = {};
    f.estimate.candidates = {};
    f.estimate.edge_points = {};
    f.estimate.curve = data::Path2{};
    log.push_back(std::move(f));
  }
  return log;
}

}  // namespace edgetrack::apps
