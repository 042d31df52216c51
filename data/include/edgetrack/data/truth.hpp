#pragma once
// Ground truth shared by the dataset generator (SequenceGenerator) and the
// closed-loop simulation (edgetrack follow): where a planar robot pose sits on
// the world's ground (height, roll, pitch), and its true Frenet state on the
// active edge piece. One implementation, so datasets and live runs agree.
#include <optional>
#include <vector>

#include "edgetrack/control/types.hpp"
#include "edgetrack/data/path.hpp"
#include "edgetrack/data/pose3.hpp"
#include "edgetrack/data/world.hpp"

namespace edgetrack::data {

// The base pose of a robot standing at `pose` (x, y, yaw) on the ground: the
// reference point on the ground surface, roll and pitch from the ground
// gradient (REP-103: pitch > 0 is nose down, roll > 0 left side up).
Pose3 pose_on_ground(const Ground& ground, const Pose2& pose);

struct TruthSample {
  double route_distance = 0.0;                 // m along World::route
  const EdgePiece* piece = nullptr;            // active piece (points into the world)
  std::optional<control::FrenetState> frenet;  // empty where no structure (past a row end)
};

// Projects successive poses on the route and on the active piece of Γ. It
// keeps a hint per curve (search window 3 m), so call it in driving order;
// the world must outlive it.
class FrenetTruth {
 public:
  explicit FrenetTruth(const World& world);
  TruthSample at(const Pose2& pose);

 private:
  const World* world_;
  std::vector<std::optional<double>> hints_;  // per piece: last projected s
  std::optional<double> route_hint_;
};

}  // namespace edgetrack::data
