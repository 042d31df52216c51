#pragma once
// Minimal line plots drawn with OpenCV, written as PNG: enough for the
// paper's figures (error vs s, headings and bounds vs s).
#include <string>
#include <vector>

namespace edgetrack::apps {

struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  unsigned char r = 0, g = 0, b = 0;
  bool dashed = false;
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  int width = 1000;
  int height = 520;
};

// Colours used across the project's plots (paper's Fig. 10: theta blue,
// theta_d magenta, bound red, theta_2 black).
Series make_series(std::string label, std::vector<double> x, std::vector<double> y,
                   const char* colour, bool dashed = false);

// Throws std::runtime_error when the file cannot be written.
void save_plot(const LinePlot& plot, const std::string& path);

}  // namespace edgetrack::apps
