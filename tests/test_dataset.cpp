// Dataset I/O: write -> read round trip; a hand-written dataset (not made by
// our writer) that the reader accepts; each malformed input gives a clear
// error naming the file and the line or field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "edgetrack/data/dataset.hpp"
#include "edgetrack/data/scenario.hpp"

namespace edgetrack::data {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

fs::path temp_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("edgetrack_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void put(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

// --- A dataset written by hand, as another group's tool might. -------------

const char* kMeta =
    "# written by hand\n"
    "format: edgetrack-dataset-1\n"
    "sensor: 2d\n"
    "sensor_pose: {x: 0.9, y: 0.0, z: 0.6, roll: 0.0, pitch: 0.0, yaw: 0.0}\n"
    "side: left\n"
    "y_d: -1.5\n"
    "odometry: true\n"
    "description: hand-made\n";

const char* kPoses =
    "stamp,x,y,z,roll,pitch,yaw\n"
    "0.0,0,0,0,0,0,0\n"
    "0.04,0.04,0.0,0,0,0,0.01\n"
    "0.08,0.08,0.001,0,0,0,0.02\n";

const char* kGroundTruth =
    "stamp,s,y,theta,curvature\n"
    "0.0,10.0,-1.4,0.0,0.0\n"
    "0.04,10.04,-1.4,0.01,0.0\n"
    "0.08,,,,\n";  // past a row end: empty, not made up

// ascii, with an extra field and CRLF line ends.
const char* kAsciiPcd =
    "# .PCD v0.7\r\nVERSION 0.7\r\nFIELDS x y z intensity\r\nSIZE 4 4 4 4\r\nTYPE F F F F\r\n"
    "COUNT 1 1 1 1\r\nWIDTH 2\r\nHEIGHT 1\r\nVIEWPOINT 0 0 0 1 0 0 0\r\nPOINTS 2\r\n"
    "DATA ascii\r\n1.5 -0.25 0 100\r\n2 3 0.5 7\r\n";

// binary with x y z as doubles after a leading float field.
std::string binary_pcd() {
  std::string s =
      "VERSION 0.7\nFIELDS intensity x y z\nSIZE 4 8 8 8\nTYPE F F F F\nCOUNT 1 1 1 1\n"
      "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA binary\n";
  const float i = 5.0f;
  const double xyz[3] = {4.0, -1.0, 0.25};
  s.append(reinterpret_cast<const char*>(&i), sizeof i);
  s.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  return s;
}

const char* kEmptyScan =
    "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n";

fs::path hand_written(const std::string& name) {
  const fs::path d = temp_dir(name);
  put(d / "meta.yaml", kMeta);
  put(d / "poses.csv", kPoses);
  put(d / "groundtruth.csv", kGroundTruth);
  put(d / "truth_edge.csv", "x,y\n0,1.5\n10,1.5\n");
  put(d / "scans/000000.pcd", kAsciiPcd);
  put(d / "scans/000001.pcd", binary_pcd());
  put(d / "scans/000002.pcd", kEmptyScan);
  return d;
}

TEST(DatasetRead, AcceptsHandWrittenDataset) {
  const fs::path d = hand_written("hand");
  const Dataset ds = read_dataset(d.string());
  ASSERT_EQ(ds.size(), 3u);
  EXPECT_EQ(ds.meta.side, control::Side::Left);
  EXPECT_DOUBLE_EQ(ds.meta.y_d, -1.5);
  EXPECT_DOUBLE_EQ(ds.meta.sensor_pose.x, 0.9);
  EXPECT_DOUBLE_EQ(ds.poses[2].pose.yaw, 0.02);
  ASSERT_EQ(ds.groundtruth.size(), 3u);
  ASSERT_TRUE(ds.groundtruth[1].state);
  EXPECT_DOUBLE_EQ(ds.groundtruth[1].state->theta, 0.01);
  EXPECT_FALSE(ds.groundtruth[2].state);
  EXPECT_EQ(ds.truth_edge.size(), 2u);
  const auto a = read_scan(ds.scan_path(0));
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0], Eigen::Vector3f(1.5f, -0.25f, 0.0f));
  EXPECT_EQ(a[1], Eigen::Vector3f(2.0f, 3.0f, 0.5f));
  const auto b = read_scan(ds.scan_path(1));
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0], Eigen::Vector3f(4.0f, -1.0f, 0.25f));
  EXPECT_TRUE(read_scan(ds.scan_path(2)).empty());
  fs::remove_all(d);
}

TEST(DatasetRoundTrip, EveryEncoding) {
  for (PcdEncoding enc : {PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed}) {
    const fs::path d = temp_dir("roundtrip");
    DatasetMeta meta;
    meta.sensor = SensorKind::Lidar3D;
    meta.sensor_pose = {0.6, 0.1, 1.1, 0.01, -0.02, 0.03};
    meta.side = control::Side::Right;
    meta.y_d = 1.0;
    meta.description = "round trip: \"quotes\", colons: ok";
    meta.side_schedule = {{0.0, control::Side::Right, 1.0, 2.0},
                          {0.1, control::Side::Left, -1.0, std::nullopt}};
    std::vector<std::vector<Eigen::Vector3f>> scans = {
        {{1.f, 2.f, 3.f}, {-4.5f, 0.125f, 1e-3f}}, {}, {{7.f, 8.f, 9.f}}};
    {
      DatasetWriter w(d.string(), meta, enc);
      for (std::size_t i = 0; i < scans.size(); ++i) {
        const double t = 0.05 * static_cast<double>(i);
        const double k = static_cast<double>(i);
        const Pose3 odom{0.1 * k, 0.2, 0.0, 0.0, 0.0, 0.3 * k};
        std::optional<control::FrenetState> st;
        if (i != 1) st = control::FrenetState{1.0 + k, 0.9, -0.05, 0.04};
        w.add(t, odom, scans[i], Pose3{0.1 * k, 0.25, 0.0, 0.0, 0.0, 0.3}, GroundTruthRow{t, st});
      }
      w.write_truth_edge({{0, -1}, {5, -1}});
      w.close();
    }
    const Dataset ds = read_dataset(d.string());
    ASSERT_EQ(ds.size(), 3u);
    EXPECT_EQ(ds.meta.sensor, SensorKind::Lidar3D);
    EXPECT_DOUBLE_EQ(ds.meta.sensor_pose.pitch, -0.02);
    EXPECT_EQ(ds.meta.description, meta.description);
    ASSERT_EQ(ds.meta.side_schedule.size(), 2u);
    EXPECT_EQ(ds.meta.side_schedule[1].side, control::Side::Left);
    EXPECT_EQ(side_at(ds.meta, 0.12).side, control::Side::Left);
    EXPECT_EQ(side_at(ds.meta, 0.05).side, control::Side::Right);
    EXPECT_DOUBLE_EQ(*ds.meta.side_schedule[0].s, 2.0);
    EXPECT_NEAR(ds.poses[2].pose.yaw, 0.6, 1e-9);
    EXPECT_NEAR(ds.truth_poses[1].pose.y, 0.25, 1e-9);
    EXPECT_FALSE(ds.groundtruth[1].state);
    ASSERT_TRUE(ds.groundtruth[2].state);
    EXPECT_NEAR(ds.groundtruth[2].state->s, 3.0, 1e-9);
    EXPECT_NEAR(ds.groundtruth[2].state->curvature, 0.04, 1e-9);
    for (std::size_t i = 0; i < scans.size(); ++i) {
      EXPECT_EQ(read_scan(ds.scan_path(i)), scans[i]) << "scan " << i;
    }
    fs::remove_all(d);
  }
}

TEST(DatasetRoundTrip, GeneratedRowEnd) {
  const fs::path d = temp_dir("generated");
  const Scenario sc = make_scenario("rows-end", 5, SensorKind::Lidar2D, 10.0);
  SequenceGenerator gen(sc);
  DatasetMeta meta;
  meta.side = sc.rows.side;
  meta.y_d = sc.rows.y_d;
  meta.sensor_pose = sc.sensor_pose;
  std::vector<Frame> frames;
  {
    DatasetWriter w(d.string(), meta, PcdEncoding::BinaryCompressed);
    while (!gen.done()) {
      frames.push_back(gen.next());
      const Frame& f = frames.back();
      w.add(f.stamp, f.odom, f.points, f.truth, GroundTruthRow{f.stamp, f.frenet});
    }
  }
  const Dataset ds = read_dataset(d.string());
  ASSERT_EQ(ds.size(), frames.size());
  std::size_t empty = 0;
  for (std::size_t i = 0; i < frames.size(); i += 37) {
    EXPECT_EQ(ds.groundtruth[i].state.has_value(), frames[i].frenet.has_value()) << i;
    if (frames[i].frenet) {
      EXPECT_NEAR(ds.groundtruth[i].state->y, frames[i].frenet->y, 1e-8);
    }
    EXPECT_NEAR(ds.poses[i].pose.yaw, frames[i].odom.yaw, 1e-8);
    EXPECT_EQ(read_scan(ds.scan_path(i)), frames[i].points) << i;
  }
  for (const auto& g : ds.groundtruth) empty += g.state ? 0 : 1;
  EXPECT_GT(empty, 10u);  // the headland
  fs::remove_all(d);
}

// Real PCD files written by someone else's tools (../shared/data/real,
// Paved2Paradise, MIT): read in place, never copied into the repository.
TEST(DatasetRead, ThirdPartyOusterPcd) {
  const fs::path dir = fs::path(EDGETRACK_SOURCE_DIR) / "../shared/data/real/orchard-ouster";
  if (!fs::exists(dir / "orchard_colored.pcd")) GTEST_SKIP() << "no " << dir;
  const auto colored = read_scan((dir / "orchard_colored.pcd").string());  // x y z rgb
  EXPECT_EQ(colored.size(), 65536u);
  std::size_t zeros = 0;
  for (const auto& p : colored) zeros += p.isZero() ? 1 : 0;
  EXPECT_EQ(zeros, 17673u);  // "no return" in that file, kept: not ours to reinterpret
  const auto plain = read_scan((dir / "orchard.pcd").string());
  EXPECT_EQ(plain.size(), 72748u);
}

// --- Malformed inputs: each names its file and line or field. --------------

class Malformed : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = hand_written("bad"); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string error() {
    try {
      read_dataset(dir_.string());
    } catch (const DatasetError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(Malformed, MissingMeta) {
  fs::remove(dir_ / "meta.yaml");
  EXPECT_THAT(error(), AllOf(HasSubstr("meta.yaml"), HasSubstr("missing")));
}

TEST_F(Malformed, MissingPoses) {
  fs::remove(dir_ / "poses.csv");
  EXPECT_THAT(error(), AllOf(HasSubstr("poses.csv"), HasSubstr("missing")));
}

TEST_F(Malformed, MissingScan) {
  fs::remove(dir_ / "scans/000001.pcd");
  EXPECT_THAT(error(), AllOf(HasSubstr("scans/000001.pcd"), HasSubstr("missing")));
}

TEST_F(Malformed, ExtraScan) {
  put(dir_ / "scans/000003.pcd", kEmptyScan);
  EXPECT_THAT(error(), AllOf(HasSubstr("scans/"), HasSubstr("4 .pcd files"), HasSubstr("3 rows")));
}

TEST_F(Malformed, GroundTruthRowCount) {
  put(dir_ / "groundtruth.csv", "stamp,s,y,theta,curvature\n0.0,10.0,-1.4,0.0,0.0\n");
  EXPECT_THAT(error(),
              AllOf(HasSubstr("groundtruth.csv"), HasSubstr("1 data rows"), HasSubstr("3")));
}

TEST_F(Malformed, NaNInPoses) {
  put(dir_ / "poses.csv",
      "stamp,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.04,0.04,0,0,0,0,nan\n0.08,0,0,0,0,0,0\n");
  EXPECT_THAT(error(), AllOf(HasSubstr("poses.csv:3"), HasSubstr("'yaw'"), HasSubstr("nan")));
}

TEST_F(Malformed, PartlyEmptyGroundTruthRow) {
  put(dir_ / "groundtruth.csv",
      "stamp,s,y,theta,curvature\n0.0,10.0,-1.4,0.0,0.0\n0.04,10.04,,0.01,0.0\n0.08,,,,\n");
  EXPECT_THAT(error(), AllOf(HasSubstr("groundtruth.csv:3"), HasSubstr("'y'")));
}

TEST_F(Malformed, StampsMustIncrease) {
  put(dir_ / "poses.csv",
      "stamp,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.0,0,0,0,0,0,0\n0.08,0,0,0,0,0,0\n");
  EXPECT_THAT(error(), AllOf(HasSubstr("poses.csv:3"), HasSubstr("stamp")));
}

TEST_F(Malformed, WrongHeader) {
  put(dir_ / "poses.csv", "time,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n");
  EXPECT_THAT(error(), AllOf(HasSubstr("poses.csv:1"), HasSubstr("header")));
}

TEST_F(Malformed, EmptyPcdFile) {  // PCL 1.13.0 would crash on this (issue #5854)
  put(dir_ / "scans/000000.pcd", "");
  EXPECT_THAT(error(), AllOf(HasSubstr("scans/000000.pcd"), HasSubstr("empty")));
  EXPECT_THROW(read_scan((dir_ / "scans/000000.pcd").string()), DatasetError);
}

TEST_F(Malformed, TruncatedBinaryPcd) {
  const std::string b = binary_pcd();
  put(dir_ / "scans/000001.pcd", b.substr(0, b.size() - 5));
  EXPECT_THAT(error(), AllOf(HasSubstr("scans/000001.pcd"), HasSubstr("truncated")));
}

TEST_F(Malformed, PcdWithoutZ) {
  put(dir_ / "scans/000000.pcd",
      "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA "
      "ascii\n1 2\n");
  EXPECT_THAT(error(), AllOf(HasSubstr("scans/000000.pcd"), HasSubstr("'z'")));
}

TEST_F(Malformed, PcdHeaderGarbage) {
  put(dir_ / "scans/000002.pcd", "this is not a point cloud\n");
  EXPECT_THAT(error(), AllOf(HasSubstr("scans/000002.pcd:1"), HasSubstr("unknown header line")));
}

TEST_F(Malformed, AsciiPcdShorterThanHeader) {
  put(dir_ / "scans/000000.pcd",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n");
  EXPECT_THAT(error(), AllOf(HasSubstr("scans/000000.pcd"), HasSubstr("1 points, header says 3")));
}

TEST_F(Malformed, YamlSyntax) {
  put(dir_ / "meta.yaml", "format: edgetrack-dataset-1\nsensor: [2d\n");
  EXPECT_THAT(error(), AllOf(HasSubstr("meta.yaml:"), HasSubstr("YAML syntax")));
}

TEST_F(Malformed, SideDisagreesWithYd) {
  std::string m = kMeta;
  m.replace(m.find("y_d: -1.5"), 9, "y_d: 1.5");
  put(dir_ / "meta.yaml", m);
  EXPECT_THAT(error(), AllOf(HasSubstr("meta.yaml:6"), HasSubstr("'y_d'"), HasSubstr("disagrees")));
}

TEST_F(Malformed, ScheduleSideDisagreesWithYd) {
  put(dir_ / "meta.yaml", std::string(kMeta) +
                              "side_schedule:\n  - {stamp: 0.0, side: left, y_d: -1.5}\n"
                              "  - {stamp: 0.04, side: left, y_d: 1.0}\n");
  EXPECT_THAT(error(), AllOf(HasSubstr("meta.yaml:11"), HasSubstr("side_schedule[1].y_d")));
}

TEST_F(Malformed, MissingMetaField) {
  std::string m = kMeta;
  m.erase(m.find("sensor: 2d\n"), 11);
  put(dir_ / "meta.yaml", m);
  EXPECT_THAT(error(), AllOf(HasSubstr("meta.yaml"), HasSubstr("'sensor'")));
}

TEST_F(Malformed, UnknownSensor) {
  std::string m = kMeta;
  m.replace(m.find("sensor: 2d"), 10, "sensor: 4d");
  put(dir_ / "meta.yaml", m);
  EXPECT_THAT(error(), AllOf(HasSubstr("meta.yaml:3"), HasSubstr("'sensor'")));
}

TEST_F(Malformed, BadSensorPoseValue) {
  std::string m = kMeta;
  m.replace(m.find("z: 0.6"), 6, "z: .nan");
  put(dir_ / "meta.yaml", m);
  EXPECT_THAT(error(), AllOf(HasSubstr("meta.yaml:4"), HasSubstr("sensor_pose.z")));
}

}  // namespace
}  // namespace edgetrack::data
