#pragma once
// Comparison of a scan2edge CSV with its golden file (edgetrack regress).
// Pure functions: no process, no printing; tested in tests/test_regress.cpp.
#include <cstddef>
#include <string>
#include <vector>

namespace edgetrack::apps {

// One row of scan2edge's output: stamp,valid,s,y,theta,curvature[,...].
struct EdgeRow {
  double stamp = 0.0;
  bool valid = false;
  double s = 0.0, y = 0.0, theta = 0.0, curvature = 0.0;  // meaningful only when valid
};

// Reads a scan2edge CSV (the public output format); throws std::runtime_error
// naming file:line and the field when a row is malformed.
std::vector<EdgeRow> read_edge_csv(const std::string& path);

// What may move before it counts as a regression (defaults: docs/real_data.md).
struct Tolerances {
  std::size_t valid_flips = 1;        // scans whose valid flag changed, allowed in any case...
  double valid_flip_fraction = 0.01;  // ...or this fraction of the scans, whichever is larger
  double y = 0.005;                   // m, |Δy| on every scan valid in both
  double theta = 0.2 * 3.14159265358979323846 / 180.0;  // rad, |Δθ̃|
  double curvature = 0.01;                              // 1/m, |Δc|
  double ds = 0.005;  // m, |Δ(s increment)| between consecutive scans valid in both
  std::size_t allowed_flips(std::size_t rows) const;
};

struct Comparison {
  std::size_t rows = 0, golden_rows = 0;
  std::size_t valid = 0, golden_valid = 0;
  std::size_t flips = 0;     // valid flag differs
  std::size_t compared = 0;  // valid in both
  double max_dy = 0.0, max_dtheta = 0.0, max_dc = 0.0, max_dds = 0.0;
  double rms_dy = 0.0;
  bool pass = false;
  std::string reason;  // why it failed ("" when it passed)
};

// Row i of `now` is compared with row i of `golden`; the stamps must agree
// (1 µs) and the row counts must match, else the comparison fails outright.
Comparison compare(const std::vector<EdgeRow>& golden, const std::vector<EdgeRow>& now,
                   const Tolerances& tol);

}  // namespace edgetrack::apps
