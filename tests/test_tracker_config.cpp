// config/perception.yaml is complete and equals the built-in defaults; bad
// values name their field.
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/robot_config.hpp"
#include "common/tracker_config.hpp"

namespace ea = edgetrack::apps;
using ::testing::HasSubstr;

TEST(TrackerConfig, ShippedFileEqualsTheDefaults) {
  const auto c = ea::load_tracker_config(std::string(EDGETRACK_SOURCE_DIR) + "/config/perception.yaml");
  const edgetrack::perception::TrackerConfig d;
  EXPECT_EQ(c.method, d.method);
  EXPECT_EQ(c.accumulate, d.accumulate);
  EXPECT_DOUBLE_EQ(c.roi_extra_width, d.roi_extra_width);
  EXPECT_DOUBLE_EQ(c.clear_range, d.clear_range);
  EXPECT_DOUBLE_EQ(c.map.resolution, d.map.resolution);
  EXPECT_EQ(c.columns_3d, d.columns_3d);
  EXPECT_DOUBLE_EQ(c.map.window, d.map.window);
  EXPECT_DOUBLE_EQ(c.selection.behind, d.selection.behind);
  EXPECT_EQ(c.selection.chain_bend_from_mean, d.selection.chain_bend_from_mean);
  EXPECT_EQ(c.selection.chain_direction_from_previous, d.selection.chain_direction_from_previous);
  EXPECT_DOUBLE_EQ(c.filter.length, d.filter.length);
  EXPECT_DOUBLE_EQ(c.filter.time, d.filter.time);
  EXPECT_DOUBLE_EQ(c.filter.max_jump, d.filter.max_jump);
  EXPECT_DOUBLE_EQ(c.filter.max_turn, d.filter.max_turn);
  EXPECT_EQ(c.map.raw_points_per_voxel, d.map.raw_points_per_voxel);
  EXPECT_DOUBLE_EQ(c.ground.band_max, d.ground.band_max);
  EXPECT_DOUBLE_EQ(c.cluster.tolerance, d.cluster.tolerance);
  EXPECT_DOUBLE_EQ(c.model.canopy_radius_max, d.model.canopy_radius_max);
  EXPECT_EQ(c.model.canopy_robust_iterations, d.model.canopy_robust_iterations);
  EXPECT_DOUBLE_EQ(c.model.canopy_robust_max_radius, d.model.canopy_robust_max_radius);
  EXPECT_DOUBLE_EQ(c.selection.chain_tolerance_per_m, d.selection.chain_tolerance_per_m);
  EXPECT_DOUBLE_EQ(c.fit.noise_sigma, d.fit.noise_sigma);
  EXPECT_DOUBLE_EQ(c.fit.outlier_min, d.fit.outlier_min);
  EXPECT_EQ(c.fit.min_points, d.fit.min_points);
  EXPECT_DOUBLE_EQ(c.validity.consensus_threshold, d.validity.consensus_threshold);
  EXPECT_DOUBLE_EQ(c.validity.front_margin, d.validity.front_margin);
  EXPECT_EQ(c.cluster.post_min_support, d.cluster.post_min_support);
  EXPECT_DOUBLE_EQ(c.cluster.post_max_extent, d.cluster.post_max_extent);
  EXPECT_EQ(c.model.split_max_segments, d.model.split_max_segments);
  EXPECT_DOUBLE_EQ(c.model.split_min_length, d.model.split_min_length);
  EXPECT_DOUBLE_EQ(c.model.split_max_gap, d.model.split_max_gap);
  EXPECT_DOUBLE_EQ(c.model.split_min_explained, d.model.split_min_explained);
  EXPECT_DOUBLE_EQ(c.selection.turn_connect, d.selection.turn_connect);
  EXPECT_EQ(c.selection.max_turns, d.selection.max_turns);
  EXPECT_DOUBLE_EQ(c.selection.chain_min_radius, d.selection.chain_min_radius);
  EXPECT_DOUBLE_EQ(c.validity.consensus_length, d.validity.consensus_length);
  EXPECT_DOUBLE_EQ(c.validity.max_curvature, d.validity.max_curvature);
  EXPECT_DOUBLE_EQ(c.validity.consensus_prior_gate, d.validity.consensus_prior_gate);
  EXPECT_DOUBLE_EQ(c.validity.consensus_max_curvature, d.validity.consensus_max_curvature);
  EXPECT_DOUBLE_EQ(c.validity.consensus_threshold_growth, d.validity.consensus_threshold_growth);
  EXPECT_DOUBLE_EQ(c.validity.consensus_prior_angle, d.validity.consensus_prior_angle);
}

// The indoor profile is the shipped file with its documented changes.
TEST(TrackerConfig, IndoorProfileKeepsPostsAndDropsTheRowOnlyGates) {
  const auto c = ea::load_tracker_config(std::string(EDGETRACK_SOURCE_DIR) + "/config/perception-indoor.yaml");
  const edgetrack::perception::TrackerConfig d;
  EXPECT_EQ(c.cluster.post_min_support, 8);
  EXPECT_DOUBLE_EQ(c.validity.consensus_threshold, 0.0);
  EXPECT_DOUBLE_EQ(c.validity.max_curvature, 0.0);
  // ...and what bench and `follow --world indoor` use without a file.
  const auto p = edgetrack::perception::indoor_profile();
  EXPECT_EQ(c.cluster.post_min_support, p.cluster.post_min_support);
  EXPECT_DOUBLE_EQ(c.validity.consensus_threshold, p.validity.consensus_threshold);
  EXPECT_DOUBLE_EQ(c.validity.max_curvature, p.validity.max_curvature);
  EXPECT_DOUBLE_EQ(c.map.ray_angle, p.map.ray_angle);
  EXPECT_DOUBLE_EQ(c.map.ray_angle, 0.0);
  EXPECT_DOUBLE_EQ(c.selection.behind, p.selection.behind);
  EXPECT_DOUBLE_EQ(c.selection.behind, 6.0);
  EXPECT_GT(d.selection.behind, c.selection.behind);
  EXPECT_EQ(c.selection.chain_bend_from_mean, p.selection.chain_bend_from_mean);
  EXPECT_FALSE(c.selection.chain_bend_from_mean);
  EXPECT_TRUE(d.selection.chain_bend_from_mean);
  EXPECT_EQ(c.selection.chain_direction_from_previous, p.selection.chain_direction_from_previous);
  EXPECT_FALSE(c.selection.chain_direction_from_previous);
  EXPECT_DOUBLE_EQ(c.filter.length, p.filter.length);
  EXPECT_DOUBLE_EQ(c.filter.length, 0.0);
  EXPECT_GT(d.filter.length, 0.0);
  EXPECT_EQ(c.fit.robust_fit, p.fit.robust_fit);
  EXPECT_FALSE(c.fit.robust_fit);
  EXPECT_TRUE(d.fit.robust_fit);
  EXPECT_EQ(c.model.split_max_segments, d.model.split_max_segments);
  EXPECT_DOUBLE_EQ(c.selection.turn_connect, d.selection.turn_connect);
  EXPECT_DOUBLE_EQ(c.cluster.tolerance, d.cluster.tolerance);
  EXPECT_DOUBLE_EQ(c.fit.noise_sigma, d.fit.noise_sigma);
}

TEST(TrackerConfig, ErrorsNameTheField) {
  auto error_of = [](const std::string& yaml) {
    try {
      ea::parse_tracker_config(yaml, "p.yaml");
    } catch (const ea::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error_of("map: {resolution: 0}\n"), HasSubstr("map.resolution"));
  EXPECT_THAT(error_of("model: {split_min_explained: 1.5}\n"), HasSubstr("model.split_min_explained"));
  EXPECT_THAT(error_of("selection: {max_turns: -1}\n"), HasSubstr("selection.max_turns"));
  EXPECT_THAT(error_of("map:\n  resolutoin: 0.1\n"), HasSubstr("p.yaml:2: map.resolutoin: unknown key"));
  EXPECT_THAT(error_of("method: magic\n"), HasSubstr("unknown method 'magic'"));
  EXPECT_THAT(error_of("cluster: {min_points: 2.5}\n"), HasSubstr("expected an integer"));
  EXPECT_THAT(error_of("ground: {band_min: 1.0, band_max: 0.5}\n"), HasSubstr("ground.band_max"));
  EXPECT_THAT(error_of("selection: {chain_min_radius: -5}\n"), HasSubstr("selection.chain_min_radius"));
  EXPECT_THAT(error_of("validity: {consensus_length: -1}\n"), HasSubstr("validity.consensus_length"));
  EXPECT_THAT(error_of("validity: {max_curvature: -0.1}\n"), HasSubstr("validity.max_curvature"));
  EXPECT_THAT(error_of("filter: {length: -1}\n"), HasSubstr("filter.length"));
  EXPECT_THAT(error_of("filter: {max_jump: 0}\n"), HasSubstr("filter.max_jump"));
  EXPECT_THAT(error_of("validity: {consensus_prior_gate: -1}\n"), HasSubstr("validity.consensus_prior_gate"));
  EXPECT_THAT(error_of("validity: {consensus_prior_angle: -0.1}\n"), HasSubstr("validity.consensus_prior_angle"));
  EXPECT_THAT(error_of("validity: {consensus_threshold: -0.1}\n"), HasSubstr("validity.consensus_threshold"));
  EXPECT_THAT(error_of("validity: {consensus_threshold_growth: -0.001}\n"),
              HasSubstr("validity.consensus_threshold_growth"));
  EXPECT_THAT(error_of("validity: {consensus_max_curvature: -0.1}\n"),
              HasSubstr("validity.consensus_max_curvature"));
  EXPECT_THAT(error_of("accumulate: maybe\n"), HasSubstr("p.yaml:1: accumulate: expected true or false"));
  EXPECT_THAT(error_of("cluster: {min_points: 1e12}\n"), HasSubstr("cluster.min_points: out of the integer range"));
  EXPECT_THAT(error_of("model: {canopy_robust_max_radius: 0}\n"), HasSubstr("model.canopy_robust_max_radius"));
  EXPECT_EQ(error_of(""), "");
}
