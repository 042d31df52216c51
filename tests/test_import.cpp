// edgetrack import: every format imports with known answers, bad input gives
// the documented errors (file/topic, message index, field), and the issue's
// Done-when command works on the real bag. Bags with known content are written
// here with rosbag_storage itself (the writer side of the library we read with).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sys/wait.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "edgetrack/data/dataset.hpp"
#include "edgetrack/import/importer.hpp"
#include "edgetrack/import/sources.hpp"

namespace fs = std::filesystem;
using edgetrack::importer::ImportError;
using edgetrack::importer::ImportOptions;
using ::testing::HasSubstr;
namespace im = edgetrack::importer;
namespace data = edgetrack::data;

namespace {

const fs::path kReal = fs::path(EDGETRACK_SOURCE_DIR) / "../shared/data/real";

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("edgetrack_import_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The message of the ImportError thrown by f (fails the test if none is thrown).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ImportError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ImportError thrown";
  return {};
}

sensor_msgs::LaserScan laser(double stamp, std::vector<float> ranges) {
  sensor_msgs::LaserScan m;
  m.header.stamp = ros::Time(stamp);
  m.header.frame_id = "laser";
  m.angle_min = -1.0f;
  m.angle_increment = 0.5f;
  m.angle_max = m.angle_min + m.angle_increment * static_cast<float>(ranges.size() - 1);
  m.range_min = 0.1f;
  m.range_max = 10.0f;
  m.ranges = std::move(ranges);
  return m;
}

nav_msgs::Odometry odom(double stamp, double x, double yaw) {
  nav_msgs::Odometry m;
  m.header.stamp = ros::Time(stamp);
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
  m.pose.pose.position.x = x;
  m.pose.pose.orientation.z = std::sin(yaw / 2);
  m.pose.pose.orientation.w = std::cos(yaw / 2);
  return m;
}

sensor_msgs::PointCloud2 cloud(double stamp, const std::vector<Eigen::Vector3f>& pts) {
  sensor_msgs::PointCloud2 m;
  m.header.stamp = ros::Time(stamp);
  m.height = 1;
  m.width = static_cast<std::uint32_t>(pts.size());
  m.point_step = 16;  // x y z + 4 bytes of intensity
  m.row_step = m.point_step * m.width;
  for (const char* n : {"x", "y", "z", "intensity"}) {
    sensor_msgs::PointField f;
    f.name = n;
    f.offset = static_cast<std::uint32_t>(4 * m.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    m.fields.push_back(f);
  }
  m.data.resize(m.row_step);
  for (std::size_t i = 0; i < pts.size(); ++i) std::memcpy(&m.data[16 * i], pts[i].data(), 12);
  return m;
}

// Rows of a dataset's poses as read back by our validating reader.
data::Dataset read_back(const fs::path& dir) { return data::read_dataset(dir.string()); }

}  // namespace

// --- LaserScan -> points ---------------------------------------------------

TEST(LaserScanToPoints, BearingsAndDroppedBeams) {
  im::LaserScanFields s;
  s.angle_min = static_cast<float>(-M_PI / 2);
  s.angle_increment = static_cast<float>(M_PI / 2);
  s.angle_max = static_cast<float>(M_PI / 2);
  s.range_min = 0.2f;
  s.range_max = 5.0f;
  s.ranges = {2.0f, 1.0f, 3.0f};
  im::BeamStats st;
  auto p = im::laserscan_to_points(s, "t", {}, &st);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0].y(), -2.0, 1e-6);       // right
  EXPECT_NEAR(p[1].x(), 1.0, 1e-6);        // ahead
  EXPECT_NEAR(p[2].y(), 3.0, 1e-6);        // left
  s.ranges = {NAN, INFINITY, 0.1f, 6.0f};  // no return, no return, below range_min, above range_max
  s.angle_max = s.angle_min + 3 * s.angle_increment;
  st = {};
  p = im::laserscan_to_points(s, "t", {}, &st);
  EXPECT_TRUE(p.empty());
  EXPECT_EQ(st.non_finite, 2u);
  EXPECT_EQ(st.out_of_range, 2u);
  s.ranges = {1.0f, 4.0f, 2.0f, 3.0f};  // user limit on top of the message's
  EXPECT_EQ(im::laserscan_to_points(s, "t", {0.0, 2.5}).size(), 2u);
}

TEST(LaserScanToPoints, MalformedHeadersNameTheField) {
  im::LaserScanFields s;
  s.angle_min = -1.0f;
  s.angle_max = 1.0f;
  s.angle_increment = 0.0f;
  s.range_max = 10.0f;
  s.ranges = {1.0f, 1.0f, 1.0f};
  EXPECT_THAT(error_of([&] { im::laserscan_to_points(s, "bag: topic /scan, message 3"); }),
              HasSubstr("bag: topic /scan, message 3: field 'angle_increment'"));
  s.angle_increment = 1.0f;
  s.range_min = 20.0f;
  EXPECT_THAT(error_of([&] { im::laserscan_to_points(s, "w"); }), HasSubstr("field 'range_min'"));
  s.range_min = 0.0f;
  s.angle_max = 20.0f;  // 21 beams implied, 3 given
  EXPECT_THAT(error_of([&] { im::laserscan_to_points(s, "w"); }),
              HasSubstr("field 'ranges' has 3 beams"));
  s.angle_max = NAN;
  EXPECT_THAT(error_of([&] { im::laserscan_to_points(s, "w"); }), HasSubstr("field 'angle_max'"));
}

// --- PointCloud2 -> points ---------------------------------------------------

TEST(PointCloud2ToPoints, Float32AndFloat64BothByteOrders) {
  // Two points, x y z as FLOAT64 big-endian at offsets 8, 16, 0 (any order).
  im::PointCloud2View c;
  c.height = 1;
  c.width = 2;
  c.point_step = 24;
  c.row_step = 48;
  c.is_bigendian = true;
  c.fields = {{"z", 0, 8, 1}, {"x", 8, 8, 1}, {"y", 16, 8, 1}};
  std::vector<std::uint8_t> buf(48);
  auto put = [&](std::size_t at, double v) {
    std::uint8_t b[8];
    std::memcpy(b, &v, 8);
    for (int i = 0; i < 8; ++i)
      buf[at + static_cast<std::size_t>(i)] = b[7 - i];  // host is little-endian
  };
  put(0, 3.0), put(8, 1.0), put(16, 2.0);    // (1, 2, 3)
  put(24, 0.0), put(32, 0.0), put(40, 0.0);  // no return
  c.data = buf.data();
  c.size = buf.size();
  im::BeamStats st;
  const auto p = im::pointcloud2_to_points(c, "w", {}, &st);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FLOAT_EQ(p[0].x(), 1.0f);
  EXPECT_FLOAT_EQ(p[0].y(), 2.0f);
  EXPECT_FLOAT_EQ(p[0].z(), 3.0f);
  EXPECT_EQ(st.out_of_range, 1u);
}

TEST(PointCloud2ToPoints, MalformedCloudsNameTheField) {
  const auto m = cloud(1.0, {{1, 2, 3}, {4, 5, 6}});
  im::PointCloud2View c;
  c.height = m.height, c.width = m.width, c.point_step = m.point_step, c.row_step = m.row_step;
  for (const auto& f : m.fields) c.fields.push_back({f.name, f.offset, f.datatype, f.count});
  c.data = m.data.data();
  c.size = m.data.size();
  EXPECT_EQ(im::pointcloud2_to_points(c, "w").size(), 2u);
  c.size = 20;  // truncated data
  EXPECT_THAT(error_of([&] { im::pointcloud2_to_points(c, "w"); }),
              HasSubstr("field 'data' holds 20 bytes"));
  c.size = m.data.size();
  c.fields[2].name = "intensity_z";  // no z
  EXPECT_THAT(error_of([&] { im::pointcloud2_to_points(c, "w"); }),
              HasSubstr("field 'fields.z' is missing"));
  c.fields[2].name = "z";
  c.fields[2].datatype = 2;  // UINT8
  EXPECT_THAT(error_of([&] { im::pointcloud2_to_points(c, "w"); }),
              HasSubstr("field 'fields.z' has datatype 2"));
  c.fields[2].datatype = 7;
  c.fields[2].offset = 14;  // 14 + 4 > point_step 16
  EXPECT_THAT(error_of([&] { im::pointcloud2_to_points(c, "w"); }),
              HasSubstr("lies outside point_step"));
}

// --- JSON range/bearing ------------------------------------------------------

TEST(JsonScan, KnownPointsNullIsNoReturn) {
  const auto s = im::parse_json_scan(
      R"({"ranges": [1.0, null, 2.0, 0.05], "bearings": [0, 0.1, 1.5707963267948966, 3],
                                         "range_min": 0.1, "stamp": 12.5})",
      "a.json");
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_NEAR(s.points[0].x(), 1.0, 1e-6);
  EXPECT_NEAR(s.points[1].y(), 2.0, 1e-6);
  EXPECT_EQ(s.stats.non_finite, 1u);
  EXPECT_EQ(s.stats.out_of_range, 1u);
  EXPECT_TRUE(s.has_stamp);
  EXPECT_DOUBLE_EQ(s.stamp, 12.5);
}

TEST(JsonScan, MalformedInputNamesFileAndField) {
  EXPECT_THAT(
      error_of([] { im::parse_json_scan(R"({"ranges": [1, 2], "bearings": [0]})", "a.json"); }),
      HasSubstr("a.json: field 'ranges' has 2 elements, 'bearings' has 1"));
  EXPECT_THAT(error_of([] { im::parse_json_scan(R"({"ranges": [1]})", "a.json"); }),
              HasSubstr("field 'bearings' is missing"));
  EXPECT_THAT(error_of([] {
                im::parse_json_scan(R"({"ranges": [1, "x"], "bearings": [0, 1]})", "a.json");
              }),
              HasSubstr("field 'ranges[1]' is not a number"));
  EXPECT_THAT(
      error_of([] { im::parse_json_scan(R"({"ranges": [1], "bearings": [null]})", "a.json"); }),
      HasSubstr("field 'bearings[0]' is not finite"));
  EXPECT_THAT(error_of([] { im::parse_json_scan(R"({"ranges": [1, 2], "bear)", "a.json"); }),
              HasSubstr("a.json: not valid JSON"));
  EXPECT_THAT(error_of([] { im::parse_json_scan("[1, 2]", "a.json"); }),
              HasSubstr("expected an object"));
  // A number beyond double range is a clear error, not an escaping
  // nlohmann::out_of_range (found by fuzz_json_scan).
  EXPECT_THAT(error_of([] { im::parse_json_scan(R"({"ranges": [1e980], "bearings": [0]})", "a.json"); }),
              HasSubstr("a.json: unreadable JSON"));
  // A range beyond float is dropped as out of range, never an inf point.
  const auto far = im::parse_json_scan(R"({"ranges": [1e300, 2.0], "bearings": [0, 0]})", "a.json");
  ASSERT_EQ(far.points.size(), 1u);
  EXPECT_TRUE(far.points[0].allFinite());
}

// --- bags with known content -----------------------------------------------

TEST(ImportBag, LaserScanWithOdometryInterpolatesPoses) {
  const fs::path dir = temp_dir("odom");
  const std::string bag_path = (dir / "a.bag").string();
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    for (int k = 0; k <= 10; ++k)
      bag.write("/odom", ros::Time(10.0 + 0.1 * k), odom(10.0 + 0.1 * k, 0.1 * k, 0.05 * k));
    bag.write("/scan", ros::Time(10.25), laser(10.25, {1.0f, NAN, 2.0f, 3.0f, 20.0f}));
    bag.write("/scan", ros::Time(10.55), laser(10.55, {1.0f, 1.0f, 1.0f, 1.0f, 1.0f}));
    bag.write("/scan", ros::Time(10.55),
              laser(10.55, {1.0f, 1.0f, 1.0f, 1.0f, 1.0f}));  // repeated stamp
    bag.write("/scan", ros::Time(12.0),
              laser(12.0, {1.0f, 1.0f, 1.0f, 1.0f, 1.0f}));  // after the odometry
  }
  ImportOptions o;
  o.side = edgetrack::control::Side::Right;
  o.sensor_pose = data::Pose3{0.3, 0.0, 0.2, 0.0, 0.0, 0.0};
  const auto sum = im::import_recording(bag_path, (dir / "out").string(), o);
  EXPECT_EQ(sum.scans_written, 2u);
  EXPECT_EQ(sum.dropped_stamp, 1u);
  EXPECT_EQ(sum.dropped_no_odometry, 1u);
  EXPECT_EQ(sum.beams.non_finite, 1u);
  EXPECT_EQ(sum.beams.out_of_range, 1u);
  EXPECT_THAT(sum.odometry_source, HasSubstr("/odom"));
  const auto d = read_back(dir / "out");
  EXPECT_TRUE(d.meta.odometry);
  EXPECT_EQ(d.meta.sensor, data::SensorKind::Lidar2D);
  EXPECT_EQ(d.meta.side, edgetrack::control::Side::Right);
  EXPECT_DOUBLE_EQ(d.meta.y_d, 1.5);
  EXPECT_DOUBLE_EQ(d.meta.sensor_pose.x, 0.3);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d.poses[0].stamp, 10.25, 1e-9);
  EXPECT_NEAR(d.poses[0].pose.x, 0.25, 1e-9);     // halfway between 0.2 and 0.3
  EXPECT_NEAR(d.poses[0].pose.yaw, 0.125, 1e-9);  // slerp halfway between 0.10 and 0.15
  EXPECT_NEAR(d.poses[1].pose.x, 0.55, 1e-9);
  EXPECT_EQ(data::read_scan(d.scan_path(0)).size(), 3u);
}

TEST(ImportBag, TfGivesPosesAndPointCloud2GivesA3dDataset) {
  const fs::path dir = temp_dir("tf");
  const std::string bag_path = (dir / "b.bag").string();
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    for (int k = 0; k <= 4; ++k) {
      tf2_msgs::TFMessage tf;
      geometry_msgs::TransformStamped t;
      t.header.stamp = ros::Time(1.0 + k);
      t.header.frame_id = "odom";
      t.child_frame_id = "base_link";
      t.transform.translation.y = 2.0 * k;
      t.transform.rotation.w = 1.0;
      tf.transforms.push_back(t);
      t.child_frame_id = "wheel";  // ignored
      tf.transforms.push_back(t);
      bag.write("/tf", t.header.stamp, tf);
    }
    // The mounting: base_link -> mount (0.5 m ahead) -> laser (0.2 m up, turned 90 deg left).
    tf2_msgs::TFMessage st;
    geometry_msgs::TransformStamped a, b;
    a.header.frame_id = "base_link", a.child_frame_id = "mount";
    a.transform.translation.x = 0.5, a.transform.rotation.w = 1.0;
    b.header.frame_id = "mount", b.child_frame_id = "laser";
    b.transform.translation.z = 0.2;
    b.transform.rotation.z = std::sin(M_PI / 4), b.transform.rotation.w = std::cos(M_PI / 4);
    st.transforms = {b, a};
    bag.write("/tf_static", ros::Time(1.0), st);
    auto c = cloud(2.5, {{1, 0, 0}, {0, 0, 0}, {NAN, 1, 1}, {2, 2, 2}});
    c.header.frame_id = "laser";
    bag.write("/points", ros::Time(2.5), c);
  }
  const auto sum = im::import_recording(bag_path, (dir / "out").string(), ImportOptions{});
  EXPECT_EQ(sum.sensor, data::SensorKind::Lidar3D);
  EXPECT_EQ(sum.beams.kept, 2u);
  const auto d = read_back(dir / "out");
  EXPECT_TRUE(d.meta.odometry);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d.poses[0].pose.y, 3.0, 1e-9);
  EXPECT_THAT(sum.sensor_pose_source, HasSubstr("/tf_static base_link -> laser"));
  EXPECT_NEAR(d.meta.sensor_pose.x, 0.5, 1e-9);
  EXPECT_NEAR(d.meta.sensor_pose.z, 0.2, 1e-9);
  EXPECT_NEAR(d.meta.sensor_pose.yaw, M_PI / 2, 1e-9);
  EXPECT_EQ(d.meta.sensor, data::SensorKind::Lidar3D);
}

TEST(ImportBag, ErrorsNameTopicMessageAndField) {
  const fs::path dir = temp_dir("bad");
  const std::string bag_path = (dir / "c.bag").string();
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    bag.write("/scan", ros::Time(1.0), laser(1.0, {1.0f, 1.0f, 1.0f}));
    auto bad = laser(1.1, {1.0f, 1.0f, 1.0f});
    bad.angle_increment = 0.0f;
    bag.write("/scan", ros::Time(1.1), bad);
    bag.write("/odom", ros::Time(1.0), odom(1.0, 0.0, 0.0));
  }
  ImportOptions o;
  o.scan_topic = "/front_scan";
  EXPECT_THAT(
      error_of([&] { im::import_recording(bag_path, (dir / "o1").string(), o); }),
      HasSubstr(
          "c.bag: topic /front_scan is not in the bag; topics: /odom (nav_msgs/Odometry), /scan"));
  o.scan_topic = "/odom";
  EXPECT_THAT(error_of([&] { im::import_recording(bag_path, (dir / "o2").string(), o); }),
              HasSubstr("topic /odom carries nav_msgs/Odometry, not sensor_msgs/LaserScan"));
  o.scan_topic = "/scan";
  o.odom_topic = "/odom";
  EXPECT_THAT(error_of([&] { im::import_recording(bag_path, (dir / "o3").string(), o); }),
              HasSubstr("c.bag: topic /scan, message 1: field 'angle_increment'"));
  EXPECT_FALSE(
      fs::exists(dir / "o3"));  // message 0 was written: a failed import removes what it made
}

TEST(ImportBag, TruncatedAndNonBagFilesAreErrorsNotCrashes) {
  const fs::path dir = temp_dir("trunc");
  const fs::path src = kReal / "ros-bags/scans_demo.bag";
  ASSERT_TRUE(fs::exists(src)) << src;
  std::ifstream in(src, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::size_t keep : {bytes.size() / 2, std::size_t{4000}, std::size_t{13}}) {
    const fs::path cut = dir / ("cut" + std::to_string(keep) + ".bag");
    std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(keep));
    EXPECT_THAT(error_of([&] {
                  im::import_recording(cut.string(), (dir / ("o" + std::to_string(keep))).string(),
                                       {});
                }),
                HasSubstr(cut.string()))
        << keep;
  }
  const fs::path text = dir / "text.bag";
  std::ofstream(text) << "not a bag\n";
  EXPECT_THAT(error_of([&] { im::import_recording(text.string(), (dir / "ot").string(), {}); }),
              HasSubstr("not a readable ROS 1 bag"));
}

// The structural check of import/src/bag_check.cpp: mutated copies of the
// real room_demo.bag. Without it, the three flips below made rosbag_storage
// segfault in readHeaderFromBuffer (an index entry's offset is not
// bounds-checked against its chunk). Layout of room_demo.bag (1 031 557 bytes,
// found by walking its records): bag header at 13, chunks at 4117 and 796041,
// the second chunk's index data record at 1027986 (82 entries of 12 bytes
// from 1028041), the connection record at index_pos 1029025, chunk infos at
// 1031325 and 1031441.
TEST(ImportBag, CorruptRecordsAreErrorsNamingTheRecordNotCrashes) {
  const fs::path dir = temp_dir("corrupt");
  const fs::path src = kReal / "ros-bags/room_demo.bag";
  ASSERT_TRUE(fs::exists(src)) << src;
  std::ifstream in(src, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(bytes.size(), 1031557u);
  ASSERT_EQ(bytes.substr(1027986 + 8, 5), "conn=");  // the layout above holds
  ASSERT_EQ(bytes.substr(1027986 + 21, 6), "count=");

  im::NullSink whole;
  im::read_bag(src.string(), {}, whole);  // the real bag passes the check unchanged
  EXPECT_EQ(whole.count, 360u);

  auto error = [&](const std::string& name, const std::string& b) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
    im::NullSink sink;
    const std::string e = error_of([&] { im::read_bag(p.string(), {}, sink); });
    EXPECT_THAT(e, HasSubstr(p.string() + ": not a readable ROS 1 bag: ")) << name;
    return e;
  };
  auto with = [&](std::size_t pos, const std::string& put) {
    std::string b = bytes;
    b.replace(pos, put.size(), put);
    return b;
  };
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  auto u64 = [](std::uint64_t v) { return std::string(reinterpret_cast<const char*>(&v), 8); };

  // The flips of the earlier mutation run that crashed rosbag (position, new byte).
  const std::vector<std::vector<std::pair<std::size_t, char>>> crashed = {
      {{1028400, '\xfa'}, {1028554, '\xc9'}},
      {{1028413, '\x42'}, {1028552, '\x69'}, {1028696, '\x02'}, {1028952, '\x89'}},
      {{1028513, '\xba'}, {1028604, '\x66'}, {1028984, '\xd3'}, {1028993, '\x1c'}}};
  for (std::size_t k = 0; k < crashed.size(); ++k) {
    std::string b = bytes;
    for (const auto& [pos, c] : crashed[k]) b[pos] = c;
    EXPECT_THAT(error("flip" + std::to_string(k) + ".bag", b),
                testing::AnyOf(HasSubstr("index data record at offset 1027986: entry "),
                               HasSubstr("in the chunk at offset 796041")))
        << k;
  }
  // The first entry's offset far past the chunk.
  EXPECT_THAT(error("offset.bag", with(1028041 + 8, u32(0xfffffff0U))),
              HasSubstr("index data record at offset 1027986: entry 0: offset 4294967280 runs "
                        "past the chunk's uncompressed size 231896"));
  // An offset inside the chunk that is not a message record's start.
  EXPECT_THAT(error("midrecord.bag", with(1028041 + 8, u32(1))),
              HasSubstr("record at offset 1 in the chunk at offset 796041: "));
  // Truncations: in the chunk infos, in the last index record, in a chunk, in the header.
  EXPECT_THAT(error("cut1.bag", bytes.substr(0, 1031500)),
              HasSubstr("chunk info record at offset 1031441: header length"));
  EXPECT_THAT(error("cut2.bag", bytes.substr(0, 1029000)),
              HasSubstr("bag header record at offset 13: index_pos 1029025 lies outside"));
  EXPECT_THAT(error("cut3.bag", bytes.substr(0, 100)),
              HasSubstr("bag header record at offset 13: data length 4027 runs past the end of "
                        "the file (100 bytes)"));
  EXPECT_THAT(error("cut4.bag", bytes.substr(0, 50)),
              HasSubstr("bag header record at offset 13: header length 69 runs past"));
  // A huge index_pos, a zero and a too large chunk_count, one connection too many.
  const std::size_t index_pos = bytes.find("index_pos=") + 10;
  const std::size_t chunk_count = bytes.find("chunk_count=") + 12;
  const std::size_t conn_count = bytes.find("conn_count=") + 11;
  ASSERT_LT(index_pos, 4096u);
  EXPECT_THAT(error("index_pos.bag", with(index_pos, u64(1ULL << 62))),
              HasSubstr("bag header record at offset 13: index_pos 4611686018427387904 lies "
                        "outside the file"));
  EXPECT_THAT(error("zero_chunks.bag", with(chunk_count, u32(0))),
              HasSubstr("bytes follow the 0 chunk info record(s)"));
  EXPECT_THAT(error("more_chunks.bag", with(chunk_count, u32(3))),
              HasSubstr("chunk info record at offset 1031557: starts past the end of the file"));
  EXPECT_THAT(error("more_conns.bag", with(conn_count, u32(2))),
              HasSubstr("connection record at offset 1031325: op is 6, expected 7"));
  // The last index record counts one message more than its chunk info.
  const std::uint32_t count = [&] {
    std::uint32_t c = 0;
    std::memcpy(&c, bytes.data() + 1027986 + 27, 4);
    return c;
  }();
  EXPECT_THAT(error("count.bag", with(1027986 + 27, u32(count + 1))),
              HasSubstr("index data record at offset 1027986: count " + std::to_string(count + 1) +
                        " disagrees with the chunk info's " + std::to_string(count)));
  // A field of the connection record's own header (its data) longer than the
  // record: ros::Header::parse only checks a field against 10^6 bytes and read
  // past its buffer (found by fuzz_bag).
  const std::uint64_t conn_data = [&] {
    std::uint32_t header_len = 0;
    std::memcpy(&header_len, bytes.data() + 1029025, 4);
    return 1029025 + 8 + header_len;
  }();
  EXPECT_THAT(error("conn_field.bag", with(conn_data, u32(60000))),
              HasSubstr("connection record at offset 1029025: a field of the connection header "
                        "runs past its"));
  // Not a version 2.0 bag.
  EXPECT_THAT(error("v12.bag", with(0, "#ROSRECORD V1.2\n")),
              HasSubstr("does not start with '#ROSBAG V2.0'"));
}

// bz2 and lz4 chunks: the check decompresses them (to check the index
// offsets against the real chunk), so compressed bags import as before, and
// a damaged compressed chunk is an error naming the chunk.
TEST(ImportBag, CompressedChunksAreCheckedAndImport) {
  const fs::path dir = temp_dir("compressed");
  for (const auto c : {rosbag::compression::BZ2, rosbag::compression::LZ4}) {
    const std::string name = c == rosbag::compression::BZ2 ? "bz2" : "lz4";
    const std::string bag_path = (dir / (name + ".bag")).string();
    {
      rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
      bag.setCompression(c);
      bag.setChunkThreshold(512);  // several chunks
      for (int k = 0; k < 5; ++k) {
        bag.write("/scan", ros::Time(1.0 + k), laser(1.0 + k, {1.0f, 2.0f, 3.0f}));
      }
    }
    im::NullSink sink;
    im::read_bag(bag_path, {}, sink);
    EXPECT_EQ(sink.count, 5u) << name;

    std::ifstream in(bag_path, std::ios::binary);
    std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t at = b.find("compression=" + name);  // the first chunk's header
    ASSERT_NE(at, std::string::npos);
    std::size_t data = b.find("op=\x05", at) + 40;  // well inside its compressed data
    for (std::size_t i = data; i < data + 16; ++i) b[i] = static_cast<char>(~b[i]);
    const fs::path bad = dir / (name + "-damaged.bag");
    std::ofstream(bad, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
    EXPECT_THAT(error_of([&] { im::read_bag(bad.string(), {}, sink); }),
                testing::AllOf(HasSubstr(": not a readable ROS 1 bag: chunk record at offset 4117"),
                               HasSubstr(name + " data does not decompress")))
        << name;
  }
}

TEST(ImportBag, ShortPointCloud2DataNamesTheMessage) {
  const fs::path dir = temp_dir("cloud");
  const std::string bag_path = (dir / "d.bag").string();
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    bag.write("/points", ros::Time(1.0), cloud(1.0, {{1, 2, 3}, {4, 5, 6}}));
    auto bad = cloud(2.0, {{1, 2, 3}, {4, 5, 6}});
    bad.data.resize(20);  // 2 points of 16 bytes announced, 20 bytes sent
    bag.write("/points", ros::Time(2.0), bad);
  }
  EXPECT_THAT(error_of([&] { im::import_recording(bag_path, (dir / "o").string(), {}); }),
              HasSubstr("d.bag: topic /points, message 1: field 'data' holds 20 bytes, height x "
                        "row_step needs 32"));
}

// roscpp_serialization trusts length prefixes: a corrupt array length made
// it allocate gigabytes for a TFMessage (fuzz_bag, out of memory) before
// noticing the short stream. The prefixes are checked first.
TEST(ImportBag, HugeArrayLengthsAreErrorsNotAllocations) {
  const fs::path dir = temp_dir("lengths");
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  auto write_patched = [&](const std::string& name, auto&& fill, const std::string& marker, long offset) {
    const fs::path path = dir / name;
    {
      rosbag::Bag bag(path.string(), rosbag::bagmode::Write);
      fill(bag);
    }
    std::ifstream in(path, std::ios::binary);
    std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t at = b.find(marker);
    EXPECT_NE(at, std::string::npos) << name;
    // The length field lies `offset` bytes from the marker.
    if (at != std::string::npos) b.replace(static_cast<std::size_t>(static_cast<long>(at) + offset), 4, u32(0x7ffffff0U));
    std::ofstream(path, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
    return path.string();
  };
  // /tf: the transforms count sits just before the first header's seq.
  const std::string tf = write_patched(
      "tf.bag",
      [](rosbag::Bag& bag) {
        tf2_msgs::TFMessage m;
        geometry_msgs::TransformStamped t;
        t.header.seq = 0xC0FFEE42U;
        t.header.stamp = ros::Time(1.0);
        t.header.frame_id = "odom";
        t.child_frame_id = "base_link";
        t.transform.rotation.w = 1.0;
        m.transforms.push_back(t);
        bag.write("/tf", ros::Time(1.0), m);
        bag.write("/points", ros::Time(1.0), cloud(1.0, {{1, 2, 3}}));
      },
      u32(0xC0FFEE42U), -4);
  EXPECT_THAT(error_of([&] { im::import_recording(tf, (dir / "o1").string(), {}); }),
              HasSubstr("tf.bag: topic /tf, message 0: corrupt tf2_msgs/TFMessage: field 'transforms' needs"));
  // /scan: the ranges count follows range_max.
  const std::string scan = write_patched(
      "scan.bag",
      [](rosbag::Bag& bag) {
        auto m = laser(1.0, {1.0f, 2.0f});
        m.range_max = 1234.5f;
        bag.write("/scan", ros::Time(1.0), m);
      },
      [] { const float f = 1234.5f; return std::string(reinterpret_cast<const char*>(&f), 4); }(), 4);
  EXPECT_THAT(error_of([&] { im::import_recording(scan, (dir / "o2").string(), {}); }),
              HasSubstr("scan.bag: topic /scan, message 0: corrupt sensor_msgs/LaserScan: field 'ranges' needs"));
}

// The decoder only knows the compiled-in layout: a message of another
// definition (a different md5 under the same type name, e.g. a custom
// sensor_msgs fork) is refused before its bytes are decoded as one.
TEST(ImportBag, AMessageOfAnotherDefinitionIsNotTheExpectedType) {
  const fs::path dir = temp_dir("md5");
  const fs::path good = dir / "scan.bag";
  {
    rosbag::Bag bag(good.string(), rosbag::bagmode::Write);
    bag.write("/scan", ros::Time(1.0), laser(1.0, {1.0f, 2.0f}));
  }
  EXPECT_NO_THROW(im::import_recording(good.string(), (dir / "o1").string(), {}));
  std::ifstream in(good, std::ios::binary);
  std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string md5 = ros::message_traits::MD5Sum<sensor_msgs::LaserScan>::value();
  std::string other = md5;
  other[0] = other[0] == '0' ? '1' : '0';
  int replaced = 0;
  for (std::size_t at = b.find(md5); at != std::string::npos; at = b.find(md5, at)) {
    b.replace(at, md5.size(), other);
    ++replaced;
  }
  EXPECT_GT(replaced, 0);  // the connection records carry it
  const fs::path patched = dir / "other.bag";
  std::ofstream(patched, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
  EXPECT_THAT(error_of([&] { im::import_recording(patched.string(), (dir / "o2").string(), {}); }),
              HasSubstr("other.bag: topic /scan, message 0: is sensor_msgs/LaserScan (md5 " + other +
                        "), not the expected type"));
  EXPECT_FALSE(fs::exists(dir / "o2"));
}

// --- the real recordings -----------------------------------------------------

TEST(ImportReal, ScansDemoBagFrontScanWithoutOdometry) {
  const fs::path dir = temp_dir("demo");
  ImportOptions o;
  o.scan_topic = "/front_scan";
  std::size_t calls = 0, total = 0;
  const auto sum =
      im::import_recording((kReal / "ros-bags/scans_demo.bag").string(), (dir / "w").string(), o,
                           [&](std::size_t, std::size_t t) { ++calls, total = t; });
  EXPECT_EQ(sum.scans_written + sum.dropped_stamp, 331u);  // README: 331 scans on /front_scan
  EXPECT_EQ(calls, 331u);
  EXPECT_EQ(total, 331u);
  const auto d = read_back(dir / "w");
  EXPECT_FALSE(d.meta.odometry);
  for (const auto& p : d.poses) EXPECT_EQ(p.pose.x, 0.0);
  const auto pts = data::read_scan(d.scan_path(0));
  EXPECT_GT(pts.size(), 300u);
  EXPECT_LE(pts.size(), 726u);  // 726 beams
  for (const auto& p : pts) ASSERT_TRUE(p.allFinite());
}

TEST(ImportReal, OrchardPcdFileAndFolder) {
  const fs::path dir = temp_dir("pcd");
  auto sum = im::import_recording((kReal / "orchard-ouster/orchard_colored.pcd").string(),
                                  (dir / "one").string(), {});
  EXPECT_EQ(sum.scans_written, 1u);
  EXPECT_EQ(sum.sensor, data::SensorKind::Lidar3D);
  EXPECT_EQ(sum.beams.kept, 65536u - 17673u);  // README: 17,673 points are (0,0,0), no return
  sum = im::import_recording((kReal / "orchard-ouster").string(), (dir / "both").string(), {});
  EXPECT_EQ(sum.scans_written, 2u);
  const auto d = read_back(dir / "both");
  EXPECT_FALSE(d.meta.odometry);
  EXPECT_EQ(d.meta.sensor, data::SensorKind::Lidar3D);
  EXPECT_NEAR(d.poses[1].stamp - d.poses[0].stamp, 0.1, 1e-12);
}

TEST(ImportReal, LaserLineExtractionJsonFolder) {
  const fs::path dir = temp_dir("json");
  ImportOptions o;
  o.limits.min = 0.15;  // README: ranges under 0.15 m are self-hits
  const auto sum =
      im::import_recording((kReal / "laser-line-extraction").string(), (dir / "j").string(), o);
  EXPECT_EQ(sum.format, im::SourceFormat::JsonFolder);
  EXPECT_EQ(sum.scans_written, 6u);
  EXPECT_EQ(sum.beams.kept + sum.beams.out_of_range + sum.beams.non_finite, 6u * 541u);
  EXPECT_GT(sum.beams.out_of_range, 0u);
  EXPECT_EQ(read_back(dir / "j").meta.sensor, data::SensorKind::Lidar2D);
}

TEST(ImportFormat, UnknownAndEmptySourcesAreErrors) {
  const fs::path dir = temp_dir("fmt");
  EXPECT_THAT(error_of([&] { im::detect_format((dir / "nope.bag").string()); }),
              HasSubstr("no such file"));
  std::ofstream(dir / "a.txt") << "x";
  EXPECT_THAT(error_of([&] { im::detect_format((dir / "a.txt").string()); }),
              HasSubstr("unknown format"));
  EXPECT_THAT(error_of([&] { im::detect_format(dir.string()); }),
              HasSubstr("neither .pcd nor .json"));
  std::ofstream(dir / "bad.json") << R"({"ranges": [1, 2, 3], "bearings": [0, 1]})";
  EXPECT_THAT(error_of([&] {
                im::import_recording((dir / "bad.json").string(), (dir / "o").string(), {});
              }),
              HasSubstr("bad.json: field 'ranges' has 3 elements"));
}

// --- the issue's Done-when, through the command line ---------------------------

namespace {
int sh(const std::string& cmd) {
  const int status = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

TEST(ImportCli, DoneWhenImportThenScan2edge) {
  const fs::path dir = temp_dir("cli");
  const std::string bin = EDGETRACK_BIN;
  ASSERT_EQ(sh(bin + " import " + (kReal / "ros-bags/scans_demo.bag").string() +
               " --scan-topic /front_scan --out " + (dir / "w").string()),
            0);
  ASSERT_EQ(sh(bin + " scan2edge " + (dir / "w").string() + " --out " + (dir / "w.csv").string()),
            0);
  std::ifstream in(dir / "w.csv");
  std::string line;
  std::size_t rows = 0;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("stamp,valid,s,y,theta,curvature", 0), 0u);
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, read_back(dir / "w").size());
  EXPECT_NE(sh(bin + " import " + (kReal / "ros-bags/scans_demo.bag").string() +
               " --scan-topic /nope --out " + (dir / "x").string()),
            0);
  EXPECT_EQ(sh(bin + " import --help"), 0);
}

namespace {
struct ValidRows {
  std::size_t rows = 0;
  std::vector<double> y, theta;  // of the valid ones
};

// import SRC with ARGS, then scan2edge with the defaults; the CSV's valid rows.
ValidRows import_and_track(const fs::path& src, const std::string& args, const fs::path& dir) {
  const std::string bin = EDGETRACK_BIN;
  ValidRows out;
  if (sh(bin + " import " + src.string() + " " + args + " --out " + (dir / "d").string()) != 0 ||
      sh(bin + " scan2edge " + (dir / "d").string() + " --out " + (dir / "e.csv").string()) != 0) {
    ADD_FAILURE() << "import or scan2edge failed on " << src;
    return out;
  }
  std::ifstream in(dir / "e.csv");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    ++out.rows;
    std::stringstream ss(line);
    std::string f[5];
    for (auto& x : f) std::getline(ss, x, ',');
    if (f[1] != "1") continue;
    out.y.push_back(std::stod(f[3]));
    out.theta.push_back(std::stod(f[4]));
  }
  return out;
}
}  // namespace

// The static robot of scans_demo.bag sees a wall 2.85 m to its right (2.81 m
// to the rear scanner's left) with furniture 0.9-1.3 m away in between. The
// furniture was the seed and hid the wall: 116 of 331 front scans valid, 143
// of 330 rear (docs/real_data.md). Now the wall is the edge on nearly every
// scan, and no valid edge puts the robot on the wrong side of its structure
// (the JSON scans' fifth was valid at y = +4.33 m on the left).
TEST(ImportCli, RealWallsBehindFurnitureAreFollowedOnTheirSide) {
  const fs::path dir = temp_dir("walls");
  const fs::path bag = kReal / "ros-bags/scans_demo.bag";
  struct Case {
    const char* name;
    fs::path src;
    std::string args;
    double wall;  // m, the raw line fit's y (0: no single wall)
  };
  const Case cases[] = {
      {"front", bag, "--scan-topic /front_scan --side right --y-d 2.8", 2.846},
      {"rear", bag, "--scan-topic /rear_scan --side left --y-d -2.7", -2.81},
      {"json", kReal / "laser-line-extraction", "--side left --y-d -1.5 --min-range 0.15", 0.0},
  };
  for (const Case& c : cases) {
    fs::create_directories(dir / c.name);
    const ValidRows r = import_and_track(c.src, c.args, dir / c.name);
    ASSERT_GT(r.rows, 0u) << c.name;
    const double side = c.args.find("right") != std::string::npos ? 1.0 : -1.0;
    std::size_t on_wall = 0;
    for (std::size_t i = 0; i < r.y.size(); ++i) {
      EXPECT_GT(side * r.y[i], 0.0) << c.name << " valid row " << i;
      EXPECT_LT(std::abs(r.theta[i]), 0.5 * M_PI) << c.name << " valid row " << i;
      on_wall += std::abs(r.y[i] - c.wall) < 0.15;
    }
    if (c.wall == 0.0) continue;
    EXPECT_GE(r.y.size(), 0.9 * static_cast<double>(r.rows)) << c.name;
    EXPECT_GE(on_wall + 5, r.y.size()) << c.name;  // all but 5 on the wall
  }
}

// `edgetrack regress` end to end on the foreign dataset: a golden moved by
// 1 cm on one scan is a regression (exit 1), --update repairs it (exit 0).
TEST(RegressCli, CatchesAMovedGoldenAndUpdateRewritesIt) {
  const fs::path dir = temp_dir("regress");
  const fs::path src = fs::path(EDGETRACK_SOURCE_DIR) / "tests/data";
  const std::string bin = EDGETRACK_BIN;
  const std::string args = " regress foreign-wall-2d --manifest " +
                           (src / "regress.yaml").string() + " --golden-dir " + dir.string();
  {
    std::ifstream in(src / "golden/foreign-wall-2d.csv");
    std::ofstream out(dir / "foreign-wall-2d.csv");
    std::string line;
    for (int n = 0; std::getline(in, line); ++n) {
      if (n == 20) {  // a valid row: stamp,1,s,y,...; move y by 1 cm
        std::vector<std::string> f;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
        ASSERT_EQ(f.at(1), "1");
        f[3] = std::to_string(std::stod(f[3]) + 0.01);
        line.clear();
        for (std::size_t i = 0; i < f.size(); ++i) line += (i ? "," : "") + f[i];
      }
      out << line << '\n';
    }
  }
  EXPECT_EQ(sh(bin + args), 1);
  EXPECT_EQ(sh(bin + args + " --update"), 0);
  EXPECT_EQ(sh(bin + args), 0);
  EXPECT_EQ(sh(bin + " regress --manifest " + (dir / "none.yaml").string()),
            1);  // nothing to run is an error
}
