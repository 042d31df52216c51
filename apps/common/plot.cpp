#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace edgetrack::apps {
namespace {

double nice_step(double range, int target_ticks) {
  const double raw = range / target_ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10.0 * mag;
}

std::string format_tick(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) + 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 4), std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

void draw_text(cv::Mat& img, const std::string& text, cv::Point at, double scale = 0.45,
               int thickness = 1) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(30, 30, 30), thickness,
              cv::LINE_AA);
}

}  // namespace

Series make_series(std::string label, std::vector<double> x, std::vector<double> y,
                   const char* colour, bool dashed) {
  static const std::map<std::string, std::array<unsigned char, 3>> kColours = {
      {"blue", {31, 119, 180}},  {"red", {214, 39, 40}},    {"magenta", {200, 0, 200}},
      {"black", {0, 0, 0}},      {"green", {44, 160, 44}},  {"orange", {255, 127, 14}},
      {"grey", {130, 130, 130}}, {"purple", {148, 103, 189}}};
  Series s{std::move(label), std::move(x), std::move(y)};
  const auto it = kColours.find(colour);
  const auto rgb = it == kColours.end() ? std::array<unsigned char, 3>{0, 0, 0} : it->second;
  s.r = rgb[0];
  s.g = rgb[1];
  s.b = rgb[2];
  s.dashed = dashed;
  return s;
}

void save_plot(const LinePlot& plot, const std::string& path) {
  cv::Mat img(plot.height, plot.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80, right = 20, top = 40, bottom = 60;
  const cv::Rect area(left, top, plot.width - left - right, plot.height - top - bottom);

  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Series& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (!std::isfinite(x0)) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
  if (x1 - x0 < 1e-9) { x0 -= 0.5; x1 += 0.5; }
  if (y1 - y0 < 1e-9) { y0 -= 0.5; y1 += 0.5; }
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto px = [&](double x) { return area.x + (x - x0) / (x1 - x0) * area.width; };
  auto py = [&](double y) { return area.y + area.height - (y - y0) / (y1 - y0) * area.height; };

  // Grid and ticks.
  const double xs = nice_step(x1 - x0, 10), ys = nice_step(y1 - y0, 8);
  for (double x = std::ceil(x0 / xs) * xs; x <= x1 + 1e-9; x += xs) {
    const int X = static_cast<int>(px(x));
    cv::line(img, {X, area.y}, {X, area.y + area.height}, cv::Scalar(225, 225, 225), 1);
    draw_text(img, format_tick(x, xs), {X - 12, area.y + area.height + 18});
  }
  for (double y = std::ceil(y0 / ys) * ys; y <= y1 + 1e-9; y += ys) {
    const int Y = static_cast<int>(py(y));
    cv::line(img, {area.x, Y}, {area.x + area.width, Y}, cv::Scalar(225, 225, 225), 1);
    draw_text(img, format_tick(y, ys), {8, Y + 5});
  }
  cv::rectangle(img, area, cv::Scalar(60, 60, 60), 1);

  for (const Series& s : plot.series) {
    const cv::Scalar colour(s.b, s.g, s.r);
    std::vector<cv::Point> run;
    auto flush = [&]() {
      if (s.dashed) {
        for (std::size_t i = 1; i < run.size(); ++i) {
          if ((i / 6) % 2 == 0) cv::line(img, run[i - 1], run[i], colour, 2, cv::LINE_AA);
        }
      } else if (run.size() > 1) {
        cv::polylines(img, run, false, colour, 2, cv::LINE_AA);
      }
      run.clear();
    };
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();  // gaps stay gaps: nothing is drawn where there is no value
        continue;
      }
      run.emplace_back(static_cast<int>(px(s.x[i])), static_cast<int>(py(s.y[i])));
    }
    flush();
  }

  // Legend.
  int ly = area.y + 18;
  for (const Series& s : plot.series) {
    const int lx = area.x + area.width - 220;
    cv::line(img, {lx, ly - 4}, {lx + 30, ly - 4}, cv::Scalar(s.b, s.g, s.r), 2, cv::LINE_AA);
    draw_text(img, s.label, {lx + 38, ly});
    ly += 18;
  }
  draw_text(img, plot.title, {left, 26}, 0.6, 1);
  draw_text(img, plot.x_label, {area.x + area.width / 2 - 40, plot.height - 15}, 0.5);
  cv::Mat label(24, area.height, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_text(label, plot.y_label, {area.height / 2 - 60, 17}, 0.5);
  cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
  label.copyTo(img(cv::Rect(50, area.y, 24, area.height)));
  (void)label;
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write plot " + path);
}

}  // namespace edgetrack::apps
