// Hardening (issue 6): what the sanitizers, the fuzzers and the soak run found,
// pinned as tests. The fuzzers' crashing inputs themselves are replayed by the
// fuzz_replay_* tests (fuzz/corpus/); these state the expected behaviour.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "edgetrack/data/dataset.hpp"
#include "edgetrack/fusion/local_map.hpp"

namespace ef = edgetrack::fusion;
namespace ed = edgetrack::data;
namespace fs = std::filesystem;

namespace {

// Writes `text` to a fresh file in the test's temporary directory.
std::string temp_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("edgetrack-hardening-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

// The DatasetError message read_scan() gives for `text`, or "" if it reads.
std::string pcd_error(const std::string& text) {
  try {
    ed::read_scan(temp_file("scan.pcd", text));
  } catch (const ed::DatasetError& e) {
    return e.what();
  }
  return "";
}

const char* kPcdHeader =
    "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";

// A wall y = y0 seen from the origin, points every 2 cm in x in [x0, x1].
std::vector<Eigen::Vector3f> wall(double y0, double x0, double x1, double z = 0.5) {
  std::vector<Eigen::Vector3f> pts;
  for (double x = x0; x <= x1; x += 0.02) {
    pts.emplace_back(static_cast<float>(x), static_cast<float>(y0), static_cast<float>(z));
  }
  return pts;
}

double max_abs_y_error(const std::vector<Eigen::Vector3f>& pts, double y0) {
  double e = 0.0;
  for (const auto& p : pts) e = std::max(e, std::abs(p.y() - y0));
  return e;
}

}  // namespace

// OctoMap's 16-bit keys span +-3276.8 m at 0.10 m: before the map was
// re-anchored, everything beyond was silently dropped and the tracker went
// blind after 3.3 km of driving (found by the soak run).
TEST(LocalMapFarFromOrigin, KeepsMappingAfterFourKilometres) {
  ef::LocalMapConfig c;
  c.window = 8.0;
  ef::LocalMap map(c);
  std::size_t max_leaves = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double x = 2.0 * k;  // 4 km along a wall at y = 1.5
    map.insert(wall(1.5, x - 4.0, x + 6.0), Eigen::Vector3d(x, 0.0, 0.5));
    if (k > 20) max_leaves = std::max(max_leaves, map.leaf_count());
    if (k % 250 == 0 && k > 0) {
      map.forget_far_from(Eigen::Vector3d(x, 0.0, 0.5));  // else up to forget_every steps late
      const auto pts = map.occupied_points(Eigen::Vector3d(x, 0.0, 0.5), 10.0);
      ASSERT_GT(pts.size(), 20u) << "at x = " << x;
      EXPECT_LT(max_abs_y_error(pts, 1.5), 0.06) << "at x = " << x;
      for (const auto& p : pts) EXPECT_LE(std::abs(p.x() - x), 8.0 + 0.2) << "at x = " << x;
    }
  }
  // Re-anchoring keeps the window bounded too.
  EXPECT_LT(static_cast<double>(map.leaf_count()), 1.5 * static_cast<double>(max_leaves) + 1.0);
}

// What the re-anchoring is for: with it disabled, a map started at the origin
// drops every point 3.5 km away (OctoMap's key range), silently.
TEST(LocalMapFarFromOrigin, WithoutReanchoringOctoMapDropsPointsBeyondItsRange) {
  ef::LocalMapConfig c;
  c.recentre_distance = 1e9;
  ef::LocalMap map(c);
  map.insert(wall(1.5, -3.0, 3.0), Eigen::Vector3d(0.0, 0.0, 0.5));
  for (int i = 0; i < 3; ++i) map.insert(wall(1.5, 3497.0, 3503.0), Eigen::Vector3d(3500.0, 0.0, 0.5));
  EXPECT_TRUE(map.occupied_points(Eigen::Vector3d(3500.0, 0.0, 0.5), 10.0).empty());
}

TEST(LocalMapFarFromOrigin, MapsFromTheFirstScanInLargeCoordinates) {
  // Odometry in a projected frame (UTM-like, tens of km): mapped all the same.
  ef::LocalMap map;
  const double x0 = 20000.0, y0 = -15000.0;
  for (int i = 0; i < 3; ++i) map.insert(wall(y0 + 2.0, x0 - 3.0, x0 + 3.0), Eigen::Vector3d(x0, y0, 0.5));
  const auto pts = map.occupied_points(Eigen::Vector3d(x0, y0, 0.5), 10.0);
  ASSERT_GT(pts.size(), 20u);
  EXPECT_LT(max_abs_y_error(pts, y0 + 2.0), 0.06);
}

TEST(LocalMapFarFromOrigin, AJumpAcrossTheWorldStartsAFreshMap) {
  ef::LocalMap map;
  for (int i = 0; i < 3; ++i) map.insert(wall(2.0, -3.0, 3.0), Eigen::Vector3d(0, 0, 0.5));
  for (int i = 0; i < 3; ++i) map.insert(wall(1e6 + 2.0, 1e6 - 3.0, 1e6 + 3.0), Eigen::Vector3d(1e6, 1e6, 0.5));
  const auto pts = map.occupied_points(Eigen::Vector3d(1e6, 1e6, 0.5), 10.0);
  ASSERT_GT(pts.size(), 10u);
  EXPECT_TRUE(map.occupied_points(Eigen::Vector3d(0, 0, 0.5), 10.0).empty());
  // Absurd origins are ignored, not turned into overflowing voxel counts.
  map.insert(wall(2.0, -3.0, 3.0), Eigen::Vector3d(1e12, 0, 0.5));
  EXPECT_EQ(map.occupied_points(Eigen::Vector3d(1e6, 1e6, 0.5), 10.0).size(), pts.size());
}

// fuzz_pcd, after 65 s: a huge COUNT on a field we ignore made PCL allocate
// and clear POINTS x point size (1 GB for this 3-point file) before failing.
TEST(PcdHardening, RejectsHugePointSizesBeforePclAllocates) {
  const std::string e = pcd_error(
      "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 88888881\n"
      "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 0 1\n1 2 0 1\n1 2 0 1\n");
  EXPECT_NE(e.find("scan.pcd"), std::string::npos) << e;
  EXPECT_NE(e.find("bytes per point"), std::string::npos) << e;
}

TEST(PcdHardening, RejectsPointCountsThatCannotBeMultiplied) {
  // WIDTH x HEIGHT overflowed a long before (UB), then sized the body check.
  const std::string e = pcd_error(std::string(kPcdHeader) +
                                  "WIDTH 4000000000000\nHEIGHT 4000000000000\nDATA binary\n");
  EXPECT_NE(e.find("WIDTH"), std::string::npos) << e;
  EXPECT_NE(e.find("exceeds"), std::string::npos) << e;
}

TEST(PcdHardening, RejectsAsciiBodiesTooShortForTheirPoints) {
  // Enough lines, far too few bytes for COUNT 16000 (PCL would allocate first).
  const std::string e = pcd_error(
      "VERSION 0.7\nFIELDS x y z i\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 16000\n"
      "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 4\n5 6 7 8\n");
  EXPECT_NE(e.find("too few"), std::string::npos) << e;
}

TEST(PcdHardening, StillReadsAValidFile) {
  const auto pts = ed::read_scan(temp_file(
      "ok.pcd", std::string(kPcdHeader) + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n-4 5.5 0\n"));
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_FLOAT_EQ(pts[1].x(), -4.0f);
  EXPECT_FLOAT_EQ(pts[1].y(), 5.5f);
}

// fuzz_pcd, after 2 min: PCL parses a line after DATA that starts with a
// header keyword as header (here a binary body starting with "COLUMNS"), then
// crashes on the re-sized fields. Refused before PCL sees it.
TEST(PcdHardening, RejectsHeaderKeywordsAfterData) {
  std::string body = "COLUMNS x y\n";
  body.resize(3 * 12, '\0');
  const std::string e = pcd_error(std::string(kPcdHeader) + "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n" + body);
  EXPECT_NE(e.find("header keyword 'COLUMNS'"), std::string::npos) << e;
  // The same bytes deep in the body are data, not a header.
  std::string ok(12, '\0');
  ok += "COLUMNS x y\n";
  ok.resize(3 * 12, '\0');
  EXPECT_EQ(pcd_error(std::string(kPcdHeader) + "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n" + ok), "");
}

// fuzz_pcd, after 7 min: a second FIELDS/SIZE/TYPE/COUNT block in the header
// (we kept the last, PCL mixed them) crashed PCL's reader.
TEST(PcdHardening, RejectsDuplicateHeaderLines) {
  const std::string e = pcd_error(std::string(kPcdHeader) +
                                  "FIELDS x y z i\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_NE(e.find("duplicate header line 'FIELDS'"), std::string::npos) << e;
}
