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
  seg.setMaxIterations(60);  // small clusters: consensus comes early
  if (model == pcl::SACMODEL_CIRCLE2D) seg.setRadiusLimits(rmin, rmax);
  seg.setInputCloud(to_cloud(pts));
  seg.segment(inliers, coefficients);
  return !inliers.indices.empty();
}

// Kasa's algebraic circle fit: least squares on x^2 + y^2 + D x + E y + F = 0.
// Closed form; fine for a half-seen trunk and for a filled blob of canopy hits
// (centre ~ the blob's centre), where a RANSAC circle finds no consensus.
bool kasa_circle(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d& centre, double& radius) {
  if (pts.size() < 3) return false;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  const Eigen::Vector2d o = pts.front();  // shift for conditioning
  for (const auto& q : pts) {
    const Eigen::Vector2d p = q - o;
    const Eigen::Vector3d row(p.x(), p.y(), 1.0);
    a += row * row.transpose();
    b -= row * p.squaredNorm();
  }
  const Eigen::Vector3d x = a.ldlt().solve(b);
  if (!x.allFinite()) return false;
  centre = o + Eigen::Vector2d(-0.5 * x(0), -0.5 * x(1));
  const double r2 = 0.25 * (x(0) * x(0) + x(1) * x(1)) - x(2);
  if (!(r2 > 0.0)) return false;
  radius = std::sqrt(r2);
  return true;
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

  // A segment (wall, box, hedge face) is long AND thin; anything else is a
  // trunk, a post or a tree's blob of hits.
  const double thin = std::sqrt(std::max(eig.eigenvalues()(0), 0.0) / std::max(eig.eigenvalues()(1), 1e-12));
  if (hi - lo <= config.trunk_max_extent || thin > config.segment_max_thickness_ratio) {
    m.kind = StructureModel::Kind::Trunk;
    const double depth_of_mean = (mean - sensor).norm();
    auto behind = [&](const Eigen::Vector2d& c) { return (c - sensor).norm() >= depth_of_mean - 0.02; };
    pcl::ModelCoefficients c;
    pcl::PointIndices in;
    // A circle from fewer than 5 points of a half-seen trunk is noise; a
    // consensus of less than half the points is not a trunk surface.
    if (cluster.size() >= 5 &&
        ransac(cluster, pcl::SACMODEL_CIRCLE2D, config.circle_threshold, config.radius_min, config.radius_max, c,
               in) &&
        c.values.size() == 3 && 2 * in.indices.size() >= cluster.size() &&
        behind(Eigen::Vector2d(c.values[0], c.values[1]))) {
      m.centre = {c.values[0], c.values[1]};
      m.radius = c.values[2];
      m.circle_fitted = true;
    } else if (Eigen::Vector2d kc; cluster.size() >= 5 && kasa_circle(cluster, kc, m.radius) &&
                                   m.radius <= config.canopy_radius_max && behind(kc) &&
                                   (kc - mean).norm() <= m.radius + 0.05) {
      // The near arc of a canopy grazed by the scan plane: its centre is the
      // trunk's (a canopy is centred on its trunk).
      m.centre = kc;
    } else {
      // Few points: the centroid pushed away from the sensor by the mean
      // depth of a half circle of the seen size.
      const double r = std::clamp(0.5 * (hi - lo), config.radius_min, config.radius_max);
      m.centre = mean + (2.0 / M_PI) * r * (mean - sensor).normalized();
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
