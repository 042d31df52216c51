#pragma once
// LiDAR simulator: beams cast against a World, then the sensor's error model:
// Gaussian range noise, random dropouts, mixed pixels at depth edges, minimum
// and maximum range. Motion during a sweep is ignored (the scan is taken at
// the pose of its stamp); at 2 m/s and 10 Hz that is at most 0.2 m of skew.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "edgetrack/data/raycaster.hpp"

namespace edgetrack::data {

enum class SensorKind { Lidar2D, Lidar3D };
const char* to_string(SensorKind kind);                    // "2d" | "3d"
SensorKind sensor_kind_from_string(const std::string& s);  // throws std::invalid_argument

struct LidarConfig {
  SensorKind kind = SensorKind::Lidar2D;
  double fov_deg = 270.0;          // horizontal field of view, centred on the sensor's x axis
  double azimuth_step_deg = 0.5;   // angular resolution
  int rings = 1;                   // elevation channels
  double elevation_min_deg = 0.0;  // lowest ring
  double elevation_max_deg = 0.0;  // highest ring (rings evenly spaced)
  double rate_hz = 25.0;           // scans per second
  double range_min = 0.05;         // m; closer returns are dropped
  double range_max = 20.0;         // m; no return beyond
  double range_noise = 0.015;      // m, sigma of the Gaussian range error
  double dropout = 0.01;           // probability that a beam returns nothing
  double mixed_pixel_prob = 0.5;   // probability that a beam on a depth edge is mixed
  double mixed_pixel_jump = 0.3;   // m, range step between neighbours that counts as an edge

  int beams_per_ring() const;
};

// SICK LMS1xx-like (LMS111/151): 270°, 0.25° at 25 Hz or 0.5° at 50 Hz, 20 m.
LidarConfig lms1xx(double azimuth_step_deg = 0.5, double rate_hz = 25.0);
// Velodyne VLP-16-like: 16 rings over ±15°, 0.2° at 10 Hz, 100 m, σ 3 cm (~29k points).
LidarConfig vlp16();

// Validates once, names the bad field; throws std::invalid_argument.
void validate(const LidarConfig& config);

// One scan: points in the SENSOR frame (x forward, y left, z up).
std::vector<Eigen::Vector3f> simulate_scan(const RayCaster& caster,
                                           const Eigen::Isometry3d& world_T_sensor,
                                           const LidarConfig& config, std::mt19937_64& rng);

}  // namespace edgetrack::data
