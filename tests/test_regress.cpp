// The golden comparison of `edgetrack regress`: what passes, what is a
// regression, and that the CSV reader enforces the public output format.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/regress.hpp"

namespace fs = std::filesystem;
using edgetrack::apps::compare;
using edgetrack::apps::EdgeRow;
using edgetrack::apps::Tolerances;
using ::testing::HasSubstr;

namespace {

// 200 scans of a straight edge at y = 1.5, s advancing 0.1 m per scan.
std::vector<EdgeRow> golden() {
  std::vector<EdgeRow> g;
  for (int i = 0; i < 200; ++i) g.push_back({0.1 * i, true, 0.1 * i, 1.5, 0.01, 0.0});
  return g;
}

}  // namespace

TEST(RegressCompare, IdenticalAndWithinTolerancePass) {
  const Tolerances tol;
  EXPECT_TRUE(compare(golden(), golden(), tol).pass);
  auto now = golden();
  for (auto& r : now) r.y += 0.004, r.theta += 0.003;  // 4 mm, 0.17 deg
  now[5].valid = false;                                // 2 flips of 200 (1 %) allowed
  now[9].valid = false;
  const auto c = compare(golden(), now, tol);
  EXPECT_TRUE(c.pass) << c.reason;
  EXPECT_EQ(c.flips, 2u);
  EXPECT_EQ(c.compared, 198u);
  EXPECT_NEAR(c.max_dy, 0.004, 1e-12);
}

TEST(RegressCompare, EachToleranceCatchesItsRegression) {
  const Tolerances tol;
  auto now = golden();
  now[50].y += 0.006;  // one scan 6 mm off
  EXPECT_THAT(compare(golden(), now, tol).reason, HasSubstr("|dy|"));
  now = golden();
  now[50].theta += 0.2 * M_PI / 180 * 1.5;
  EXPECT_THAT(compare(golden(), now, tol).reason, HasSubstr("|dtheta|"));
  now = golden();
  now[50].curvature = 0.02;
  EXPECT_THAT(compare(golden(), now, tol).reason, HasSubstr("|dc|"));
  now = golden();
  for (std::size_t i = 100; i < now.size(); ++i) now[i].s += 0.01;  // a jump of s
  EXPECT_THAT(compare(golden(), now, tol).reason, HasSubstr("d(ds)"));
  now = golden();
  for (int i : {1, 3, 5}) now[static_cast<std::size_t>(i)].valid = false;  // 3 flips > 2
  EXPECT_THAT(compare(golden(), now, tol).reason, HasSubstr("3 valid flips > 2"));
  now = golden();
  now.pop_back();
  EXPECT_THAT(compare(golden(), now, tol).reason, HasSubstr("row count 200 -> 199"));
  now = golden();
  now[3].stamp += 0.01;
  EXPECT_THAT(compare(golden(), now, tol).reason, HasSubstr("stamp of row 3"));
}

TEST(RegressCompare, ThetaDifferencesWrap) {
  auto g = golden(), now = golden();
  g[0].theta = M_PI - 0.001;
  now[0].theta = -M_PI + 0.001;  // 0.002 rad apart across the wrap
  EXPECT_TRUE(compare(g, now, Tolerances{}).pass);
}

TEST(RegressCsv, ReadsScan2edgeOutputAndRejectsMadeUpNumbers) {
  const fs::path f =
      fs::temp_directory_path() / ("edgetrack_regress_csv_" + std::to_string(getpid()) + ".csv");
  std::ofstream(f)
      << "stamp,valid,s,y,theta,curvature,confidence\n0.1,1,0.5,1.5,0.01,0,0.9\n0.2,0,,,,,\n";
  const auto rows = edgetrack::apps::read_edge_csv(f.string());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[0].valid);
  EXPECT_DOUBLE_EQ(rows[0].y, 1.5);
  EXPECT_FALSE(rows[1].valid);
  std::ofstream(f) << "stamp,valid,s,y,theta,curvature\n0.1,0,1,,,\n";
  EXPECT_THROW(edgetrack::apps::read_edge_csv(f.string()), std::runtime_error);
  std::ofstream(f) << "stamp,valid,s,y,theta,curvature\n0.1,1,1,nan,0,0\n";
  try {
    edgetrack::apps::read_edge_csv(f.string());
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(":2: field 'y'"));
  }
  fs::remove(f);
}
