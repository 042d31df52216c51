#include "common/regress.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace edgetrack::apps {
namespace {

const char* kCols[] = {"stamp", "valid", "s", "y", "theta", "curvature"};

double number(const std::string& cell, const std::string& where, const char* col) {
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(cell, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != cell.size() || !std::isfinite(v)) {
    throw std::runtime_error(where + ": field '" + col + "' = '" + cell +
                             "' is not a finite number");
  }
  return v;
}

double wrap(double a) {
  const double pi = 3.14159265358979323846;
  a = std::fmod(a + pi, 2.0 * pi);
  if (a <= 0.0) a += 2.0 * pi;
  return a - pi;
}

}  // namespace

std::vector<EdgeRow> read_edge_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line.rfind("stamp,valid,s,y,theta,curvature", 0) != 0) {
    throw std::runtime_error(path + ":1: header must start with stamp,valid,s,y,theta,curvature");
  }
  std::vector<EdgeRow> rows;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    const std::string where = path + ":" + std::to_string(n);
    if (f.size() < 6)
      throw std::runtime_error(where + ": " + std::to_string(f.size()) +
                               " fields, need at least 6");
    EdgeRow r;
    r.stamp = number(f[0], where, kCols[0]);
    if (f[1] != "0" && f[1] != "1")
      throw std::runtime_error(where + ": field 'valid' must be 0 or 1");
    r.valid = f[1] == "1";
    if (r.valid) {
      r.s = number(f[2], where, kCols[2]);
      r.y = number(f[3], where, kCols[3]);
      r.theta = number(f[4], where, kCols[4]);
      r.curvature = number(f[5], where, kCols[5]);
    } else {
      for (int c = 2; c < 6; ++c) {
        if (!f[static_cast<std::size_t>(c)].empty()) {
          throw std::runtime_error(where + ": field '" + kCols[c] +
                                   "' must be empty when valid = 0");
        }
      }
    }
    rows.push_back(r);
  }
  return rows;
}

std::size_t Tolerances::allowed_flips(std::size_t rows) const {
  return std::max(valid_flips, static_cast<std::size_t>(
                                   std::floor(valid_flip_fraction * static_cast<double>(rows))));
}

Comparison compare(const std::vector<EdgeRow>& golden, const std::vector<EdgeRow>& now,
                   const Tolerances& tol) {
  Comparison c;
  c.rows = now.size();
  c.golden_rows = golden.size();
  for (const auto& r : golden) c.golden_valid += r.valid;
  for (const auto& r : now) c.valid += r.valid;
  if (c.rows != c.golden_rows) {
    c.reason = "row count " + std::to_string(c.golden_rows) + " -> " + std::to_string(c.rows);
    return c;
  }
  double sum_dy2 = 0.0;
  for (std::size_t i = 0; i < now.size(); ++i) {
    const EdgeRow &g = golden[i], &r = now[i];
    if (std::abs(g.stamp - r.stamp) >
        1e-5 + 1e-15 * std::abs(g.stamp)) {  // 10 us (epoch stamps too)
      c.reason = "stamp of row " + std::to_string(i) + " differs";
      return c;
    }
    if (g.valid != r.valid) {
      ++c.flips;
      continue;
    }
    if (!r.valid) continue;
    ++c.compared;
    const double dy = std::abs(r.y - g.y);
    sum_dy2 += dy * dy;
    c.max_dy = std::max(c.max_dy, dy);
    c.max_dtheta = std::max(c.max_dtheta, std::abs(wrap(r.theta - g.theta)));
    c.max_dc = std::max(c.max_dc, std::abs(r.curvature - g.curvature));
    // s has an arbitrary origin: only its increments are compared.
    if (i > 0 && now[i - 1].valid && golden[i - 1].valid) {
      const double dds = std::abs((r.s - now[i - 1].s) - (g.s - golden[i - 1].s));
      c.max_dds = std::max(c.max_dds, dds);
    }
  }
  if (c.compared > 0) c.rms_dy = std::sqrt(sum_dy2 / static_cast<double>(c.compared));
  std::vector<std::string> why;
  if (c.flips > tol.allowed_flips(c.rows)) {
    why.push_back(std::to_string(c.flips) + " valid flips > " +
                  std::to_string(tol.allowed_flips(c.rows)));
  }
  if (c.max_dy > tol.y) why.push_back("|dy| > tolerance");
  if (c.max_dtheta > tol.theta) why.push_back("|dtheta| > tolerance");
  if (c.max_dc > tol.curvature) why.push_back("|dc| > tolerance");
  if (c.max_dds > tol.ds) why.push_back("|d(ds)| > tolerance");
  for (const auto& w : why) c.reason += (c.reason.empty() ? "" : "; ") + w;
  c.pass = why.empty();
  return c;
}

}  // namespace edgetrack::apps
