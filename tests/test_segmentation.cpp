// Segmentation stages on point sets with known answers.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "edgetrack/perception/segmentation.hpp"

namespace ep = edgetrack::perception;

namespace {

// The near half of a trunk of radius r at c, seen from `sensor`, with noise.
std::vector<Eigen::Vector2d> half_trunk(const Eigen::Vector2d& c, double r, const Eigen::Vector2d& sensor,
                                        double sigma, int n, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  const Eigen::Vector2d to = (sensor - c).normalized();
  const double base = std::atan2(to.y(), to.x());
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < n; ++i) {
    const double a = base - 1.3 + 2.6 * i / (n - 1);
    pts.push_back(c + (r + noise(rng)) * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return pts;
}

}  // namespace

TEST(Models, CircleRecoversTheTrunkCentreNotTheCentroid) {
  std::mt19937 rng(3);
  const Eigen::Vector2d sensor(0, 0), c(3.0, -1.5);
  const auto pts = half_trunk(c, 0.12, sensor, 0.005, 30, rng);
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& p : pts) centroid += p;
  centroid /= static_cast<double>(pts.size());
  ASSERT_GT((centroid - c).norm(), 0.05);  // the centroid is biased by ~2r/pi
  const auto m = ep::fit_structure(pts, sensor);
  EXPECT_EQ(m.kind, ep::StructureModel::Kind::Trunk);
  EXPECT_TRUE(m.circle_fitted);
  EXPECT_LT((m.centre - c).norm(), 0.02);
  EXPECT_NEAR(m.radius, 0.12, 0.02);
}

TEST(Models, FewPointsFallBackToAPushedBackCentroid) {
  std::mt19937 rng(4);
  const Eigen::Vector2d sensor(0, 0), c(2.0, 1.0);
  const auto pts = half_trunk(c, 0.1, sensor, 0.0, 3, rng);
  const auto m = ep::fit_structure(pts, sensor);
  EXPECT_FALSE(m.circle_fitted);
  EXPECT_LT((m.centre - c).norm(), 0.06);
}

TEST(Models, WallIsASegmentWithEvenEdgePoints) {
  std::vector<Eigen::Vector2d> pts;
  for (double x = 0; x <= 5.0; x += 0.01) pts.emplace_back(x, 1.0 + 0.002 * std::sin(40 * x));
  const auto m = ep::fit_structure(pts, Eigen::Vector2d(2.5, 0.0));
  EXPECT_EQ(m.kind, ep::StructureModel::Kind::Segment);
  EXPECT_NEAR(m.a.y(), 1.0, 0.01);
  EXPECT_NEAR(std::abs(m.b.x() - m.a.x()), 5.0, 0.02);
  EXPECT_GE(m.edge_points.size(), 30u);
  for (const auto& p : m.edge_points) EXPECT_NEAR(p.y(), 1.0, 0.01);
}

TEST(Clusters, SeparatesTrunksAndKeepsThemWhole) {
  std::mt19937 rng(5);
  std::vector<Eigen::Vector2d> pts;
  for (int k = 0; k < 6; ++k) {
    const auto t = half_trunk({2.0 * k, -1.5}, 0.1, {2.0 * k, 0.0}, 0.005, 12, rng);
    pts.insert(pts.end(), t.begin(), t.end());
  }
  pts.emplace_back(50.0, 50.0);  // lone outlier: below min_points
  const auto clusters = ep::euclidean_clusters(pts);
  ASSERT_EQ(clusters.size(), 6u);
  for (const auto& c : clusters) EXPECT_EQ(c.size(), 12u);
  EXPECT_TRUE(ep::euclidean_clusters({}).empty());
}

// The clusters are the connected components of the "within tolerance"
// graph: checked against a brute-force union-find on random scatter (the
// grid search behind PCL's clustering must find every neighbour, also
// across cell borders and at negative coordinates).
TEST(Clusters, AreTheComponentsOfTheToleranceGraph) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 400; ++i) pts.emplace_back(u(rng), u(rng));
  pts.emplace_back(1e7, -1e7);  // far away: its own component
  ep::ClusterConfig c;
  c.min_points = 1;
  std::vector<int> parent(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) parent[i] = static_cast<int>(i);
  auto root = [&](int i) {
    while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)];
    return i;
  };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (std::size_t j = i + 1; j < pts.size(); ++j) {
      if ((pts[i] - pts[j]).norm() <= c.tolerance) parent[static_cast<std::size_t>(root(static_cast<int>(i)))] = root(static_cast<int>(j));
    }
  }
  std::vector<std::vector<int>> expected(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) expected[static_cast<std::size_t>(root(static_cast<int>(i)))].push_back(static_cast<int>(i));
  expected.erase(std::remove_if(expected.begin(), expected.end(), [](const auto& v) { return v.empty(); }), expected.end());
  auto got = ep::euclidean_clusters(pts, c);
  std::sort(expected.begin(), expected.end());
  std::sort(got.begin(), got.end());
  EXPECT_GT(expected.size(), 5u);  // the scatter is neither one blob nor dust
  EXPECT_EQ(got, expected);
  c.kd_tree = true;  // PCL's kd-tree: the same clusters
  auto kd = ep::euclidean_clusters(pts, c);
  std::sort(kd.begin(), kd.end());
  EXPECT_EQ(kd, expected);
}

// The models reuse RANSAC results for an input seen before: the same input
// gives the same model, and a slightly different one is fitted afresh.
TEST(Models, RepeatedInputGivesTheSameModel) {
  std::mt19937 rng(3);
  const Eigen::Vector2d sensor(0.0, 0.0);
  auto pts = half_trunk({0.0, 2.0}, 0.12, sensor, 0.004, 40, rng);
  const auto a = ep::fit_structure(pts, sensor);
  const auto b = ep::fit_structure(pts, sensor);
  ASSERT_TRUE(a.circle_fitted);
  EXPECT_EQ(a.centre, b.centre);
  EXPECT_EQ(a.radius, b.radius);
  for (auto& p : pts) p += Eigen::Vector2d(0.5, 0.0);  // the same trunk 0.5 m further right
  const auto c = ep::fit_structure(pts, sensor);
  EXPECT_NEAR(c.centre.x(), a.centre.x() + 0.5, 1e-3);
  EXPECT_NEAR(c.centre.y(), a.centre.y(), 1e-3);
}

TEST(Ground, RemovesASlopedPlaneAndKeepsTheTrunkBand) {
  std::mt19937 rng(6);
  std::normal_distribution<double> n(0.0, 0.02);
  const double slope = std::tan(10.0 * M_PI / 180.0);
  std::vector<Eigen::Vector3f> pts;
  for (double x = -5; x < 15; x += 0.1) {
    for (double y = -6; y < 6; y += 0.2) {
      pts.emplace_back(x, y, -0.8 + slope * x + n(rng));  // ground, sensor 0.8 m up
    }
  }
  int trunk_points = 0;
  const ep::GroundConfig band;
  for (double z = 0.0; z < 3.0; z += 0.05) {  // a trunk at (6, -1.5), 3 m tall
    const double g = -0.8 + slope * 6.0;
    pts.emplace_back(6.0f, -1.5f, static_cast<float>(g + z));
    trunk_points += (z >= band.band_min && z <= band.band_max);
  }
  const auto r = ep::remove_ground(pts);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(std::acos(r.plane.z()), 10.0 * M_PI / 180.0, 0.01);
  int kept_trunk = 0, kept_ground = 0;
  for (const auto& p : r.kept) {
    if (std::abs(p.x() - 6.0f) < 1e-3 && std::abs(p.y() + 1.5f) < 1e-3) {
      ++kept_trunk;
    } else {
      ++kept_ground;
    }
  }
  EXPECT_GE(kept_trunk, trunk_points - 1);
  EXPECT_LE(kept_ground, 5);  // 2 cm noise never reaches the band
}

TEST(Ground, NoPlaneKeepsPointsByHeight) {
  std::vector<Eigen::Vector3f> pts = {{1, 0, 0.5f}, {2, 0, 3.0f}};
  const auto r = ep::remove_ground(pts);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.kept.size(), 1u);
}

namespace {

// Points every `step` m from a to b, with a small deterministic ripple.
void add_face(std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step,
              std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.005);
  const Eigen::Vector2d d = (b - a).normalized(), n(-d.y(), d.x());
  for (double t = 0.0; t <= (b - a).norm(); t += step) pts.push_back(a + t * d + noise(rng) * n);
}

}  // namespace

// A box's face along the path and its side: one L-shaped cluster, too thick
// for one segment. It must come out as two segments meeting at the corner.
TEST(Models, LShapedClusterSplitsIntoTwoSegmentsAtTheCorner) {
  std::mt19937 rng(7);
  std::vector<Eigen::Vector2d> pts;
  add_face(pts, {6.0, -1.0}, {10.0, -1.0}, 0.02, rng);   // face along the path
  add_face(pts, {10.0, -1.0}, {10.0, -3.5}, 0.02, rng);  // the side, round the corner
  std::shuffle(pts.begin(), pts.end(), rng);             // map points have no order
  ASSERT_EQ(ep::fit_structure(pts, {8.0, 0.0}).kind, ep::StructureModel::Kind::Trunk);  // the old answer
  const auto models = ep::fit_structures(pts, {8.0, 0.0});
  ASSERT_EQ(models.size(), 2u);
  auto has_ends = [](const ep::StructureModel& m, const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    return ((m.a - p).norm() < 0.03 && (m.b - q).norm() < 0.03) || ((m.a - q).norm() < 0.03 && (m.b - p).norm() < 0.03);
  };
  int along = 0, side = 0;
  for (const auto& m : models) {
    EXPECT_EQ(m.kind, ep::StructureModel::Kind::Segment);
    along += has_ends(m, {6.0, -1.0}, {10.0, -1.0});
    side += has_ends(m, {10.0, -1.0}, {10.0, -3.5});
    for (const auto& p : m.edge_points) EXPECT_LT(std::min(std::abs(p.y() + 1.0), std::abs(p.x() - 10.0)), 0.01);
  }
  EXPECT_EQ(along, 1);
  EXPECT_EQ(side, 1);
}

TEST(Models, UShapedBlockGivesThreeSegments) {
  std::mt19937 rng(8);
  std::vector<Eigen::Vector2d> pts;
  add_face(pts, {6.0, -4.4}, {6.0, -1.0}, 0.03, rng);
  add_face(pts, {6.0, -1.0}, {10.4, -1.0}, 0.03, rng);
  add_face(pts, {10.4, -1.0}, {10.4, -4.4}, 0.03, rng);
  const auto models = ep::fit_structures(pts, {8.0, 0.0});
  ASSERT_EQ(models.size(), 3u);
  double total = 0.0;
  for (const auto& m : models) total += (m.b - m.a).norm();
  EXPECT_NEAR(total, 3.4 + 4.4 + 3.4, 0.05);
}

// What must not be split: a straight wall stays one segment, a filled blob of
// canopy hits stays a trunk.
TEST(Models, StraightWallAndCanopyBlobAreNotSplit) {
  std::mt19937 rng(9);
  std::vector<Eigen::Vector2d> wall;
  add_face(wall, {0.0, 1.0}, {5.0, 1.0}, 0.01, rng);
  const auto w = ep::fit_structures(wall, {2.5, 0.0});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].kind, ep::StructureModel::Kind::Segment);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector2d> blob;
  while (blob.size() < 300) {
    const Eigen::Vector2d q(u(rng), u(rng));
    if (q.norm() <= 1.0) blob.push_back(Eigen::Vector2d(4.0, 2.0) + 0.8 * q);
  }
  const auto b = ep::fit_structures(blob, {0.0, 0.0});
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].kind, ep::StructureModel::Kind::Trunk);
}

// A 4 cm shelf leg fills one voxel column: kept only when solidly supported
// (raw points behind the column) and the post rule is on.
TEST(Clusters, SmallClusterIsAPostOnlyWithEnoughSupport) {
  const std::vector<Eigen::Vector2d> pts = {{1.0, 1.0}, {3.0, 1.0}, {3.05, 1.02}, {5.0, 0.0}, {5.1, 0.0}, {5.2, 0.0}};
  const std::vector<int> support = {8, 1, 2, 1, 1, 1};
  ep::ClusterConfig off;
  EXPECT_EQ(ep::euclidean_clusters(pts, off, &support).size(), 1u);  // only the 3-column cluster
  ep::ClusterConfig on;
  on.post_min_support = 8;
  const auto c = ep::euclidean_clusters(pts, on, &support);
  ASSERT_EQ(c.size(), 2u);  // + the leg at (1, 1); the stray pair at x = 3 holds 3 raw points
  bool leg = false;
  for (const auto& k : c) leg = leg || (k.size() == 1 && k[0] == 0);
  EXPECT_TRUE(leg);
}

// rows-straight's canopy discs (0.2 m at the scan plane) are rings of hits
// round their trunk, seen from all sides as the robot passes; a weed between
// the row and the robot merges into the cluster. No circle holds half the
// points, so the Kasa path gives the centre: plainly fitted, the weed pulls it
// 4 cm towards the robot (up to 10 cm measured on the suite); the
// Tukey-reweighted fit gives the weed no weight. (A weed holding a fifth of
// the points or more is absorbed by the first fit and keeps its pull.)
TEST(Models, WeedMergedIntoACanopyRingDoesNotPullItsCentre) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector2d c(5.0, 1.5), sensor(3.0, 0.0), weed(5.0, 1.14);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 110; ++i) {  // a ring 0.17-0.26 m from the trunk centre
    const double a = 2.0 * M_PI * u(rng), r = 0.17 + 0.09 * u(rng);
    pts.push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  for (int i = 0; i < 15; ++i) {  // a weed 0.36 m from it, 0.1 m across
    const double a = 2.0 * M_PI * u(rng), r = 0.05 * std::sqrt(u(rng));
    pts.push_back(weed + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  ep::ModelConfig plain, robust;
  plain.canopy_robust_iterations = 0;
  robust.canopy_robust_iterations = 5;
  // The Kasa fits alone: the rim's refit (on by default) is the next test's.
  plain.canopy_envelope_bin_deg = robust.canopy_envelope_bin_deg = 0.0;
  const auto before = ep::fit_structure(pts, sensor, plain);
  ASSERT_EQ(before.kind, ep::StructureModel::Kind::Trunk);
  ASSERT_FALSE(before.circle_fitted);
  ASSERT_GT((before.centre - c).norm(), 0.03);  // the weed's pull this test is about (4 cm)
  const auto m = ep::fit_structure(pts, sensor, robust);
  EXPECT_EQ(m.kind, ep::StructureModel::Kind::Trunk);
  EXPECT_FALSE(m.circle_fitted);
  EXPECT_LT((m.centre - c).norm(), 0.01);
  EXPECT_NEAR(m.radius, 0.2, 0.04);
  // Without the weed both fits agree: the reweighting only removes outliers.
  pts.resize(110);
  EXPECT_LT((ep::fit_structure(pts, sensor, robust).centre - ep::fit_structure(pts, sensor, plain).centre).norm(), 0.01);
}

// A dense canopy disc (radius 0.7 m at the scan plane) seen by a robot
// driving past 1.5 m from its rim: every beam enters the canopy and stops a
// random depth inside (mean free path 0.25 m), so the hits are a crescent
// on the robot's side, thicker than the rim. A circle through the crescent
// comes out too small and too near the robot (foliage-2d's canopies: radius
// 0.55 m for 0.69, centres 8-11 cm towards the robot); through the
// outermost hit of each 20-degree sector, the rim, it does not.
TEST(Models, CanopyCircleIsFittedThroughItsRimNotTheCrescentOfHits) {
  std::mt19937 rng(5);
  std::exponential_distribution<double> depth(1.0 / 0.25);
  std::normal_distribution<double> noise(0.0, 0.01);
  const Eigen::Vector2d c(5.0, 2.2);
  const double radius = 0.7;
  std::vector<Eigen::Vector2d> pts;
  for (double sx = -1.0; sx <= 11.0; sx += 0.25) {  // the robot's path along y = 0
    const Eigen::Vector2d sensor(sx, 0.0);
    const Eigen::Vector2d to = c - sensor;
    const double half = std::asin(radius / to.norm()), base = std::atan2(to.y(), to.x());
    for (double a = base - half; a <= base + half; a += 0.01) {
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      // Entry and exit of the ray through the disc.
      const double along = to.dot(dir), off2 = to.squaredNorm() - along * along;
      if (off2 >= radius * radius) continue;
      const double chord = std::sqrt(radius * radius - off2);
      const double d = std::min(depth(rng), 2.0 * chord);
      pts.push_back(sensor + (along - chord + d + noise(rng)) * dir);
    }
  }
  ASSERT_GT(pts.size(), 500u);
  const Eigen::Vector2d sensor(5.0, 0.0);
  ep::ModelConfig crescent, rim;
  crescent.canopy_envelope_bin_deg = 0.0;
  rim.canopy_envelope_bin_deg = 20.0;
  rim.canopy_envelope_min_radius = 0.3;  // the crescent's first circle (0.56 m) is larger
  const auto before = ep::fit_structure(pts, sensor, crescent);
  ASSERT_EQ(before.kind, ep::StructureModel::Kind::Trunk);
  ASSERT_FALSE(before.circle_fitted);
  // The bias this test is about: 3.6 cm towards the robot.
  EXPECT_GT(c.y() - before.centre.y(), 0.025);
  EXPECT_LT(before.radius, 0.62);
  const auto m = ep::fit_structure(pts, sensor, rim);
  ASSERT_EQ(m.kind, ep::StructureModel::Kind::Trunk);
  EXPECT_FALSE(m.circle_fitted);
  EXPECT_LT((m.centre - c).norm(), 0.01);
  EXPECT_NEAR(m.radius, radius, 0.03);
}

// Canopies merged into one cluster (foliage-2d: 1.5 m apart, sections of
// 0.55-0.83 m at the scan height) show a long, thin, wavy near face. As a
// segment its edge points lay on that face, a canopy's radius towards the
// robot; a line explains few of its points, so it is a blob now
// (model.segment_min_inliers), centred behind the face. A wall as noisy as
// a scan stays a segment.
TEST(Models, MergedCanopiesAreNoSegmentButAWallIs) {
  std::mt19937 rng(3);
  std::exponential_distribution<double> depth(1.0 / 0.1);
  std::normal_distribution<double> noise(0.0, 0.01);
  const double row = 2.2, radius = 0.7;
  std::vector<Eigen::Vector2d> canopies, wall;
  for (double tree : {3.5, 5.0, 6.5}) {
    // The near side of each disc, facing the robot's path along y = 0.
    for (double a = -0.5 * M_PI - 1.0; a <= -0.5 * M_PI + 1.0; a += 0.01) {
      const double r = radius - depth(rng) + noise(rng);
      canopies.emplace_back(tree + r * std::cos(a), row + r * std::sin(a));
    }
  }
  for (double x = 3.0; x <= 7.0; x += 0.01) wall.emplace_back(x, row + noise(rng));
  const Eigen::Vector2d sensor(5.0, 0.0);
  ep::ModelConfig any_face;
  any_face.segment_min_inliers = 0.0;
  const auto face = ep::fit_structures(canopies, sensor, any_face);
  ASSERT_EQ(face.size(), 1u);
  ASSERT_EQ(face[0].kind, ep::StructureModel::Kind::Segment) << "the case: a long thin cluster";
  double mean_y = 0.0;
  for (const auto& p : face[0].edge_points)
    mean_y += p.y() / static_cast<double>(face[0].edge_points.size());
  const auto blob = ep::fit_structures(canopies, sensor);
  // Measured: the face's edge points 0.59 m towards the robot; the blob's
  // centre (the centroid pushed back: no circle round three arcs) 0.31 m.
  EXPECT_GT(row - mean_y, 0.4);
  ASSERT_EQ(blob.size(), 1u);
  EXPECT_EQ(blob[0].kind, ep::StructureModel::Kind::Trunk);
  EXPECT_LT(row - blob[0].centre.y(), row - mean_y - 0.2);
  const auto w = ep::fit_structures(wall, sensor);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].kind, ep::StructureModel::Kind::Segment);
}

// A 3D band holds a canopy's base: horizontal sections whose radius grows
// with height (arc-3d's canopy: 0.25 m at 0.6 m, 0.53 m at 0.8 m), each seen
// on its near side. Stacked into one 2D blob they are a thick crescent, and
// one circle through it sits towards the robot; circles that share a centre,
// one radius per slice (model.canopy_slice_3d), find the trunk's axis.
TEST(Models, ConcentricSlicesFindTheAxisOfAStackOfCanopySections) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  const Eigen::Vector2d c(5.0, 1.5);
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> heights;
  for (double z = 0.6125; z <= 0.8; z += 0.025) {  // off the 0.05 m slice boundaries
    const double u = (z - 1.55) / 1.0, radius = 0.8 * std::sqrt(1.0 - u * u);
    for (double sx = 2.0; sx <= 8.0; sx += 0.5) {  // the robot's path along y = 0
      const Eigen::Vector2d to = c - Eigen::Vector2d(sx, 0.0);
      const double half = std::asin(radius / to.norm()), base = std::atan2(to.y(), to.x());
      for (double a = base - half; a <= base + half; a += 0.01) {
        const Eigen::Vector2d dir(std::cos(a), std::sin(a));
        const double along = to.dot(dir), off2 = to.squaredNorm() - along * along;
        if (off2 >= radius * radius) continue;
        pts.push_back(Eigen::Vector2d(sx, 0.0) +
                      (along - std::sqrt(radius * radius - off2) + noise(rng)) * dir);
        heights.push_back(z);
      }
    }
  }
  ASSERT_GT(pts.size(), 500u);
  const Eigen::Vector2d sensor(5.0, 0.0);
  ep::ModelConfig stacked, sliced;
  stacked.canopy_envelope_bin_deg = sliced.canopy_envelope_bin_deg = 0.0;  // as in 3D
  sliced.canopy_slice_3d = 0.05;
  const auto before = ep::fit_structures(pts, sensor, stacked, &heights);
  ASSERT_EQ(before.size(), 1u);
  ASSERT_EQ(before[0].kind, ep::StructureModel::Kind::Trunk);
  ASSERT_FALSE(before[0].circle_fitted);
  // Measured: 5.1 cm towards the robot, radius 0.40 m; sliced 0.35 cm, 0.504 m.
  EXPECT_GT(c.y() - before[0].centre.y(), 0.04) << "the stacked blob's bias this test is about";
  const auto m = ep::fit_structures(pts, sensor, sliced, &heights);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_LT((m[0].centre - c).norm(), 0.015);
  EXPECT_NEAR(m[0].radius, 0.52, 0.03);  // the widest slice's (0.518 m at 0.79 m)
  // Without heights (a 2D sensor) the knob does nothing.
  const auto flat = ep::fit_structures(pts, sensor, sliced);
  EXPECT_EQ(flat[0].centre, before[0].centre);
}
