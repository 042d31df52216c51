#pragma once
// Ray casting against a World, accelerated by a uniform 2D grid over the
// primitives' footprints (rays of a ground robot's LiDAR are nearly
// horizontal, so a 2D grid prunes almost as well as a 3D one at a fraction of
// the memory). Media are sampled per ray (Beer-Lambert), so a caster needs a
// random engine; with the same engine state the result is deterministic.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "edgetrack/data/world.hpp"

namespace edgetrack::data {

struct RayHit {
  double t = 0.0;      // m along the unit direction
  int primitive = -1;  // index into World::primitives; -1: the ground
};

struct RayCasterConfig {
  // m. Smaller cells test fewer primitives per cell but visit more cells;
  // 0.5-1 m suits trunks 1-6 m apart (measured in benchmarks/bench_lidar).
  double cell_size = 0.75;
};

class RayCaster {
 public:
  explicit RayCaster(const World& world, const RayCasterConfig& config = {});

  // First hit of origin + t * dir for t in (0, t_max]; dir must be unit length.
  // Not thread-safe (it keeps a scratch mailbox): use one caster per thread.
  std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                             double t_max, std::mt19937_64& rng) const;

  const World& world() const { return *world_; }

 private:
  std::optional<double> ground_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                   double t_max) const;

  const World* world_;
  double cell_ = 1.0;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  double zlo_ = 0.0, zhi_ = 0.0;
  std::vector<std::uint32_t> cell_start_;  // CSR: cell i holds items [start[i], start[i+1])
  std::vector<std::uint32_t> items_;
  mutable std::vector<std::uint32_t> mailbox_;  // last ray id that tested a primitive
  mutable std::uint32_t ray_id_ = 0;
};

// Entry/exit of a ray with one primitive (exposed for the tests).
struct Interval {
  double t_in = 0.0;
  double t_out = 0.0;
};
std::optional<Interval> intersect(const Primitive& p, const Eigen::Vector3d& o,
                                  const Eigen::Vector3d& d);

}  // namespace edgetrack::data
