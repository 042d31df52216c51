// The validating dataset reader: every check names the file and line/field.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "csv.hpp"
#include "edgetrack/data/dataset.hpp"
#include "meta.hpp"
#include "pcd.hpp"
#include "tables.hpp"

namespace edgetrack::data {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kPoseCols = {"stamp", "x", "y", "z", "roll", "pitch", "yaw"};
const std::vector<std::string> kGtCols = {"stamp", "s", "y", "theta", "curvature"};
const std::vector<std::string> kEdgeCols = {"x", "y"};

std::vector<StampedPose> poses_from(const std::vector<csv::Row>& rows, const std::string& name) {
  std::vector<StampedPose> out;
  for (const auto& r : rows) {
    double v[7];
    for (std::size_t c = 0; c < 7; ++c) v[c] = csv::number(name, r, c, kPoseCols);
    if (!out.empty() && !(v[0] > out.back().stamp)) {
      throw DatasetError(name, r.line, "field 'stamp' does not increase (" + r.fields[0] + ")");
    }
    out.push_back({v[0], {v[1], v[2], v[3], v[4], v[5], v[6]}});
  }
  return out;
}

void check_count(const std::string& name, std::size_t rows, std::size_t expected) {
  if (rows != expected) {
    throw DatasetError(
        name, 0,
        "has " + std::to_string(rows) + " data rows, poses.csv has " + std::to_string(expected));
  }
}

void check_stamp(const std::string& name, const csv::Row& r, double stamp, double expected) {
  if (std::abs(stamp - expected) > 1e-6 * std::max(1.0, std::abs(expected))) {
    throw DatasetError(
        name, r.line,
        "field 'stamp' = " + r.fields[0] + " differs from the stamp of the same row in poses.csv");
  }
}

const char* kGtFile = "groundtruth.csv";

std::vector<GroundTruthRow> groundtruth_from(const std::vector<csv::Row>& rows,
                                             const std::vector<StampedPose>& poses) {
  const std::string name = kGtFile;
  check_count(name, rows.size(), poses.size());
  std::vector<GroundTruthRow> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const csv::Row& r = rows[i];
    GroundTruthRow g;
    g.stamp = csv::number(name, r, 0, kGtCols);
    check_stamp(name, r, g.stamp, poses[i].stamp);
    int empty = 0;
    for (std::size_t c = 1; c < 5; ++c) empty += r.fields[c].empty() ? 1 : 0;
    if (empty == 4) {  // no structure here: legal, and never a made-up number
      out.push_back(g);
      continue;
    }
    control::FrenetState st;
    st.s = csv::number(name, r, 1, kGtCols);  // a partly empty row fails here, naming the field
    st.y = csv::number(name, r, 2, kGtCols);
    st.theta = csv::number(name, r, 3, kGtCols);
    st.curvature = csv::number(name, r, 4, kGtCols);
    g.state = st;
    out.push_back(g);
  }
  return out;
}

void check_scans(const Dataset& d) {
  const fs::path scans = fs::path(d.dir) / "scans";
  if (!fs::is_directory(scans)) throw DatasetError("scans/", 0, "missing directory");
  std::size_t pcd = 0;
  for (const auto& e : fs::directory_iterator(scans)) {
    if (e.path().extension() == ".pcd") ++pcd;
  }
  for (std::size_t i = 0; i < d.size(); ++i) {
    const std::string p = d.scan_path(i);
    if (!fs::exists(p)) {
      throw DatasetError(fs::relative(p, d.dir).string(), 0,
                         "missing (scan " + std::to_string(i) + " of the " +
                             std::to_string(d.size()) + " in poses.csv)");
    }
  }
  if (pcd != d.size()) {
    throw DatasetError("scans/", 0,
                       "holds " + std::to_string(pcd) + " .pcd files, poses.csv has " +
                           std::to_string(d.size()) + " rows");
  }
}

std::vector<StampedPose> read_poses(const std::string& dir, const std::string& name) {
  return poses_from(csv::read(dir, name, kPoseCols), name);
}

}  // namespace

std::vector<StampedPose> parse_poses(std::istream& is, const std::string& name) {
  return poses_from(csv::parse(is, name, kPoseCols), name);
}

std::vector<GroundTruthRow> parse_groundtruth(std::istream& is,
                                              const std::vector<StampedPose>& poses) {
  return groundtruth_from(csv::parse(is, kGtFile, kGtCols), poses);
}

std::string Dataset::scan_path(std::size_t i) const {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu.pcd", i);
  return (fs::path(dir) / "scans" / name).string();
}

Dataset read_dataset(const std::string& dir, const ReadOptions& options) {
  if (!fs::is_directory(dir)) throw DatasetError(dir, 0, "is not a directory");
  Dataset d;
  d.dir = dir;
  d.meta = read_meta(dir);
  d.poses = read_poses(dir, "poses.csv");
  if (d.poses.empty()) throw DatasetError("poses.csv", 0, "has no data rows");
  check_scans(d);
  if (options.check_scan_headers) {
    for (std::size_t i = 0; i < d.size(); ++i) {
      check_pcd_file(d.scan_path(i), fs::relative(d.scan_path(i), dir).string());
    }
  }
  if (fs::exists(fs::path(dir) / "groundtruth.csv")) d.groundtruth = groundtruth_from(csv::read(dir, kGtFile, kGtCols), d.poses);
  if (fs::exists(fs::path(dir) / "truth_poses.csv")) {
    d.truth_poses = read_poses(dir, "truth_poses.csv");
    check_count("truth_poses.csv", d.truth_poses.size(), d.poses.size());
  }
  if (fs::exists(fs::path(dir) / "truth_edge.csv")) {
    const std::string name = "truth_edge.csv";
    for (const auto& r : csv::read(dir, name, kEdgeCols)) {
      d.truth_edge.emplace_back(csv::number(name, r, 0, kEdgeCols),
                                csv::number(name, r, 1, kEdgeCols));
    }
    if (d.truth_edge.size() < 2) throw DatasetError(name, 0, "needs at least 2 points");
  }
  if (!d.meta.side_schedule.empty() && d.meta.side_schedule.front().stamp > d.poses.front().stamp) {
    throw DatasetError("meta.yaml", 0, "field 'side_schedule[0].stamp' is after the first scan");
  }
  return d;
}

}  // namespace edgetrack::data
