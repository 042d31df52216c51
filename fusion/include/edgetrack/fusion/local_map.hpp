#pragma once
// Accumulation of scans in the odom frame in an OctoMap occupancy tree with
// ray-cast free space, a sliding window, and a region-of-interest output.
//
// OctoMap decides WHICH space is occupied; the points we hand on are the mean
// of the raw points that fell in each occupied voxel, not the voxel centres:
// at 0.10 m a centre alone can bias a trunk centre by several centimetres on a
// row parallel to an axis. No OctoMap type appears here (compile time).
#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace edgetrack::fusion {

struct LocalMapConfig {
  // Voxel edge, m. Cost: insertion ~ number of voxels each ray crosses
  // (~range / resolution), memory ~ (window / resolution)^2 in 2D, ^3 in 3D.
  double resolution = 0.10;
  // Rays are cast up to this range (m); farther points are dropped. Cost ~ linear.
  double max_range = 20.0;
  // Voxels farther than this from the robot (m, horizontal) are forgotten, so
  // memory does not grow with distance travelled.
  double window = 12.0;
  // Forget every this many insertions: the sweep rebuilds the tree, O(leaves),
  // about 3 ms in 2D; in between, the map may exceed the window by the
  // distance driven in this many scans (2 m at 10 Hz and 1 m/s).
  int forget_every = 20;
  // Clear free space along each ray (stale and moving points disappear).
  // Off: only hits are recorded (cheaper, but nothing is ever cleared).
  bool ray_cast = true;
  // rad: one ray per direction cell of about this angle from the sensor;
  // the other points of the cell are marked occupied without a ray. Cost of
  // insertion ~ rays x range / resolution, so a dense 3D scan pays for its
  // directions, not its points; 0: a ray to every point.
  double ray_angle = 0.02;
  // 2.5D: points and the sensor origin go into the tree at height 0, so it
  // holds one cell per (x, y) column and rays run in the horizontal plane
  // (one per ray_angle of azimuth). For a 3D sensor's height band (trunks,
  // 0.35-0.8 m): one OctoMap update per occupied column instead of one per
  // voxel of the band, and rays per azimuth instead of per azimuth and
  // elevation. Means and raw points keep their true z; what is lost is only
  // what the clustering drops anyway (which height of a column is occupied).
  bool columns = false;
  // Occupancy model (probabilities): a voxel needs a few hits to be occupied,
  // a few misses to be cleared.
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double occupancy_threshold = 0.5;
  // Raw points kept per voxel (the most recent ones), for fits that need more
  // than one point per voxel, such as a circle on a 10 cm trunk. Memory ~
  // occupied voxels x this x 12 bytes.
  int raw_points_per_voxel = 8;
  // m: OctoMap addresses only +-32768 voxels (+-3.3 km at 0.10 m) around the
  // tree's origin, so the tree is re-anchored on the robot when it gets this
  // far from it (a rebuild, like forgetting: cheap, rare). Must stay well
  // below 32768 x resolution - window.
  double recentre_distance = 1000.0;
};

enum class MapPoints {
  Means,  // one point per occupied voxel: the mean of its raw points
  Raw,    // the raw points kept in each occupied voxel
};

struct OccupiedVoxel {
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();  // of every raw point that fell in it
  std::vector<Eigen::Vector3f> raw;                // the latest raw_points_per_voxel of them
};

class LocalMap {
 public:
  explicit LocalMap(const LocalMapConfig& config = {});
  ~LocalMap();
  LocalMap(LocalMap&&) noexcept;
  LocalMap& operator=(LocalMap&&) noexcept;

  // Points already in odom; the sensor origin in odom (rays start there).
  // Non-finite points are ignored.
  void insert(const std::vector<Eigen::Vector3f>& points_odom, const Eigen::Vector3d& sensor_origin);

  // Free space only: rays towards points outside the region of interest,
  // cut at `range` (m) from the origin. They still clear what moved or went
  // stale near the robot (e.g. between the trunks of the followed row),
  // without paying for their full length or recording their far hits.
  void clear_along(const std::vector<Eigen::Vector3f>& points_odom, const Eigen::Vector3d& sensor_origin,
                   double range);

  // Forgets voxels farther than `window` from `robot` (horizontal distance).
  // Called by insert() every `forget_every` insertions with the last origin;
  // call it directly to force it.
  void forget_far_from(const Eigen::Vector3d& robot);

  // Points of the occupied voxels within `radius` (m, horizontal) of `centre`.
  std::vector<Eigen::Vector3f> occupied_points(const Eigen::Vector3d& centre, double radius,
                                               MapPoints kind = MapPoints::Means) const;

  // The same voxels with their means and raw points: cluster on the means
  // (one point per voxel: cheap), fit models on the raw points.
  std::vector<OccupiedVoxel> occupied_voxels(const Eigen::Vector3d& centre, double radius) const;

  void clear();
  std::size_t leaf_count() const;    // octree leaves (occupied and free)
  std::size_t point_voxels() const;  // voxels holding raw-point means
  std::size_t memory_bytes() const;  // octree + means, approximate
  const LocalMapConfig& config() const { return config_; }

 private:
  struct Impl;
  LocalMapConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace edgetrack::fusion
