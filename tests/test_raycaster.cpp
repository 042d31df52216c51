// Ray caster against analytic intersections, and the grid against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "edgetrack/data/raycaster.hpp"

namespace edgetrack::data {
namespace {

Primitive cyl(double x, double y, double r, double z0, double z1) {
  Primitive p;
  p.kind = ShapeKind::Cylinder;
  p.a = {x, y, z0};
  p.b = {x, y, z1};
  p.radius = r;
  return p;
}

World world_of(std::vector<Primitive> prims) {
  World w;
  w.primitives = std::move(prims);
  w.ground.z0 = -100.0;  // out of the way unless a test wants it
  return w;
}

std::optional<double> cast(const World& w, Eigen::Vector3d o, Eigen::Vector3d d,
                           double tmax = 50.0) {
  RayCaster c(w);
  std::mt19937_64 rng(1);
  const auto h = c.cast(o, d.normalized(), tmax, rng);
  if (!h) return std::nullopt;
  return h->t;
}

TEST(RayCaster, CylinderFrontAndOffset) {
  const World w = world_of({cyl(5.0, 0.0, 0.5, 0.0, 2.0)});
  EXPECT_NEAR(*cast(w, {0, 0, 0.5}, {1, 0, 0}), 4.5, 1e-9);
  EXPECT_NEAR(*cast(w, {0, 0.3, 0.5}, {1, 0, 0}), 5.0 - std::sqrt(0.25 - 0.09), 1e-9);
  EXPECT_FALSE(cast(w, {0, 0, 3.0}, {1, 0, 0}));       // above the top
  EXPECT_FALSE(cast(w, {0, 0.6, 0.5}, {1, 0, 0}));     // passes beside
  EXPECT_FALSE(cast(w, {0, 0, 0.5}, {-1, 0, 0}));      // behind the origin
  EXPECT_FALSE(cast(w, {0, 0, 0.5}, {1, 0, 0}, 4.0));  // beyond t_max
  // Downward ray meets the top cap at z = 2.
  EXPECT_NEAR(*cast(w, {5.0, 0.0, 3.0}, {0, 0, -1}), 1.0, 1e-9);
}

TEST(RayCaster, RotatedBoxCorner) {
  Primitive b;
  b.kind = ShapeKind::Box;
  b.a = {4.0, 0.0, 0.0};
  b.b = {4.0, 0.0, 1.0};
  b.half = {1.0, 1.0, 0.0};
  b.yaw = M_PI / 4;
  const World w = world_of({b});
  EXPECT_NEAR(*cast(w, {0, 0, 0.5}, {1, 0, 0}), 4.0 - std::sqrt(2.0), 1e-9);
}

TEST(RayCaster, CapsuleSideAndCap) {
  Primitive c;
  c.kind = ShapeKind::Capsule;
  c.a = {3.0, -1.0, 1.0};
  c.b = {3.0, 1.0, 1.0};
  c.radius = 0.1;
  const World w = world_of({c});
  EXPECT_NEAR(*cast(w, {0, 0, 1}, {1, 0, 0}), 2.9, 1e-9);
  EXPECT_NEAR(*cast(w, {3, -5, 1}, {0, 1, 0}), 3.9, 1e-9);  // end sphere
}

TEST(RayCaster, SlopedGroundPlane) {
  World w;
  w.ground.slope_x = 0.1;
  // z = 1 - t/sqrt2 meets z = 0.1 x = 0.1 t/sqrt2 at t = sqrt2 / 1.1.
  const auto t = cast(w, {0, 0, 1}, {1, 0, -1});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, std::sqrt(2.0) / 1.1, 1e-9);
  EXPECT_FALSE(cast(w, {0, 0, 1}, {1, 0, 0.2}));  // upward: never
}

TEST(RayCaster, RoughGroundHitLiesOnTheSurface) {
  World w;
  w.ground.roughness = 0.05;
  w.ground.seed = 3;
  RayCaster c(w);
  std::mt19937_64 rng(1);
  for (double az = -1.0; az <= 1.0; az += 0.1) {
    const Eigen::Vector3d o(0, 0, 1.0),
        d = Eigen::Vector3d(std::cos(az), std::sin(az), -0.5).normalized();
    const auto h = c.cast(o, d, 50.0, rng);
    ASSERT_TRUE(h);
    const Eigen::Vector3d q = o + h->t * d;
    EXPECT_NEAR(q.z(), w.ground.height(q.x(), q.y()), 2e-3);
  }
}

TEST(RayCaster, MediumFreePathIsExponential) {
  Primitive e;
  e.kind = ShapeKind::Ellipsoid;
  e.a = {30.0, 0.0, 0.0};
  e.half = {20.0, 20.0, 20.0};
  e.extinction = 2.0;  // mean free path 0.5 m, interval 40 m: truncation negligible
  const World w = world_of({e});
  RayCaster c(w);
  std::mt19937_64 rng(5);
  double sum = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const auto h = c.cast({0, 0, 0}, {1, 0, 0}, 100.0, rng);
    ASSERT_TRUE(h);
    ASSERT_GE(h->t, 10.0);
    sum += h->t - 10.0;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.5 * 0.03);
}

TEST(RayCaster, GridMatchesBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-20.0, 20.0), r(0.05, 0.6);
  std::vector<Primitive> prims;
  for (int i = 0; i < 300; ++i) prims.push_back(cyl(u(rng), u(rng), r(rng), 0.0, 1.0 + r(rng)));
  const World w = world_of(prims);
  for (double cell : {0.3, 0.75, 2.0}) {
    RayCaster c(w, RayCasterConfig{cell});
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d o(u(rng), u(rng), 0.5);
      const double a = u(rng);
      const Eigen::Vector3d d =
          Eigen::Vector3d(std::cos(a), std::sin(a), 0.02 * std::sin(3 * a)).normalized();
      std::optional<double> brute;
      for (const auto& p : prims) {
        const auto iv = intersect(p, o, d);
        if (iv && iv->t_in > 0.0 && iv->t_in <= 30.0 && (!brute || iv->t_in < *brute))
          brute = iv->t_in;
      }
      const auto h = c.cast(o, d, 30.0, rng);
      ASSERT_EQ(h.has_value(), brute.has_value()) << "cell " << cell << " ray " << i;
      if (h) {
        EXPECT_NEAR(h->t, *brute, 1e-9);
      }
    }
  }
}

}  // namespace
}  // namespace edgetrack::data
