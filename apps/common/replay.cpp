#include "common/replay.hpp"

#include <cmath>
#include <stdexcept>

#include "common/controller_slot.hpp"

namespace edgetrack::apps {

const char* to_string(ReplayStatus s) {
  switch (s) {
    case ReplayStatus::Tracking: return "tracking";
    case ReplayStatus::RowEnd: return "row_end";
    case ReplayStatus::Lost: return "lost";
  }
  return "?";
}

struct Replayer::Impl {
  ReplayConfig cfg;
  data::DatasetMeta meta;
  std::optional<perception::EdgeTracker> tracker;
  std::optional<ControllerSlot> controller;
  std::optional<double> last_stamp;
  control::Command last_command{};
  ReplayStep current;

  double y_d_at(double stamp) const {
    const data::SideChange side = data::side_at(meta, stamp);
    return cfg.y_d ? std::copysign(std::abs(*cfg.y_d), side.y_d) : side.y_d;
  }

};

Replayer::Replayer(const ReplayConfig& config, const data::DatasetMeta& meta) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.cfg = config;
  m.meta = meta;
  if (config.y_d && (!std::isfinite(*config.y_d) || *config.y_d == 0.0 || (*config.y_d > 0.0) != (meta.y_d > 0.0))) {
    throw std::invalid_argument("--y-d " + format_offset(*config.y_d) + " disagrees with the dataset's side '" +
                                control::to_string(meta.side) + "' (y_d > 0 means the structure is on the right)");
  }
  if (!(config.first_dt > 0.0)) throw std::invalid_argument("first_dt must be > 0");
  perception::TrackerConfig tc = config.tracker;
  if (!meta.odometry) tc.accumulate = false;  // unknown motion: a map would smear
  m.tracker.emplace(tc, meta.sensor_pose, meta.sensor == data::SensorKind::Lidar3D);
  m.controller.emplace(config.robot.controller);
  m.controller->for_offset(m.y_d_at(0.0));
}

Replayer::~Replayer() = default;

bool Replayer::accumulates() const { return impl_->tracker->config().accumulate; }

const ReplayStep& Replayer::step(double stamp, const data::Pose3& odom, const std::vector<Eigen::Vector3f>& scan) {
  Impl& m = *impl_;
  ReplayStep& r = m.current;
  const std::size_t index = m.last_stamp ? r.index + 1 : 0;
  r = ReplayStep{};
  r.index = index;
  r.stamp = stamp;
  const data::SideChange side = data::side_at(m.meta, stamp);
  r.y_d = m.y_d_at(stamp);
  r.estimate = m.tracker->process({stamp, &scan, odom, side.side, r.y_d});
  control::Controller& controller = m.controller->for_offset(r.y_d);
  // dt <= 0 (a stamp going backwards) reaches the controller, which then
  // holds the steering (Diagnostics::dt_valid) rather than divide by it.
  const double dt = m.last_stamp ? stamp - *m.last_stamp : m.cfg.first_dt;
  m.last_stamp = stamp;
  if (r.estimate.valid) {
    r.status = ReplayStatus::Tracking;
    r.control = controller.step(r.estimate.state, m.last_command, dt);
  } else {
    r.status = r.estimate.status.find("past the end") != std::string::npos ? ReplayStatus::RowEnd
                                                                            : ReplayStatus::Lost;
    r.control = controller.stop(m.last_command, dt);
  }
  m.last_command = r.control.command;
  return r;
}

}  // namespace edgetrack::apps
