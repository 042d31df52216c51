// Dataset writer: meta.yaml first, then one line per scan in each CSV, so a
// sequence can be written while it is simulated (no full copy in memory).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "edgetrack/data/dataset.hpp"
#include "meta.hpp"

namespace edgetrack::data {
namespace {

namespace fs = std::filesystem;

std::ofstream open(const std::string& dir, const char* name, const char* header) {
  std::ofstream os(fs::path(dir) / name);
  if (!os) throw std::runtime_error("cannot write " + dir + "/" + name);
  os.precision(10);
  os << header << '\n';
  return os;
}

double z(double v) { return v + 0.0; }  // prints -0 as 0

// Stamps get 16 significant digits: recorded stamps are seconds since 1970
// (~1.5e9), where the 10 digits of the other fields would round to 1 s.
struct Stamp {
  double v;
};
std::ostream& operator<<(std::ostream& os, Stamp s) {
  const auto old = os.precision(16);
  os << s.v;
  os.precision(old);
  return os;
}

void pose_line(std::ofstream& os, double stamp, const Pose3& p) {
  os << Stamp{stamp} << ',' << z(p.x) << ',' << z(p.y) << ',' << z(p.z) << ',' << z(p.roll) << ','
     << z(p.pitch) << ',' << z(p.yaw) << '\n';
}

constexpr const char* kPoseHeader = "stamp,x,y,z,roll,pitch,yaw";

}  // namespace

struct DatasetWriter::Files {
  std::ofstream poses, truth, gt;
};

DatasetWriter::DatasetWriter(std::string dir, const DatasetMeta& meta, PcdEncoding encoding)
    : dir_(std::move(dir)), encoding_(encoding), files_(std::make_unique<Files>()) {
  std::error_code ec;
  fs::create_directories(fs::path(dir_) / "scans", ec);
  if (ec) throw std::runtime_error("cannot create " + dir_ + "/scans: " + ec.message());
  for (const auto& e : fs::directory_iterator(fs::path(dir_) / "scans")) {
    if (e.path().extension() == ".pcd") {  // stale scans would fail validation later
      throw std::runtime_error(dir_ + "/scans already holds .pcd files; use an empty directory");
    }
  }
  write_meta(dir_, meta);
  files_->poses = open(dir_, "poses.csv", kPoseHeader);
}

DatasetWriter::~DatasetWriter() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() explicitly to see errors
  }
}

void DatasetWriter::add(double stamp, const Pose3& odom, const std::vector<Eigen::Vector3f>& points,
                        const std::optional<Pose3>& truth_pose,
                        const std::optional<GroundTruthRow>& groundtruth) {
  if (!files_) throw std::logic_error("DatasetWriter: add() after close()");
  char name[32];
  std::snprintf(name, sizeof name, "%06zu.pcd", count_);
  write_scan((fs::path(dir_) / "scans" / name).string(), points, encoding_);
  pose_line(files_->poses, stamp, odom);
  if (truth_pose) {
    if (!files_->truth.is_open()) files_->truth = open(dir_, "truth_poses.csv", kPoseHeader);
    pose_line(files_->truth, stamp, *truth_pose);
  }
  if (groundtruth) {
    if (!files_->gt.is_open())
      files_->gt = open(dir_, "groundtruth.csv", "stamp,s,y,theta,curvature");
    files_->gt << Stamp{stamp} << ',';
    if (const auto& st = groundtruth->state) {
      files_->gt << st->s << ',' << st->y << ',' << st->theta << ',' << st->curvature << '\n';
    } else {
      files_->gt << ",,,\n";  // no structure: empty, never a made-up number
    }
  }
  ++count_;
}

void DatasetWriter::write_truth_edge(const std::vector<Eigen::Vector2d>& polyline) {
  std::ofstream os = open(dir_, "truth_edge.csv", "x,y");
  for (const auto& p : polyline) os << p.x() << ',' << p.y() << '\n';
  if (!os) throw std::runtime_error("cannot write " + dir_ + "/truth_edge.csv");
}

void DatasetWriter::close() {
  if (!files_) return;
  const bool ok = files_->poses.good() && (!files_->truth.is_open() || files_->truth.good()) &&
                  (!files_->gt.is_open() || files_->gt.good());
  files_.reset();
  if (!ok) throw std::runtime_error("write error in " + dir_);
}

}  // namespace edgetrack::data
