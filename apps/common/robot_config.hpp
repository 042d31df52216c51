#pragma once
// Robot configuration files (YAML) -> RobotModel. The one place where user
// files are checked: unknown keys, wrong types, positive gains and impossible
// geometry are errors that name the file, the line and the field.
#include <optional>
#include <stdexcept>
#include <string>

#include "edgetrack/control/types.hpp"
#include "edgetrack/data/robot_presets.hpp"

namespace edgetrack::apps {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

control::RobotKind robot_kind_from_string(const std::string& name);  // skid|car|4ws

// Starts from the preset of the file's `robot:` kind (or `kind` when the file
// has none), then applies every field present. `source` names the input in
// error messages.
data::RobotModel parse_robot_config(const std::string& yaml_text, const std::string& source,
                                    std::optional<control::RobotKind> kind = std::nullopt);
data::RobotModel load_robot_config(const std::string& path,
                                   std::optional<control::RobotKind> kind = std::nullopt);

// A complete file (every field) for a model, as config/robots/*.yaml.
std::string to_yaml(const data::RobotModel& model);

}  // namespace edgetrack::apps
