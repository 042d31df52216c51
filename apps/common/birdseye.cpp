#include "birdseye.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace edgetrack::apps {

BirdsEye::BirdsEye(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, int width_px) : lo_(lo) {
  const Eigen::Vector2d span = (hi - lo).cwiseMax(Eigen::Vector2d(1.0, 1.0));
  scale_ = width_px / span.x();
  // Very elongated scenes (a 60 m row seen 10 m wide) would be unreadably flat.
  const int h = std::clamp(static_cast<int>(std::lround(span.y() * scale_)), 300, 1400);
  if (span.y() * scale_ > 1400) scale_ = 1400 / span.y();
  // Even sizes: video codecs (mp4v, yuv420) need them.
  const int w = std::max(2, static_cast<int>(std::lround(span.x() * scale_)) / 2 * 2);
  img_ = cv::Mat(h / 2 * 2, w, CV_8UC3, cv::Scalar(255, 255, 255));
  lo_.y() = lo.y() - 0.5 * (img_.rows / scale_ - span.y());  // centre vertically
}

cv::Point BirdsEye::px(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::lround((p.x() - lo_.x()) * scale_)),
          img_.rows - 1 - static_cast<int>(std::lround((p.y() - lo_.y()) * scale_))};
}

void BirdsEye::points(const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& bgr, int radius) {
  const cv::Vec3b c(static_cast<uchar>(bgr[0]), static_cast<uchar>(bgr[1]),
                    static_cast<uchar>(bgr[2]));
  for (const auto& p : pts) {
    const cv::Point q = px(p);
    if (q.x < 0 || q.y < 0 || q.x >= img_.cols || q.y >= img_.rows) continue;
    if (radius <= 0) {
      img_.at<cv::Vec3b>(q) = c;
    } else {
      cv::circle(img_, q, radius, bgr, cv::FILLED);
    }
  }
}

void BirdsEye::polyline(const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& bgr,
                        int thickness, bool dashed) {
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (dashed && (i / 8) % 2 == 1) continue;
    if ((pts[i] - pts[i - 1]).norm() > 0.75) continue;  // a jump between edge pieces
    cv::line(img_, px(pts[i - 1]), px(pts[i]), bgr, thickness, cv::LINE_AA);
  }
}

void BirdsEye::robot(const Eigen::Vector2d& p, double yaw, const cv::Scalar& bgr) {
  const Eigen::Vector2d f(std::cos(yaw), std::sin(yaw)), l(-f.y(), f.x());
  const std::vector<cv::Point> tri = {px(p + 0.6 * f), px(p - 0.3 * f + 0.3 * l),
                                      px(p - 0.3 * f - 0.3 * l)};
  cv::fillConvexPoly(img_, tri, bgr, cv::LINE_AA);
}

void BirdsEye::legend(const std::vector<std::pair<std::string, cv::Scalar>>& items,
                      const std::string& title) {
  cv::putText(img_, title, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {20, 20, 20}, 1, cv::LINE_AA);
  int y = 44;
  for (const auto& [label, colour] : items) {
    cv::rectangle(img_, {10, y - 10}, {24, y + 2}, colour, cv::FILLED);
    cv::putText(img_, label, {30, y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {20, 20, 20}, 1, cv::LINE_AA);
    y += 20;
  }
}

void BirdsEye::scale_bar() {
  const double m = scale_ * 5.0 < 60 ? 10.0 : scale_ * 5.0 > 400 ? 1.0 : 5.0;  // metres
  const cv::Point a(img_.cols - 20 - static_cast<int>(m * scale_), img_.rows - 20);
  const cv::Point b(img_.cols - 20, img_.rows - 20);
  cv::line(img_, a, b, {20, 20, 20}, 2);
  cv::putText(img_, std::to_string(static_cast<int>(m)) + " m", {a.x, a.y - 6},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, {20, 20, 20}, 1, cv::LINE_AA);
}

void BirdsEye::save_png(const std::string& path) const {
  if (!cv::imwrite(path, img_)) throw std::runtime_error("cannot write " + path);
}

}  // namespace edgetrack::apps
