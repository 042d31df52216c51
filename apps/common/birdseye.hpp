#pragma once
// A bird's-eye canvas in a metric frame (x right, y up on the image), drawn
// with OpenCV: points, polylines, the robot, a scale bar and a legend.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace edgetrack::apps {

class BirdsEye {
 public:
  // Fits [lo, hi] (m) into a width-pixel image, keeping the aspect ratio.
  BirdsEye(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, int width_px);

  cv::Point px(const Eigen::Vector2d& p) const;
  double scale() const { return scale_; }  // px per m

  void points(const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& bgr, int radius = 0);
  void polyline(const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& bgr, int thickness = 2,
                bool dashed = false);
  void robot(const Eigen::Vector2d& p, double yaw, const cv::Scalar& bgr);
  void legend(const std::vector<std::pair<std::string, cv::Scalar>>& items,
              const std::string& title);
  void scale_bar();

  cv::Mat& image() { return img_; }
  void save_png(const std::string& path) const;  // throws std::runtime_error

 private:
  Eigen::Vector2d lo_;
  double scale_ = 1.0;
  cv::Mat img_;
};

}  // namespace edgetrack::apps
