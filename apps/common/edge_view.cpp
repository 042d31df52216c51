#include "common/edge_view.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/birdseye.hpp"
#include "common/footprint.hpp"

namespace edgetrack::apps {

namespace {

using control::rad2deg;

const cv::Scalar kScan(160, 110, 40), kMap(205, 205, 205), kCand(0, 140, 255), kEdgePts(40, 160, 40),
    kFit(40, 40, 220), kTruth(20, 20, 20), kDesired(200, 0, 200), kRobot(200, 90, 30);

// The scan in odom; a 3D scan without its ground rings (they hide the rest).
std::vector<Eigen::Vector2d> scan_in_odom(const ViewSetup& setup, const ViewFrame& f) {
  std::vector<Eigen::Vector2d> out;
  if (f.scan == nullptr) return out;
  const Eigen::Isometry3d T_bs = setup.sensor_in_base.isometry();
  const Eigen::Isometry3d T = f.odom.isometry() * T_bs;
  out.reserve(f.scan->size());
  for (const auto& p : *f.scan) {
    const Eigen::Vector3d q = p.cast<double>();
    if (setup.sensor_3d && (T_bs * q).z() < 0.15) continue;
    out.push_back((T * q).head<2>());
  }
  return out;
}

void draw_estimate(BirdsEye& view, const perception::EdgeEstimate& e, double y_d) {
  if (e.has_curve) {
    view.polyline(e.curve.points(), kFit, 2);
    std::vector<Eigen::Vector2d> desired;
    for (double s = 0.0; s <= e.curve.length(); s += 0.2) {
      const data::Pose2 p = e.curve.pose_at(s, y_d);
      desired.emplace_back(p.x, p.y);
    }
    view.polyline(desired, kDesired, 1, true);
  }
  view.points(e.candidates, kCand, 3);
  view.points(e.edge_points, kEdgePts, 4);
}

std::string command_line(const ViewSetup& setup, const ViewFrame& f) {
  const auto& cmd = f.command;
  char line[200];
  if (setup.kind == control::RobotKind::SkidSteer) {
    std::snprintf(line, sizeof line, "t %.1f s  %s  v %.2f m/s  omega %+.2f rad/s", f.t, f.status.c_str(), cmd.v,
                  cmd.omega);
  } else {
    std::snprintf(line, sizeof line, "t %.1f s  %s  v %.2f m/s  dF %+.1f deg  dR %+.1f deg", f.t, f.status.c_str(),
                  cmd.v, rad2deg(cmd.delta_f), rad2deg(cmd.delta_r));
  }
  return line;
}

}  // namespace

cv::Mat draw_edge_view(const ViewSetup& setup, const ViewFrame& f) {
  const Eigen::Vector2d c(f.odom.x, f.odom.y);
  const Eigen::Vector2d fw(std::cos(f.odom.yaw), std::sin(f.odom.yaw));
  const Eigen::Vector2d centre = c + 4.0 * fw;  // the robot looks ahead: show more of that
  BirdsEye view(centre - Eigen::Vector2d(10, 10), centre + Eigen::Vector2d(10, 10), 800);
  if (f.estimate) view.points(f.estimate->map_points, kMap, 2);
  view.points(scan_in_odom(setup, f), kScan, 1);
  view.polyline(f.true_edge, kTruth, 1, true);
  if (f.estimate) draw_estimate(view, *f.estimate, f.y_d);
  const auto corners = footprint_corners(setup.kind, setup.geometry, {f.odom.x, f.odom.y, f.odom.yaw});
  std::vector<cv::Point> fp;
  for (const auto& p : corners) fp.push_back(view.px(p));
  cv::polylines(view.image(), fp, true, kRobot, 2, cv::LINE_AA);  // BirdsEye::polyline skips long edges
  view.robot(c, f.odom.yaw, kRobot);
  std::vector<std::pair<std::string, cv::Scalar>> legend = {{"scan", kScan},
                                                            {"map points", kMap},
                                                            {"structure candidates", kCand},
                                                            {"edge points", kEdgePts},
                                                            {"fitted edge", kFit},
                                                            {"desired path (y_d)", kDesired}};
  if (!f.true_edge.empty()) legend.emplace_back("true edge", kTruth);
  legend.emplace_back("robot footprint", kRobot);
  view.legend(legend, command_line(setup, f));
  std::string est = "no estimate";
  if (f.estimate) {
    est = f.estimate->valid ? cv::format("estimate y %+.3f m  theta %+.2f deg", f.estimate->state.y,
                                         rad2deg(f.estimate->state.theta))
                            : "estimate invalid: " + f.estimate->status;
  }
  if (f.true_e_y) est += cv::format("   true e_y %+.3f m", *f.true_e_y);
  cv::Mat& img = view.image();
  cv::putText(img, est, {10, img.rows - 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {20, 20, 20}, 1, cv::LINE_AA);
  const cv::Scalar colour = f.level == StatusLevel::Ok        ? cv::Scalar(40, 160, 40)
                            : f.level == StatusLevel::Warning ? cv::Scalar(0, 160, 230)
                                                              : cv::Scalar(30, 30, 220);
  cv::putText(img, f.status, {img.cols - 170, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.9, colour, 2, cv::LINE_AA);
  view.scale_bar();
  return img;
}

std::vector<Eigen::Vector2d> world_to_odom(const std::vector<Eigen::Vector2d>& pts, const data::Pose2& truth_pose,
                                           const data::Pose3& odom, double radius, std::size_t every) {
  // odom_T_world = odom_T_base * (world_T_base)^-1, planar.
  const Eigen::Rotation2Dd R(odom.yaw - truth_pose.yaw);
  const Eigen::Vector2d tw(truth_pose.x, truth_pose.y), c(odom.x, odom.y);
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < pts.size(); i += std::max<std::size_t>(1, every)) {
    if ((pts[i] - tw).norm() < radius) out.push_back(c + R * (pts[i] - tw));
  }
  return out;
}

std::vector<Eigen::Vector2d> true_edge_polyline(const data::World& world) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& piece : world.pieces) {
    const auto& pts = piece.edge.points();
    out.insert(out.end(), pts.begin(), pts.end());
  }
  return out;
}

ViewOutput::ViewOutput(ViewOutputConfig config) : config_(std::move(config)) {}

bool ViewOutput::wants(std::size_t index) const {
  const bool snap = config_.snapshot_every > 0 && index % static_cast<std::size_t>(config_.snapshot_every) == 0;
  return !config_.video_path.empty() || config_.window || snap;
}

void ViewOutput::show(const cv::Mat& frame, std::size_t index) {
  if (!config_.video_path.empty()) {
    if (!video_.isOpened()) {
      video_.open(config_.video_path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), config_.fps, frame.size());
      if (!video_.isOpened()) throw std::runtime_error("cannot open video writer for " + config_.video_path);
    }
    video_.write(frame);
  }
  if (config_.snapshot_every > 0 && index % static_cast<std::size_t>(config_.snapshot_every) == 0) {
    std::filesystem::create_directories(config_.snapshot_dir);
    const std::string file = config_.snapshot_dir + cv::format("/frame_%06zu.png", index);
    if (!cv::imwrite(file, frame)) throw std::runtime_error("cannot write " + file);
  }
  if (config_.window) {
    cv::imshow(config_.window_title, frame);
    cv::waitKey(1);
  }
}

void ViewOutput::close() { video_.release(); }

bool display_available() {
  const char* d = std::getenv("DISPLAY");
  return d != nullptr && *d != '\0';
}

}  // namespace edgetrack::apps
