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
};

LocalMap::LocalMap(const LocalMapConfig& config) : config_(config), impl_(std::make_unique<Impl>(config)) {}
LocalMap::~LocalMap() = default;
LocalMap::LocalMap(LocalMap&&) noexcept = default;
LocalMap& LocalMap::operator=(LocalMap&&) noexcept = default;

void LocalMap::insert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& origin) {
  if (!origin.allFinite()) return;
  octomap::Pointcloud cloud;  // rays are cast to these
  std::vector<octomap::OcTreeKey> hits;  // only marked occupied (a ray in their direction was cast)
  cloud.reserve(points.size());
  const double max2 = config_.max_range * config_.max_range;
  std::unordered_set<std::int64_t> directions;
  const double inv_angle = config_.ray_cast && config_.ray_angle > 0.0 ? 1.0 / config_.ray_angle : 0.0;
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d d = p.cast<double>() - origin;
    if (d.squaredNorm() > max2) continue;
    bool ray = true;
    if (inv_angle > 0.0 && d.squaredNorm() > 1e-6) {
      const Eigen::Vector3d u = d * (inv_angle / d.norm());
      const auto ix = static_cast<std::int64_t>(std::floor(u.x())) & 0xFFFF;
      const auto iy = static_cast<std::int64_t>(std::floor(u.y())) & 0xFFFF;
      const auto iz = static_cast<std::int64_t>(std::floor(u.z())) & 0xFFFF;
      ray = directions.insert((ix << 32) | (iy << 16) | iz).second;
    }
    octomap::OcTreeKey key;
    if (ray) {
      cloud.push_back(p.x(), p.y(), p.z());
    } else if (impl_->tree.coordToKeyChecked(p.x(), p.y(), p.z(), key)) {
      hits.push_back(key);
    }
    if (!impl_->tree.coordToKeyChecked(p.x(), p.y(), p.z(), key)) continue;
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
  const octomap::point3d o(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                           static_cast<float>(origin.z()));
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
  if (!config_.ray_cast || !origin.allFinite() || !(range > 0.0)) return;
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    if (p.allFinite()) cloud.push_back(p.x(), p.y(), p.z());
  }
  const octomap::point3d o(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                           static_cast<float>(origin.z()));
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
  const double w2 = config_.window * config_.window;
  auto far = [&](double x, double y) {
    const double dx = x - robot.x(), dy = y - robot.y();
    return dx * dx + dy * dy > w2;
  };
  // OctoMap's deleteNode() trips an assertion in Debian's build when it
  // removes the last child of a node (OctoMap issues #283, #287), so the tree
  // is rebuilt with the leaves inside the window instead. Finest-depth leaves
  // keep their log-odds; coarser (pruned, homogeneous free) leaves are
  // dropped and become unknown again, which only costs a re-observation.
  auto kept = std::make_unique<octomap::OcTree>(config_.resolution);
  kept->setProbHit(config_.prob_hit);
  kept->setProbMiss(config_.prob_miss);
  kept->setOccupancyThres(config_.occupancy_threshold);
  const unsigned finest = impl_->tree.getTreeDepth();
  for (auto it = impl_->tree.begin_leafs(), end = impl_->tree.end_leafs(); it != end; ++it) {
    if (it.getDepth() != finest || far(it.getX(), it.getY())) continue;
    kept->setNodeValue(it.getKey(), it->getLogOdds(), true);
  }
  kept->updateInnerOccupancy();
  impl_->tree.swapContent(*kept);
  for (auto it = impl_->means.begin(); it != impl_->means.end();) {
    const Eigen::Vector3d c = it->second.sum / it->second.count;
    it = far(c.x(), c.y()) ? impl_->means.erase(it) : std::next(it);
  }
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
}

std::size_t LocalMap::leaf_count() const { return impl_->tree.getNumLeafNodes(); }
std::size_t LocalMap::point_voxels() const { return impl_->means.size(); }
std::size_t LocalMap::memory_bytes() const {
  return impl_->tree.memoryUsage() + impl_->means.size() * (sizeof(Mean) + sizeof(octomap::OcTreeKey) + 16 +
                                 static_cast<std::size_t>(std::max(0, config_.raw_points_per_voxel)) *
                                     sizeof(Eigen::Vector3f));
}

}  // namespace edgetrack::fusion
