// Drives the simulated robot along the world's route and produces one frame
// per scan. The trajectory is precomputed (cheap); scans are cast on demand.
#include <cmath>
#include <stdexcept>

#include "edgetrack/control/laws.hpp"
#include "edgetrack/data/scenario.hpp"
#include "edgetrack/data/truth.hpp"

namespace edgetrack::data {
namespace {
constexpr double kTwoPi = 6.283185307179586;
}

struct SequenceGenerator::Impl {
  Scenario sc;
  World world;
  std::unique_ptr<RayCaster> caster;
  Path2 path;                  // the path the robot actually drives (world frame)
  std::vector<double> stamps;  // s
  std::vector<double> u;       // m along `path` at each stamp
  std::optional<OdometrySim> odo;
  std::optional<FrenetTruth> truth;  // route and edge projections (truth.hpp)
  std::size_t k = 0;
  Pose3 prev_truth;

  Pose3 truth_at(double ui) const {
    const Eigen::Vector2d p = path.point(ui);
    return pose_on_ground(world.ground, {p.x(), p.y(), path.heading(ui)});
  }
};

SequenceGenerator::SequenceGenerator(const Scenario& sc) : impl_(std::make_unique<Impl>()) {
  validate(sc.lidar);
  const DriveConfig& dr = sc.drive;
  if (!(dr.speed_min > 0.0 && dr.speed_max >= dr.speed_min)) {
    throw std::invalid_argument("drive: need 0 < speed_min <= speed_max");
  }
  Impl& m = *impl_;
  m.sc = sc;
  m.world = build_world(sc);
  m.caster = std::make_unique<RayCaster>(m.world);
  // Driven path: the route plus a decaying initial error and a slow wobble.
  std::vector<Eigen::Vector2d> pts;
  const double d0 = m.world.route_start;
  for (double d = d0; d <= m.world.route_end; d += 0.05) {
    const double x = d - d0;
    const double off = dr.initial_offset * std::exp(-x / dr.offset_decay) +
                       dr.wobble_amplitude * std::sin(kTwoPi * x / dr.wobble_wavelength);
    const Pose2 p = m.world.route.pose_at(d, off);
    pts.emplace_back(p.x, p.y);
  }
  m.path = Path2::from_points(pts);
  // Speed starts at speed_min and swings smoothly up to speed_max and back.
  const double dt = 1.0 / sc.lidar.rate_hz;
  const double mid = 0.5 * (dr.speed_min + dr.speed_max);
  const double amp = 0.5 * (dr.speed_max - dr.speed_min);
  double ui = 0.0;
  for (std::size_t k = 0; ui <= m.path.length(); ++k) {
    const double t = static_cast<double>(k) * dt;  // no accumulated rounding in the stamps
    m.stamps.push_back(t);
    m.u.push_back(ui);
    ui += (mid - amp * std::cos(kTwoPi * (t + 0.5 * dt) / dr.speed_period)) * dt;
  }
  m.truth.emplace(m.world);
  m.odo.emplace(sc.odometry, m.truth_at(0.0), sc.seed * 7919U + 17U);
}

SequenceGenerator::~SequenceGenerator() = default;

const World& SequenceGenerator::world() const { return impl_->world; }
std::size_t SequenceGenerator::size() const { return impl_->stamps.size(); }
bool SequenceGenerator::done() const { return impl_->k >= impl_->stamps.size(); }

Frame SequenceGenerator::next(bool with_scan) {
  Impl& m = *impl_;
  if (done()) throw std::out_of_range("SequenceGenerator: no more frames");
  const std::size_t k = m.k++;
  Frame f;
  f.index = k;
  f.stamp = m.stamps[k];
  f.truth = m.truth_at(m.u[k]);
  if (k == 0) {
    f.odom = m.odo->pose();  // odom and world coincide at the first scan
  } else {
    const double dt = m.stamps[k] - m.stamps[k - 1];
    const double pitch_mid = 0.5 * (f.truth.pitch + m.prev_truth.pitch);
    const double v = (m.u[k] - m.u[k - 1]) / dt / std::cos(pitch_mid);
    const double w = control::wrap_angle(f.truth.yaw - m.prev_truth.yaw) / dt;
    f.odom = m.odo->step(v, w, dt, f.truth.roll, f.truth.pitch);
    f.speed = v;
  }
  m.prev_truth = f.truth;

  // True Frenet state on the active piece of Γ.
  const TruthSample truth = m.truth->at({f.truth.x, f.truth.y, f.truth.yaw});
  f.piece = truth.piece;
  f.frenet = truth.frenet;

  if (with_scan) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(m.sc.seed) * 1000003ULL + k);
    const Eigen::Isometry3d T = f.truth.isometry() * m.sc.sensor_pose.isometry();
    f.points = simulate_scan(*m.caster, T, m.sc.lidar, rng);
  }
  return f;
}

}  // namespace edgetrack::data
