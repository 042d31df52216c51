// Format detection and the sink that writes the dataset (edgetrack::dataset's
// writer). Policies (docs/real_data.md): a scan whose stamp is not after the
// previous one is dropped and counted; without odometry the pose is constant
// (identity) and meta.yaml says odometry: false.
#include "edgetrack/import/importer.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>

#include "edgetrack/import/sources.hpp"

namespace edgetrack::importer {
namespace {

namespace fs = std::filesystem;

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

std::vector<std::string> files_with(const std::string& dir, const std::string& ext) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && lower_ext(e.path()) == ext) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());  // scan order = name order (zero-padded names)
  return out;
}

double y_d_of(const ImportOptions& o) {
  const double y_d = o.y_d.value_or(o.side == control::Side::Right ? 1.5 : -1.5);
  if (!std::isfinite(y_d) || y_d == 0.0 || (y_d > 0.0) != (o.side == control::Side::Right)) {
    throw std::invalid_argument("y_d " + std::to_string(y_d) + " disagrees with side " +
                                control::to_string(o.side) +
                                " (y_d > 0 means the structure is on the right)");
  }
  return y_d;
}

class DatasetSink : public ScanSink {
 public:
  DatasetSink(std::string out, const ImportOptions& o, ImportSummary& summary,
              const ProgressFn& progress)
      : out_(std::move(out)), o_(o), summary_(summary), progress_(progress) {}

  void begin(const SourceInfo& info) override {
    info_ = info;
    data::DatasetMeta meta;
    meta.sensor = info.sensor;
    if (o_.sensor_pose) {
      meta.sensor_pose = *o_.sensor_pose;
      summary_.sensor_pose_source = "--sensor-pose";
    } else if (info.sensor_pose) {
      meta.sensor_pose = *info.sensor_pose;
      summary_.sensor_pose_source = info.sensor_pose_source;
    } else {
      summary_.sensor_pose_source = "identity (no --sensor-pose, no /tf_static)";
    }
    meta.side = o_.side;
    meta.y_d = y_d_of(o_);
    meta.odometry = info.odometry;
    meta.description =
        "imported by edgetrack import from " + info.detail +
        (info.odometry ? "; poses: " + info.odometry_source : "; no odometry: constant poses");
    writer_ = std::make_unique<data::DatasetWriter>(out_, meta, o_.encoding);
    summary_.sensor = info.sensor;
    summary_.source_detail = info.detail;
    summary_.odometry_source = info.odometry_source;
  }

  void add(RecordedScan&& s) override {
    ++seen_;
    if (progress_) progress_(seen_, info_.expected);
    if (has_last_ && !(s.stamp > last_stamp_)) {
      ++summary_.dropped_stamp;
      return;
    }
    if (info_.odometry && !s.pose) {
      ++summary_.dropped_no_odometry;
      return;
    }
    writer_->add(s.stamp, s.pose.value_or(data::Pose3{}), s.points);
    summary_.beams += s.stats;
    has_last_ = true;
    last_stamp_ = s.stamp;
  }

  void close() {
    if (!writer_) throw ImportError("the recording holds no scan");
    summary_.scans_written = writer_->size();
    writer_->close();
    if (summary_.scans_written == 0) {
      throw ImportError("no scan left to write (" + std::to_string(summary_.dropped_stamp) +
                        " with a stamp not after "
                        "the previous one, " +
                        std::to_string(summary_.dropped_no_odometry) +
                        " outside the odometry's time span)");
    }
  }

 private:
  std::string out_;
  const ImportOptions& o_;
  ImportSummary& summary_;
  const ProgressFn& progress_;
  SourceInfo info_;
  std::unique_ptr<data::DatasetWriter> writer_;
  std::size_t seen_ = 0;
  bool has_last_ = false;
  double last_stamp_ = 0.0;
};

}  // namespace

const char* to_string(SourceFormat f) {
  switch (f) {
    case SourceFormat::Bag:
      return "ROS 1 bag";
    case SourceFormat::PcdFile:
      return "PCD file";
    case SourceFormat::PcdFolder:
      return "folder of PCD files";
    case SourceFormat::JsonFile:
      return "JSON range/bearing scan";
    case SourceFormat::JsonFolder:
      return "folder of JSON range/bearing scans";
  }
  return "?";
}

SourceFormat detect_format(const std::string& src) {
  const fs::path p(src);
  if (fs::is_directory(p)) {
    const bool pcd = !files_with(src, ".pcd").empty(), json = !files_with(src, ".json").empty();
    if (pcd && json)
      throw ImportError(src + ": holds both .pcd and .json files; import one kind at a time");
    if (pcd) return SourceFormat::PcdFolder;
    if (json) return SourceFormat::JsonFolder;
    throw ImportError(src + ": a folder with neither .pcd nor .json files");
  }
  if (!fs::exists(p)) throw ImportError(src + ": no such file or folder");
  const std::string e = lower_ext(p);
  if (e == ".bag") return SourceFormat::Bag;
  if (e == ".pcd") return SourceFormat::PcdFile;
  if (e == ".json") return SourceFormat::JsonFile;
  throw ImportError(
      src + ": unknown format (expected .bag, .pcd, .json or a folder of .pcd / .json files)");
}

ImportSummary import_recording(const std::string& src, const std::string& out,
                               const ImportOptions& options, const ProgressFn& progress) {
  if (!(options.period > 0.0)) throw std::invalid_argument("period must be > 0");
  y_d_of(options);  // a configuration error before anything is read
  ImportSummary summary;
  summary.format = detect_format(src);
  // A failed import leaves no half-written dataset behind (when it made `out`).
  const bool existed = fs::exists(out);
  try {
    DatasetSink sink(out, options, summary, progress);
    switch (summary.format) {
      case SourceFormat::Bag:
        read_bag(src, options, sink);
        break;
      case SourceFormat::PcdFile:
        read_pcd_files({src}, options, sink);
        break;
      case SourceFormat::PcdFolder:
        read_pcd_files(files_with(src, ".pcd"), options, sink);
        break;
      case SourceFormat::JsonFile:
        read_json_files({src}, options, sink);
        break;
      case SourceFormat::JsonFolder:
        read_json_files(files_with(src, ".json"), options, sink);
        break;
    }
    sink.close();
  } catch (...) {
    std::error_code ec;
    if (!existed) fs::remove_all(out, ec);
    throw;
  }
  return summary;
}

}  // namespace edgetrack::importer
