#pragma once
// The bird's-eye view shared by `edgetrack follow` (closed loop) and
// `edgetrack replay` (open loop over a dataset): scan, map points, structure
// candidates, edge points, fitted edge, desired path, true edge (when known),
// robot footprint, the command and the status, drawn in the odom frame around
// the robot. ViewOutput sends the frames to DIR/run.mp4, a window and PNGs.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "edgetrack/control/config.hpp"
#include "edgetrack/control/types.hpp"
#include "edgetrack/data/pose3.hpp"
#include "edgetrack/data/world.hpp"
#include "edgetrack/perception/edge_tracker.hpp"

namespace edgetrack::apps {

// What does not change during a run.
struct ViewSetup {
  data::Pose3 sensor_in_base{};
  bool sensor_3d = false;
  control::RobotKind kind = control::RobotKind::FourWheelSteering;
  control::Geometry geometry{};
};

// How the status word is coloured: green, orange, red.
enum class StatusLevel { Ok, Warning, Stop };

// One frame. Pointers must stay valid during draw_edge_view().
struct ViewFrame {
  double t = 0.0;                                    // s
  data::Pose3 odom{};                                // base in odom
  const std::vector<Eigen::Vector3f>* scan = nullptr;  // sensor frame
  const perception::EdgeEstimate* estimate = nullptr;
  double y_d = 0.0;                                  // m, in force
  std::string status;                                // e.g. tracking, lost
  StatusLevel level = StatusLevel::Ok;
  control::Command command{};
  std::optional<double> true_e_y;                    // m, when ground truth is known
  std::vector<Eigen::Vector2d> true_edge;            // odom frame; empty: not drawn
};

cv::Mat draw_edge_view(const ViewSetup& setup, const ViewFrame& frame);

// A polyline known in `world` (the true edge), brought into odom through the
// planar offset between the true and the odometry pose at this instant (the
// drift), kept within `radius` m of the robot and subsampled every `every`
// points.
std::vector<Eigen::Vector2d> world_to_odom(const std::vector<Eigen::Vector2d>& world_polyline,
                                           const data::Pose2& truth_pose, const data::Pose3& odom,
                                           double radius = 16.0, std::size_t every = 1);
// Every edge piece of a world, concatenated (dense: Path2 points).
std::vector<Eigen::Vector2d> true_edge_polyline(const data::World& world);

struct ViewOutputConfig {
  std::string video_path;   // empty: no video
  bool window = false;      // an OpenCV window (the caller checks DISPLAY)
  std::string window_title = "edgetrack";
  std::string snapshot_dir; // frames/frame_NNNNNN.png every snapshot_every frames
  int snapshot_every = 0;
  double fps = 25.0;
};

class ViewOutput {
 public:
  explicit ViewOutput(ViewOutputConfig config);
  // Whether a frame for `index` would be used (skip drawing otherwise).
  bool wants(std::size_t index) const;
  // Throws std::runtime_error when the video cannot be opened.
  void show(const cv::Mat& frame, std::size_t index);
  void close();

 private:
  ViewOutputConfig config_;
  cv::VideoWriter video_;
};

// A window only when asked for and when a display exists.
bool display_available();

}  // namespace edgetrack::apps
