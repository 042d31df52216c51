// edgetrack view: bird's-eye PNG of a dataset (scan points in odom, true edge,
// odometry and true paths) and optionally an MP4 of the sequence.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "commands.hpp"
#include "common/birdseye.hpp"
#include "common/progress.hpp"
#include "edgetrack/data/dataset.hpp"

namespace edgetrack::apps {
namespace {

struct ViewOptions {
  std::string dir;
  std::string out;
  std::string video;
  int width = 1400;
  double margin = 8.0;
  std::size_t max_points = 1500000;
};

// Colours (BGR).
const cv::Scalar kEdge(40, 40, 220), kOdom(200, 110, 20), kTruth(30, 30, 30),
    kGround(200, 200, 200), kLow(40, 110, 40), kHigh(120, 200, 120), kScan(0, 140, 255);

// Scan points of scan i in odom, with their height above the base (for colour).
void scan_in_odom(const data::Dataset& d, std::size_t i, std::vector<Eigen::Vector2d>& ground,
                  std::vector<Eigen::Vector2d>& low, std::vector<Eigen::Vector2d>& high,
                  std::size_t stride = 1) {
  const Eigen::Isometry3d mount = d.meta.sensor_pose.isometry();
  const Eigen::Isometry3d T = d.poses[i].pose.isometry() * mount;
  const auto pts = data::read_scan(d.scan_path(i));
  for (std::size_t k = 0; k < pts.size(); k += stride) {
    const Eigen::Vector3d q = T * pts[k].cast<double>();
    const double h = (mount * pts[k].cast<double>()).z();  // above the base plane (slopes)
    if (d.meta.sensor == data::SensorKind::Lidar3D && h < 0.15) {
      ground.push_back(q.head<2>());
    } else if (h < 1.0 || d.meta.sensor == data::SensorKind::Lidar2D) {
      low.push_back(q.head<2>());
    } else {
      high.push_back(q.head<2>());
    }
  }
}

std::vector<Eigen::Vector2d> xy(const std::vector<data::StampedPose>& poses, std::size_t n) {
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < std::min(n, poses.size()); ++i)
    out.emplace_back(poses[i].pose.x, poses[i].pose.y);
  return out;
}

BirdsEye background(const data::Dataset& d, const ViewOptions& o, int width) {
  Eigen::Vector2d lo(1e18, 1e18), hi(-1e18, -1e18);
  const auto grow = [&](const std::vector<Eigen::Vector2d>& v) {
    for (const auto& p : v) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  };
  grow(xy(d.poses, d.size()));
  grow(xy(d.truth_poses, d.size()));
  grow(d.truth_edge);
  return BirdsEye(lo.array() - o.margin, hi.array() + o.margin, width);
}

void legend(BirdsEye& img, const data::Dataset& d, bool with_scan) {
  std::vector<std::pair<std::string, cv::Scalar>> items;
  if (with_scan) {
    items.push_back({"current scan", kScan});
  } else if (d.meta.sensor == data::SensorKind::Lidar3D) {
    items.push_back({"scan points: ground", kGround});
    items.push_back({"scan points < 1 m", kLow});
    items.push_back({"scan points > 1 m (canopy)", kHigh});
  } else {
    items.push_back({"scan points (odom frame)", kLow});
  }
  if (!d.truth_edge.empty()) items.push_back({"true edge (world)", kEdge});
  if (!d.truth_poses.empty()) items.push_back({"true path (world)", kTruth});
  items.push_back({"odometry path (odom)", kOdom});
  const std::string name = std::filesystem::path(d.dir).filename().string();
  img.legend(items, name + ": " + d.meta.description.substr(0, 110));
  img.scale_bar();
}

void draw_truth(BirdsEye& img, const data::Dataset& d) {
  if (!d.truth_edge.empty()) img.polyline(d.truth_edge, kEdge, 2);
  if (!d.truth_poses.empty()) img.polyline(xy(d.truth_poses, d.size()), kTruth, 1, true);
}

void render_png(const data::Dataset& d, const ViewOptions& o, const std::string& path) {
  BirdsEye img = background(d, o, o.width);
  // Enough scans and points for a dense picture, bounded in memory and time.
  const auto first = data::read_scan(d.scan_path(0)).size();
  const std::size_t per_scan = std::max<std::size_t>(1, first);
  const std::size_t stride = std::max<std::size_t>(1, per_scan * d.size() / o.max_points);
  const std::size_t scan_step = std::max<std::size_t>(1, std::min<std::size_t>(stride, 5));
  const std::size_t point_step = std::max<std::size_t>(1, stride / scan_step);
  std::vector<Eigen::Vector2d> ground, low, high;
  Progress progress("view: reading scans", d.size());
  for (std::size_t i = 0; i < d.size(); i += scan_step) {
    scan_in_odom(d, i, ground, low, high, point_step);
    progress.update(i + 1);
  }
  progress.update(d.size());
  progress.finish();
  img.points(ground, kGround);
  img.points(high, kHigh);
  img.points(low, kLow);
  draw_truth(img, d);
  img.polyline(xy(d.poses, d.size()), kOdom, 2);
  legend(img, d, false);
  img.save_png(path);
  spdlog::info("view: {} ({} scans, {} points drawn) -> {}", d.dir, d.size(),
               ground.size() + low.size() + high.size(), path);
}

void render_video(const data::Dataset& d, const ViewOptions& o, const std::string& path) {
  BirdsEye base = background(d, o, std::min(o.width, 1280));
  draw_truth(base, d);
  legend(base, d, true);
  const double span = d.poses.back().stamp - d.poses.front().stamp;
  const double fps = d.size() > 1 && span > 0 ? static_cast<double>(d.size() - 1) / span : 10.0;
  cv::VideoWriter video(path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps,
                        base.image().size());
  if (!video.isOpened()) throw std::runtime_error("cannot open video writer for " + path);
  Progress progress("view: video", d.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    BirdsEye frame = base;
    frame.image() = base.image().clone();
    std::vector<Eigen::Vector2d> ground, low, high;
    scan_in_odom(d, i, ground, low, high);
    frame.points(ground, kGround);
    frame.points(low, kScan, 1);
    frame.points(high, kHigh, 1);
    frame.polyline(xy(d.poses, i + 1), kOdom, 2);
    const auto& p = d.poses[i].pose;
    frame.robot({p.x, p.y}, p.yaw, kOdom);
    char t[64];
    std::snprintf(t, sizeof t, "t = %.2f s  scan %zu", d.poses[i].stamp, i);
    cv::putText(frame.image(), t, {10, frame.image().rows - 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                {20, 20, 20}, 1, cv::LINE_AA);
    video.write(frame.image());
    progress.update(i + 1);
  }
  progress.finish();
  spdlog::info("view: video of {} frames at {:.1f} fps -> {}", d.size(), fps, path);
}

void run(const ViewOptions& o) {
  const data::Dataset d = data::read_dataset(o.dir);
  render_png(d, o, o.out.empty() ? (std::filesystem::path(o.dir) / "view.png").string() : o.out);
  if (!o.video.empty()) render_video(d, o, o.video);
}

}  // namespace

void register_view(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Validate a dataset and draw it from above: every scan's points in the odom frame\n"
      "(3D: coloured by height), the true edge and path when the dataset has them, and\n"
      "the odometry path. With --video, also an MP4 (mp4v) of the sequence, one frame\n"
      "per scan. A dataset that fails validation is reported with file and line.");
  cmd->add_option("dir", o->dir, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o->out, "PNG file (default: DIR/view.png)");
  cmd->add_option("--video", o->video, "MP4 file to write (one frame per scan)");
  cmd->add_option("--width", o->width, "Image width, px")
      ->capture_default_str()
      ->check(CLI::Range(200, 8000));
  cmd->add_option("--margin", o->margin, "Margin around the paths, m")->capture_default_str();
  cmd->callback([o]() { run(*o); });
}

}  // namespace edgetrack::apps
