// A structure model per cluster: RANSAC circle (PCL) for trunks and posts,
// RANSAC line for walls, boxes and hedges.
#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "edgetrack/perception/segmentation.hpp"

namespace edgetrack::perception {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr to_cloud(const std::vector<Eigen::Vector2d>& pts) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : pts) cloud->push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f});
  return cloud;
}

bool ransac(const std::vector<Eigen::Vector2d>& pts, int model, double threshold, double rmin, double rmax,
            pcl::ModelCoefficients& coefficients, pcl::PointIndices& inliers) {
  pcl::SACSegmentation<pcl::PointXYZ> seg;  // seeded: deterministic
  seg.setOptimizeCoefficients(true);
  seg.setModelType(model);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(threshold);
  seg.setMaxIterations(200);
  if (model == pcl::SACMODEL_CIRCLE2D) seg.setRadiusLimits(rmin, rmax);
  seg.setInputCloud(to_cloud(pts));
  seg.segment(inliers, coefficients);
  return !inliers.indices.empty();
}

}  // namespace

StructureModel fit_structure(const std::vector<Eigen::Vector2d>& cluster, const Eigen::Vector2d& sensor,
                             const ModelConfig& config) {
  StructureModel m;
  m.support = static_cast<int>(cluster.size());
  if (cluster.empty()) return m;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : cluster) mean += p;
  mean /= static_cast<double>(cluster.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : cluster) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d axis = eig.eigenvectors().col(1);
  double lo = 0.0, hi = 0.0;
  for (const auto& p : cluster) {
    const double t = (p - mean).dot(axis);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }

  if (hi - lo <= config.trunk_max_extent) {
    m.kind = StructureModel::Kind::Trunk;
    pcl::ModelCoefficients c;
    pcl::PointIndices in;
    // A circle from fewer than 5 points of a half-seen trunk is noise.
    const bool ok = cluster.size() >= 5 &&
                    ransac(cluster, pcl::SACMODEL_CIRCLE2D, config.circle_threshold, config.radius_min,
                           config.radius_max, c, in) &&
                    c.values.size() == 3;
    // The centre must lie behind the seen surface, not in front of it.
    if (ok && (Eigen::Vector2d(c.values[0], c.values[1]) - sensor).norm() >= (mean - sensor).norm() - 0.01) {
      m.centre = {c.values[0], c.values[1]};
      m.radius = c.values[2];
      m.circle_fitted = true;
    } else {
      // Few points: the centroid pushed away from the sensor by the half
      // extent (a radius prior from what is seen).
      const double r = std::clamp(0.5 * (hi - lo), config.radius_min, config.radius_max);
      const Eigen::Vector2d away = (mean - sensor).normalized();
      m.centre = mean + (2.0 / M_PI) * r * away;  // mean depth of a half circle
      m.radius = r;
    }
    m.edge_points = {m.centre};
    return m;
  }

  m.kind = StructureModel::Kind::Segment;
  pcl::ModelCoefficients c;
  pcl::PointIndices in;
  Eigen::Vector2d origin = mean, dir = axis;
  if (ransac(cluster, pcl::SACMODEL_LINE, config.line_threshold, 0, 0, c, in) && c.values.size() == 6) {
    origin = {c.values[0], c.values[1]};
    dir = Eigen::Vector2d(c.values[3], c.values[4]).normalized();
  }
  lo = 1e9;
  hi = -1e9;
  for (const auto& p : cluster) {
    const double t = (p - origin).dot(dir);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  m.a = origin + lo * dir;
  m.b = origin + hi * dir;
  m.centre = 0.5 * (m.a + m.b);
  // The segment's near surface, sampled evenly: long walls do not outweigh
  // short boxes in the curve fit by their point count.
  const int n = std::max(2, static_cast<int>(std::ceil((hi - lo) / config.segment_sample)) + 1);
  for (int i = 0; i < n; ++i) m.edge_points.push_back(m.a + (m.b - m.a) * (i / double(n - 1)));
  return m;
}

}  // namespace edgetrack::perception
