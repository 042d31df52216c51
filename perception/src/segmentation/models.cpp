// A structure model per cluster: RANSAC circle (PCL) for trunks and posts,
// RANSAC line for walls, boxes and hedges; clusters made of several straight
// faces (corners) split into one segment per face by sequential RANSAC lines.
#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <unordered_map>

#include "edgetrack/perception/segmentation.hpp"

namespace edgetrack::perception {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr to_cloud(const std::vector<Eigen::Vector2d>& pts) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : pts) cloud->push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f});
  return cloud;
}

// Mean and principal axes of a point set: the one PCA behind a segment's
// direction, a cluster's extent and its thickness.
struct Spread {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  // major axis (unit)
  Eigen::Vector2d variance = Eigen::Vector2d::Zero();  // eigenvalues of the scatter, ascending
};

Spread spread(const std::vector<Eigen::Vector2d>& pts) {
  Spread out;
  if (pts.empty()) return out;
  for (const auto& p : pts) out.mean += p;
  out.mean /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) cov += (p - out.mean) * (p - out.mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  out.axis = eig.eigenvectors().col(1);
  out.variance = eig.eigenvalues();
  return out;
}

// Width / length (standard deviations across / along).
double thinness(const Spread& s) {
  return std::sqrt(std::max(s.variance(0), 0.0) / std::max(s.variance(1), 1e-12));
}

bool ransac_uncached(const std::vector<Eigen::Vector2d>& pts, int model, double threshold, double rmin, double rmax,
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

// Memo of RANSAC results by their exact input. A trunk the sensor no longer
// sees (behind a 2D LiDAR, occluded) keeps the same raw points in the map
// scan after scan, and PCL's RANSAC is seeded, so its result depends on the
// points and parameters alone: reusing it is exact, not an approximation.
// Two generations of at most kMemoSize entries each (a cheap LRU); one memo
// per thread.
class RansacMemo {
 public:
  struct Result {
    bool ok = false;
    std::vector<float> values;
    std::vector<int> indices;
    std::vector<double> circle;  // robust_kasa: centre x, y, radius (always a fit: `ok` unused)
  };
  const Result* find(const std::string& key) {
    if (auto it = current_.find(key); it != current_.end()) return &it->second;
    if (auto it = previous_.find(key); it != previous_.end()) return &store(key, std::move(it->second));
    return nullptr;
  }
  const Result& store(const std::string& key, Result r) {
    if (current_.size() >= kMemoSize) {
      previous_.swap(current_);
      current_.clear();
    }
    return current_[key] = std::move(r);
  }

 private:
  static constexpr std::size_t kMemoSize = 256;
  std::unordered_map<std::string, Result> current_, previous_;
};

// The memo's key: the parameters and the points, byte for byte.
std::string memo_key(const double (&params)[4], const std::vector<Eigen::Vector2d>& pts) {
  std::string key(sizeof params + pts.size() * sizeof(Eigen::Vector2d), '\0');
  std::memcpy(key.data(), params, sizeof params);
  if (!pts.empty()) std::memcpy(key.data() + sizeof params, pts.data(), pts.size() * sizeof(Eigen::Vector2d));
  return key;
}

RansacMemo& memo() {
  thread_local RansacMemo m;
  return m;
}

bool ransac(const std::vector<Eigen::Vector2d>& pts, int model, double threshold, double rmin, double rmax,
            pcl::ModelCoefficients& coefficients, pcl::PointIndices& inliers) {
  const double params[4] = {static_cast<double>(model), threshold, rmin, rmax};
  const std::string key = memo_key(params, pts);
  const RansacMemo::Result* r = memo().find(key);
  if (!r) {
    RansacMemo::Result fresh;
    fresh.ok = ransac_uncached(pts, model, threshold, rmin, rmax, coefficients, inliers);
    fresh.values = coefficients.values;
    fresh.indices = inliers.indices;
    memo().store(key, std::move(fresh));
    return !inliers.indices.empty();
  }
  coefficients.values = r->values;
  inliers.indices = r->indices;
  return r->ok;
}

// Kasa's algebraic circle fit: least squares on x^2 + y^2 + D x + E y + F = 0.
// Closed form; fine for a half-seen trunk and for a filled blob of canopy hits
// (centre ~ the blob's centre), where a RANSAC circle finds no consensus.
// `weights` (optional): one per point, >= 0.
bool kasa_circle(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d& centre, double& radius,
                 const std::vector<double>* weights = nullptr) {
  if (pts.size() < 3) return false;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  const Eigen::Vector2d o = pts.front();  // shift for conditioning
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d p = pts[i] - o;
    const Eigen::Vector3d row(p.x(), p.y(), 1.0);
    const double w = weights ? (*weights)[i] : 1.0;
    a += w * row * row.transpose();
    b -= w * row * p.squaredNorm();
  }
  const Eigen::Vector3d x = a.ldlt().solve(b);
  if (!x.allFinite()) return false;
  centre = o + Eigen::Vector2d(-0.5 * x(0), -0.5 * x(1));
  const double r2 = 0.25 * (x(0) * x(0) + x(1) * x(1)) - x(2);
  if (!(r2 > 0.0)) return false;
  radius = std::sqrt(r2);
  return true;
}

// Kasa's fit reweighted by Tukey's biweight of each point's distance off the
// circle, the scale 1.4826 x its median (no less than `min_scale`), cut at 3
// scales. A canopy disc cut by the scan plane is a ring of hits around its
// trunk; a weed beside it merged into the cluster lies off that ring and
// pulled the plain fit's centre by up to 10 cm (rows-straight). Starts from
// and falls back to the plain fit (`plain_centre`, `plain_radius`: the
// caller's kasa_circle of the same points).
void robust_kasa_uncached(const std::vector<Eigen::Vector2d>& pts, int iterations, double min_scale,
                          const Eigen::Vector2d& plain_centre, double plain_radius,
                          Eigen::Vector2d& centre, double& radius) {
  centre = plain_centre;
  radius = plain_radius;
  std::vector<double> w(pts.size()), res(pts.size()), abs_res(pts.size());
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      res[i] = (pts[i] - centre).norm() - radius;
      abs_res[i] = std::abs(res[i]);
    }
    const auto mid = abs_res.begin() + static_cast<std::ptrdiff_t>(abs_res.size() / 2);
    std::nth_element(abs_res.begin(), mid, abs_res.end());
    const double cut = 3.0 * std::max(min_scale, 1.4826 * *mid);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double u = res[i] / cut;
      w[i] = std::abs(u) < 1.0 ? (1.0 - u * u) * (1.0 - u * u) : 0.0;
    }
    Eigen::Vector2d c;
    double r = 0.0;
    if (!kasa_circle(pts, c, r, &w)) break;  // too few weighted points: keep the last fit
    centre = c;
    radius = r;
  }
}

// Memoised like the RANSAC fits (a blob behind the robot keeps its points
// scan after scan): exact reuse, not an approximation. The circle it starts
// from is part of the key: it depends on more than the points (the rim, the
// height slices, the sensor through the canopy test).
void robust_kasa_circle(const std::vector<Eigen::Vector2d>& pts, int iterations, double min_scale,
                        const Eigen::Vector2d& plain_centre, double plain_radius,
                        Eigen::Vector2d& centre, double& radius) {
  const double params[4] = {-1.0, static_cast<double>(iterations), min_scale, 0.0};
  std::string key = memo_key(params, pts);
  const double start[3] = {plain_centre.x(), plain_centre.y(), plain_radius};
  key.append(reinterpret_cast<const char*>(start), sizeof start);
  const RansacMemo::Result* r = memo().find(key);
  if (!r) {
    RansacMemo::Result fresh;
    robust_kasa_uncached(pts, iterations, min_scale, plain_centre, plain_radius, centre, radius);
    fresh.circle = {centre.x(), centre.y(), radius};
    r = &memo().store(key, std::move(fresh));
  }
  centre = {r->circle[0], r->circle[1]};
  radius = r->circle[2];
}

// Edge points every `step` m from a to b: a long wall does not outweigh a
// short box in the curve fit by its point count.
StructureModel segment_model(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int support, double step) {
  StructureModel m;
  m.kind = StructureModel::Kind::Segment;
  m.support = support;
  m.a = a;
  m.b = b;
  m.centre = 0.5 * (a + b);
  const int n = std::max(2, static_cast<int>(std::ceil((b - a).norm() / step)) + 1);
  for (int i = 0; i < n; ++i) m.edge_points.push_back(a + (b - a) * (i / double(n - 1)));
  return m;
}

// A straight run of points: the least-squares line through them (PCA) and
// its extent.
struct Face {
  Eigen::Vector2d a, b;
  int support = 0;
};

// sp: spread(pts), passed in where the caller has it already.
Face face_of(const std::vector<Eigen::Vector2d>& pts, const Spread& sp) {
  const Eigen::Vector2d& mean = sp.mean;
  const Eigen::Vector2d& dir = sp.axis;
  double lo = 1e18, hi = -1e18;
  for (const auto& p : pts) {
    lo = std::min(lo, (p - mean).dot(dir));
    hi = std::max(hi, (p - mean).dot(dir));
  }
  return {mean + lo * dir, mean + hi * dir, static_cast<int>(pts.size())};
}

// Two faces meeting at a corner (both ends near the intersection of their
// lines, the lines more than 30 deg apart) get the corner as their common end.
void snap_corners(std::vector<Face>& faces, double reach) {
  for (std::size_t i = 0; i < faces.size(); ++i) {
    for (std::size_t j = i + 1; j < faces.size(); ++j) {
      const Eigen::Vector2d di = (faces[i].b - faces[i].a).normalized(), dj = (faces[j].b - faces[j].a).normalized();
      const double cross = di.x() * dj.y() - di.y() * dj.x();
      if (std::abs(cross) < std::sin(M_PI / 6.0)) continue;
      const Eigen::Vector2d w = faces[j].a - faces[i].a;
      const Eigen::Vector2d x = faces[i].a + di * ((w.x() * dj.y() - w.y() * dj.x()) / cross);
      Eigen::Vector2d* ei = (faces[i].a - x).norm() < (faces[i].b - x).norm() ? &faces[i].a : &faces[i].b;
      Eigen::Vector2d* ej = (faces[j].a - x).norm() < (faces[j].b - x).norm() ? &faces[j].a : &faces[j].b;
      if ((*ei - x).norm() <= reach && (*ej - x).norm() <= reach) *ei = *ej = x;
    }
  }
}

// Sequential RANSAC: the line with the most inliers among the points left,
// its longest run without a gap, removed; again. Empty when fewer than two
// faces come out or they leave too many points unexplained (not made of
// straight faces: a canopy, a trunk with a branch).
std::vector<Face> split_faces(const std::vector<Eigen::Vector2d>& cluster, const ModelConfig& c) {
  std::vector<std::size_t> rest(cluster.size());
  std::iota(rest.begin(), rest.end(), std::size_t{0});
  std::vector<Face> faces;
  std::size_t explained = 0;
  std::vector<Eigen::Vector2d> pts;
  while (static_cast<int>(faces.size()) < c.split_max_segments && rest.size() >= 5) {
    pts.clear();
    for (std::size_t i : rest) pts.push_back(cluster[i]);
    pcl::ModelCoefficients co;
    pcl::PointIndices in;
    if (!ransac(pts, pcl::SACMODEL_LINE, c.line_threshold, 0, 0, co, in) || co.values.size() != 6) break;
    const Eigen::Vector2d origin(co.values[0], co.values[1]);
    const Eigen::Vector2d dir = Eigen::Vector2d(co.values[3], co.values[4]).normalized();
    std::vector<std::pair<double, int>> along;
    for (int k : in.indices) along.emplace_back((pts[static_cast<std::size_t>(k)] - origin).dot(dir), k);
    std::sort(along.begin(), along.end());
    std::size_t best0 = 0, best1 = 0, start = 0;  // longest run [best0, best1]
    for (std::size_t k = 1; k <= along.size(); ++k) {
      if (k == along.size() || along[k].first - along[k - 1].first > c.split_max_gap) {
        if (along[k - 1].first - along[start].first > along[best1].first - along[best0].first) {
          best0 = start;
          best1 = k - 1;
        }
        start = k;
      }
    }
    if (along.empty() || along[best1].first - along[best0].first < c.split_min_length) break;
    std::vector<Eigen::Vector2d> run;
    std::vector<bool> used(pts.size(), false);
    for (std::size_t k = best0; k <= best1; ++k) {
      const auto idx = static_cast<std::size_t>(along[k].second);
      run.push_back(pts[idx]);
      used[idx] = true;
    }
    faces.push_back(face_of(run, spread(run)));
    explained += run.size();
    std::vector<std::size_t> left;
    for (std::size_t k = 0; k < rest.size(); ++k) {
      if (!used[k]) left.push_back(rest[k]);
    }
    rest.swap(left);
  }
  if (faces.size() < 2 || static_cast<double>(explained) < c.split_min_explained * static_cast<double>(cluster.size())) {
    return {};
  }
  snap_corners(faces, c.split_max_gap + c.line_threshold);
  return faces;
}

// Kasa's circle through the canopy's rim: the outermost point (from
// `centre`) of each `bin_deg` sector, refitted about the new centre once
// more. A uniform outward bias of the outermost points (range noise) only
// inflates the radius; the centre stays. false (centre, radius untouched):
// fewer than 5 sectors hold points, or a fit failed.
bool rim_circle(const std::vector<Eigen::Vector2d>& pts, double bin_deg, Eigen::Vector2d& centre,
                double& radius) {
  // At most 3600 sectors: a tiny width must not allocate without bound.
  const int sectors = static_cast<int>(std::clamp(std::ceil(360.0 / bin_deg), 1.0, 3600.0));
  std::vector<int> outermost(static_cast<std::size_t>(sectors));
  std::vector<double> reach(static_cast<std::size_t>(sectors));
  std::vector<Eigen::Vector2d> rim;
  Eigen::Vector2d c = centre;
  double r = radius;
  for (int round = 0; round < 2; ++round) {
    std::fill(outermost.begin(), outermost.end(), -1);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector2d v = pts[i] - c;
      const double turn = (std::atan2(v.y(), v.x()) + M_PI) / (2.0 * M_PI);  // [0, 1]
      const auto k =
          static_cast<std::size_t>(std::clamp(static_cast<int>(turn * sectors), 0, sectors - 1));
      const double d = v.norm();
      if (outermost[k] < 0 || d > reach[k]) {
        outermost[k] = static_cast<int>(i);
        reach[k] = d;
      }
    }
    rim.clear();
    for (int i : outermost) {
      if (i >= 0) rim.push_back(pts[static_cast<std::size_t>(i)]);
    }
    if (rim.size() < 5 || !kasa_circle(rim, c, r)) return false;
  }
  centre = c;
  radius = r;
  return true;
}

// Kasa's fit of circles that share one centre, one radius per height slice
// (x^2 + y^2 + D x + E y + F_k = 0): a canopy is a body of revolution round
// its trunk, so a 3D band's sections of different radii still agree on the
// centre. Each slice's F_k is eliminated by centring its x, y and x^2 + y^2
// on the slice's means, which leaves a 2x2 system for D, E. Slices with
// fewer than 3 points are left out. `radius`: the widest slice's.
bool concentric_kasa(const std::vector<Eigen::Vector2d>& pts, const std::vector<int>& slice,
                     const std::vector<int>& use, Eigen::Vector2d& centre, double& radius) {
  struct Mean {
    int n = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();  // x, y, x^2 + y^2
  };
  if (use.size() < 3) return false;
  const Eigen::Vector2d o = pts[static_cast<std::size_t>(use.front())];  // shift for conditioning
  std::map<int, Mean> means;
  auto row = [&](int i) {
    const Eigen::Vector2d p = pts[static_cast<std::size_t>(i)] - o;
    return Eigen::Vector3d(p.x(), p.y(), p.squaredNorm());
  };
  for (int i : use) {
    Mean& m = means[slice[static_cast<std::size_t>(i)]];
    ++m.n;
    m.sum += row(i);
  }
  Eigen::Matrix2d a = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  int used = 0;
  for (int i : use) {
    const Mean& m = means[slice[static_cast<std::size_t>(i)]];
    if (m.n < 3) continue;
    const Eigen::Vector3d d = row(i) - m.sum / m.n;
    a += d.head<2>() * d.head<2>().transpose();
    b -= d.head<2>() * d.z();
    ++used;
  }
  if (used < 3 || !(a.determinant() > 1e-12 * std::max(1.0, a.trace() * a.trace()))) return false;
  const Eigen::Vector2d de = a.ldlt().solve(b);
  if (!de.allFinite()) return false;
  const Eigen::Vector2d c = -0.5 * de;
  double r2 = 0.0;
  for (const auto& [k, m] : means) {
    if (m.n < 3) continue;
    const Eigen::Vector3d mu = m.sum / m.n;
    r2 = std::max(r2, c.squaredNorm() + mu.z() + de.dot(mu.head<2>()));
  }
  if (!(r2 > 0.0)) return false;
  centre = o + c;
  radius = std::sqrt(r2);
  return true;
}

// concentric_kasa with the points sliced every `slice_height` m of height.
// (Through each slice's rim instead, as rim_circle does for one slice, was
// measured no better, and the 3D tracker has the rim off: session 17.)
bool concentric_canopy(const std::vector<Eigen::Vector2d>& pts, const std::vector<double>& heights,
                       double slice_height, Eigen::Vector2d& centre, double& radius) {
  // A slice index must fit an int: no NaN height, no vanishing slice.
  if (heights.size() != pts.size() || !(slice_height >= 1e-3)) return false;
  for (double z : heights) {
    if (!(std::abs(z) <= 1e3)) return false;
  }
  std::vector<int> slice(pts.size()), all(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    slice[i] = static_cast<int>(std::floor(heights[i] / slice_height));
    all[i] = static_cast<int>(i);
  }
  return concentric_kasa(pts, slice, all, centre, radius);
}

// sp: spread(cluster), cluster not empty.
StructureModel fit_with_spread(const std::vector<Eigen::Vector2d>& cluster, const Spread& sp,
                               const Eigen::Vector2d& sensor, const ModelConfig& config,
                               const std::vector<double>* heights) {
  StructureModel m;
  m.support = static_cast<int>(cluster.size());
  const Eigen::Vector2d& mean = sp.mean;
  const Eigen::Vector2d& axis = sp.axis;
  double lo = 0.0, hi = 0.0;
  for (const auto& p : cluster) {
    const double t = (p - mean).dot(axis);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }

  // A segment (wall, box, hedge face) is long AND thin, and straight: the
  // near faces of canopies merged into one cluster are long and thin too,
  // but a line explains few of their points, and their edge is the trunks
  // behind them, not the face. Anything else is a trunk, a post or a
  // tree's blob of hits.
  bool segment =
      hi - lo > config.trunk_max_extent && thinness(sp) <= config.segment_max_thickness_ratio;
  pcl::ModelCoefficients line;
  pcl::PointIndices line_in;
  bool line_ok = false;
  if (segment) {
    line_ok = ransac(cluster, pcl::SACMODEL_LINE, config.line_threshold, 0, 0, line, line_in) &&
              line.values.size() == 6;
    const double explained = line_ok ? static_cast<double>(line_in.indices.size()) : 0.0;
    segment = explained >= config.segment_min_inliers * static_cast<double>(cluster.size());
  }
  if (!segment) {
    m.kind = StructureModel::Kind::Trunk;
    const double depth_of_mean = (mean - sensor).norm();
    auto behind = [&](const Eigen::Vector2d& c) { return (c - sensor).norm() >= depth_of_mean - 0.02; };
    // A canopy's circle: not too large, behind the hits, and around them.
    auto canopy = [&](const Eigen::Vector2d& c, double r) {
      return r <= config.canopy_radius_max && behind(c) && (c - mean).norm() <= r + 0.05;
    };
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
    } else if (Eigen::Vector2d kc;
               cluster.size() >= 5 && kasa_circle(cluster, kc, m.radius) && canopy(kc, m.radius)) {
      // The near arc of a canopy grazed by the scan plane: its centre is the
      // trunk's (a canopy is centred on its trunk), best seen on its rim.
      // Refitted: in 3D through height slices sharing the centre, else
      // through the blob's rim.
      Eigen::Vector2d rim_c = kc;
      double rim_r = m.radius;
      const bool refitted =
          heights && config.canopy_slice_3d > 0.0
              ? concentric_canopy(cluster, *heights, config.canopy_slice_3d, rim_c, rim_r)
              : config.canopy_envelope_bin_deg > 0.0 &&
                    m.radius >= config.canopy_envelope_min_radius &&
                    rim_circle(cluster, config.canopy_envelope_bin_deg, rim_c, rim_r);
      if (refitted && canopy(rim_c, rim_r)) {
        kc = rim_c;
        m.radius = rim_r;
      }
      m.centre = kc;
      Eigen::Vector2d rc;
      double rr = 0.0;
      if (config.canopy_robust_iterations > 0 && m.radius <= config.canopy_robust_max_radius) {
        robust_kasa_circle(cluster, config.canopy_robust_iterations, config.circle_threshold, kc,
                           m.radius, rc, rr);
        if (canopy(rc, rr)) {
          m.centre = rc;
          m.radius = rr;
        }
      }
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
  Eigen::Vector2d origin = mean, dir = axis;
  if (line_ok) {
    origin = {line.values[0], line.values[1]};
    dir = Eigen::Vector2d(line.values[3], line.values[4]).normalized();
  }
  lo = 1e9;
  hi = -1e9;
  for (const auto& p : cluster) {
    const double t = (p - origin).dot(dir);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  return segment_model(origin + lo * dir, origin + hi * dir, m.support, config.segment_sample);
}

}  // namespace

std::vector<StructureModel> fit_structures(const std::vector<Eigen::Vector2d>& cluster,
                                           const Eigen::Vector2d& sensor, const ModelConfig& config,
                                           const std::vector<double>* heights) {
  if (cluster.empty()) return {StructureModel{}};
  const Spread sp = spread(cluster);  // one PCA for the split test and the model
  // Only clusters too thick for one segment: a thin one (a wall, a hedge
  // face) keeps its one segment, so vegetation is not cut into faces.
  if (config.split_max_segments >= 2 && cluster.size() >= 10) {
    const Face whole = face_of(cluster, sp);
    if ((whole.b - whole.a).norm() > config.trunk_max_extent && thinness(sp) > config.segment_max_thickness_ratio) {
      const std::vector<Face> faces = split_faces(cluster, config);
      if (!faces.empty()) {
        std::vector<StructureModel> out;
        for (const Face& f : faces) out.push_back(segment_model(f.a, f.b, f.support, config.segment_sample));
        return out;
      }
    }
  }
  return {fit_with_spread(cluster, sp, sensor, config, heights)};
}

StructureModel fit_structure(const std::vector<Eigen::Vector2d>& cluster, const Eigen::Vector2d& sensor,
                             const ModelConfig& config) {
  if (cluster.empty()) return {};
  return fit_with_spread(cluster, spread(cluster), sensor, config, nullptr);
}

}  // namespace edgetrack::perception
