// config/perception.yaml is complete and equals the built-in defaults; bad
// values name their field.
#include <fstream>
#include <sstream>
#include <type_traits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/robot_config.hpp"
#include "common/tracker_config.hpp"

namespace ea = edgetrack::apps;
using ::testing::HasSubstr;

// A double as EXPECT_DOUBLE_EQ compares it, anything else exactly; the key
// names the field in the failure message.
template <class T>
void expect_same(const char* key, const T& shipped, const T& defaults) {
  if constexpr (std::is_floating_point_v<T>) {
    EXPECT_DOUBLE_EQ(shipped, defaults) << key;
  } else {
    EXPECT_EQ(shipped, defaults) << key;
  }
}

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
  EXPECT_EQ(c.selection.stretch_follows_bend, d.selection.stretch_follows_bend);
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
  // Every other key the parser reads (apps/common/tracker_config.cpp).
  expect_same("roi_radius", c.roi_radius, d.roi_radius);
  expect_same("resolution_3d", c.resolution_3d, d.resolution_3d);
  expect_same("clear_angle_2d", c.clear_angle_2d, d.clear_angle_2d);
  expect_same("clear_angle_3d", c.clear_angle_3d, d.clear_angle_3d);
  expect_same("model_max_points", c.model_max_points, d.model_max_points);
  expect_same("model_max_points_3d", c.model_max_points_3d, d.model_max_points_3d);
  expect_same("max_pose_jump", c.max_pose_jump, d.max_pose_jump);
  expect_same("line_threshold", c.line_threshold, d.line_threshold);
  expect_same("map.max_range", c.map.max_range, d.map.max_range);
  expect_same("map.forget_every", c.map.forget_every, d.map.forget_every);
  expect_same("map.ray_cast", c.map.ray_cast, d.map.ray_cast);
  expect_same("map.prob_hit", c.map.prob_hit, d.map.prob_hit);
  expect_same("map.prob_miss", c.map.prob_miss, d.map.prob_miss);
  expect_same("map.occupancy_threshold", c.map.occupancy_threshold, d.map.occupancy_threshold);
  expect_same("map.ray_angle", c.map.ray_angle, d.map.ray_angle);
  expect_same("ground.distance", c.ground.distance, d.ground.distance);
  expect_same("ground.iterations", c.ground.iterations, d.ground.iterations);
  expect_same("ground.max_slope_deg", c.ground.max_slope_deg, d.ground.max_slope_deg);
  expect_same("ground.voxel", c.ground.voxel, d.ground.voxel);
  expect_same("ground.max_points", c.ground.max_points, d.ground.max_points);
  expect_same("ground.band_min", c.ground.band_min, d.ground.band_min);
  expect_same("cluster.cell", c.cluster.cell, d.cluster.cell);
  expect_same("cluster.kd_tree", c.cluster.kd_tree, d.cluster.kd_tree);
  expect_same("cluster.min_points", c.cluster.min_points, d.cluster.min_points);
  expect_same("cluster.max_points", c.cluster.max_points, d.cluster.max_points);
  expect_same("model.trunk_max_extent", c.model.trunk_max_extent, d.model.trunk_max_extent);
  expect_same("model.segment_max_thickness_ratio", c.model.segment_max_thickness_ratio,
              d.model.segment_max_thickness_ratio);
  expect_same("model.radius_min", c.model.radius_min, d.model.radius_min);
  expect_same("model.radius_max", c.model.radius_max, d.model.radius_max);
  expect_same("model.circle_threshold", c.model.circle_threshold, d.model.circle_threshold);
  expect_same("model.line_threshold", c.model.line_threshold, d.model.line_threshold);
  expect_same("model.segment_sample", c.model.segment_sample, d.model.segment_sample);
  expect_same("selection.seed_length", c.selection.seed_length, d.selection.seed_length);
  expect_same("selection.merge_distance", c.selection.merge_distance, d.selection.merge_distance);
  expect_same("selection.segment_max_angle", c.selection.segment_max_angle,
              d.selection.segment_max_angle);
  expect_same("selection.chain_step", c.selection.chain_step, d.selection.chain_step);
  expect_same("selection.chain_tolerance", c.selection.chain_tolerance,
              d.selection.chain_tolerance);
  expect_same("selection.lateral_margin", c.selection.lateral_margin, d.selection.lateral_margin);
  expect_same("selection.ahead", c.selection.ahead, d.selection.ahead);
  expect_same("selection.gate", c.selection.gate, d.selection.gate);
  expect_same("selection.gate_growth", c.selection.gate_growth, d.selection.gate_growth);
  expect_same("selection.row_gap", c.selection.row_gap, d.selection.row_gap);
  expect_same("fit.min_bandwidth", c.fit.min_bandwidth, d.fit.min_bandwidth);
  expect_same("fit.max_bandwidth", c.fit.max_bandwidth, d.fit.max_bandwidth);
  expect_same("fit.outlier_k", c.fit.outlier_k, d.fit.outlier_k);
  expect_same("fit.robust_fit", c.fit.robust_fit, d.fit.robust_fit);
  expect_same("fit.smoothing", c.fit.smoothing, d.fit.smoothing);
  expect_same("fit.knot_spacing", c.fit.knot_spacing, d.fit.knot_spacing);
  expect_same("fit.sample_step", c.fit.sample_step, d.fit.sample_step);
  expect_same("fit.max_gap", c.fit.max_gap, d.fit.max_gap);
  expect_same("fit.extrapolate", c.fit.extrapolate, d.fit.extrapolate);
  expect_same("validity.outlier_min", c.validity.outlier_min, d.validity.outlier_min);
  expect_same("validity.min_points", c.validity.min_points, d.validity.min_points);
  expect_same("validity.back_margin", c.validity.back_margin, d.validity.back_margin);
  expect_same("validity.end_step_tolerance", c.validity.end_step_tolerance,
              d.validity.end_step_tolerance);
  expect_same("validity.max_rms", c.validity.max_rms, d.validity.max_rms);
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
  EXPECT_EQ(c.selection.stretch_follows_bend, p.selection.stretch_follows_bend);
  EXPECT_FALSE(c.selection.stretch_follows_bend);
  EXPECT_TRUE(d.selection.stretch_follows_bend);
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
  EXPECT_THAT(error_of("validity: {end_step_tolerance: 0.5}\n"),
              HasSubstr("validity.end_step_tolerance"));
  EXPECT_THAT(error_of("validity: {end_step_tolerance: -0.1}\n"),
              HasSubstr("validity.end_step_tolerance"));
  EXPECT_THAT(error_of("accumulate: maybe\n"), HasSubstr("p.yaml:1: accumulate: expected true or false"));
  EXPECT_THAT(error_of("cluster: {min_points: 1e12}\n"), HasSubstr("cluster.min_points: out of the integer range"));
  EXPECT_THAT(error_of("model: {canopy_robust_max_radius: 0}\n"), HasSubstr("model.canopy_robust_max_radius"));
  EXPECT_EQ(error_of(""), "");
}
