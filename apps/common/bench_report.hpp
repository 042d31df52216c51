#pragma once
// The report of `edgetrack bench`: DIR/report.md with its PNG plots, and the
// same figures as CSV (accuracy.csv, timing.csv, closed_loop.csv) for scripts.
#include <string>
#include <vector>

#include "common/bench_suite.hpp"

namespace edgetrack::apps {

// The closed-loop targets of issue 5, and whether a run meets them.
struct LoopTarget {
  std::string what;        // e.g. "|e_y| RMS <= 3 cm"
  bool met = false;
};
std::vector<LoopTarget> loop_targets(const LoopResult& r);

struct BenchRun {
  bool quick = false;
  std::string date;        // UTC, ISO 8601
  std::string machine;     // CPU model, cores
  double wall_seconds = 0.0;
  std::vector<ScenarioAccuracy> accuracy;
  std::vector<LoopResult> loops;
  std::vector<CornerResult> corners;
};

// The machine the numbers come from: "<CPU model> (N cores online)".
std::string machine_description();

// Writes everything under dir (which must exist); throws std::runtime_error
// naming the file that could not be written.
void write_bench_report(const std::string& dir, const BenchRun& run);

}  // namespace edgetrack::apps
