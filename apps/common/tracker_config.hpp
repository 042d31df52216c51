#pragma once
// Perception configuration files (YAML) -> perception::TrackerConfig. Every
// key is optional (the struct's documented default); unknown keys and bad
// values fail with file:line: field: reason.
#include <string>
#include <utility>
#include <vector>

#include "edgetrack/perception/edge_tracker.hpp"

namespace edgetrack::apps {

perception::TrackerConfig parse_tracker_config(const std::string& yaml_text, const std::string& source);
perception::TrackerConfig load_tracker_config(const std::string& path);

// Every key the parser reads (all but `method`), named as in the file
// ("roi_radius", "validity.front_margin"), with its value in `c`; integers
// and booleans as numbers. Tests compare whole configurations with it.
std::vector<std::pair<std::string, double>> tracker_config_values(
    const perception::TrackerConfig& c);

}  // namespace edgetrack::apps
