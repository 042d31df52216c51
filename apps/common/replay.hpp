#pragma once
// The open loop of `edgetrack replay`: a recorded dataset's scans and poses
// -> EdgeTracker -> Controller, one step per scan, recording the command the
// robot would have been sent. Nothing moves: the poses are the recording's.
// No printing, no files (cmd_replay.cpp does that), so tests call it directly.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "edgetrack/control/controller.hpp"
#include "edgetrack/data/dataset.hpp"
#include "edgetrack/data/robot_presets.hpp"
#include "edgetrack/perception/edge_tracker.hpp"

namespace edgetrack::apps {

// commands.csv `status`:
//   tracking  valid estimate: the controller's command
//   row_end   no valid estimate and the tracker says "past the end of the
//             structure": Controller::stop (v = 0, omega = 0, steering held)
//   lost      no valid estimate for any other reason: Controller::stop
// Open loop there is no coasting (follow's supervisor): with `odometry:
// false` the distance driven on a stale edge is unknown, and a stop is the
// command that cannot hurt.
enum class ReplayStatus { Tracking, RowEnd, Lost };
const char* to_string(ReplayStatus status);

struct ReplayConfig {
  perception::TrackerConfig tracker;  // accumulate is forced off when the dataset has no odometry
  data::RobotModel robot;             // controller.y_d is replaced by the dataset's (or y_d below)
  std::optional<double> y_d;          // m; its magnitude replaces the dataset's, the sign stays the side's
  double first_dt = 0.04;             // s, rate-limit step for the first scan (no previous stamp)
};

struct ReplayStep {
  std::size_t index = 0;
  double stamp = 0.0;
  double y_d = 0.0;                  // m, in force
  perception::EdgeEstimate estimate;
  control::StepResult control{};     // command and diagnostics
  ReplayStatus status = ReplayStatus::Lost;
};

class Replayer {
 public:
  // Throws std::invalid_argument naming the bad setting (y_d = 0 or of the
  // wrong sign for the dataset's side, invalid controller configuration).
  Replayer(const ReplayConfig& config, const data::DatasetMeta& meta);
  ~Replayer();
  Replayer(const Replayer&) = delete;
  Replayer& operator=(const Replayer&) = delete;

  // One scan (sensor frame) with its odometry pose. The actuators are taken
  // to follow the previous command exactly (the recording's real actuator
  // states are unknown).
  const ReplayStep& step(double stamp, const data::Pose3& odom, const std::vector<Eigen::Vector3f>& scan);
  bool accumulates() const;  // false: scan by scan (odometry: false)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace edgetrack::apps
