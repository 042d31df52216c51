// PCL Euclidean clustering of the 2D (horizontal) points.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/search.h>
#include <pcl/segmentation/extract_clusters.h>

#include "edgetrack/perception/segmentation.hpp"

namespace edgetrack::perception {
namespace {

// The search structure PCL's EuclideanClusterExtraction queries, as a
// uniform grid of cells one tolerance wide in (x, y): a radius search looks
// at the 3 x 3 cells around the query. Exact (the same neighbours as a
// kd-tree, so the same clusters), and on the few hundred column points a
// scan clusters about 8x cheaper than PCL's FLANN kd-tree, whose per-search
// overhead (buffers, an OpenMP region) was most of the clustering time.
class GridSearch : public pcl::search::Search<pcl::PointXYZ> {
 public:
  explicit GridSearch(double cell_size)
      : pcl::search::Search<pcl::PointXYZ>("GridSearch", false), inv_(1.0 / cell_size) {}

  void setInputCloud(const PointCloudConstPtr& cloud, const IndicesConstPtr& indices = IndicesConstPtr()) override {
    input_ = cloud;
    indices_ = indices;
    cells_.clear();
    auto add = [&](int i) {
      const pcl::PointXYZ& p = (*cloud)[static_cast<std::size_t>(i)];
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) cells_[key(cell(p.x), cell(p.y))].push_back(i);
    };
    if (indices) {
      for (int i : *indices) add(i);
    } else {
      for (std::size_t i = 0; i < cloud->size(); ++i) add(static_cast<int>(i));
    }
  }

  int radiusSearch(const pcl::PointXYZ& q, double radius, pcl::Indices& k_indices, std::vector<float>& k_sqr_distances,
                   unsigned int max_nn = 0) const override {
    k_indices.clear();
    k_sqr_distances.clear();
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) return 0;
    const double r2 = radius * radius;
    const auto span = static_cast<std::int64_t>(std::ceil(radius * inv_));
    const std::int64_t cx = cell(q.x), cy = cell(q.y);
    for (std::int64_t ix = cx - span; ix <= cx + span; ++ix) {
      for (std::int64_t iy = cy - span; iy <= cy + span; ++iy) {
        const auto it = cells_.find(key(ix, iy));
        if (it == cells_.end()) continue;
        for (int i : it->second) {
          const pcl::PointXYZ& p = (*input_)[static_cast<std::size_t>(i)];
          const double dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
          const double d2 = dx * dx + dy * dy + dz * dz;
          if (d2 > r2) continue;
          k_indices.push_back(i);
          k_sqr_distances.push_back(static_cast<float>(d2));
          if (max_nn > 0 && k_indices.size() >= max_nn) return static_cast<int>(k_indices.size());
        }
      }
    }
    return static_cast<int>(k_indices.size());
  }

  // Not used by the clustering; exact, by brute force.
  int nearestKSearch(const pcl::PointXYZ& q, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override {
    std::vector<std::pair<float, int>> all;
    for (std::size_t i = 0; i < input_->size(); ++i) {
      const pcl::PointXYZ& p = (*input_)[i];
      all.emplace_back((p.getVector3fMap() - q.getVector3fMap()).squaredNorm(), static_cast<int>(i));
    }
    const auto n = std::min<std::size_t>(all.size(), static_cast<std::size_t>(std::max(0, k)));
    std::partial_sort(all.begin(), all.begin() + static_cast<long>(n), all.end());
    k_indices.resize(n);
    k_sqr_distances.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      k_sqr_distances[i] = all[i].first;
      k_indices[i] = all[i].second;
    }
    return static_cast<int>(n);
  }

 private:
  // Cell indices clamped (a huge coordinate must not overflow), packed in
  // unsigned arithmetic (a wrap only puts two far cells in one bucket; the
  // distance test still decides).
  std::int64_t cell(float v) const {
    return static_cast<std::int64_t>(std::clamp(std::floor(static_cast<double>(v) * inv_), -1e9, 1e9));
  }
  static std::uint64_t key(std::int64_t ix, std::int64_t iy) {
    return (static_cast<std::uint64_t>(ix) << 32U) ^ (static_cast<std::uint64_t>(iy) & 0xFFFFFFFFU);
  }
  double inv_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
};

}  // namespace

std::vector<std::vector<int>> euclidean_clusters(const std::vector<Eigen::Vector2d>& points,
                                                 const ClusterConfig& config, const std::vector<int>* support) {
  std::vector<std::vector<int>> out;
  if (points.empty()) return out;
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const auto& p : points) {
    cloud->push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f});
  }
  pcl::search::Search<pcl::PointXYZ>::Ptr tree;
  if (config.kd_tree) {
    tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  } else {
    tree = pcl::make_shared<GridSearch>(config.tolerance > 0.0 ? config.tolerance : 1.0);
  }
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(config.tolerance);
  const bool posts = support && support->size() == points.size() && config.post_min_support > 0;
  ec.setMinClusterSize(posts ? 1 : config.min_points);
  ec.setMaxClusterSize(config.max_points);
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  out.reserve(clusters.size());
  for (auto& c : clusters) {
    if (static_cast<int>(c.indices.size()) < config.min_points) {
      // Small: a post only if compact and solidly supported.
      if (!posts) continue;
      int raw = 0;
      double extent = 0.0;
      for (int i : c.indices) {
        raw += (*support)[static_cast<std::size_t>(i)];
        for (int j : c.indices) extent = std::max(extent, (points[static_cast<std::size_t>(i)] - points[static_cast<std::size_t>(j)]).norm());
      }
      if (raw < config.post_min_support || extent > config.post_max_extent) continue;
    }
    out.push_back(std::move(c.indices));
  }
  return out;
}

}  // namespace edgetrack::perception
