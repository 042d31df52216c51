// Ground truth of generated sequences: the Frenet state against a finite-
// difference check of the Frenet kinematics, row ends, the indoor side
// switch, determinism, world sanity.
#include <gtest/gtest.h>

#include <cmath>

#include "edgetrack/control/laws.hpp"
#include "edgetrack/data/scenario.hpp"

namespace edgetrack::data {
namespace {

std::vector<Frame> frames(const Scenario& sc) {
  SequenceGenerator g(sc);
  std::vector<Frame> out;
  while (!g.done()) out.push_back(g.next(false));
  return out;
}

// ds/dt = v cos(theta) / (1 - c y), dy/dt = v sin(theta) (Frenet kinematics,
// Eq. (2) of the paper), checked by central differences of the ground truth.
void check_frenet_kinematics(const std::string& world) {
  Scenario sc = make_scenario(world, 3);
  const auto f = frames(sc);
  ASSERT_GT(f.size(), 100u);
  int checked = 0;
  for (std::size_t i = 1; i + 1 < f.size(); ++i) {
    if (!f[i - 1].frenet || !f[i].frenet || !f[i + 1].frenet) continue;
    if (f[i - 1].piece != f[i + 1].piece) continue;
    const auto& a = *f[i - 1].frenet;
    const auto& m = *f[i].frenet;
    const auto& b = *f[i + 1].frenet;
    // A curvature step (line -> tight arc at the indoor corner) inside the
    // stencil breaks the central difference, not the kinematics: skip it.
    if (std::abs(b.curvature - a.curvature) > 0.05) continue;
    const double dt = f[i + 1].stamp - f[i - 1].stamp;
    const double v = f[i].speed;
    EXPECT_NEAR((b.s - a.s) / dt, v * std::cos(m.theta) / (1.0 - m.curvature * m.y),
                0.03 * v + 0.01)
        << world << " frame " << i;
    EXPECT_NEAR((b.y - a.y) / dt, v * std::sin(m.theta), 0.03 * v + 0.01)
        << world << " frame " << i;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(Sequence, FrenetKinematicsArc) { check_frenet_kinematics("rows-arc"); }
TEST(Sequence, FrenetKinematicsSCurve) { check_frenet_kinematics("rows-scurve"); }
TEST(Sequence, FrenetKinematicsIndoor) { check_frenet_kinematics("indoor"); }

TEST(Sequence, StartsAtDesiredOffsetPlusInitialError) {
  const Scenario sc = make_scenario("rows-straight", 2);
  const auto f = frames(sc);
  ASSERT_TRUE(f.front().frenet);
  EXPECT_NEAR(f.front().frenet->y, sc.rows.y_d + sc.drive.initial_offset, 1e-3);
  EXPECT_NEAR(f.front().frenet->curvature, 0.0, 1e-9);
  // Speed stays in the plausible range.
  for (std::size_t i = 1; i < f.size(); ++i) {
    EXPECT_GE(f[i].speed, sc.drive.speed_min - 0.02);
    EXPECT_LE(f[i].speed, sc.drive.speed_max + 0.02);
  }
}

TEST(Sequence, ArcCurvatureIsOneOverR) {
  const auto f = frames(make_scenario("rows-arc", 2));
  const auto& mid = f[f.size() / 2];
  ASSERT_TRUE(mid.frenet);
  EXPECT_NEAR(mid.frenet->curvature, 1.0 / 25.0, 1e-3);
}

TEST(Sequence, RowEndLeavesGroundTruthEmpty) {
  const auto f = frames(make_scenario("rows-end", 2, std::nullopt, 20.0));
  EXPECT_TRUE(f.front().frenet.has_value());
  EXPECT_FALSE(f.back().frenet.has_value());
  std::size_t empty = 0;
  for (const auto& x : f) empty += x.frenet ? 0 : 1;
  EXPECT_GT(empty, 5u);
}

TEST(Sequence, IndoorSwitchesFromRightToLeftAndBack) {
  // Frame::piece points into the generator's world: keep the generator alive
  // (frames() destroys it; ASan found the use after free).
  SequenceGenerator gen(make_scenario("indoor", 1));
  std::vector<control::Side> sides;
  while (!gen.done()) {
    const Frame x = gen.next(false);
    ASSERT_NE(x.piece, nullptr);
    if (sides.empty() || sides.back() != x.piece->side) sides.push_back(x.piece->side);
    EXPECT_EQ(x.piece->y_d > 0.0, x.piece->side == control::Side::Right);
  }
  const std::vector<control::Side> expected = {control::Side::Right, control::Side::Left,
                                               control::Side::Right};
  EXPECT_EQ(sides, expected);
}

TEST(Sequence, DeterministicFromSeed) {
  const Scenario a = make_scenario("rows-foliage", 9, SensorKind::Lidar2D, 15.0);
  SequenceGenerator g1(a), g2(a);
  const Frame f1 = g1.next(), f2 = g2.next();
  ASSERT_EQ(f1.points.size(), f2.points.size());
  for (std::size_t i = 0; i < f1.points.size(); ++i) EXPECT_EQ(f1.points[i], f2.points[i]);
  SequenceGenerator g3(make_scenario("rows-foliage", 10, SensorKind::Lidar2D, 15.0));
  const Frame f3 = g3.next();
  EXPECT_TRUE(f3.points.size() != f1.points.size() || f3.points != f1.points);
}

TEST(Worlds, TreeRowParametersAreRespected) {
  const Scenario sc = make_scenario("rows-straight", 4);
  const World w = build_world(sc);
  int trunks = 0;
  for (const auto& p : w.primitives) {
    if (p.material != Material::Trunk) continue;
    ++trunks;
    EXPECT_GE(2 * p.radius, sc.rows.trunk_diameter_min - 1e-12);
    EXPECT_LE(2 * p.radius, sc.rows.trunk_diameter_max + 1e-12);
    // Trunk centres of the followed row lie on Γ (lateral 0).
    const auto pr = w.pieces[0].edge.project({p.a.x(), p.a.y(), 0.0});
    if (std::abs(pr.state.y) < 1.0 && pr.inside) {
      EXPECT_NEAR(pr.state.y, 0.0, 1e-6);
    }
  }
  EXPECT_GT(trunks, 30);
  EXPECT_THROW(make_scenario("no-such-world"), std::invalid_argument);
  EXPECT_GE(benchmark_suite().size(), 8u);
}

}  // namespace
}  // namespace edgetrack::data
