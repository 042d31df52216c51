#pragma once
// A scenario = a named world + sensor + odometry + how the robot drives; all
// pinned, so a (name, seed) pair always gives the same dataset. The sequence
// generator yields one frame per scan: odometry pose, true pose, true Frenet
// state and the scan.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "edgetrack/data/lidar.hpp"
#include "edgetrack/data/odometry.hpp"
#include "edgetrack/data/pose3.hpp"
#include "edgetrack/data/world.hpp"
#include "edgetrack/data/worlds.hpp"

namespace edgetrack::data {

// How the simulated driver deviates from the nominal route (lateral offsets
// are added to y_d, positive to the left): an initial error that decays, and
// a slow wobble, at a speed that varies between speed_min and speed_max.
struct DriveConfig {
  double initial_offset = 0.4;      // m, lateral error at the start
  double offset_decay = 6.0;        // m of travel for the initial error to fall by e
  double wobble_amplitude = 0.10;   // m
  double wobble_wavelength = 14.0;  // m
  double speed_min = 0.5;           // m/s
  double speed_max = 2.0;           // m/s
  double speed_period = 25.0;       // s, period of the speed variation
};

struct Scenario {
  std::string world = "rows-straight";  // world preset name (see world_names())
  std::string description;
  unsigned seed = 1;
  double length = 40.0;  // m of row (rows worlds; the indoor course has a fixed length)
  LidarConfig lidar = lms1xx();
  Pose3 sensor_pose{0.9, 0.0, 0.6, 0.0, 0.0, 0.0};  // base -> sensor
  OdometryConfig odometry;
  DriveConfig drive;
  RowWorldConfig rows;  // used by the rows-* worlds
  IndoorConfig indoor;  // used by the indoor world
};

std::vector<std::string> world_names();
// The preset for a world name with the default sensor of that world unless
// `sensor` is given; throws std::invalid_argument naming the unknown world.
Scenario make_scenario(const std::string& world, unsigned seed = 1,
                       std::optional<SensorKind> sensor = std::nullopt,
                       std::optional<double> length = std::nullopt);
World build_world(const Scenario& scenario);

// The benchmark suite: fixed names, every parameter pinned (docs/data.md).
struct SuiteEntry {
  std::string name;
  Scenario scenario;
};
std::vector<SuiteEntry> benchmark_suite();

struct Frame {
  std::size_t index = 0;
  double stamp = 0.0;                          // s
  Pose3 odom;                                  // base in odom (drifts)
  Pose3 truth;                                 // base in world
  double speed = 0.0;                          // m/s, true
  std::optional<control::FrenetState> frenet;  // true; empty where no structure
  const EdgePiece* piece = nullptr;     // active piece; points into world(), lives as long as it
  std::vector<Eigen::Vector3f> points;  // sensor frame
};

class SequenceGenerator {
 public:
  explicit SequenceGenerator(const Scenario& scenario);
  ~SequenceGenerator();
  SequenceGenerator(const SequenceGenerator&) = delete;
  SequenceGenerator& operator=(const SequenceGenerator&) = delete;

  const World& world() const;
  std::size_t size() const;  // number of frames
  // Frame i (in order: odometry integrates); with_scan = false skips the
  // LiDAR (ground-truth checks).
  Frame next(bool with_scan = true);
  bool done() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace edgetrack::data
