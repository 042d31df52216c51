// PCD and JSON files: one scan per file, no odometry.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "edgetrack/data/dataset.hpp"
#include "edgetrack/import/sources.hpp"

namespace edgetrack::importer {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImportError(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string name_of(const std::vector<std::string>& files) {
  if (files.size() == 1) return fs::path(files.front()).filename().string();
  return std::to_string(files.size()) + " files of " +
         fs::path(files.front()).parent_path().filename().string() + "/";
}

}  // namespace

void read_pcd_files(const std::vector<std::string>& files, const ImportOptions& o, ScanSink& sink) {
  if (files.empty()) throw ImportError("no PCD file to import");
  SourceInfo info;
  info.sensor = o.sensor.value_or(data::SensorKind::Lidar3D);
  info.detail = "PCD " + name_of(files);
  info.expected = files.size();
  sink.begin(info);
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::vector<Eigen::Vector3f> raw;
    try {
      raw = data::read_scan(files[i]);  // validates the header; drops non-finite points
    } catch (const data::DatasetError& e) {
      throw ImportError(e.what());
    }
    RecordedScan s;
    s.stamp = static_cast<double>(i) * o.period;
    s.points.reserve(raw.size());
    for (const auto& p : raw) {
      const double r = p.cast<double>().norm();
      if (r == 0.0 || r < o.limits.min || (o.limits.max > 0.0 && r > o.limits.max)) {
        ++s.stats.out_of_range;  // (0,0,0) is "no return" in unorganised Ouster/Velodyne clouds
        continue;
      }
      s.points.push_back(p);
    }
    s.stats.kept = s.points.size();
    sink.add(std::move(s));
  }
}

void read_json_files(const std::vector<std::string>& files, const ImportOptions& o,
                     ScanSink& sink) {
  if (files.empty()) throw ImportError("no JSON file to import");
  // Parse all first: stamps are taken from the files only when every file has one.
  std::vector<JsonScan> scans;
  scans.reserve(files.size());
  bool stamped = true;
  for (const auto& f : files) {
    scans.push_back(parse_json_scan(slurp(f), f, o.limits));
    stamped = stamped && scans.back().has_stamp;
  }
  SourceInfo info;
  info.sensor = o.sensor.value_or(data::SensorKind::Lidar2D);
  info.detail = "JSON range/bearing scans, " + name_of(files);
  info.expected = files.size();
  sink.begin(info);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    RecordedScan s;
    s.stamp = stamped ? scans[i].stamp : static_cast<double>(i) * o.period;
    s.points = std::move(scans[i].points);
    s.stats = scans[i].stats;
    sink.add(std::move(s));
  }
}

}  // namespace edgetrack::importer
