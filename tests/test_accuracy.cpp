// The row-end measure scan2edge and bench report: exact on hand-made runs.
#include <gtest/gtest.h>

#include <vector>

#include "common/accuracy.hpp"

namespace ea = edgetrack::apps;

namespace {

// Scans 0.5 m apart.
std::vector<double> every_half_metre(std::size_t n) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = 0.5 * static_cast<double>(i);
  return t;
}

// n scans, the first k of them true.
std::vector<bool> first(std::size_t n, std::size_t k) {
  std::vector<bool> v(n, false);
  for (std::size_t i = 0; i < k && i < n; ++i) v[i] = true;
  return v;
}

}  // namespace

TEST(RowEndValidity, MeasuresFromTheTruthsLastScanToTheLastValidEstimate) {
  const auto travel = every_half_metre(20);      // 0 .. 9.5 m
  const auto truth = first(20, 10);              // the structure ends at scan 9 (4.5 m)
  const auto valid = first(20, 12);              // valid up to scan 11 (5.5 m)
  const auto r = ea::row_end_validity(truth, valid, travel);
  EXPECT_TRUE(r.found);
  EXPECT_DOUBLE_EQ(r.valid_past_end, 1.0);
  EXPECT_FALSE(r.valid_at_data_end);
}

TEST(RowEndValidity, InvalidRightAtTheEndIsZero) {
  const auto r = ea::row_end_validity(first(20, 10), first(20, 10), every_half_metre(20));
  EXPECT_TRUE(r.found);
  EXPECT_DOUBLE_EQ(r.valid_past_end, 0.0);
}

TEST(RowEndValidity, AValidEstimateAfterAGapCountsToItsScan) {
  auto valid = first(20, 10);
  valid[15] = true;  // re-acquired something 3 m past the end: that is what the figure must show
  const auto r = ea::row_end_validity(first(20, 10), valid, every_half_metre(20));
  EXPECT_DOUBLE_EQ(r.valid_past_end, 3.0);
}

TEST(RowEndValidity, ValidAtTheLastScanIsFlaggedAsALowerBound) {
  const auto r = ea::row_end_validity(first(20, 10), first(20, 20), every_half_metre(20));
  EXPECT_TRUE(r.found);
  EXPECT_DOUBLE_EQ(r.valid_past_end, 5.0);
  EXPECT_TRUE(r.valid_at_data_end);
}

TEST(RowEndValidity, NoRowEndWhenTheDataStopsWithinTwoMetres) {
  // 1.5 m of data after the truth's end: too short to judge a 1 m target.
  EXPECT_FALSE(ea::row_end_validity(first(13, 10), first(13, 13), every_half_metre(13)).found);
  EXPECT_TRUE(ea::row_end_validity(first(14, 10), first(14, 14), every_half_metre(14)).found);  // 2.0 m
  // A truth that never has a structure, or always has one: no row end.
  EXPECT_FALSE(ea::row_end_validity(first(20, 0), first(20, 20), every_half_metre(20)).found);
  EXPECT_FALSE(ea::row_end_validity(first(20, 20), first(20, 20), every_half_metre(20)).found);
  // Empty and mismatched inputs: nothing, no crash.
  EXPECT_FALSE(ea::row_end_validity({}, {}, {}).found);
  EXPECT_FALSE(ea::row_end_validity(first(20, 10), first(5, 5), every_half_metre(20)).found);
}

TEST(RowEndValidity, TablesMarkALowerBoundAndNoRowEnd) {
  EXPECT_EQ(ea::format_past_end({}), "—");
  EXPECT_EQ(ea::format_past_end({true, 0.614, false}), "0.61");
  EXPECT_EQ(ea::format_past_end({true, 5.0, true}), ">5.00");
}
