// `edgetrack replay` and `edgetrack bench` as a user runs them (issue 5):
// replay on a dataset stripped of its ground truth and odometry, and the
// quick bench that CI runs: a report with finite numbers and its plots.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_run.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {

using edgetrack::test::Result;
using edgetrack::test::run;
using edgetrack::test::slurp;
using edgetrack::test::temp_dir;

using Row = std::map<std::string, std::string>;

std::vector<Row> read_csv(const fs::path& file, std::vector<std::string>* header_out = nullptr) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  if (header_out) *header_out = header;
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    Row row;
    std::string cell;
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (!std::getline(ls, cell, ',')) cell.clear();
      row[header[i]] = cell;
    }
    rows.push_back(row);
  }
  return rows;
}

double number(const Row& r, const std::string& key) {
  const auto it = r.find(key);
  if (it == r.end() || it->second.empty()) return std::nan("");
  return std::stod(it->second);
}

// A recording as another tool might write it: no ground truth, and
// `odometry: false` with constant poses.
void strip_truth_and_odometry(const fs::path& d) {
  fs::remove(d / "groundtruth.csv");
  fs::remove(d / "truth_poses.csv");
  fs::remove(d / "truth_edge.csv");
  std::string meta = slurp(d / "meta.yaml");
  const auto pos = meta.find("odometry: true");
  ASSERT_NE(pos, std::string::npos) << meta;
  meta.replace(pos, 14, "odometry: false");
  std::ofstream(d / "meta.yaml") << meta;
  std::vector<std::string> header;
  const auto rows = read_csv(d / "poses.csv", &header);
  std::ofstream out(d / "poses.csv");
  out << "stamp,x,y,z,roll,pitch,yaw\n";
  for (const auto& r : rows) {
    out << r.at("stamp") << ',' << rows.front().at("x") << ',' << rows.front().at("y") << ','
        << rows.front().at("z") << ',' << rows.front().at("roll") << ',' << rows.front().at("pitch") << ','
        << rows.front().at("yaw") << '\n';
  }
}

TEST(ReplayCli, CommandsOnADatasetWithoutTruthOrOdometry) {
  const fs::path dir = temp_dir("replay");
  const fs::path data = dir / "data";
  ASSERT_EQ(run("generate --world rows-straight --length 10 --seed 2 --out " + data.string()).code, 0);
  strip_truth_and_odometry(data);
  const fs::path out = dir / "out";
  const Result r = run("replay " + data.string() + " --robot skid --no-window --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no odometry: scan by scan"));
  EXPECT_TRUE(fs::exists(out / "run.mp4"));
  std::vector<std::string> header;
  const auto rows = read_csv(out / "commands.csv", &header);
  ASSERT_GE(header.size(), 13u);
  const std::vector<std::string> public_format = {"stamp", "valid", "s", "y", "theta", "curvature"};
  EXPECT_EQ(std::vector<std::string>(header.begin(), header.begin() + 6), public_format);
  ASSERT_GT(rows.size(), 100u);
  std::size_t valid = 0;
  for (const auto& row : rows) {
    for (const char* k : {"stamp", "v", "omega", "delta_f", "delta_r"}) {
      ASSERT_TRUE(std::isfinite(number(row, k))) << k << " at stamp " << row.at("stamp");
    }
    if (row.at("valid") == "1") {
      ++valid;
      EXPECT_EQ(row.at("status"), "tracking");
      EXPECT_TRUE(std::isfinite(number(row, "y")));
    } else {
      EXPECT_EQ(number(row, "v"), 0.0) << "stamp " << row.at("stamp");
      EXPECT_TRUE(row.at("y").empty()) << "an invalid scan must not carry a made-up y";
      EXPECT_THAT(row.at("status"), ::testing::AnyOf("lost", "row_end"));
    }
  }
  // Scan by scan, perception finds this row on a minority of the scans (issue
  // 4's business); replay must run exactly scan2edge's perception on them.
  EXPECT_GT(valid, 10u);
  const Result s2e = run("scan2edge " + data.string() + " --out " + (dir / "s2e.csv").string());
  ASSERT_EQ(s2e.code, 0) << s2e.output;
  const auto est = read_csv(dir / "s2e.csv");
  ASSERT_EQ(est.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].at("valid"), est[i].at("valid")) << "scan " << i;
    if (rows[i].at("valid") == "1") {
      EXPECT_NEAR(number(rows[i], "y"), number(est[i], "y"), 1e-6) << "scan " << i;
    }
  }
  fs::remove_all(dir);
}

TEST(ReplayCli, WrongSideIsAClearError) {
  const fs::path dir = temp_dir("replay_side");
  ASSERT_EQ(run("generate --world rows-straight --length 10 --out " + (dir / "d").string()).code, 0);
  const Result r = run("replay " + (dir / "d").string() + " --y-d 1.5 --no-video --no-window --out " +
                       (dir / "o").string());
  EXPECT_NE(r.code, 0);
  EXPECT_THAT(r.output, HasSubstr("--y-d"));
  fs::remove_all(dir);
}

// What CI runs: the quick bench must produce a complete report with finite
// numbers, and a working loop (loose bound: a broken loop fails, a 1 cm
// regression does not).
TEST(BenchCli, QuickReportIsCompleteAndFinite) {
  const fs::path out = temp_dir("bench");
  const Result r = run("bench --quick --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string md = slurp(out / "report.md");
  for (const char* section : {"## Closed-loop targets", "## Closed loop", "## Perception accuracy",
                              "## Per-stage timing", "## The collision bound at an inside corner", "machine:"}) {
    EXPECT_THAT(md, HasSubstr(section));
  }
  EXPECT_THAT(md, ::testing::Not(HasSubstr("nan")));
  EXPECT_THAT(md, ::testing::Not(HasSubstr("inf |")));
  for (const char* png : {"indoor-skid_heading.png", "indoor-skid_clearance.png", "corner-4ws_heading.png", "timing_2d.png", "accuracy_straight-2d.png",
                          "loop_straight-4ws-s3/theta2.png"}) {
    EXPECT_GT(fs::exists(out / png) ? fs::file_size(out / png) : 0u, 1000u) << png;
  }
  const auto acc = read_csv(out / "accuracy.csv");
  ASSERT_EQ(acc.size(), 6u);  // 2 scenarios x 3 methods
  for (const auto& row : acc) {
    for (const char* k : {"valid_fraction", "y_rms_m", "theta_rms_rad", "t_median_ms", "t_p99_ms"}) {
      EXPECT_TRUE(std::isfinite(number(row, k))) << row.at("scenario") << ' ' << row.at("method") << ' ' << k;
    }
    EXPECT_GT(number(row, "valid_fraction"), 0.5) << row.at("scenario") << ' ' << row.at("method");
  }
  const auto loops = read_csv(out / "closed_loop.csv");
  ASSERT_GE(loops.size(), 5u);
  for (const auto& row : loops) {
    const std::string name = row.at("run");
    for (const char* k : {"rms_ey_m", "max_ey_m", "rms_theta_rad", "valid_fraction", "min_clearance_m"}) {
      EXPECT_TRUE(std::isfinite(number(row, k))) << name << ' ' << k;
    }
    if (row.at("world") == "rows-straight") {
      EXPECT_LT(number(row, "rms_ey_m"), 0.15) << name;
      EXPECT_GT(number(row, "valid_fraction"), 0.8) << name;
      EXPECT_GT(number(row, "min_clearance_m"), 0.0) << name << ": the footprint hit a trunk";
    }
  }
  fs::remove_all(out);
}

}  // namespace
