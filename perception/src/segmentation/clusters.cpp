// PCL Euclidean clustering of the 2D (horizontal) points.
#include <algorithm>

#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "edgetrack/perception/segmentation.hpp"

namespace edgetrack::perception {

std::vector<std::vector<int>> euclidean_clusters(const std::vector<Eigen::Vector2d>& points,
                                                 const ClusterConfig& config, const std::vector<int>* support) {
  std::vector<std::vector<int>> out;
  if (points.empty()) return out;
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const auto& p : points) {
    cloud->push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f});
  }
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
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
