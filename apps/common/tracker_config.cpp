#include "tracker_config.hpp"

#include <fstream>
#include <sstream>
#include <variant>
#include <vector>

#include "yaml_reader.hpp"

namespace edgetrack::apps {
namespace {

void require(const Reader& r, const YAML::Node& node, const std::string& field, bool ok,
             const char* what) {
  if (!ok) r.fail(node, field, what);
}

// One key of a section: its YAML name and the member it fills.
template <class S>
struct Key {
  const char* name;
  std::variant<double S::*, int S::*, bool S::*> member;
};

void read_value(const Reader& r, const YAML::Node& n, const std::string& prefix, const char* key,
                double& out) {
  r.number(n, prefix, key, out);
}
void read_value(const Reader& r, const YAML::Node& n, const std::string& prefix, const char* key,
                int& out) {
  r.integer(n, prefix, key, out);
}
void read_value(const Reader& r, const YAML::Node& n, const std::string& prefix, const char* key,
                bool& out) {
  r.boolean(n, prefix, key, out);
}

// Unknown keys are errors; `nested`: the keys read elsewhere (sections, method).
template <class S, std::size_t N>
void read_section(const Reader& r, const YAML::Node& node, const std::string& prefix, S& out,
                  const Key<S> (&keys)[N], std::set<std::string> nested = {}) {
  for (const Key<S>& k : keys) nested.insert(k.name);
  r.check_keys(node, prefix, nested);
  for (const Key<S>& k : keys)
    std::visit([&](auto member) { read_value(r, node, prefix, k.name, out.*member); }, k.member);
}

using Root = perception::TrackerConfig;
using Map = fusion::LocalMapConfig;
using Ground = perception::GroundConfig;
using Cluster = perception::ClusterConfig;
using Model = perception::ModelConfig;
using Selection = perception::SelectionConfig;
using Fit = perception::EdgeFitConfig;
using Validity = perception::ValidityConfig;
using Filter = perception::StateFilterConfig;

// The keys of each section, for the parser and for tracker_config_values().
constexpr Key<Root> kRootKeys[] = {{"accumulate", &Root::accumulate},
                                   {"roi_radius", &Root::roi_radius},
                                   {"roi_extra_width", &Root::roi_extra_width},
                                   {"clear_range", &Root::clear_range},
                                   {"resolution_3d", &Root::resolution_3d},
                                   {"columns_3d", &Root::columns_3d},
                                   {"clear_angle_2d", &Root::clear_angle_2d},
                                   {"clear_angle_3d", &Root::clear_angle_3d},
                                   {"model_max_points", &Root::model_max_points},
                                   {"model_max_points_3d", &Root::model_max_points_3d},
                                   {"max_pose_jump", &Root::max_pose_jump},
                                   {"line_threshold", &Root::line_threshold}};

constexpr Key<Map> kMapKeys[] = {{"resolution", &Map::resolution},
                                 {"max_range", &Map::max_range},
                                 {"window", &Map::window},
                                 {"forget_every", &Map::forget_every},
                                 {"ray_cast", &Map::ray_cast},
                                 {"prob_hit", &Map::prob_hit},
                                 {"prob_miss", &Map::prob_miss},
                                 {"occupancy_threshold", &Map::occupancy_threshold},
                                 {"raw_points_per_voxel", &Map::raw_points_per_voxel},
                                 {"ray_angle", &Map::ray_angle}};

constexpr Key<Ground> kGroundKeys[] = {{"distance", &Ground::distance},
                                       {"iterations", &Ground::iterations},
                                       {"max_slope_deg", &Ground::max_slope_deg},
                                       {"voxel", &Ground::voxel},
                                       {"max_points", &Ground::max_points},
                                       {"band_min", &Ground::band_min},
                                       {"band_max", &Ground::band_max}};

constexpr Key<Cluster> kClusterKeys[] = {{"tolerance", &Cluster::tolerance},
                                         {"cell", &Cluster::cell},
                                         {"kd_tree", &Cluster::kd_tree},
                                         {"min_points", &Cluster::min_points},
                                         {"max_points", &Cluster::max_points},
                                         {"post_min_support", &Cluster::post_min_support},
                                         {"post_max_extent", &Cluster::post_max_extent}};

constexpr Key<Model> kModelKeys[] = {
    {"trunk_max_extent", &Model::trunk_max_extent},
    {"segment_max_thickness_ratio", &Model::segment_max_thickness_ratio},
    {"radius_min", &Model::radius_min},
    {"canopy_radius_max", &Model::canopy_radius_max},
    {"radius_max", &Model::radius_max},
    {"circle_threshold", &Model::circle_threshold},
    {"canopy_robust_iterations", &Model::canopy_robust_iterations},
    {"canopy_robust_max_radius", &Model::canopy_robust_max_radius},
    {"canopy_envelope_bin_deg", &Model::canopy_envelope_bin_deg},
    {"canopy_envelope_min_radius", &Model::canopy_envelope_min_radius},
    {"canopy_slice_3d", &Model::canopy_slice_3d},
    {"line_threshold", &Model::line_threshold},
    {"segment_min_inliers", &Model::segment_min_inliers},
    {"segment_sample", &Model::segment_sample},
    {"split_max_segments", &Model::split_max_segments},
    {"split_min_length", &Model::split_min_length},
    {"split_max_gap", &Model::split_max_gap},
    {"split_min_explained", &Model::split_min_explained}};

constexpr Key<Selection> kSelectionKeys[] = {
    {"seed_length", &Selection::seed_length},
    {"merge_distance", &Selection::merge_distance},
    {"segment_max_angle", &Selection::segment_max_angle},
    {"chain_step", &Selection::chain_step},
    {"chain_tolerance", &Selection::chain_tolerance},
    {"chain_tolerance_per_m", &Selection::chain_tolerance_per_m},
    {"chain_min_radius", &Selection::chain_min_radius},
    {"chain_bend_from_mean", &Selection::chain_bend_from_mean},
    {"stretch_follows_bend", &Selection::stretch_follows_bend},
    {"chain_direction_from_previous", &Selection::chain_direction_from_previous},
    {"chain_prior_tolerance", &Selection::chain_prior_tolerance},
    {"lateral_margin", &Selection::lateral_margin},
    {"ahead", &Selection::ahead},
    {"behind", &Selection::behind},
    {"gate", &Selection::gate},
    {"gate_growth", &Selection::gate_growth},
    {"row_gap", &Selection::row_gap},
    {"seed_fallback_groups", &Selection::seed_fallback_groups},
    {"turn_connect", &Selection::turn_connect},
    {"max_turns", &Selection::max_turns}};

constexpr Key<Fit> kFitKeys[] = {
    {"min_bandwidth", &Fit::min_bandwidth}, {"max_bandwidth", &Fit::max_bandwidth},
    {"outlier_k", &Fit::outlier_k},         {"outlier_min", &Fit::outlier_min},
    {"robust_fit", &Fit::robust_fit},       {"noise_sigma", &Fit::noise_sigma},
    {"smoothing", &Fit::smoothing},         {"knot_spacing", &Fit::knot_spacing},
    {"sample_step", &Fit::sample_step},     {"max_gap", &Fit::max_gap},
    {"extrapolate", &Fit::extrapolate},     {"min_points", &Fit::min_points}};

constexpr Key<Validity> kValidityKeys[] = {
    {"consensus_threshold", &Validity::consensus_threshold},
    {"consensus_threshold_growth", &Validity::consensus_threshold_growth},
    {"consensus_length", &Validity::consensus_length},
    {"consensus_tie_votes", &Validity::consensus_tie_votes},
    {"consensus_fallback_gate", &Validity::consensus_fallback_gate},
    {"max_curvature", &Validity::max_curvature},
    {"consensus_prior_gate", &Validity::consensus_prior_gate},
    {"consensus_prior_angle", &Validity::consensus_prior_angle},
    {"consensus_jump", &Validity::consensus_jump},
    {"consensus_jump_hold", &Validity::consensus_jump_hold},
    {"consensus_jump_hold_time", &Validity::consensus_jump_hold_time},
    {"consensus_max_curvature", &Validity::consensus_max_curvature},
    {"outlier_min", &Validity::outlier_min},
    {"min_points", &Validity::min_points},
    {"front_margin", &Validity::front_margin},
    {"end_step_tolerance", &Validity::end_step_tolerance},
    {"back_margin", &Validity::back_margin},
    {"back_margin_span", &Validity::back_margin_span},
    {"max_rms", &Validity::max_rms}};

constexpr Key<Filter> kFilterKeys[] = {{"length", &Filter::length},
                                       {"time", &Filter::time},
                                       {"max_jump", &Filter::max_jump},
                                       {"max_turn", &Filter::max_turn}};

}  // namespace

perception::TrackerConfig parse_tracker_config(const std::string& yaml_text,
                                               const std::string& source) {
  Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) +
                      ": malformed YAML: " + e.msg);
  }
  perception::TrackerConfig c;
  if (root.IsNull()) return c;
  read_section(
      r, root, "", c, kRootKeys,
      {"method", "map", "ground", "cluster", "model", "selection", "fit", "validity", "filter"});
  if (root["method"]) {
    try {
      c.method = perception::method_from_string(root["method"].as<std::string>());
    } catch (const std::exception& e) {
      r.fail(root["method"], "method", e.what());
    }
  }
  require(r, root, "resolution_3d", c.resolution_3d >= 0.01 && c.resolution_3d <= 1.0,
          "must be in [0.01, 1] m");
  require(r, root, "clear_angle_2d", c.clear_angle_2d >= 0.001 && c.clear_angle_2d <= 0.5,
          "must be in [0.001, 0.5] rad");
  require(r, root, "clear_angle_3d", c.clear_angle_3d >= 0.001 && c.clear_angle_3d <= 0.5,
          "must be in [0.001, 0.5] rad");
  require(r, root, "model_max_points", c.model_max_points >= 10, "must be >= 10");
  require(r, root, "model_max_points_3d", c.model_max_points_3d >= 10, "must be >= 10");
  if (const YAML::Node m = root["map"]) {
    read_section(r, m, "map", c.map, kMapKeys);
    require(r, m, "map.ray_angle", c.map.ray_angle >= 0.0 && c.map.ray_angle <= 0.2,
            "must be in [0, 0.2] rad");
    require(r, m, "map.resolution", c.map.resolution >= 0.01 && c.map.resolution <= 1.0,
            "must be in [0.01, 1] m");
    require(r, m, "map.prob_hit", c.map.prob_hit > 0.5 && c.map.prob_hit < 1.0,
            "must be in (0.5, 1)");
    require(r, m, "map.prob_miss", c.map.prob_miss > 0.0 && c.map.prob_miss < 0.5,
            "must be in (0, 0.5)");
  }
  if (const YAML::Node g = root["ground"]) {
    read_section(r, g, "ground", c.ground, kGroundKeys);
    require(r, g, "ground.max_points", c.ground.max_points >= 0, "must be >= 0 (0: all)");
    require(r, g, "ground.band_max", c.ground.band_max > c.ground.band_min,
            "must be above band_min");
  }
  if (const YAML::Node k = root["cluster"]) {
    read_section(r, k, "cluster", c.cluster, kClusterKeys);
    require(r, k, "cluster.post_min_support", c.cluster.post_min_support >= 0,
            "must be >= 0 (0: never)");
    require(r, k, "cluster.tolerance", c.cluster.tolerance > 0.0, "must be > 0");
    require(r, k, "cluster.cell", c.cluster.cell >= 0.0 && c.cluster.cell < c.cluster.tolerance,
            "must be in [0, cluster.tolerance) m");
  }
  if (const YAML::Node m = root["model"]) {
    read_section(r, m, "model", c.model, kModelKeys);
    require(r, m, "model.canopy_robust_iterations", c.model.canopy_robust_iterations >= 0,
            "must be >= 0 (0: plain Kasa)");
    require(r, m, "model.canopy_robust_max_radius", c.model.canopy_robust_max_radius > 0.0,
            "must be > 0 m");
    const double rim = c.model.canopy_envelope_bin_deg;
    // A blob seen from one side fills about half a turn: wider than 36 deg
    // leaves fewer than the 5 sectors a circle needs, and the knob would do
    // nothing without a word.
    require(r, m, "model.canopy_envelope_bin_deg", rim == 0.0 || (rim >= 1.0 && rim <= 36.0),
            "must be 0 (off) or in [1, 36] deg");
    require(r, m, "model.canopy_envelope_min_radius", c.model.canopy_envelope_min_radius >= 0.0,
            "must be >= 0 m");
    // Each slice needs 3 points of a blob: thinner than 2 cm holds none.
    const double slice = c.model.canopy_slice_3d;
    require(r, m, "model.canopy_slice_3d", slice == 0.0 || (slice >= 0.02 && slice <= 0.5),
            "must be 0 (off) or in [0.02, 0.5] m");
    require(r, m, "model.segment_sample", c.model.segment_sample > 0.0, "must be > 0");
    require(r, m, "model.segment_min_inliers",
            c.model.segment_min_inliers >= 0.0 && c.model.segment_min_inliers <= 1.0,
            "must be in [0, 1] (0: every long thin cluster is a segment)");
    require(r, m, "model.split_max_segments", c.model.split_max_segments >= 0,
            "must be >= 0 (0: no split)");
    require(r, m, "model.split_min_length", c.model.split_min_length > 0.0, "must be > 0");
    require(r, m, "model.split_max_gap", c.model.split_max_gap > 0.0, "must be > 0");
    require(r, m, "model.split_min_explained",
            c.model.split_min_explained > 0.0 && c.model.split_min_explained <= 1.0,
            "must be in (0, 1]");
  }
  if (const YAML::Node s = root["selection"]) {
    read_section(r, s, "selection", c.selection, kSelectionKeys);
    require(r, s, "selection.turn_connect", c.selection.turn_connect >= 0.0, "must be >= 0");
    require(r, s, "selection.max_turns", c.selection.max_turns >= 0, "must be >= 0 (0: never)");
    require(r, s, "selection.seed_fallback_groups", c.selection.seed_fallback_groups >= 0,
            "must be >= 0 (0: the nearest group only)");
    require(r, s, "selection.chain_min_radius", c.selection.chain_min_radius >= 0.0,
            "must be >= 0 (0: no bend allowance)");
    require(r, s, "selection.chain_prior_tolerance", c.selection.chain_prior_tolerance >= 0.0,
            "must be >= 0 m (0: never)");
  }
  if (const YAML::Node f = root["fit"]) {
    read_section(r, f, "fit", c.fit, kFitKeys);
    require(r, f, "fit.noise_sigma", c.fit.noise_sigma > 0.0, "must be > 0");
    require(r, f, "fit.sample_step", c.fit.sample_step > 0.0, "must be > 0");
  }
  if (const YAML::Node v = root["validity"]) {
    read_section(r, v, "validity", c.validity, kValidityKeys);
    require(r, v, "validity.end_step_tolerance",
            c.validity.end_step_tolerance >= 0.0 && c.validity.end_step_tolerance < 0.5,
            "must be in [0, 0.5) (0: off; from 0.5 on every step is on the rhythm)");
    require(r, v, "validity.consensus_threshold", c.validity.consensus_threshold >= 0.0,
            "must be >= 0 (0: no consensus gate)");
    require(r, v, "validity.consensus_prior_gate", c.validity.consensus_prior_gate >= 0.0,
            "must be >= 0 (0: no prior)");
    require(r, v, "validity.max_curvature", c.validity.max_curvature >= 0.0,
            "must be >= 0 (0: no limit)");
    require(r, v, "validity.consensus_length", c.validity.consensus_length >= 0.0,
            "must be >= 0 (0: equal votes)");
    require(r, v, "validity.consensus_tie_votes",
            c.validity.consensus_tie_votes >= 0.0 && c.validity.consensus_tie_votes < 0.5,
            "must be in [0, 0.5) (0: votes alone)");
    require(r, v, "validity.consensus_fallback_gate", c.validity.consensus_fallback_gate >= 0.0,
            "must be >= 0 (0: every point goes to the fit)");
    require(r, v, "validity.consensus_threshold_growth", c.validity.consensus_threshold_growth >= 0.0,
            "must be >= 0 (0: the same threshold everywhere)");
    require(r, v, "validity.consensus_prior_angle", c.validity.consensus_prior_angle >= 0.0,
            "must be >= 0 (0: no angle gate)");
    require(r, v, "validity.consensus_max_curvature", c.validity.consensus_max_curvature >= 0.0,
            "must be >= 0 (0: 1 / selection.chain_min_radius)");
    require(r, v, "validity.consensus_jump", c.validity.consensus_jump >= 0.0,
            "must be >= 0 (0: no jump is held)");
    require(r, v, "validity.consensus_jump_hold", c.validity.consensus_jump_hold >= 0.0,
            "must be >= 0 (0: no jump is held)");
    require(r, v, "validity.consensus_jump_hold_time", c.validity.consensus_jump_hold_time >= 0.0,
            "must be >= 0 (0: no jump is held)");
  }
  if (const YAML::Node f = root["filter"]) {
    read_section(r, f, "filter", c.filter, kFilterKeys);
    require(r, f, "filter.length", c.filter.length >= 0.0 && c.filter.length <= 10.0,
            "must be in [0, 10] m (0: off; longer: the state stops following the scans)");
    require(r, f, "filter.time", c.filter.time > 0.0 && c.filter.time <= 10.0, "must be in (0, 10] s");
    require(r, f, "filter.max_jump", c.filter.max_jump > 0.0, "must be > 0 m");
    require(r, f, "filter.max_turn", c.filter.max_turn > 0.0, "must be > 0 rad");
  }
  return c;
}

std::vector<std::pair<std::string, double>> tracker_config_values(
    const perception::TrackerConfig& c) {
  std::vector<std::pair<std::string, double>> out;
  auto add = [&out](const std::string& prefix, const auto& section, const auto& keys) {
    for (const auto& k : keys) {
      std::visit(
          [&](auto member) {
            out.emplace_back(prefix + k.name, static_cast<double>(section.*member));
          },
          k.member);
    }
  };
  add("", c, kRootKeys);
  add("map.", c.map, kMapKeys);
  add("ground.", c.ground, kGroundKeys);
  add("cluster.", c.cluster, kClusterKeys);
  add("model.", c.model, kModelKeys);
  add("selection.", c.selection, kSelectionKeys);
  add("fit.", c.fit, kFitKeys);
  add("validity.", c.validity, kValidityKeys);
  add("filter.", c.filter, kFilterKeys);
  return out;
}

perception::TrackerConfig load_tracker_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the perception configuration");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_tracker_config(ss.str(), path);
}

}  // namespace edgetrack::apps
