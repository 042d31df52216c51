// PCL Euclidean clustering of the 2D (horizontal) points.
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "edgetrack/perception/segmentation.hpp"

namespace edgetrack::perception {

std::vector<std::vector<int>> euclidean_clusters(const std::vector<Eigen::Vector2d>& points,
                                                 const ClusterConfig& config) {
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
  ec.setMinClusterSize(config.min_points);
  ec.setMaxClusterSize(config.max_points);
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  out.reserve(clusters.size());
  for (auto& c : clusters) out.push_back(std::move(c.indices));
  return out;
}

}  // namespace edgetrack::perception
