// RANSAC ground plane (PCL), robust to slope: the plane's normal may tilt up
// to max_slope_deg from the base z axis.
#include <cmath>
#include <unordered_map>

#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "edgetrack/perception/segmentation.hpp"

namespace edgetrack::perception {
namespace {

// One point per voxel (the first one seen): RANSAC cost without the density
// of the near field.
pcl::PointCloud<pcl::PointXYZ>::Ptr downsample(const std::vector<Eigen::Vector3f>& points, double voxel) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::unordered_map<std::int64_t, bool> seen;
  seen.reserve(points.size());
  const double inv = 1.0 / voxel;
  for (const auto& p : points) {
    const auto ix = static_cast<std::int64_t>(std::floor(p.x() * inv)) & 0x1FFFFF;
    const auto iy = static_cast<std::int64_t>(std::floor(p.y() * inv)) & 0x1FFFFF;
    const auto iz = static_cast<std::int64_t>(std::floor(p.z() * inv)) & 0x1FFFFF;
    if (seen.emplace((ix << 42) | (iy << 21) | iz, true).second) cloud->push_back({p.x(), p.y(), p.z()});
  }
  return cloud;
}

}  // namespace

GroundResult remove_ground(const std::vector<Eigen::Vector3f>& points, const GroundConfig& config) {
  GroundResult out;
  const auto cloud = downsample(points, config.voxel);
  if (cloud->size() >= 20) {
    pcl::SACSegmentation<pcl::PointXYZ> seg;  // seeded (12345): deterministic
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    seg.setAxis(Eigen::Vector3f::UnitZ());
    seg.setEpsAngle(config.max_slope_deg * M_PI / 180.0);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(config.distance);
    seg.setMaxIterations(config.iterations);
    seg.setInputCloud(cloud);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    seg.segment(inliers, coefficients);
    // A plane must carry a fair share of the points to be the ground, not a
    // box top or a canopy layer.
    if (coefficients.values.size() == 4 && inliers.indices.size() >= std::max<std::size_t>(10, cloud->size() / 10)) {
      Eigen::Vector4d plane(coefficients.values[0], coefficients.values[1], coefficients.values[2],
                            coefficients.values[3]);
      if (plane.z() < 0) plane = -plane;  // normal up
      plane /= plane.head<3>().norm();
      out.found = true;
      out.plane = plane;
    }
  }
  out.kept.reserve(points.size() / 2);
  for (const auto& p : points) {
    const double h = out.plane.head<3>().dot(p.cast<double>()) + out.plane.w();
    if (h >= config.band_min && h <= config.band_max) out.kept.push_back(p);
  }
  return out;
}

}  // namespace edgetrack::perception
