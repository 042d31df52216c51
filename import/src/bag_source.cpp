// ROS 1 bags through Debian's rosbag_storage. The only file that sees ROS
// headers. Two passes over the bag: the odometry first (small), then the
// scans, streamed to the sink one by one.
#include <nav_msgs/Odometry.h>
#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <Eigen/Geometry>
#include <boost/make_shared.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "bag_check.hpp"
#include "message_check.hpp"
#include "edgetrack/import/sources.hpp"
#include "pose_track.hpp"

namespace edgetrack::importer {
namespace {

constexpr const char* kLaserScan = "sensor_msgs/LaserScan";
constexpr const char* kCloud = "sensor_msgs/PointCloud2";
constexpr const char* kOdometry = "nav_msgs/Odometry";
constexpr const char* kTf = "tf2_msgs/TFMessage";

std::string where(const std::string& file, const std::string& topic, std::size_t index) {
  return file + ": topic " + topic + ", message " + std::to_string(index);
}

// topic -> datatype of every connection in the bag.
std::map<std::string, std::string> topics_of(rosbag::Bag& bag, const std::string& file) {
  rosbag::View all(bag);
  std::map<std::string, std::string> out;
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    const auto [it, fresh] = out.emplace(c->topic, c->datatype);
    if (!fresh && it->second != c->datatype) {
      throw ImportError(file + ": topic " + c->topic + " carries both " + it->second + " and " +
                        c->datatype);
    }
  }
  return out;
}

std::string list(const std::map<std::string, std::string>& topics) {
  std::string s;
  for (const auto& [t, type] : topics) s += (s.empty() ? "" : ", ") + t + " (" + type + ")";
  return s.empty() ? "none" : s;
}

// The topic to read: the one asked for (checked), or the only one of the types.
std::string choose(const std::map<std::string, std::string>& topics, const std::string& asked,
                   const std::set<std::string>& types, const char* what, const std::string& file,
                   bool required) {
  if (!asked.empty()) {
    const auto it = topics.find(asked);
    if (it == topics.end())
      throw ImportError(file + ": topic " + asked + " is not in the bag; topics: " + list(topics));
    if (!types.count(it->second)) {
      throw ImportError(file + ": topic " + asked + " carries " + it->second + ", not " + what);
    }
    return asked;
  }
  std::vector<std::string> found;
  for (const auto& [t, type] : topics) {
    if (types.count(type)) found.push_back(t);
  }
  if (found.size() == 1) return found.front();
  if (found.empty() && !required) return {};
  std::string names;
  for (const auto& t : found) names += " " + t;
  throw ImportError(file + ": " +
                    (found.empty()
                         ? std::string("no ") + what + " topic in the bag; topics: " + list(topics)
                         : std::string("several ") + what + " topics (" + names +
                               " ); choose one with --" +
                               (types.count(kOdometry) ? "odom" : "scan") + "-topic"));
}

template <typename T>
constexpr MessageKind kind_of();
template <>
constexpr MessageKind kind_of<sensor_msgs::LaserScan>() { return MessageKind::LaserScan; }
template <>
constexpr MessageKind kind_of<sensor_msgs::PointCloud2>() { return MessageKind::PointCloud2; }
template <>
constexpr MessageKind kind_of<nav_msgs::Odometry>() { return MessageKind::Odometry; }
template <>
constexpr MessageKind kind_of<tf2_msgs::TFMessage>() { return MessageKind::TFMessage; }

// Reads a message's bytes once, checks them and decodes that buffer, as
// rosbag's MessageInstance::instantiate decodes its own copy (its
// PreDeserialize hook, which fills a __connection_header, is a no-op for
// these four types: none has one; the frame ids are in the messages). Any
// exception from rosbag/roscpp_serialization becomes an ImportError naming
// the message (a truncated or corrupt message overruns its stream).
template <typename T>
boost::shared_ptr<T> instantiate(const rosbag::MessageInstance& m, const std::string& w) {
  // Another definition (name or md5) would be misread: the decoder only
  // knows T's layout.
  if (!m.isType<T>())
    throw ImportError(w + ": is " + m.getDataType() + " (md5 " + m.getMD5Sum() +
                      "), not the expected type");
  // The decoder trusts array length prefixes (message_check.hpp): check them
  // first.
  std::vector<std::uint8_t> bytes;
  std::string bad;
  try {
    bytes.resize(m.size());
    ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
    m.write(out);
    bad = check_message(kind_of<T>(), bytes.data(), bytes.size());
  } catch (const std::exception& e) {
    throw ImportError(w + ": cannot read " + m.getDataType() + ": " + e.what());
  }
  if (!bad.empty()) throw ImportError(w + ": corrupt " + m.getDataType() + ": " + bad);
  auto msg = boost::make_shared<T>();
  try {
    ros::serialization::IStream in(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
    ros::serialization::deserialize(in, *msg);
  } catch (const std::exception& e) {
    throw ImportError(w + ": cannot deserialise " + m.getDataType() + ": " + e.what());
  }
  return msg;
}

double stamp_of(const std_msgs::Header& h, const rosbag::MessageInstance& m) {
  return h.stamp.isZero() ? m.getTime().toSec() : h.stamp.toSec();
}

Eigen::Quaterniond quaternion(const geometry_msgs::Quaternion& q, const std::string& w,
                              const char* field) {
  const Eigen::Quaterniond e(q.w, q.x, q.y, q.z);
  if (!e.coeffs().allFinite() || std::abs(e.norm() - 1.0) > 1e-3) {
    throw ImportError(w + ": field '" + field + "' is not a unit quaternion");
  }
  return e.normalized();
}

Eigen::Vector3d vec(double x, double y, double z, const std::string& w, const char* field) {
  const Eigen::Vector3d v(x, y, z);
  if (!v.allFinite()) throw ImportError(w + ": field '" + field + "' is not finite");
  return v;
}

PoseTrack read_odometry(rosbag::Bag& bag, const std::string& file, const std::string& topic) {
  PoseTrack track;
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  std::size_t i = 0;
  for (const rosbag::MessageInstance& m : view) {
    const std::string w = where(file, topic, i++);
    const auto msg = instantiate<nav_msgs::Odometry>(m, w);
    const auto& p = msg->pose.pose;
    track.add(stamp_of(msg->header, m),
              vec(p.position.x, p.position.y, p.position.z, w, "pose.pose.position"),
              quaternion(p.orientation, w, "pose.pose.orientation"), w);
  }
  return track;
}

// odom_frame -> base_frame transforms published directly on /tf (no chains).
PoseTrack read_tf(rosbag::Bag& bag, const std::string& file, const std::string& topic,
                  const ImportOptions& o) {
  PoseTrack track;
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  std::size_t i = 0;
  auto strip = [](const std::string& f) { return !f.empty() && f[0] == '/' ? f.substr(1) : f; };
  for (const rosbag::MessageInstance& m : view) {
    const std::string w = where(file, topic, i++);
    const auto msg = instantiate<tf2_msgs::TFMessage>(m, w);
    for (const auto& t : msg->transforms) {
      if (strip(t.header.frame_id) != o.odom_frame || strip(t.child_frame_id) != o.base_frame)
        continue;
      const auto& tr = t.transform.translation;
      track.add(stamp_of(t.header, m), vec(tr.x, tr.y, tr.z, w, "transforms.transform.translation"),
                quaternion(t.transform.rotation, w, "transforms.transform.rotation"), w);
    }
  }
  return track;
}

// base_frame -> `frame` composed along the /tf_static tree (child -> parent
// links), or nullopt when the chain does not reach base_frame.
std::optional<data::Pose3> static_mount(rosbag::Bag& bag, const std::string& file,
                                        const std::string& frame, const ImportOptions& o) {
  auto strip = [](const std::string& f) { return !f.empty() && f[0] == '/' ? f.substr(1) : f; };
  std::map<std::string, std::pair<std::string, Eigen::Isometry3d>>
      parent;  // child -> (parent, parent_T_child)
  rosbag::View view(bag, rosbag::TopicQuery("/tf_static"));
  std::size_t i = 0;
  for (const rosbag::MessageInstance& m : view) {
    const std::string w = where(file, "/tf_static", i++);
    const auto msg = instantiate<tf2_msgs::TFMessage>(m, w);
    for (const auto& t : msg->transforms) {
      const auto& tr = t.transform.translation;
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() =
          quaternion(t.transform.rotation, w, "transforms.transform.rotation").toRotationMatrix();
      T.translation() = vec(tr.x, tr.y, tr.z, w, "transforms.transform.translation");
      parent[strip(t.child_frame_id)] = {strip(t.header.frame_id), T};
    }
  }
  Eigen::Isometry3d base_T = Eigen::Isometry3d::Identity();
  std::string f = strip(frame);
  for (std::size_t depth = 0; f != o.base_frame; ++depth) {
    const auto it = parent.find(f);
    if (it == parent.end() || depth > 64) return std::nullopt;  // no chain (or a cycle)
    base_T = it->second.second * base_T;
    f = it->second.first;
  }
  return to_pose(base_T.translation(), Eigen::Quaterniond(base_T.linear()));
}

// The header.frame_id of the first scan message ("" when there is none).
std::string first_frame(rosbag::View& view, bool is_cloud, const std::string& file,
                        const std::string& topic) {
  for (const rosbag::MessageInstance& m : view) {
    const std::string w = where(file, topic, 0);
    return is_cloud ? instantiate<sensor_msgs::PointCloud2>(m, w)->header.frame_id
                    : instantiate<sensor_msgs::LaserScan>(m, w)->header.frame_id;
  }
  return {};
}

RecordedScan from_laserscan(const sensor_msgs::LaserScan& msg, const rosbag::MessageInstance& m,
                            const std::string& w, const ImportOptions& o) {
  LaserScanFields f{msg.angle_min, msg.angle_max, msg.angle_increment,
                    msg.range_min, msg.range_max, msg.ranges};
  RecordedScan s;
  s.stamp = stamp_of(msg.header, m);
  s.points = laserscan_to_points(f, w, o.limits, &s.stats);
  return s;
}

RecordedScan from_cloud(const sensor_msgs::PointCloud2& msg, const rosbag::MessageInstance& m,
                        const std::string& w, const ImportOptions& o) {
  PointCloud2View c;
  c.height = msg.height;
  c.width = msg.width;
  c.point_step = msg.point_step;
  c.row_step = msg.row_step;
  c.is_bigendian = msg.is_bigendian != 0;
  for (const auto& f : msg.fields) c.fields.push_back({f.name, f.offset, f.datatype, f.count});
  c.data = msg.data.data();
  c.size = msg.data.size();
  RecordedScan s;
  s.stamp = stamp_of(msg.header, m);
  s.points = pointcloud2_to_points(c, w, o.limits, &s.stats);
  return s;
}

void read_open_bag(rosbag::Bag& bag, const std::string& file, const ImportOptions& o,
                   ScanSink& sink) {
  const auto topics = topics_of(bag, file);
  const std::string scan_topic = choose(topics, o.scan_topic, {kLaserScan, kCloud},
                                        "sensor_msgs/LaserScan or PointCloud2", file, true);
  const bool is_cloud = topics.at(scan_topic) == kCloud;
  const std::string odom_topic = choose(topics, o.odom_topic, {kOdometry}, kOdometry, file, false);

  PoseTrack track;
  SourceInfo info;
  if (!odom_topic.empty()) {
    track = read_odometry(bag, file, odom_topic);
    info.odometry_source = std::string(kOdometry) + " on " + odom_topic;
  } else if (o.use_tf && topics.count("/tf") && topics.at("/tf") == kTf) {
    track = read_tf(bag, file, "/tf", o);
    if (!track.empty()) info.odometry_source = "/tf " + o.odom_frame + " -> " + o.base_frame;
  }
  if (!info.odometry_source.empty() && track.empty()) {
    throw ImportError(file + ": " + info.odometry_source + " holds no pose");
  }
  info.odometry = !track.empty();
  info.sensor = o.sensor.value_or(is_cloud ? data::SensorKind::Lidar3D : data::SensorKind::Lidar2D);
  info.detail = "topic " + scan_topic + " (" + topics.at(scan_topic) + ") of " +
                std::filesystem::path(file).filename().string();
  rosbag::View view(bag, rosbag::TopicQuery(scan_topic));
  info.expected = view.size();
  if (!o.sensor_pose && topics.count("/tf_static") && topics.at("/tf_static") == kTf) {
    const std::string frame = first_frame(view, is_cloud, file, scan_topic);
    info.sensor_pose = static_mount(bag, file, frame, o);
    if (info.sensor_pose) info.sensor_pose_source = "/tf_static " + o.base_frame + " -> " + frame;
  }
  sink.begin(info);

  std::size_t i = 0;
  for (const rosbag::MessageInstance& m : view) {
    const std::string w = where(file, scan_topic, i++);
    RecordedScan s = is_cloud ? from_cloud(*instantiate<sensor_msgs::PointCloud2>(m, w), m, w, o)
                              : from_laserscan(*instantiate<sensor_msgs::LaserScan>(m, w), m, w, o);
    if (info.odometry) s.pose = track.at(s.stamp);
    sink.add(std::move(s));
  }
}

}  // namespace

void read_bag(const std::string& path, const ImportOptions& options, ScanSink& sink) {
  const std::string file = std::filesystem::path(path).filename().string();
  check_bag_structure(path);  // rosbag does not bounds-check a bag's index (bag_check.cpp)
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw ImportError(path +
                      ": not a readable ROS 1 bag (truncated, unindexed or not a bag; rosbag "
                      "reindex repairs an unindexed one): " +
                      e.what());
  }
  try {
    read_open_bag(bag, file, options, sink);
  } catch (const ImportError&) {
    throw;
  } catch (const rosbag::BagException& e) {  // a chunk cut short, a corrupt index...
    throw ImportError(path + ": corrupt or truncated bag (" + e.what() + ")");
  }
}

}  // namespace edgetrack::importer
