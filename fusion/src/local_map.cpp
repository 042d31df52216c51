#include "edgetrack/fusion/local_map.hpp"

#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include <octomap/OcTree.h>

namespace edgetrack::fusion {
namespace {

struct Mean {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double count = 0.0;
  std::vector<Eigen::Vector3f> raw;  // ring buffer of the latest raw points
  std::size_t next = 0;
};

// Older hits are down-weighted once a voxel has this many, so a voxel follows
// a slowly drifting odometry instead of averaging its whole history.
constexpr double kMaxWeight = 30.0;

}  // namespace

struct LocalMap::Impl {
  explicit Impl(const LocalMapConfig& c) : tree(c.resolution) {
    tree.setProbHit(c.prob_hit);
    tree.setProbMiss(c.prob_miss);
    tree.setOccupancyThres(c.occupancy_threshold);
  }
  octomap::OcTree tree;
  std::unordered_map<octomap::OcTreeKey, Mean, octomap::OcTreeKey::KeyHash> means;
  int insertions = 0;
  // OctoMap keys are 16 bits: at 0.10 m the tree spans only +-3276.8 m around
  // its origin and silently drops everything beyond (a long drive, odometry
  // in UTM coordinates). The tree therefore works relative to `anchor` (odom,
  // a whole number of voxels), which moves to the robot whenever the robot is
  // more than config.recentre_distance from it. Means and raw points stay in odom.
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();
  bool anchored = false;
  octomap::point3d local(double x, double y, double z) const {
    return {static_cast<float>(x - anchor.x()), static_cast<float>(y - anchor.y()),
            static_cast<float>(z)};
  }
  // Keeps the finest leaves and the means within `window` of `robot` (odom),
  // their keys moved by -shift voxels.
  void rebuild(const LocalMapConfig& c, const Eigen::Vector3d& robot, const Eigen::Vector2i& shift);
};

void LocalMap::Impl::rebuild(const LocalMapConfig& c, const Eigen::Vector3d& robot,
                             const Eigen::Vector2i& shift) {
  const double w2 = c.window * c.window;
  auto far = [&](double x, double y) {  // odom
    const double dx = x - robot.x(), dy = y - robot.y();
    return dx * dx + dy * dy > w2;
  };
  auto moved = [&](octomap::OcTreeKey key, bool& ok) {
    for (int i = 0; i < 2; ++i) {
      const int k = static_cast<int>(key[static_cast<unsigned>(i)]) - shift[i];
      ok = ok && k >= 0 && k <= 0xFFFF;
      key[static_cast<unsigned>(i)] = static_cast<octomap::key_type>(ok ? k : 0);
    }
    return key;
  };
  // OctoMap's deleteNode() trips an assertion in Debian's build when it
  // removes the last child of a node (OctoMap issues #283, #287), so the tree
  // is rebuilt with the leaves inside the window instead. Finest-depth leaves
  // keep their log-odds; coarser (pruned, homogeneous free) leaves are
  // dropped and become unknown again, which only costs a re-observation.
  auto kept = std::make_unique<octomap::OcTree>(c.resolution);
  kept->setProbHit(c.prob_hit);
  kept->setProbMiss(c.prob_miss);
  kept->setOccupancyThres(c.occupancy_threshold);
  const unsigned finest = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (it.getDepth() != finest || far(it.getX() + anchor.x(), it.getY() + anchor.y())) continue;
    bool ok = true;
    const octomap::OcTreeKey key = moved(it.getKey(), ok);
    if (ok) kept->setNodeValue(key, it->getLogOdds(), true);
  }
  kept->updateInnerOccupancy();
  tree.swapContent(*kept);
  if (shift.isZero()) {
    for (auto it = means.begin(); it != means.end();) {
      const Eigen::Vector3d m = it->second.sum / it->second.count;
      it = far(m.x(), m.y()) ? means.erase(it) : std::next(it);
    }
  } else {
    decltype(means) moved_means;
    for (auto& [key, m] : means) {
      const Eigen::Vector3d mean = m.sum / m.count;
      bool ok = !far(mean.x(), mean.y());
      const octomap::OcTreeKey k = moved(key, ok);
      if (ok) moved_means.emplace(k, std::move(m));
    }
    means.swap(moved_means);
  }
  anchor += shift.cast<double>() * c.resolution;
}

LocalMap::LocalMap(const LocalMapConfig& config) : config_(config), impl_(std::make_unique<Impl>(config)) {}
LocalMap::~LocalMap() = default;
LocalMap::LocalMap(LocalMap&&) noexcept = default;
LocalMap& LocalMap::operator=(LocalMap&&) noexcept = default;

void LocalMap::insert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& origin) {
  if (!origin.allFinite()) return;
  // Beyond 1e9 m (no odometry frame is that large) voxel counts would overflow.
  if (std::abs(origin.x()) > 1e9 || std::abs(origin.y()) > 1e9) return;
  Impl& im = *impl_;
  if (!im.anchored || (origin.head<2>() - im.anchor).norm() > config_.recentre_distance) {
    const double r = config_.resolution;
    const Eigen::Vector2d target(std::round(origin.x() / r) * r, std::round(origin.y() / r) * r);
    if (!im.anchored || (im.tree.size() == 0 && im.means.empty())) {
      im.anchor = target;
    } else {
      const Eigen::Vector2i shift(static_cast<int>(std::lround((target.x() - im.anchor.x()) / r)),
                                  static_cast<int>(std::lround((target.y() - im.anchor.y()) / r)));
      if (std::abs(shift.x()) > 0xFFFF || std::abs(shift.y()) > 0xFFFF) {
        clear();  // a jump far beyond the tree: nothing of the map survives anyway
        im.anchor = target;
      } else {
        im.rebuild(config_, origin, shift);
      }
    }
    im.anchored = true;
  }
  octomap::Pointcloud cloud;  // rays are cast to these (map-local coordinates)
  std::vector<octomap::OcTreeKey> hits;  // only marked occupied (a ray in their direction was cast)
  cloud.reserve(points.size());
  const double max2 = config_.max_range * config_.max_range;
  std::unordered_set<std::int64_t> directions;
  const double inv_angle = config_.ray_cast && config_.ray_angle > 0.0 ? 1.0 / config_.ray_angle : 0.0;
  const bool columns = config_.columns;
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;
    Eigen::Vector3d d = p.cast<double>() - origin;
    if (columns) d.z() = 0.0;
    if (d.squaredNorm() > max2) continue;
    bool ray = true;
    if (inv_angle > 0.0 && d.squaredNorm() > 1e-6) {
      const Eigen::Vector3d u = d * (inv_angle / d.norm());
      const auto ix = static_cast<std::int64_t>(std::floor(u.x())) & 0xFFFF;
      const auto iy = static_cast<std::int64_t>(std::floor(u.y())) & 0xFFFF;
      const auto iz = static_cast<std::int64_t>(std::floor(u.z())) & 0xFFFF;
      ray = directions.insert((ix << 32) | (iy << 16) | iz).second;
    }
    const octomap::point3d q = im.local(p.x(), p.y(), columns ? 0.0 : p.z());
    octomap::OcTreeKey key;
    if (!impl_->tree.coordToKeyChecked(q, key)) continue;
    if (ray) {
      cloud.push_back(q);
    } else {
      hits.push_back(key);
    }
    Mean& m = impl_->means[key];
    if (m.count >= kMaxWeight) {
      m.sum *= (kMaxWeight - 1.0) / m.count;
      m.count = kMaxWeight - 1.0;
    }
    m.sum += p.cast<double>();
    m.count += 1.0;
    const auto cap = static_cast<std::size_t>(std::max(0, config_.raw_points_per_voxel));
    if (m.raw.size() < cap) {
      m.raw.push_back(p);
    } else if (cap > 0) {
      m.raw[m.next] = p;
      m.next = (m.next + 1) % cap;
    }
  }
  const octomap::point3d o = im.local(origin.x(), origin.y(), columns ? 0.0 : origin.z());
  if (config_.ray_cast) {
    // discretize = true: one ray per end voxel, not per point (many points of
    // a dense scan share a voxel).
    // lazy_eval: inner nodes are not updated per voxel (we query leaves only;
    // forget_far_from() rebuilds them): about half the cost of a ray.
    impl_->tree.insertPointCloud(cloud, o, config_.max_range, true, true);
    for (const auto& key : hits) impl_->tree.updateNode(key, true, true);
  } else {
    for (const auto& p : cloud) impl_->tree.updateNode(p, true, true);
    impl_->tree.updateInnerOccupancy();
  }
  if (++impl_->insertions % std::max(1, config_.forget_every) == 0) forget_far_from(origin);
}

void LocalMap::clear_along(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& origin,
                           double range) {
  if (!config_.ray_cast || !origin.allFinite() || !(range > 0.0) || !impl_->anchored) return;
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  const bool columns = config_.columns;
  // 2.5D: the rays are horizontal, one per ray_angle of azimuth (the
  // elevations of a 3D scan would cast the same ray many times).
  std::unordered_set<std::int64_t> azimuths;
  const double inv_angle = columns && config_.ray_angle > 0.0 ? 1.0 / config_.ray_angle : 0.0;
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;
    if (inv_angle > 0.0) {
      const double a = std::atan2(p.y() - origin.y(), p.x() - origin.x());
      if (!azimuths.insert(static_cast<std::int64_t>(std::floor(a * inv_angle))).second) continue;
    }
    cloud.push_back(impl_->local(p.x(), p.y(), columns ? 0.0 : p.z()));
  }
  const octomap::point3d o = impl_->local(origin.x(), origin.y(), columns ? 0.0 : origin.z());
  // With maxrange, OctoMap casts rays longer than it as free space only, up to
  // maxrange: no endpoint is marked occupied. Shorter rays would mark their end
  // occupied, so pull every point out beyond the range first.
  for (auto& p : cloud) {
    const octomap::point3d d = p - o;
    const double n = d.norm();
    if (n < 1e-6) continue;
    p = o + d * static_cast<float>((range + 1.0) / n);
  }
  impl_->tree.insertPointCloud(cloud, o, range, true, true);
}

void LocalMap::forget_far_from(const Eigen::Vector3d& robot) {
  impl_->rebuild(config_, robot, Eigen::Vector2i::Zero());
}

std::vector<Eigen::Vector3f> LocalMap::occupied_points(const Eigen::Vector3d& centre, double radius,
                                                       MapPoints kind) const {
  std::vector<Eigen::Vector3f> out;
  const double r2 = radius * radius;
  for (auto it = impl_->means.begin(); it != impl_->means.end(); ++it) {
    const Eigen::Vector3d p = it->second.sum / it->second.count;
    const double dx = p.x() - centre.x(), dy = p.y() - centre.y();
    if (dx * dx + dy * dy > r2) continue;
    const octomap::OcTreeNode* node = impl_->tree.search(it->first);
    if (!node || !impl_->tree.isNodeOccupied(node)) continue;
    if (kind == MapPoints::Means) {
      out.push_back(p.cast<float>());
    } else {
      out.insert(out.end(), it->second.raw.begin(), it->second.raw.end());
    }
  }
  return out;
}

std::vector<OccupiedVoxel> LocalMap::occupied_voxels(const Eigen::Vector3d& centre, double radius) const {
  std::vector<OccupiedVoxel> out;
  const double r2 = radius * radius;
  for (const auto& [key, m] : impl_->means) {
    const Eigen::Vector3d p = m.sum / m.count;
    const double dx = p.x() - centre.x(), dy = p.y() - centre.y();
    if (dx * dx + dy * dy > r2) continue;
    const octomap::OcTreeNode* node = impl_->tree.search(key);
    if (node && impl_->tree.isNodeOccupied(node)) out.push_back({p.cast<float>(), m.raw});
  }
  return out;
}

void LocalMap::clear() {
  impl_->tree.clear();
  impl_->means.clear();
  impl_->anchored = false;
}

std::size_t LocalMap::leaf_count() const { return impl_->tree.getNumLeafNodes(); }
std::size_t LocalMap::point_voxels() const { return impl_->means.size(); }
std::size_t LocalMap::memory_bytes() const {
  return impl_->tree.memoryUsage() + impl_->means.size() * (sizeof(Mean) + sizeof(octomap::OcTreeKey) + 16 +
                                 static_cast<std::size_t>(std::max(0, config_.raw_points_per_voxel)) *
                                     sizeof(Eigen::Vector3f));
}

}  // namespace edgetrack::fusion
