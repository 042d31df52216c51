// The edgetrack command line as a user runs it.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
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

// Rows of a CSV file as columns by name.
std::map<std::string, std::vector<double>> read_csv(const fs::path& file, std::vector<std::string>& header) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string cell;
    for (std::size_t i = 0; std::getline(ls, cell, ',') && i < header.size(); ++i) {
      cols[header[i]].push_back(std::stod(cell));
    }
  }
  return cols;
}

// Every line of a CSV file as its cells, as text: an empty field (an
// invalid scan's, a missing figure) stays an empty cell.
std::vector<std::vector<std::string>> read_cells(const fs::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST(Cli, HelpListsTheSubcommands) {
  const Result r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.output, HasSubstr("control-sim"));
  EXPECT_THAT(r.output, HasSubstr("robot-config"));
  const Result sub = run("control-sim --help");
  EXPECT_EQ(sub.code, 0);
  EXPECT_THAT(sub.output, HasSubstr("--robot"));
  EXPECT_THAT(sub.output, HasSubstr("--y-d"));
}

TEST(Cli, ControlSimLogDecaysAsTheGainsPromise) {
  const fs::path out = temp_dir("cs");
  const Result r = run("control-sim --robot 4ws --path straight --y-d 1.5 --y0 2.0 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::vector<std::string> header;
  const auto cols = read_csv(out / "log.csv", header);
  for (const char* c : {"t", "s", "y", "theta", "curvature", "theta_d", "theta_col_left", "theta_col_right",
                        "v", "omega", "delta_f", "delta_r", "x_world", "y_world", "yaw"}) {
    EXPECT_NE(std::find(header.begin(), header.end(), c), header.end()) << c;
  }
  const auto& s = cols.at("s");
  const auto& y = cols.at("y");
  ASSERT_GT(s.size(), 100u);
  EXPECT_NEAR(y.front(), 2.0, 1e-6);
  // e_y(s) ~ 0.5 exp(-0.5 (s - s0)): at one settling distance (6 m) it is ~5 %.
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double d = s[i] - s.front();
    if (d > 6.5) {
      EXPECT_LT(std::abs(y[i] - 1.5), 0.025) << d;
    }
    if (d > 1.0 && d < 3.0) {
      EXPECT_GT(y[i] - 1.5, 0.1) << d;
    }
  }
  for (const char* png : {"error_y.png", "heading.png", "theta2.png"}) {
    EXPECT_GT(fs::file_size(out / png), 1000u) << png;
  }
  fs::remove_all(out);
}

TEST(Cli, ControlSimWithoutYdUsesThePresetOffset) {
  const fs::path out = temp_dir("cs_default");
  const Result r = run("control-sim --robot 4ws --path straight --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::vector<std::string> header;
  const auto cols = read_csv(out / "log.csv", header);
  EXPECT_NEAR(cols.at("y").back(), -1.5, 0.01);  // the paper's row on the left at 1.5 m
  fs::remove_all(out);
}

TEST(Cli, BadConfigurationFailsWithTheFieldName) {
  const fs::path dir = temp_dir("badcfg");
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "robot: car\ngains:\n  k_theta: 2.0\n";
  const Result r = run("control-sim --robot car --config " + (dir / "bad.yaml").string() + " --out " +
                       (dir / "out").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.output, HasSubstr("gains.k_theta"));
  const Result unknown = run("control-sim --robot boat --out " + (dir / "out").string());
  EXPECT_NE(unknown.code, 0);
  EXPECT_THAT(unknown.output, HasSubstr("boat"));
  fs::remove_all(dir);
}

// Two runs into one directory keep a report each (they overwrote one
// report.md before); --report DIR keeps the plain names.
TEST(Cli, Scan2EdgeReportsAreNamedAfterTheirCsv) {
  const fs::path dir = temp_dir("s2e_reports");
  const fs::path d = dir / "data";
  ASSERT_EQ(run("generate --world rows-straight --length 10 --seed 5 --out " + d.string()).code, 0);
  ASSERT_EQ(run("scan2edge " + d.string() + " --out " + (dir / "a.csv").string()).code, 0);
  const std::string poly2 = " --method poly2 --out " + (dir / "c.csv").string();
  ASSERT_EQ(run("scan2edge " + d.string() + poly2).code, 0);
  EXPECT_THAT(slurp(dir / "a_report.md"), HasSubstr("| edgetrack |"));
  EXPECT_THAT(slurp(dir / "c_report.md"), HasSubstr("| poly2 |"));
  EXPECT_FALSE(fs::exists(dir / "report.md"));
  const std::string report = " --report " + (dir / "rep").string();
  ASSERT_EQ(run("scan2edge " + d.string() + " --out " + (dir / "e.csv").string() + report).code, 0);
  EXPECT_TRUE(fs::exists(dir / "rep" / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "rep" / "error_y.png"));
  EXPECT_FALSE(fs::exists(dir / "e_report.md"));
  fs::remove_all(dir);
}

TEST(Cli, Scan2EdgeNeverReadsTheGroundTruth) {
  const fs::path dir = temp_dir("s2e");
  const fs::path d = dir / "data";
  ASSERT_EQ(run("generate --world rows-straight --length 12 --seed 5 --out " + d.string()).code, 0);
  const Result a = run("scan2edge " + d.string() + " --out " + (dir / "a.csv").string());
  ASSERT_EQ(a.code, 0) << a.output;
  EXPECT_THAT(a.output, HasSubstr("y RMS"));  // the report, since ground truth is there
  EXPECT_TRUE(fs::exists(dir / "a_report.md"));  // named after the CSV, next to it
  EXPECT_TRUE(fs::exists(dir / "a_error_y.png"));
  // The same dataset without any truth file.
  const fs::path bare = dir / "bare";
  fs::create_directories(bare);
  fs::copy(d / "scans", bare / "scans");
  fs::copy(d / "meta.yaml", bare / "meta.yaml");
  fs::copy(d / "poses.csv", bare / "poses.csv");
  const Result b = run("scan2edge " + bare.string() + " --out " + (dir / "b.csv").string());
  ASSERT_EQ(b.code, 0) << b.output;
  std::ifstream fa(dir / "a.csv"), fb(dir / "b.csv");
  const std::string ta((std::istreambuf_iterator<char>(fa)), {}), tb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_GT(ta.size(), 100u);
  EXPECT_EQ(ta, tb);
  // Header and one row per scan, invalid rows with empty fields.
  std::stringstream lines(ta);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "stamp,valid,s,y,theta,curvature,confidence");
  int rows = 0;
  while (std::getline(lines, line)) {
    ++rows;
    const std::string valid = line.substr(line.find(',') + 1, 1);
    if (valid == "0") {
      EXPECT_NE(line.find(",0,,,,"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(static_cast<std::size_t>(rows),
            static_cast<std::size_t>(std::distance(fs::directory_iterator(d / "scans"), fs::directory_iterator{})));
  fs::remove_all(dir);
}

// The summary is what scripts read (scripts/heldout.sh,
// scripts/perception_suite.sh): it must hold the report's figures, one row
// per method in run order, and leave accuracy empty without ground truth.
TEST(Cli, Scan2EdgeSummaryHoldsTheReportsFiguresPerMethod) {
  const fs::path dir = temp_dir("s2e_summary");
  const fs::path d = dir / "data";
  ASSERT_EQ(run("generate --world rows-arc --length 10 --seed 3 --out " + d.string()).code, 0);
  const Result a =
      run("scan2edge " + d.string() + " --method all --out " + (dir / "a.csv").string());
  ASSERT_EQ(a.code, 0) << a.output;
  const auto summary = read_cells(dir / "a_summary.csv");
  ASSERT_EQ(summary.size(), 4u);
  const std::vector<std::string> header = {"method",
                                           "scans",
                                           "valid_scans",
                                           "scored",
                                           "valid_pct",
                                           "y_rms_cm",
                                           "y_max_cm",
                                           "theta_rms_deg",
                                           "c_rms_per_m",
                                           "past_end_m",
                                           "past_end_at_data_end",
                                           "time_median_ms",
                                           "time_p95_ms",
                                           "time_p99_ms"};
  EXPECT_EQ(summary[0], header);
  // The report's table rows:
  // | method | scored | valid % | y RMS | y max | θ RMS | c RMS | past end |
  std::vector<std::vector<std::string>> report;
  std::stringstream md(slurp(dir / "a_report.md"));
  for (std::string line; std::getline(md, line);) {
    for (const char* m : {"| edgetrack |", "| poly2 |", "| line |"}) {
      if (line.rfind(m, 0) != 0) continue;
      std::vector<std::string> cells;
      std::stringstream ls(line.substr(2));
      for (std::string c; std::getline(ls, c, '|');) {
        const auto first = c.find_first_not_of(' '), last = c.find_last_not_of(' ');
        cells.push_back(first == std::string::npos ? "" : c.substr(first, last - first + 1));
      }
      report.push_back(cells);
    }
  }
  ASSERT_EQ(report.size(), 3u);
  const auto csv = read_cells(dir / "a.csv");  // stamp,valid,...: invalid rows have empty fields
  ASSERT_GT(csv.size(), 1u);
  const std::size_t scans = csv.size() - 1;
  const auto valid_rows = static_cast<std::size_t>(
      std::count_if(csv.begin() + 1, csv.end(), [](const auto& r) { return r.at(1) == "1"; }));
  const char* methods[] = {"edgetrack", "poly2", "line"};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& row = summary[k + 1];
    ASSERT_EQ(row.size(), header.size());
    EXPECT_EQ(row[0], methods[k]);
    EXPECT_EQ(row[0], report[k][0]);
    EXPECT_EQ(std::stoul(row[1]), scans);
    for (std::size_t c = 3; c <= 8; ++c) EXPECT_EQ(row[c], report[k][c - 2]) << header[c];
    EXPECT_EQ(row[9], "");  // no row end in an arc
    EXPECT_GT(std::stod(row[11]), 0.0);
    EXPECT_LE(std::stod(row[11]), std::stod(row[12]));
    EXPECT_LE(std::stod(row[12]), std::stod(row[13]));
  }
  EXPECT_EQ(std::stoul(summary[1][2]), valid_rows);  // the CSV holds edgetrack's rows
  EXPECT_LT(std::stod(summary[1][5]), 5.0);          // and a sane y RMS (cm) on a 10 m arc

  // Without ground truth: counts and timing, accuracy fields empty.
  const fs::path bare = dir / "bare";
  fs::create_directories(bare);
  fs::copy(d / "scans", bare / "scans");
  fs::copy(d / "meta.yaml", bare / "meta.yaml");
  fs::copy(d / "poses.csv", bare / "poses.csv");
  ASSERT_EQ(run("scan2edge " + bare.string() + " --out " + (dir / "b.csv").string()).code, 0);
  const auto plain = read_cells(dir / "b_summary.csv");
  ASSERT_EQ(plain.size(), 2u);
  ASSERT_EQ(plain[1].size(), header.size());
  EXPECT_EQ(plain[1][0], "edgetrack");
  EXPECT_EQ(plain[1][2], summary[1][2]);
  for (std::size_t c = 3; c <= 10; ++c) EXPECT_EQ(plain[1][c], "") << header[c];
  EXPECT_GT(std::stod(plain[1][11]), 0.0);
  EXPECT_FALSE(fs::exists(dir / "b_report.md"));

  // Nothing scored (all travel skipped): no valid fraction and no errors,
  // not zeros, in the summary and in the report.
  ASSERT_EQ(run("scan2edge " + d.string() + " --skip 1000 --out " + (dir / "c.csv").string()).code,
            0);
  const auto none = read_cells(dir / "c_summary.csv");
  ASSERT_EQ(none.size(), 2u);
  ASSERT_EQ(none[1].size(), header.size());
  EXPECT_EQ(none[1][3], "0");
  for (std::size_t c = 4; c <= 8; ++c) EXPECT_EQ(none[1][c], "") << header[c];
  EXPECT_THAT(slurp(dir / "c_report.md"), HasSubstr("| edgetrack | 0 | — | — | — | — | — |"));

  // A row end: the travel past it, and whether the estimate was still
  // valid where the data ends, as the report gives them.
  const fs::path end = dir / "end";
  ASSERT_EQ(run("generate --world rows-end --length 10 --seed 4 --out " + end.string()).code, 0);
  ASSERT_EQ(run("scan2edge " + end.string() + " --out " + (dir / "e.csv").string()).code, 0);
  const auto ended = read_cells(dir / "e_summary.csv");
  ASSERT_EQ(ended.size(), 2u);
  ASSERT_EQ(ended[1].size(), header.size());
  ASSERT_NE(ended[1][9], "") << "rows-end has a row end";
  EXPECT_LT(std::stod(ended[1][9]), 1.0);  // the README's row-end target
  EXPECT_EQ(ended[1][10], "0");            // invalid before the data ends
  EXPECT_THAT(slurp(dir / "e_report.md"), HasSubstr(" | " + ended[1][9] + " |\n"));
  fs::remove_all(dir);
}

TEST(Cli, Scan2EdgeRejectsABrokenDatasetClearly) {
  const fs::path dir = temp_dir("s2e_bad");
  fs::create_directories(dir / "scans");
  std::ofstream(dir / "meta.yaml") << "format: edgetrack-dataset-1\nsensor: 2d\n";
  const Result r = run("scan2edge " + dir.string() + " --out " + (dir / "o.csv").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.output, HasSubstr("meta.yaml"));
  fs::remove_all(dir);
}
