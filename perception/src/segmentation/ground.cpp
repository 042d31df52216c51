// RANSAC ground plane (PCL), robust to slope: the plane's normal may tilt up
// to max_slope_deg from the base z axis.
#include <cmath>
#include <unordered_set>

#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "edgetrack/perception/segmentation.hpp"

namespace edgetrack::perception {
namespace {

// One point per voxel (the first one seen): RANSAC cost without the density
// of the near field; then at most max_points of them, evenly strided (a
// VLP-16's ground rings thin to several thousand voxels, and the plane's
// inlier count needs far fewer). Deterministic.
pcl::PointCloud<pcl::PointXYZ>::Ptr downsample(const std::vector<Eigen::Vector3f>& points, double voxel,
                                               int max_points) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::unordered_set<std::int64_t> seen;  // insert() looks up before allocating: no node per duplicate
  seen.reserve(points.size());
  const double inv = 1.0 / voxel;
  for (const auto& p : points) {
    const auto ix = static_cast<std::int64_t>(std::floor(p.x() * inv)) & 0x1FFFFF;
    const auto iy = static_cast<std::int64_t>(std::floor(p.y() * inv)) & 0x1FFFFF;
    const auto iz = static_cast<std::int64_t>(std::floor(p.z() * inv)) & 0x1FFFFF;
    if (seen.insert((ix << 42) | (iy << 21) | iz).second) cloud->push_back({p.x(), p.y(), p.z()});
  }
  if (max_points > 0 && cloud->size() > static_cast<std::size_t>(max_points)) {
    const double stride = static_cast<double>(cloud->size()) / max_points;
    for (int k = 0; k < max_points; ++k) (*cloud)[static_cast<std::size_t>(k)] = (*cloud)[static_cast<std::size_t>(k * stride)];
    cloud->resize(static_cast<std::size_t>(max_points));
  }
  return cloud;
}

}  // namespace

GroundResult remove_ground(const std::vector<Eigen::Vector3f>& points, const GroundConfig& config) {
  GroundResult out;
  const auto cloud = downsample(points, config.voxel, config.max_points);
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
