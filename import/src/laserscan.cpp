// sensor_msgs/LaserScan -> points (sensor frame, z = 0).
#include <cmath>
#include <limits>

#include "edgetrack/import/conversions.hpp"

namespace edgetrack::importer {
namespace {

[[noreturn]] void fail(const std::string& where, const char* field, const std::string& why) {
  throw ImportError(where + ": field '" + field + "' " + why);
}

bool within(double r, double lo, double hi, const RangeLimits& user) {
  if (r < lo || r > hi) return false;
  if (r < user.min) return false;
  return user.max <= 0.0 || r <= user.max;
}

}  // namespace

std::vector<Eigen::Vector3f> laserscan_to_points(const LaserScanFields& scan,
                                                 const std::string& where,
                                                 const RangeLimits& limits, BeamStats* stats) {
  if (!std::isfinite(scan.angle_min)) fail(where, "angle_min", "is not finite");
  if (!std::isfinite(scan.angle_max)) fail(where, "angle_max", "is not finite");
  if (!std::isfinite(scan.angle_increment) || scan.angle_increment == 0.0f) {
    fail(where, "angle_increment",
         "must be finite and non-zero (got " + std::to_string(scan.angle_increment) + ")");
  }
  if (std::isnan(scan.range_min) || scan.range_min < 0.0f) fail(where, "range_min", "must be >= 0");
  if (std::isnan(scan.range_max)) fail(where, "range_max", "is NaN");
  if (scan.range_min > scan.range_max) {
    fail(where, "range_min",
         "(" + std::to_string(scan.range_min) + ") exceeds range_max (" +
             std::to_string(scan.range_max) + ")");
  }
  // angle_max is informative, but a count far from it means a corrupt message
  // (drivers differ by one beam in how they round it).
  const double span = (static_cast<double>(scan.angle_max) - scan.angle_min) / scan.angle_increment;
  const double n = static_cast<double>(scan.ranges.size());
  if (!scan.ranges.empty() && std::abs(span + 1.0 - n) > 2.0) {
    fail(where, "ranges",
         "has " + std::to_string(scan.ranges.size()) +
             " beams, angle_min/angle_max/angle_increment" + " imply " +
             std::to_string(static_cast<long long>(std::lround(span + 1.0))));
  }
  BeamStats s;
  std::vector<Eigen::Vector3f> out;
  out.reserve(scan.ranges.size());
  for (std::size_t k = 0; k < scan.ranges.size(); ++k) {
    const float r = scan.ranges[k];
    if (!std::isfinite(r)) {
      ++s.non_finite;
      continue;
    }
    if (!within(r, scan.range_min, scan.range_max, limits)) {
      ++s.out_of_range;
      continue;
    }
    const double a = scan.angle_min + static_cast<double>(k) * scan.angle_increment;
    out.emplace_back(static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)),
                     0.0f);
  }
  s.kept = out.size();
  if (stats) *stats += s;
  return out;
}

}  // namespace edgetrack::importer
