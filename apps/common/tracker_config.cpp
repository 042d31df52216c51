#include "tracker_config.hpp"

#include <fstream>
#include <sstream>

#include "yaml_reader.hpp"

namespace edgetrack::apps {
namespace {

void require(const Reader& r, const YAML::Node& node, const std::string& field, bool ok, const char* what) {
  if (!ok) r.fail(node, field, what);
}

}  // namespace

perception::TrackerConfig parse_tracker_config(const std::string& yaml_text, const std::string& source) {
  Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  perception::TrackerConfig c;
  if (root.IsNull()) return c;
  r.check_keys(root, "", {"method", "accumulate", "roi_radius", "roi_extra_width", "clear_range", "max_pose_jump", "resolution_3d", "columns_3d", "clear_angle_2d", "clear_angle_3d", "model_max_points", "model_max_points_3d", "line_threshold", "map", "ground",
                          "cluster", "model", "selection", "fit", "validity"});
  if (root["method"]) {
    try {
      c.method = perception::method_from_string(root["method"].as<std::string>());
    } catch (const std::exception& e) {
      r.fail(root["method"], "method", e.what());
    }
  }
  r.boolean(root, "", "accumulate", c.accumulate);
  r.number(root, "", "roi_radius", c.roi_radius);
  r.number(root, "", "roi_extra_width", c.roi_extra_width);
  r.number(root, "", "clear_range", c.clear_range);
  r.number(root, "", "resolution_3d", c.resolution_3d);
  require(r, root, "resolution_3d", c.resolution_3d >= 0.01 && c.resolution_3d <= 1.0, "must be in [0.01, 1] m");
  r.boolean(root, "", "columns_3d", c.columns_3d);
  r.number(root, "", "clear_angle_2d", c.clear_angle_2d);
  require(r, root, "clear_angle_2d", c.clear_angle_2d >= 0.001 && c.clear_angle_2d <= 0.5, "must be in [0.001, 0.5] rad");
  r.number(root, "", "clear_angle_3d", c.clear_angle_3d);
  require(r, root, "clear_angle_3d", c.clear_angle_3d >= 0.001 && c.clear_angle_3d <= 0.5, "must be in [0.001, 0.5] rad");
  r.integer(root, "", "model_max_points", c.model_max_points);
  require(r, root, "model_max_points", c.model_max_points >= 10, "must be >= 10");
  r.integer(root, "", "model_max_points_3d", c.model_max_points_3d);
  require(r, root, "model_max_points_3d", c.model_max_points_3d >= 10, "must be >= 10");
  r.number(root, "", "max_pose_jump", c.max_pose_jump);
  r.number(root, "", "line_threshold", c.line_threshold);
  if (const YAML::Node m = root["map"]) {
    r.check_keys(m, "map", {"resolution", "max_range", "window", "forget_every", "ray_cast", "prob_hit", "prob_miss",
                            "occupancy_threshold", "raw_points_per_voxel", "ray_angle"});
    r.number(m, "map", "resolution", c.map.resolution);
    r.number(m, "map", "max_range", c.map.max_range);
    r.number(m, "map", "window", c.map.window);
    r.integer(m, "map", "forget_every", c.map.forget_every);
    r.boolean(m, "map", "ray_cast", c.map.ray_cast);
    r.number(m, "map", "prob_hit", c.map.prob_hit);
    r.number(m, "map", "prob_miss", c.map.prob_miss);
    r.number(m, "map", "occupancy_threshold", c.map.occupancy_threshold);
    r.integer(m, "map", "raw_points_per_voxel", c.map.raw_points_per_voxel);
    r.number(m, "map", "ray_angle", c.map.ray_angle);
    require(r, m, "map.ray_angle", c.map.ray_angle >= 0.0 && c.map.ray_angle <= 0.2, "must be in [0, 0.2] rad");
    require(r, m, "map.resolution", c.map.resolution >= 0.01 && c.map.resolution <= 1.0, "must be in [0.01, 1] m");
    require(r, m, "map.prob_hit", c.map.prob_hit > 0.5 && c.map.prob_hit < 1.0, "must be in (0.5, 1)");
    require(r, m, "map.prob_miss", c.map.prob_miss > 0.0 && c.map.prob_miss < 0.5, "must be in (0, 0.5)");
  }
  if (const YAML::Node g = root["ground"]) {
    r.check_keys(g, "ground", {"distance", "iterations", "max_slope_deg", "voxel", "max_points", "band_min", "band_max"});
    r.number(g, "ground", "distance", c.ground.distance);
    r.integer(g, "ground", "iterations", c.ground.iterations);
    r.number(g, "ground", "max_slope_deg", c.ground.max_slope_deg);
    r.number(g, "ground", "voxel", c.ground.voxel);
    r.integer(g, "ground", "max_points", c.ground.max_points);
    require(r, g, "ground.max_points", c.ground.max_points >= 0, "must be >= 0 (0: all)");
    r.number(g, "ground", "band_min", c.ground.band_min);
    r.number(g, "ground", "band_max", c.ground.band_max);
    require(r, g, "ground.band_max", c.ground.band_max > c.ground.band_min, "must be above band_min");
  }
  if (const YAML::Node k = root["cluster"]) {
    r.check_keys(k, "cluster", {"tolerance", "cell", "min_points", "max_points", "post_min_support", "post_max_extent", "kd_tree"});
    r.number(k, "cluster", "tolerance", c.cluster.tolerance);
    r.number(k, "cluster", "cell", c.cluster.cell);
    r.boolean(k, "cluster", "kd_tree", c.cluster.kd_tree);
    r.integer(k, "cluster", "min_points", c.cluster.min_points);
    r.integer(k, "cluster", "max_points", c.cluster.max_points);
    r.integer(k, "cluster", "post_min_support", c.cluster.post_min_support);
    r.number(k, "cluster", "post_max_extent", c.cluster.post_max_extent);
    require(r, k, "cluster.post_min_support", c.cluster.post_min_support >= 0, "must be >= 0 (0: never)");
    require(r, k, "cluster.tolerance", c.cluster.tolerance > 0.0, "must be > 0");
    require(r, k, "cluster.cell", c.cluster.cell >= 0.0 && c.cluster.cell < c.cluster.tolerance,
            "must be in [0, cluster.tolerance) m");
  }
  if (const YAML::Node m = root["model"]) {
    r.check_keys(m, "model", {"trunk_max_extent", "segment_max_thickness_ratio", "radius_min", "canopy_radius_max", "radius_max", "circle_threshold", "line_threshold",
                              "canopy_robust_iterations", "canopy_robust_max_radius",
                              "segment_sample", "split_max_segments", "split_min_length", "split_max_gap",
                              "split_min_explained"});
    r.number(m, "model", "trunk_max_extent", c.model.trunk_max_extent);
    r.number(m, "model", "segment_max_thickness_ratio", c.model.segment_max_thickness_ratio);
    r.number(m, "model", "radius_min", c.model.radius_min);
    r.number(m, "model", "canopy_radius_max", c.model.canopy_radius_max);
    r.number(m, "model", "radius_max", c.model.radius_max);
    r.number(m, "model", "circle_threshold", c.model.circle_threshold);
    r.integer(m, "model", "canopy_robust_iterations", c.model.canopy_robust_iterations);
    r.number(m, "model", "canopy_robust_max_radius", c.model.canopy_robust_max_radius);
    require(r, m, "model.canopy_robust_iterations", c.model.canopy_robust_iterations >= 0, "must be >= 0 (0: plain Kasa)");
    r.number(m, "model", "line_threshold", c.model.line_threshold);
    r.number(m, "model", "segment_sample", c.model.segment_sample);
    require(r, m, "model.segment_sample", c.model.segment_sample > 0.0, "must be > 0");
    r.integer(m, "model", "split_max_segments", c.model.split_max_segments);
    r.number(m, "model", "split_min_length", c.model.split_min_length);
    r.number(m, "model", "split_max_gap", c.model.split_max_gap);
    r.number(m, "model", "split_min_explained", c.model.split_min_explained);
    require(r, m, "model.split_max_segments", c.model.split_max_segments >= 0, "must be >= 0 (0: no split)");
    require(r, m, "model.split_min_length", c.model.split_min_length > 0.0, "must be > 0");
    require(r, m, "model.split_max_gap", c.model.split_max_gap > 0.0, "must be > 0");
    require(r, m, "model.split_min_explained",
            c.model.split_min_explained > 0.0 && c.model.split_min_explained <= 1.0, "must be in (0, 1]");
  }
  if (const YAML::Node s = root["selection"]) {
    r.check_keys(s, "selection", {"lateral_margin", "ahead", "behind", "gate", "gate_growth", "row_gap",
                                  "merge_distance", "segment_max_angle", "seed_length", "chain_step", "chain_tolerance", "chain_tolerance_per_m",
                                  "chain_min_radius",
                                  "turn_connect", "max_turns"});
    r.number(s, "selection", "seed_length", c.selection.seed_length);
    r.number(s, "selection", "merge_distance", c.selection.merge_distance);
    r.number(s, "selection", "segment_max_angle", c.selection.segment_max_angle);
    r.number(s, "selection", "chain_step", c.selection.chain_step);
    r.number(s, "selection", "chain_tolerance", c.selection.chain_tolerance);
    r.number(s, "selection", "chain_tolerance_per_m", c.selection.chain_tolerance_per_m);
    r.number(s, "selection", "chain_min_radius", c.selection.chain_min_radius);
    r.number(s, "selection", "lateral_margin", c.selection.lateral_margin);
    r.number(s, "selection", "ahead", c.selection.ahead);
    r.number(s, "selection", "behind", c.selection.behind);
    r.number(s, "selection", "gate", c.selection.gate);
    r.number(s, "selection", "gate_growth", c.selection.gate_growth);
    r.number(s, "selection", "row_gap", c.selection.row_gap);
    r.number(s, "selection", "turn_connect", c.selection.turn_connect);
    r.integer(s, "selection", "max_turns", c.selection.max_turns);
    require(r, s, "selection.turn_connect", c.selection.turn_connect >= 0.0, "must be >= 0");
    require(r, s, "selection.max_turns", c.selection.max_turns >= 0, "must be >= 0 (0: never)");
    require(r, s, "selection.chain_min_radius", c.selection.chain_min_radius >= 0.0, "must be >= 0 (0: no bend allowance)");
  }
  if (const YAML::Node f = root["fit"]) {
    r.check_keys(f, "fit", {"noise_sigma", "smoothing", "knot_spacing", "sample_step", "max_gap", "extrapolate",
                            "min_points", "min_bandwidth", "max_bandwidth", "outlier_k", "outlier_min"});
    r.number(f, "fit", "min_bandwidth", c.fit.min_bandwidth);
    r.number(f, "fit", "max_bandwidth", c.fit.max_bandwidth);
    r.number(f, "fit", "outlier_k", c.fit.outlier_k);
    r.number(f, "fit", "outlier_min", c.fit.outlier_min);
    r.number(f, "fit", "noise_sigma", c.fit.noise_sigma);
    r.number(f, "fit", "smoothing", c.fit.smoothing);
    r.number(f, "fit", "knot_spacing", c.fit.knot_spacing);
    r.number(f, "fit", "sample_step", c.fit.sample_step);
    r.number(f, "fit", "max_gap", c.fit.max_gap);
    r.number(f, "fit", "extrapolate", c.fit.extrapolate);
    r.integer(f, "fit", "min_points", c.fit.min_points);
    require(r, f, "fit.noise_sigma", c.fit.noise_sigma > 0.0, "must be > 0");
    require(r, f, "fit.sample_step", c.fit.sample_step > 0.0, "must be > 0");
  }
  if (const YAML::Node v = root["validity"]) {
    r.check_keys(v, "validity", {"min_points", "front_margin", "back_margin", "max_rms", "outlier_min",
                                 "consensus_threshold", "consensus_length", "consensus_prior_gate",
                                 "max_curvature"});
    r.number(v, "validity", "consensus_threshold", c.validity.consensus_threshold);
    r.number(v, "validity", "consensus_length", c.validity.consensus_length);
    r.number(v, "validity", "max_curvature", c.validity.max_curvature);
    r.number(v, "validity", "consensus_prior_gate", c.validity.consensus_prior_gate);
    require(r, v, "validity.consensus_prior_gate", c.validity.consensus_prior_gate >= 0.0, "must be >= 0 (0: no prior)");
    require(r, v, "validity.max_curvature", c.validity.max_curvature >= 0.0, "must be >= 0 (0: no limit)");
    require(r, v, "validity.consensus_length", c.validity.consensus_length >= 0.0, "must be >= 0 (0: equal votes)");
    r.number(v, "validity", "outlier_min", c.validity.outlier_min);
    r.integer(v, "validity", "min_points", c.validity.min_points);
    r.number(v, "validity", "front_margin", c.validity.front_margin);
    r.number(v, "validity", "back_margin", c.validity.back_margin);
    r.number(v, "validity", "max_rms", c.validity.max_rms);
  }
  return c;
}

perception::TrackerConfig load_tracker_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the perception configuration");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_tracker_config(ss.str(), path);
}

}  // namespace edgetrack::apps
