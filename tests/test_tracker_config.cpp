// config/perception.yaml is complete and equals the built-in defaults; bad
// values name their field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/robot_config.hpp"
#include "common/tracker_config.hpp"

namespace ea = edgetrack::apps;
using ::testing::HasSubstr;

// Every key the parser reads, compared by name: a key the parser learns is
// compared from then on.
void expect_same_values(const edgetrack::perception::TrackerConfig& got,
                        const edgetrack::perception::TrackerConfig& want, const std::string& what) {
  EXPECT_EQ(got.method, want.method) << what;
  const auto g = ea::tracker_config_values(got);
  const auto w = ea::tracker_config_values(want);
  ASSERT_EQ(g.size(), w.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    ASSERT_EQ(g[i].first, w[i].first);
    EXPECT_DOUBLE_EQ(g[i].second, w[i].second) << what << ": " << g[i].first;
  }
}

TEST(TrackerConfig, ShippedFileEqualsTheDefaults) {
  const std::string path = std::string(EDGETRACK_SOURCE_DIR) + "/config/perception.yaml";
  expect_same_values(ea::load_tracker_config(path), edgetrack::perception::TrackerConfig{},
                     "config/perception.yaml");
  // ...and writes every key out (it is the reference users copy from).
  const YAML::Node file = YAML::LoadFile(path);
  EXPECT_TRUE(file["method"].IsDefined());
  for (const auto& [name, value] : ea::tracker_config_values(edgetrack::perception::TrackerConfig{})) {
    const auto dot = name.find('.');
    const YAML::Node node =
        dot == std::string::npos ? file[name] : file[name.substr(0, dot)][name.substr(dot + 1)];
    EXPECT_TRUE(node.IsDefined()) << name << " is not in config/perception.yaml";
  }
}

// The listing holds every section and the keys read last in each (a table
// cut short would compare less and pass).
TEST(TrackerConfig, ValuesNameEveryKeyOnce) {
  const auto v = ea::tracker_config_values(edgetrack::perception::TrackerConfig{});
  std::set<std::string> names;
  for (const auto& [name, value] : v) {
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
    EXPECT_TRUE(std::isfinite(value)) << name;
  }
  for (const char* key :
       {"line_threshold", "map.ray_angle", "ground.band_max", "cluster.post_max_extent",
        "model.split_min_explained", "selection.max_turns", "fit.min_points", "validity.max_rms",
        "validity.end_step_tolerance", "filter.max_turn", "selection.stretch_follows_bend"}) {
    EXPECT_EQ(names.count(key), 1u) << key;
  }
  // Changing a value changes the listing, under its name.
  edgetrack::perception::TrackerConfig changed;
  changed.validity.end_step_tolerance = 0.1;
  const auto w = ea::tracker_config_values(changed);
  ASSERT_EQ(w.size(), v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i].first == "validity.end_step_tolerance") {
      EXPECT_DOUBLE_EQ(w[i].second, 0.1);
    } else {
      EXPECT_DOUBLE_EQ(w[i].second, v[i].second) << v[i].first;
    }
  }
}

// The indoor profile is the shipped file with its documented changes.
TEST(TrackerConfig, IndoorProfileKeepsPostsAndDropsTheRowOnlyGates) {
  const auto c = ea::load_tracker_config(std::string(EDGETRACK_SOURCE_DIR) + "/config/perception-indoor.yaml");
  // ...equals what bench and `follow --world indoor` use without a file...
  expect_same_values(c, edgetrack::perception::indoor_profile(), "config/perception-indoor.yaml");
  // ...and differs from the defaults in the twelve keys its header lists.
  const auto v = ea::tracker_config_values(c);
  const auto d = ea::tracker_config_values(edgetrack::perception::TrackerConfig{});
  std::set<std::string> changed;
  for (std::size_t i = 0; i < v.size() && i < d.size(); ++i) {
    if (v[i].second != d[i].second) changed.insert(v[i].first);
  }
  EXPECT_EQ(changed,
            (std::set<std::string>{
                "cluster.post_min_support", "validity.consensus_threshold",
                "validity.max_curvature", "map.ray_angle", "selection.behind",
                "selection.chain_bend_from_mean", "selection.stretch_follows_bend",
                "selection.chain_direction_from_previous", "selection.chain_prior_tolerance",
                "filter.length", "fit.robust_fit", "model.canopy_envelope_bin_deg"}));
  EXPECT_EQ(c.cluster.post_min_support, 8);
  EXPECT_DOUBLE_EQ(c.selection.behind, 6.0);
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
  EXPECT_THAT(error_of("validity: {consensus_tie_votes: 0.5}\n"),
              HasSubstr("validity.consensus_tie_votes"));
  EXPECT_THAT(error_of("validity: {consensus_tie_votes: -0.05}\n"),
              HasSubstr("validity.consensus_tie_votes"));
  EXPECT_THAT(error_of("validity: {consensus_fallback_gate: -0.4}\n"),
              HasSubstr("validity.consensus_fallback_gate"));
  EXPECT_THAT(error_of("validity: {max_curvature: -0.1}\n"), HasSubstr("validity.max_curvature"));
  EXPECT_THAT(error_of("filter: {length: -1}\n"), HasSubstr("filter.length"));
  EXPECT_THAT(error_of("filter: {max_jump: 0}\n"), HasSubstr("filter.max_jump"));
  EXPECT_THAT(error_of("validity: {consensus_prior_gate: -1}\n"), HasSubstr("validity.consensus_prior_gate"));
  EXPECT_THAT(error_of("validity: {consensus_prior_angle: -0.1}\n"), HasSubstr("validity.consensus_prior_angle"));
  EXPECT_THAT(error_of("validity: {consensus_jump: -0.4}\n"),
              HasSubstr("validity.consensus_jump: must"));
  EXPECT_THAT(error_of("validity: {consensus_jump_hold: -2}\n"),
              HasSubstr("validity.consensus_jump_hold: must"));
  EXPECT_THAT(error_of("validity: {consensus_jump_hold_time: -1}\n"),
              HasSubstr("validity.consensus_jump_hold_time: must"));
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
  EXPECT_THAT(error_of("model: {canopy_envelope_bin_deg: 0.001}\n"),
              HasSubstr("model.canopy_envelope_bin_deg"));
  EXPECT_THAT(error_of("model: {canopy_envelope_bin_deg: 45}\n"),
              HasSubstr("model.canopy_envelope_bin_deg"));
  EXPECT_THAT(error_of("model: {canopy_envelope_bin_deg: -20}\n"),
              HasSubstr("model.canopy_envelope_bin_deg"));
  EXPECT_EQ(error_of("model: {canopy_envelope_bin_deg: 36}\n"), "");
  EXPECT_THAT(error_of("model: {canopy_envelope_min_radius: .nan}\n"),
              HasSubstr("model.canopy_envelope_min_radius"));
  EXPECT_EQ(error_of("model: {canopy_envelope_bin_deg: 0}\n"), "");
  EXPECT_THAT(error_of("model: {canopy_slice_3d: 0.01}\n"), HasSubstr("model.canopy_slice_3d"));
  EXPECT_THAT(error_of("model: {canopy_slice_3d: -0.05}\n"), HasSubstr("model.canopy_slice_3d"));
  EXPECT_THAT(error_of("model: {canopy_slice_3d: .inf}\n"), HasSubstr("model.canopy_slice_3d"));
  EXPECT_EQ(error_of("model: {canopy_slice_3d: 0.05}\n"), "");
  EXPECT_THAT(error_of("model: {segment_min_inliers: 1.5}\n"),
              HasSubstr("model.segment_min_inliers"));
  EXPECT_THAT(error_of("model: {segment_min_inliers: -0.1}\n"),
              HasSubstr("model.segment_min_inliers"));
  EXPECT_EQ(error_of("model: {segment_min_inliers: 0}\n"), "");
  EXPECT_EQ(error_of(""), "");
}
