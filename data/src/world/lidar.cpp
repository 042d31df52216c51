#include "edgetrack/data/lidar.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace edgetrack::data {
namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr float kNoReturn = std::numeric_limits<float>::quiet_NaN();
}  // namespace

const char* to_string(SensorKind kind) { return kind == SensorKind::Lidar2D ? "2d" : "3d"; }

SensorKind sensor_kind_from_string(const std::string& s) {
  if (s == "2d") return SensorKind::Lidar2D;
  if (s == "3d") return SensorKind::Lidar3D;
  throw std::invalid_argument("sensor must be 2d or 3d, got '" + s + "'");
}

int LidarConfig::beams_per_ring() const {
  // A full turn does not repeat its first beam; a partial fan includes both ends.
  const double n = fov_deg / azimuth_step_deg;
  return fov_deg >= 360.0 ? static_cast<int>(std::lround(n)) : static_cast<int>(std::lround(n)) + 1;
}

LidarConfig lms1xx(double azimuth_step_deg, double rate_hz) {
  LidarConfig c;
  c.azimuth_step_deg = azimuth_step_deg;
  c.rate_hz = rate_hz;
  return c;
}

LidarConfig vlp16() {
  LidarConfig c;
  c.kind = SensorKind::Lidar3D;
  c.fov_deg = 360.0;
  c.azimuth_step_deg = 0.2;
  c.rings = 16;
  c.elevation_min_deg = -15.0;
  c.elevation_max_deg = 15.0;
  c.rate_hz = 10.0;
  c.range_min = 0.5;
  c.range_max = 100.0;
  c.range_noise = 0.03;
  c.dropout = 0.02;
  return c;
}

void validate(const LidarConfig& c) {
  const auto bad = [](const char* f) { throw std::invalid_argument(std::string("lidar: ") + f); };
  if (!(c.fov_deg > 0.0 && c.fov_deg <= 360.0)) bad("fov_deg must be in (0, 360]");
  if (!(c.azimuth_step_deg > 0.0)) bad("azimuth_step_deg must be > 0");
  if (c.rings < 1) bad("rings must be >= 1");
  if (!(c.rate_hz > 0.0)) bad("rate_hz must be > 0");
  if (!(c.range_min >= 0.0 && c.range_max > c.range_min)) bad("need 0 <= range_min < range_max");
  if (!(c.range_noise >= 0.0)) bad("range_noise must be >= 0");
  if (!(c.dropout >= 0.0 && c.dropout <= 1.0)) bad("dropout must be in [0, 1]");
  if (!(c.mixed_pixel_prob >= 0.0 && c.mixed_pixel_prob <= 1.0))
    bad("mixed_pixel_prob must be in [0, 1]");
}

std::vector<Eigen::Vector3f> simulate_scan(const RayCaster& caster,
                                           const Eigen::Isometry3d& world_T_sensor,
                                           const LidarConfig& c, std::mt19937_64& rng) {
  const int n = c.beams_per_ring();
  const Eigen::Vector3d o = world_T_sensor.translation();
  const Eigen::Matrix3d R = world_T_sensor.linear();
  std::normal_distribution<double> noise(0.0, c.range_noise);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<float> ranges(static_cast<std::size_t>(n));
  std::vector<Eigen::Vector3d> dirs(static_cast<std::size_t>(n));
  std::vector<Eigen::Vector3f> out;
  out.reserve(static_cast<std::size_t>(n) * c.rings);
  for (int ring = 0; ring < c.rings; ++ring) {
    const double el = c.rings == 1
                          ? c.elevation_min_deg * kDeg
                          : (c.elevation_min_deg +
                             (c.elevation_max_deg - c.elevation_min_deg) * ring / (c.rings - 1)) *
                                kDeg;
    // True ranges of the ring first: mixed pixels need both neighbours.
    for (int i = 0; i < n; ++i) {
      const double az = (-0.5 * c.fov_deg + i * c.azimuth_step_deg) * kDeg;
      dirs[i] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
      const auto hit = caster.cast(o, R * dirs[i], c.range_max, rng);
      ranges[i] = hit ? static_cast<float>(hit->t) : kNoReturn;
    }
    // Mixed pixels: a beam whose footprint straddles a depth edge returns a
    // range between the near and the far surface (the "veiling" effect).
    for (int i = 0; i + 1 < n && c.mixed_pixel_prob > 0.0; ++i) {
      const float a = ranges[i], b = ranges[i + 1];
      if (std::isnan(a) || std::isnan(b) || std::abs(a - b) < c.mixed_pixel_jump) continue;
      if (u01(rng) >= c.mixed_pixel_prob) continue;
      const double w = 0.1 + 0.8 * u01(rng);
      const int far = a > b ? i : i + 1;
      ranges[far] = static_cast<float>(std::min(a, b) + w * std::abs(a - b));
      ++i;  // the next pair shares this beam: do not mix it twice
    }
    for (int i = 0; i < n; ++i) {
      if (std::isnan(ranges[i])) continue;
      if (c.dropout > 0.0 && u01(rng) < c.dropout) continue;
      const double r = ranges[i] + (c.range_noise > 0.0 ? noise(rng) : 0.0);
      if (r < c.range_min || r > c.range_max) continue;
      out.push_back((r * dirs[i]).cast<float>());
    }
  }
  return out;
}

}  // namespace edgetrack::data
