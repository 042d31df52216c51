// LiDAR error model: noise mean and sigma, dropouts, range limits, mixed
// pixels, beam counts; odometry drift.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "edgetrack/data/lidar.hpp"
#include "edgetrack/data/odometry.hpp"

namespace edgetrack::data {
namespace {

// A wall whose near face is the plane x = d, spanning |y| <= 10, z 0..3.
World wall_at(double d, double near_half = 0.0) {
  World w;
  Primitive p;
  p.kind = ShapeKind::Box;
  p.a = {d + 0.5, 0.0, 0.0};
  p.b = {d + 0.5, 0.0, 3.0};
  p.half = {0.5, 10.0, 0.0};
  w.primitives.push_back(p);
  if (near_half > 0.0) {  // a second, nearer wall covering y in [0, near_half]
    Primitive q = p;
    q.a = {d - 2.0 + 0.05, 0.5 * near_half, 0.0};
    q.b = {q.a.x(), q.a.y(), 3.0};
    q.half = {0.05, 0.5 * near_half, 0.0};
    w.primitives.push_back(q);
  }
  w.ground.z0 = -10.0;
  return w;
}

LidarConfig clean(double sigma) {
  LidarConfig c = lms1xx(0.25, 25.0);
  c.fov_deg = 40.0;
  c.range_noise = sigma;
  c.dropout = 0.0;
  c.mixed_pixel_prob = 0.0;
  return c;
}

Eigen::Isometry3d sensor_at_origin() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0, 1.0);
  return T;
}

TEST(Lidar, RangeNoiseMeanAndSigma) {
  for (double sigma : {0.01, 0.03}) {
    const World w = wall_at(5.0);
    const RayCaster caster(w);
    const LidarConfig c = clean(sigma);
    std::mt19937_64 rng(3);
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int scan = 0; scan < 60; ++scan) {
      for (const auto& p : simulate_scan(caster, sensor_at_origin(), c, rng)) {
        const Eigen::Vector3d q = p.cast<double>();
        const double err = q.norm() - 5.0 * q.norm() / q.x();  // measured - true range
        sum += err;
        sum2 += err * err;
        ++n;
      }
    }
    ASSERT_GT(n, 5000);
    const double mean = sum / n;
    const double sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_LT(std::abs(mean), 0.1 * sigma) << "sigma " << sigma;
    EXPECT_NEAR(sd, sigma, 0.1 * sigma) << "sigma " << sigma;
  }
}

TEST(Lidar, DropoutRate) {
  const World w = wall_at(5.0);
  const RayCaster caster(w);
  LidarConfig c = clean(0.0);
  c.dropout = 0.2;
  std::mt19937_64 rng(4);
  std::size_t got = 0;
  const int scans = 50;
  for (int s = 0; s < scans; ++s) got += simulate_scan(caster, sensor_at_origin(), c, rng).size();
  const double kept = static_cast<double>(got) / (scans * c.beams_per_ring());
  EXPECT_NEAR(kept, 0.8, 0.8 * 0.05);
}

TEST(Lidar, RangeLimits) {
  const LidarConfig c = clean(0.0);
  std::mt19937_64 rng(5);
  const World far = wall_at(25.0);  // beyond the LMS's 20 m
  EXPECT_TRUE(simulate_scan(RayCaster(far), sensor_at_origin(), c, rng).empty());
  LidarConfig close = c;
  close.range_min = 0.5;
  const World near = wall_at(0.3);
  EXPECT_TRUE(simulate_scan(RayCaster(near), sensor_at_origin(), close, rng).empty());
  const World mid = wall_at(5.0);
  EXPECT_EQ(simulate_scan(RayCaster(mid), sensor_at_origin(), c, rng).size(),
            static_cast<std::size_t>(c.beams_per_ring()));
}

TEST(Lidar, MixedPixelsOnlyAtDepthEdges) {
  const World w = wall_at(6.0, 5.0);  // near wall at x = 4 for y in [0, 5]: one depth edge
  const RayCaster caster(w);
  for (double prob : {0.0, 1.0}) {
    LidarConfig c = clean(0.0);
    c.mixed_pixel_prob = prob;
    std::mt19937_64 rng(6);
    int between = 0;
    for (const auto& p : simulate_scan(caster, sensor_at_origin(), c, rng)) {
      const double x = p.x();
      if (x > 4.01 && x < 5.99) ++between;  // neither wall: a mixed pixel
    }
    EXPECT_EQ(between, prob > 0.0 ? 1 : 0);  // one edge: one mixed beam, or none
  }
}

TEST(Lidar, BeamCounts) {
  EXPECT_EQ(vlp16().beams_per_ring() * vlp16().rings, 28800);
  EXPECT_EQ(lms1xx(0.5).beams_per_ring(), 541);
  EXPECT_EQ(lms1xx(0.25).beams_per_ring(), 1081);
  LidarConfig bad = lms1xx();
  bad.range_max = 0.0;
  EXPECT_THROW(validate(bad), std::invalid_argument);
}

TEST(Odometry, ExactWithoutErrorsDriftsWithThem) {
  OdometryConfig zero;
  zero.scale_error = zero.speed_noise = zero.yaw_rate_bias = zero.yaw_rate_noise = 0.0;
  OdometrySim a(zero, Pose3{}, 1);
  OdometrySim b(OdometryConfig{}, Pose3{}, 1);
  const double dt = 0.04, v = 1.0, w = 0.1;  // a circle of radius 10 m for 20 s
  for (int i = 0; i < 500; ++i) {
    a.step(v, w, dt, 0.0, 0.0);
    b.step(v, w, dt, 0.0, 0.0);
  }
  const double yaw = 0.1 * 20.0;
  EXPECT_NEAR(a.pose().x, 10.0 * std::sin(yaw), 1e-3);
  EXPECT_NEAR(a.pose().y, 10.0 * (1 - std::cos(yaw)), 1e-3);
  const double drift = std::hypot(b.pose().x - a.pose().x, b.pose().y - a.pose().y);
  EXPECT_GT(drift, 0.05);  // 2 % scale error alone gives ~0.4 m over 20 m
  EXPECT_LT(drift, 2.0);
}

}  // namespace
}  // namespace edgetrack::data
