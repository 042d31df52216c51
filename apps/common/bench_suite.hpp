#pragma once
// What `edgetrack bench` measures, without the CLI: perception accuracy and
// per-stage timing of each method on a suite scenario (frames streamed from
// the generator, no disk), and one closed-loop run (FollowLoop) with the true
// footprint clearance. cmd_bench.cpp prints, plots and writes the report.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/accuracy.hpp"
#include "common/follow_loop.hpp"
#include "common/paper_plots.hpp"
#include "edgetrack/data/scenario.hpp"

namespace edgetrack::apps {

using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

// Per-scan samples of EdgeEstimate::times, ms.
struct StageSamples {
  std::vector<double> transform, ground, map, cluster, model, select, fit, total;
  void add(const perception::StageTimes& t);
  void append(const StageSamples& other);
};

struct MethodAccuracy {
  perception::Method method = perception::Method::EdgeTrack;
  Score score;
  StageSamples times;
  std::vector<double> s_true, y_error_cm;  // per scan with a true state; NaN where invalid
};

struct ScenarioAccuracy {
  std::string name;
  data::SensorKind sensor = data::SensorKind::Lidar2D;
  std::size_t scans = 0;
  std::vector<MethodAccuracy> methods;
};

// Every method sees the same frames (one tracker each, fed in turn). Scoring
// as scan2edge: scans after the first `skip` m of true travel where a
// structure exists, RMS over the valid ones.
ScenarioAccuracy run_accuracy(const data::SuiteEntry& entry, const std::vector<perception::Method>& methods,
                              const perception::TrackerConfig& tracker, double skip, const ProgressFn& progress);

struct LoopCase {
  std::string name;                // e.g. straight-skid
  std::string world;               // rows-straight, rows-arc, indoor
  control::RobotKind kind = control::RobotKind::SkidSteer;
  unsigned seed = 1;
  std::optional<double> length;    // m of row; empty: the world's
  std::optional<double> y_d;       // m; empty: the world's
  double speed = 1.0;              // m/s
  bool true_state = false;         // the controller gets the true state (FollowConfig::true_state)
  bool indoor_profile = false;     // perception::indoor_profile() over the bench's configuration
};

struct LoopResult {
  LoopCase c;
  FollowSummary summary;
  double settling = 0.0;           // m (3/|k_y|)
  double min_clearance = 0.0;      // m, footprint to the nearest solid obstacle over the run
  double min_clearance_s = 0.0;    // true s (or time when no truth) where it happened
  std::size_t clamp_steps = 0;     // steps with the collision bound active (Eq. 27)
  std::size_t steps = 0;
  StageSamples times;              // perception per step
  PaperTraces traces;              // per step with a true state
  std::vector<double> bound_active_side_deg;  // the bound on the structure's side, per trace sample
  std::vector<double> clearance;              // m, per trace sample
};

// Runs the closed loop to the end. Throws std::invalid_argument on a bad case.
LoopResult run_loop(const LoopCase& c, const perception::TrackerConfig& tracker, const ProgressFn& progress);

// The controller alone (exact Frenet state, control-sim's loop) on an inside
// corner: the structure closes in ahead, as at the paper's points B and C,
// and the collision bound (Eq. 25-27) must hold the front off it (Fig. 10).
struct CornerResult {
  std::string name;
  control::RobotKind kind = control::RobotKind::FourWheelSteering;
  double y_d = 0.0, radius = 0.0;  // m
  std::size_t steps = 0, clamp_steps = 0;
  double clamp_distance = 0.0;     // m of s with the bound active
  double min_clearance = 0.0;      // m, footprint corners to Γ
  PaperTraces traces;
  std::vector<double> bound_deg;   // the bound on the structure's side
};
CornerResult run_corner(control::RobotKind kind, double y_d, double radius);

}  // namespace edgetrack::apps
