// meta.yaml: reading with validation, writing; DatasetError; side schedule.
#include "meta.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace edgetrack::data {
namespace {

const char* kFile = "meta.yaml";

std::size_t line_of(const YAML::Node& n) { return static_cast<std::size_t>(n.Mark().line) + 1; }

[[noreturn]] void fail(const YAML::Node& n, const std::string& what) {
  throw DatasetError(kFile, n.Mark().is_null() ? 0 : line_of(n), what);
}

YAML::Node need(const YAML::Node& parent, const std::string& key, const std::string& where) {
  const YAML::Node n = parent[key];
  if (!n) fail(parent, "missing field '" + where + key + "'");
  return n;
}

double number(const YAML::Node& parent, const std::string& key, const std::string& where) {
  const YAML::Node n = need(parent, key, where);
  double v = NAN;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(n, "field '" + where + key + "' is not a number");
  }
  if (!std::isfinite(v)) fail(n, "field '" + where + key + "' is not finite");
  return v;
}

control::Side side_of(const YAML::Node& parent, const std::string& where) {
  const YAML::Node n = need(parent, "side", where);
  const std::string s = n.IsScalar() ? n.as<std::string>() : "";
  if (s == "left") return control::Side::Left;
  if (s == "right") return control::Side::Right;
  fail(n, "field '" + where + "side' must be left or right, got '" + s + "'");
}

void check_sign(const YAML::Node& n, control::Side side, double y_d, const std::string& where) {
  if (y_d == 0.0 || (y_d > 0.0) != (side == control::Side::Right)) {
    fail(n, "field '" + where + "y_d' = " + std::to_string(y_d) + " disagrees with side '" +
                control::to_string(side) + "' (y_d > 0 means the structure is on the right)");
  }
}

}  // namespace

DatasetError::DatasetError(std::string file, std::size_t line, const std::string& what)
    : std::runtime_error(file + (line ? ":" + std::to_string(line) : std::string()) + ": " + what),
      file_(std::move(file)),
      line_(line) {}

SideChange side_at(const DatasetMeta& meta, double stamp) {
  SideChange c{0.0, meta.side, meta.y_d, std::nullopt};
  for (const SideChange& e : meta.side_schedule) {
    if (e.stamp <= stamp) c = e;
  }
  return c;
}

DatasetMeta read_meta(const std::string& dir) {
  const auto path = std::filesystem::path(dir) / kFile;
  if (!std::filesystem::exists(path)) throw DatasetError(kFile, 0, "missing");
  std::ifstream is(path, std::ios::binary);
  std::ostringstream text;
  text << is.rdbuf();
  if (!is) throw DatasetError(kFile, 0, "unreadable");
  return parse_meta(text.str());
}

DatasetMeta parse_meta(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw DatasetError(kFile, static_cast<std::size_t>(e.mark.line) + 1, "YAML syntax: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw DatasetError(kFile, 0, std::string("cannot read: ") + e.what());
  }
  if (!root.IsMap()) throw DatasetError(kFile, 0, "is not a YAML mapping");
  DatasetMeta m;
  const YAML::Node fmt = need(root, "format", "");
  if (!fmt.IsScalar() || fmt.as<std::string>() != kDatasetFormat) {
    fail(fmt, std::string("field 'format' must be '") + kDatasetFormat + "'");
  }
  const YAML::Node sensor = need(root, "sensor", "");
  try {
    m.sensor = sensor_kind_from_string(sensor.IsScalar() ? sensor.as<std::string>() : "");
  } catch (const std::invalid_argument& e) {
    fail(sensor, std::string("field 'sensor': ") + e.what());
  }
  const YAML::Node sp = need(root, "sensor_pose", "");
  if (!sp.IsMap()) fail(sp, "field 'sensor_pose' must be a mapping {x, y, z, roll, pitch, yaw}");
  m.sensor_pose = {number(sp, "x", "sensor_pose."),     number(sp, "y", "sensor_pose."),
                   number(sp, "z", "sensor_pose."),     number(sp, "roll", "sensor_pose."),
                   number(sp, "pitch", "sensor_pose."), number(sp, "yaw", "sensor_pose.")};
  m.side = side_of(root, "");
  m.y_d = number(root, "y_d", "");
  check_sign(root["y_d"], m.side, m.y_d, "");
  const YAML::Node odo = need(root, "odometry", "");
  try {
    m.odometry = odo.as<bool>();
  } catch (const YAML::Exception&) {
    fail(odo, "field 'odometry' must be true or false");
  }
  if (root["description"] && root["description"].IsScalar()) {
    m.description = root["description"].as<std::string>();
  }
  if (const YAML::Node sched = root["side_schedule"]) {
    if (!sched.IsSequence() || sched.size() == 0) {
      fail(sched, "field 'side_schedule' must be a non-empty list of {stamp, side, y_d}");
    }
    for (std::size_t i = 0; i < sched.size(); ++i) {
      const YAML::Node e = sched[i];
      const std::string where = "side_schedule[" + std::to_string(i) + "].";
      if (!e.IsMap())
        fail(e, "field '" + where.substr(0, where.size() - 1) + "' must be a mapping");
      SideChange c;
      c.stamp = number(e, "stamp", where);
      c.side = side_of(e, where);
      c.y_d = number(e, "y_d", where);
      check_sign(e["y_d"], c.side, c.y_d, where);
      if (e["s"]) c.s = number(e, "s", where);
      if (!m.side_schedule.empty() && !(c.stamp > m.side_schedule.back().stamp)) {
        fail(e["stamp"], "field '" + where + "stamp' must increase along the schedule");
      }
      m.side_schedule.push_back(c);
    }
    const SideChange& first = m.side_schedule.front();
    if (first.side != m.side || first.y_d != m.y_d) {
      fail(sched[0], "field 'side_schedule[0]' must repeat the top-level side and y_d");
    }
  }
  return m;
}

void write_meta(const std::string& dir, const DatasetMeta& m) {
  YAML::Emitter out;
  // Same 10 significant digits as the CSV files, so a schedule stamp equals
  // the poses.csv stamp it was taken from once both are parsed back.
  out.SetDoublePrecision(10);
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kDatasetFormat;
  out << YAML::Key << "sensor" << YAML::Value << to_string(m.sensor);
  out << YAML::Key << "sensor_pose" << YAML::Value << YAML::Flow << YAML::BeginMap;
  const Pose3& p = m.sensor_pose;
  out << YAML::Key << "x" << YAML::Value << p.x << YAML::Key << "y" << YAML::Value << p.y
      << YAML::Key << "z" << YAML::Value << p.z << YAML::Key << "roll" << YAML::Value << p.roll
      << YAML::Key << "pitch" << YAML::Value << p.pitch << YAML::Key << "yaw" << YAML::Value
      << p.yaw;
  out << YAML::EndMap;
  out << YAML::Key << "side" << YAML::Value << control::to_string(m.side);
  out << YAML::Key << "y_d" << YAML::Value << m.y_d;
  out << YAML::Key << "odometry" << YAML::Value << m.odometry;
  out << YAML::Key << "description" << YAML::Value << m.description;
  if (!m.side_schedule.empty()) {
    out << YAML::Key << "side_schedule" << YAML::Value << YAML::BeginSeq;
    for (const SideChange& c : m.side_schedule) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "stamp" << YAML::Value << c.stamp
          << YAML::Key << "side" << YAML::Value << control::to_string(c.side) << YAML::Key << "y_d"
          << YAML::Value << c.y_d;
      if (c.s) out << YAML::Key << "s" << YAML::Value << *c.s;
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
  std::ofstream os(std::filesystem::path(dir) / kFile);
  if (!os) throw std::runtime_error("cannot write " + dir + "/" + kFile);
  os << out.c_str() << '\n';
  if (!os) throw std::runtime_error("cannot write " + dir + "/" + kFile);
}

}  // namespace edgetrack::data
