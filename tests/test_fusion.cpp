// fusion: scans into odom, and the OctoMap local map (occupancy, clearing,
// forgetting, unbiased per-voxel means).
#include <cmath>

#include <gtest/gtest.h>

#include "edgetrack/fusion/local_map.hpp"
#include "edgetrack/fusion/scan_transform.hpp"

namespace ef = edgetrack::fusion;
namespace ed = edgetrack::data;

namespace {

// A wall y = y0 seen from the origin, points every 2 cm in x in [x0, x1].
std::vector<Eigen::Vector3f> wall(double y0, double x0, double x1, double z = 0.5) {
  std::vector<Eigen::Vector3f> pts;
  for (double x = x0; x <= x1; x += 0.02) pts.emplace_back(x, y0, z);
  return pts;
}

}  // namespace

TEST(ScanTransform, ComposesBaseAndMountingPoses) {
  ed::Pose3 base;
  base.x = 10.0;
  base.y = 5.0;
  base.yaw = M_PI / 2;
  ed::Pose3 sensor;
  sensor.x = 1.0;
  sensor.z = 0.6;
  const auto s = ef::scan_to_odom({Eigen::Vector3f(2.0f, 0.0f, 0.0f),
                                   Eigen::Vector3f(NAN, 0.0f, 0.0f)},
                                  base, sensor);
  ASSERT_EQ(s.points.size(), 1u);
  EXPECT_EQ(s.dropped, 1u);
  // sensor at (10, 6, 0.6) looking along +y; a point 2 m ahead -> (10, 8, 0.6)
  EXPECT_NEAR(s.points[0].x(), 10.0, 1e-5);
  EXPECT_NEAR(s.points[0].y(), 8.0, 1e-5);
  EXPECT_NEAR(s.points[0].z(), 0.6, 1e-5);
  EXPECT_NEAR(s.sensor_origin.y(), 6.0, 1e-12);
}

TEST(LocalMap, OccupiedPointsAreRawMeansNotVoxelCentres) {
  ef::LocalMap map;
  // y = 1.234 lies 1.6 cm from the nearest voxel centre (1.25) at 0.10 m.
  for (int i = 0; i < 5; ++i) map.insert(wall(1.234, -2.0, 2.0), Eigen::Vector3d(0, 0, 0.5));
  const auto pts = map.occupied_points(Eigen::Vector3d::Zero(), 10.0);
  ASSERT_GT(pts.size(), 30u);
  double mean_y = 0.0;
  for (const auto& p : pts) mean_y += p.y();
  mean_y /= static_cast<double>(pts.size());
  EXPECT_NEAR(mean_y, 1.234, 1e-4);
  // Raw mode hands on the kept raw points: 25 fell in each voxel, the last 8 are kept.
  const auto raw = map.occupied_points(Eigen::Vector3d::Zero(), 10.0, ef::MapPoints::Raw);
  EXPECT_EQ(raw.size(), 8 * pts.size());
  for (const auto& p : raw) EXPECT_NEAR(p.y(), 1.234, 1e-6);
}

TEST(LocalMap, RayCastingClearsWhatMovedAway) {
  ef::LocalMap map;
  const Eigen::Vector3d origin(0, 0, 0.5);
  for (int i = 0; i < 3; ++i) map.insert(wall(2.0, -1.0, 1.0), origin);  // an object at y = 2
  ASSERT_FALSE(map.occupied_points(origin, 10.0).empty());
  for (int i = 0; i < 10; ++i) map.insert(wall(4.0, -2.0, 2.0), origin);  // it left; the wall behind
  for (const auto& p : map.occupied_points(origin, 10.0)) {
    EXPECT_GT(p.y(), 3.5) << "stale point at y = " << p.y();
  }
}

TEST(LocalMap, ColumnsKeepOneVoxelPerColumnWithTheTrueHeight) {
  ef::LocalMapConfig c;
  c.columns = true;
  ef::LocalMap map(c);
  const Eigen::Vector3d origin(0, 0, 1.5);  // a 3D sensor above the band
  std::vector<Eigen::Vector3f> band;  // a wall at y = 2 seen at 5 heights of the band
  for (double z = 0.3; z < 1.05; z += 0.15) {
    const auto w = wall(2.05, -1.0, 1.0, z);
    band.insert(band.end(), w.begin(), w.end());
  }
  for (int i = 0; i < 3; ++i) map.insert(band, origin);
  const auto pts = map.occupied_points(origin.cwiseProduct(Eigen::Vector3d(1, 1, 0)), 10.0);
  // One mean per 0.10 m column along the 2 m wall, not one per height.
  EXPECT_GE(pts.size(), 19u);
  EXPECT_LE(pts.size(), 22u);
  for (const auto& p : pts) {
    EXPECT_GT(p.z(), 0.35) << "a mean of the band's heights, not a layer at 0";
    EXPECT_LT(p.z(), 0.95);
  }
  // Horizontal rays clear the columns of what left, whatever its height.
  for (int i = 0; i < 10; ++i) map.insert(wall(4.0, -2.0, 2.0, 0.9), origin);
  for (const auto& p : map.occupied_points(origin, 10.0)) EXPECT_GT(p.y(), 3.5) << "stale column at y = " << p.y();
}

TEST(LocalMap, WithoutRayCastingNothingIsCleared) {
  ef::LocalMapConfig c;
  c.ray_cast = false;
  ef::LocalMap map(c);
  const Eigen::Vector3d origin(0, 0, 0.5);
  for (int i = 0; i < 3; ++i) map.insert(wall(2.0, -1.0, 1.0), origin);
  for (int i = 0; i < 10; ++i) map.insert(wall(4.0, -2.0, 2.0), origin);
  bool stale = false;
  for (const auto& p : map.occupied_points(origin, 10.0)) stale = stale || p.y() < 2.5;
  EXPECT_TRUE(stale);
}

TEST(LocalMap, MemoryIsBoundedByTheWindowNotTheDistance) {
  ef::LocalMapConfig c;
  c.window = 8.0;
  ef::LocalMap map(c);
  std::size_t leaves_at_100 = 0, leaves_at_400 = 0;
  for (int k = 0; k <= 400; ++k) {
    const double x = 0.5 * k;  // 200 m along a wall at y = -1.5 and trees at y = 2
    std::vector<Eigen::Vector3f> pts = wall(-1.5, x - 6.0, x + 10.0);
    const auto trees = wall(2.0, x - 3.0, x + 8.0);
    pts.insert(pts.end(), trees.begin(), trees.end());
    map.insert(pts, Eigen::Vector3d(x, 0.0, 0.5));
    if (k == 100) leaves_at_100 = map.leaf_count();
    if (k == 400) leaves_at_400 = map.leaf_count();
  }
  map.forget_far_from(Eigen::Vector3d(200.0, 0.0, 0.5));
  for (const auto& p : map.occupied_points(Eigen::Vector3d(200.0, 0.0, 0.5), 1e3)) {
    EXPECT_LE(std::hypot(p.x() - 200.0, p.y()), 8.0 + 0.2);
  }
  ASSERT_GT(leaves_at_100, 0u);
  EXPECT_LT(static_cast<double>(leaves_at_400), 1.3 * static_cast<double>(leaves_at_100));
}

TEST(LocalMap, IgnoresNonFiniteInput) {
  ef::LocalMap map;
  map.insert({Eigen::Vector3f(NAN, 1, 1), Eigen::Vector3f(1, INFINITY, 0)}, Eigen::Vector3d(0, 0, 0));
  map.insert(wall(1.0, 0, 1), Eigen::Vector3d(NAN, 0, 0));
  EXPECT_EQ(map.point_voxels(), 0u);
}
