#pragma once
// Perception configuration files (YAML) -> perception::TrackerConfig. Every
// key is optional (the struct's documented default); unknown keys and bad
// values fail with file:line: field: reason.
#include <string>

#include "edgetrack/perception/edge_tracker.hpp"

namespace edgetrack::apps {

perception::TrackerConfig parse_tracker_config(const std::string& yaml_text, const std::string& source);
perception::TrackerConfig load_tracker_config(const std::string& path);

}  // namespace edgetrack::apps
