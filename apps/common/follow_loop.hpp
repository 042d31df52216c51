#pragma once
// The closed loop of `edgetrack follow`, without the CLI: simulated world and
// LiDAR -> EdgeTracker -> safety supervisor -> Controller -> kinematic robot
// (actuator lag) with drifting odometry, one step per LiDAR scan. It never
// prints, writes files or opens windows (cmd_follow.cpp does), so tests call
// it directly.
#include <optional>
#include <string>
#include <vector>

#include "edgetrack/control/controller.hpp"
#include "edgetrack/data/robot_presets.hpp"
#include "edgetrack/data/scenario.hpp"
#include "edgetrack/perception/edge_tracker.hpp"

namespace edgetrack::apps {

// What the loop does at a step (log.csv `status`):
//   tracking  the estimate is valid; the controller follows it
//   coasting  the estimate is invalid: the controller follows the last valid
//             edge (re-projected with odometry) at reduced speed
//   row_end   coasting ran out after the tracker reported "past the end of the
//             structure": braking, v = 0 commanded
//   lost      coasting ran out for any other reason: braking, v = 0 commanded
//   stopped   v = 0 commanded and the robot's actual speed is below
//             SafetyConfig::stopped_speed
enum class FollowStatus { Tracking, Coasting, RowEnd, Lost, Stopped, Obstacle };
const char* to_string(FollowStatus status);

struct SafetyConfig {
  double coast_distance = 1.5;      // m driven (odometry) on a stale edge before stopping
  double coast_speed_factor = 0.5;  // fraction of v_desired while coasting
  double stopped_speed = 0.02;      // m/s: a braking robot below this counts as stopped
  double stop_hold = 2.0;           // s stopped before the run ends
  double acquire_timeout = 5.0;     // s waiting (stopped) for a first valid estimate
  // Obstacle stop, whatever the edge says: an occupied point of the local
  // map (EdgeEstimate::map_points) inside the footprint, or up to
  // obstacle_lookahead past its front and obstacle_margin beside it, stops
  // the robot (status obstacle). A wrong edge then cannot drive it into what
  // it sees (the indoor course's shelf legs did). Off by default: in tree
  // rows branches reach into the alley and a robot brushes them (rows-end
  // seed 3: a branch 0.3 m beside the 4WS's axis would stop it); on for
  // rigid structures (`follow --world indoor`, `--obstacle-stop`).
  bool obstacle_stop = false;
  double obstacle_lookahead = 0.3;  // m past the front (L1)
  double obstacle_margin = 0.05;    // m beside the footprint (T)
  // Plausibility gate: a valid estimate is still treated as invalid (the loop
  // coasts, then stops) when its heading error is beyond max_heading, or when
  // it disagrees with the last accepted edge re-projected with odometry by
  // more than max_jump in y or max_heading_jump in θ̃. The tracker can switch
  // to a wrong fit with confidence; driving on it takes the robot off the row.
  // Scan to scan (25 Hz), the estimate's own changes beyond the truth's are
  // p99 4 cm and 1.4° on rows-straight; a wrong fit jumped 30 cm and 10°.
  // A jump that persists (reanchor_scans estimates in a row that agree with
  // each other) is taken as the tracker correcting itself and accepted; the
  // first edge is acquired the same way. The
  // prior is kept after a stop, so a stopped robot resumes only on an
  // estimate that agrees with the last good edge or persists.
  double max_heading = 0.7854;      // rad (45°)
  double max_jump = 0.2;            // m
  double max_heading_jump = 0.14;   // rad (8°)
  int reanchor_scans = 5;           // 0.2 s at 25 Hz
};

struct FollowConfig {
  data::Scenario scenario;
  data::RobotModel robot;          // controller.y_d is replaced by the world's (or y_d below)
  std::optional<double> y_d;       // m, signed; empty: each edge piece's own y_d
  perception::TrackerConfig tracker;
  SafetyConfig safety;
  double max_time = 600.0;         // s of simulated time
  // Feed the controller the TRUE Frenet state instead of the estimate
  // (perception still runs and is logged). Separates control from
  // perception: a run that fails with the estimate but not with the truth
  // fails in perception. Where the world has no structure beside the robot,
  // the supervisor coasts on the last true tangent line as usual.
  bool true_state = false;
};

struct FollowStep {
  std::size_t index = 0;
  double t = 0.0;                              // s, scan stamp
  data::Pose2 truth_pose{};                    // base in world
  data::Pose3 odom{};                          // base in odom (drifts)
  std::optional<control::FrenetState> truth;   // true state; empty where no structure
  double y_d = 0.0;                            // m, in force at this step
  perception::EdgeEstimate estimate;           // the tracker's output for this scan
  control::FrenetState fed{};                  // what the controller got (estimate or coasted)
  control::StepResult control{};               // command and diagnostics
  control::Command actual{};                   // actuators after the step (lags)
  FollowStatus status = FollowStatus::Tracking;
  bool accepted = false;                       // the estimate passed the plausibility gate
  double route_fraction = 0.0;                 // 0..1 of the world's route driven
  std::vector<Eigen::Vector3f> scan;           // sensor frame
};

class FollowLoop {
 public:
  // Throws std::invalid_argument naming the bad setting (y_d sign vs the
  // world's side, invalid controller configuration).
  explicit FollowLoop(const FollowConfig& config);
  ~FollowLoop();
  FollowLoop(const FollowLoop&) = delete;
  FollowLoop& operator=(const FollowLoop&) = delete;

  // One LiDAR period: scan at the current pose, perception, control, advance.
  const FollowStep& step();
  // End of the route, stopped for stop_hold, or max_time.
  bool done() const;

  const data::World& world() const;
  double y_d() const;                 // at the start
  double scan_period() const;         // s
  std::size_t expected_steps() const; // at v_desired over the route (progress bars)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct FollowSummary {
  std::size_t steps = 0;
  double settling = 0.0;        // m of true s excluded at the start (3/|k_y|)
  std::size_t scored = 0;       // steps with a true state after the settling distance
  double rms_ey = 0.0;          // m, true |e_y| RMS over the scored steps
  double max_ey = 0.0;          // m
  double rms_theta = 0.0;       // rad, true |θ̃| RMS over the scored steps
  double valid_fraction = 0.0;  // valid estimates among steps with a structure beside the robot
  double accepted_fraction = 0.0;  // of those, also through the plausibility gate
  double distance = 0.0;        // m of true s covered
  FollowStatus final_status = FollowStatus::Tracking;
  double final_v = 0.0;         // m/s, last command
};

FollowSummary summarize(const std::vector<FollowStep>& log, double settling);

// Runs to the end; the stored steps drop the bulky per-scan data (scan, map
// points, candidates, curve) to keep memory flat.
std::vector<FollowStep> run_follow(const FollowConfig& config);

}  // namespace edgetrack::apps
