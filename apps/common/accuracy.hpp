#pragma once
// Accuracy of per-scan edge estimates against ground truth, and timing
// summaries: what scan2edge and bench report.
#include <string>
#include <vector>

#include "edgetrack/data/dataset.hpp"
#include "edgetrack/perception/edge_tracker.hpp"

namespace edgetrack::apps {

struct RowEndValidity {
  bool found = false;              // the truth ends >= kRowEndRun before the data
  double valid_past_end = 0.0;     // m from the truth's last scan to the last valid estimate after it (0: none)
  bool valid_at_data_end = false;  // the last scan is valid (the figure is censored)
};

struct Score {
  std::size_t scored = 0;      // scans that count: past the first metres, structure present
  std::size_t valid = 0;       // of those, with valid = 1
  double valid_fraction = 0.0;
  double rms_y = 0.0;          // m, over valid scored scans
  double max_y = 0.0;          // m
  double rms_theta = 0.0;      // rad
  double rms_curvature = 0.0;  // 1/m
  RowEndValidity row_end{};    // where the truth ends before the data (row_end_validity below)
};

// m of travel the data must go on after the truth's last structure for that
// to count as a row end: twice the target (valid within 1 m), so an
// estimate valid to the end of the data cannot read as a met target.
inline constexpr double kRowEndRun = 2.0;

// has_truth, valid and travel: one entry per scan (the shortest length counts).
RowEndValidity row_end_validity(const std::vector<bool>& has_truth, const std::vector<bool>& valid,
                                const std::vector<double>& travel);
// For tables: "—" without a row end, ">x.xx" when still valid at the data's end, else "x.xx".
std::string format_past_end(const RowEndValidity& r);

// Distance travelled at each scan (m), from the true poses when the dataset
// has them, else from odometry.
std::vector<double> travel_distance(const data::Dataset& dataset);

// Counts the scans after the first `skip` m of travel where ground truth has a
// structure. s is not scored (its origin is arbitrary).
Score score(const std::vector<perception::EdgeEstimate>& estimates, const std::vector<data::GroundTruthRow>& truth,
            const std::vector<double>& travel, double skip = 2.0);

struct Percentiles {
  double median = 0.0, p95 = 0.0, p99 = 0.0;
};
Percentiles percentiles(std::vector<double> values);

}  // namespace edgetrack::apps
