// Writes the seed bags of fuzz/corpus/bag/ with rosbag_storage's own writer:
// small bags (a few KB) of each kind read_bag takes, so that the fuzzer
// starts from valid record structures and mutates them.
//   seed-scan-odom.bag      /scan LaserScan + /odom Odometry, uncompressed,
//                           a small chunk threshold: 3 chunks, 2 connections
//   seed-scan-odom-bz2.bag  the same, bz2 chunks
//   seed-scan-odom-lz4.bag  the same, lz4 chunks
//   seed-cloud-tf.bag       /points PointCloud2 + /tf + /tf_static
// Not part of the build (one run makes the corpus). From the repository root:
//   g++ -std=c++17 -O1 fuzz/seed_bag.cpp -o /tmp/seed_bag -I/usr/include/pluginlib \
//     -I/usr/include/class_loader -I/usr/include/rcpputils -I/usr/include/rcutils \
//     -I/usr/include/ament_index_cpp -lrosbag_storage -lrostime -lroscpp_serialization \
//     -lcpp_common -lconsole_bridge -lclass_loader -lrcpputils -lrcutils -lament_index_cpp
//   /tmp/seed_bag fuzz/corpus/bag
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstring>
#include <string>

namespace {

sensor_msgs::LaserScan laser(double t) {
  sensor_msgs::LaserScan m;
  m.header.stamp = ros::Time(t);
  m.header.frame_id = "laser";
  m.angle_min = -1.5f;
  m.angle_increment = 0.25f;
  m.angle_max = m.angle_min + 12 * m.angle_increment;
  m.range_min = 0.1f;
  m.range_max = 20.0f;
  for (int i = 0; i < 13; ++i)
    m.ranges.push_back(i == 3 ? NAN : 2.0f + 0.1f * static_cast<float>(i));
  return m;
}

nav_msgs::Odometry odom(double t) {
  nav_msgs::Odometry m;
  m.header.stamp = ros::Time(t);
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
  m.pose.pose.position.x = 0.5 * t;
  m.pose.pose.orientation.w = 1.0;
  return m;
}

void scan_odom(const std::string& path, rosbag::compression::CompressionType c) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.setCompression(c);
  bag.setChunkThreshold(700);  // bytes: a new chunk every few messages
  for (int k = 0; k < 6; ++k) {
    const double t = 100.0 + 0.1 * k;
    bag.write("/odom", ros::Time(t), odom(t));
    if (k % 2 == 1) bag.write("/scan", ros::Time(t + 0.02), laser(t + 0.02));
  }
}

geometry_msgs::TransformStamped transform(double t, const char* parent, const char* child,
                                          double x) {
  geometry_msgs::TransformStamped s;
  s.header.stamp = ros::Time(t);
  s.header.frame_id = parent;
  s.child_frame_id = child;
  s.transform.translation.x = x;
  s.transform.rotation.w = 1.0;
  return s;
}

void cloud_tf(const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  tf2_msgs::TFMessage st;
  st.transforms.push_back(transform(1.0, "base_link", "lidar", 0.3));
  bag.write("/tf_static", ros::Time(1.0), st);
  for (int k = 0; k < 3; ++k) {
    const double t = 1.0 + 0.1 * k;
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(transform(t, "odom", "base_link", 0.2 * k));
    bag.write("/tf", ros::Time(t), tf);
  }
  sensor_msgs::PointCloud2 m;
  m.header.stamp = ros::Time(1.05);
  m.header.frame_id = "lidar";
  m.height = 1;
  m.width = 4;
  m.point_step = 12;
  m.row_step = 48;
  for (const char* n : {"x", "y", "z"}) {
    sensor_msgs::PointField f;
    f.name = n;
    f.offset = static_cast<std::uint32_t>(4 * m.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    m.fields.push_back(f);
  }
  m.data.resize(48);
  const float xyz[12] = {1, 2, 0, 1.5f, 2, 0, 2, 2, 0.5f, 2.5f, 2, 0};
  std::memcpy(m.data.data(), xyz, sizeof xyz);
  bag.write("/points", ros::Time(1.05), m);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  scan_odom(dir + "/seed-scan-odom.bag", rosbag::compression::Uncompressed);
  scan_odom(dir + "/seed-scan-odom-bz2.bag", rosbag::compression::BZ2);
  scan_odom(dir + "/seed-scan-odom-lz4.bag", rosbag::compression::LZ4);
  cloud_tf(dir + "/seed-cloud-tf.bag");
  return 0;
}
