#pragma once
// Checked reads from YAML nodes: every error names the source, the line and
// the dotted field, and unknown keys are errors (a typo must not silently
// fall back to a default).
#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "robot_config.hpp"

namespace edgetrack::apps {

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& what) const {
    std::ostringstream os;
    os << source_;
    if (node.IsDefined() && node.Mark().line >= 0) os << ":" << node.Mark().line + 1;
    os << ": " << field << ": " << what;
    throw ConfigError(os.str());
  }

  void check_keys(const YAML::Node& map, const std::string& prefix,
                  const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(map, prefix.empty() ? "(top level)" : prefix, "expected a mapping");
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, prefix.empty() ? key : prefix + "." + key, "unknown key (allowed: " + list + ")");
      }
    }
  }

  // Reads map[key] into out when present; `scale` converts user units.
  bool number(const YAML::Node& map, const std::string& prefix, const std::string& key,
              double& out, double scale = 1.0) const {
    const YAML::Node n = map[key];
    if (!n) return false;
    const std::string field = prefix.empty() ? key : prefix + "." + key;
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, field, "expected a number");
    }
    if (!std::isfinite(v)) fail(n, field, "must be finite");
    out = v * scale;
    return true;
  }

  bool integer(const YAML::Node& map, const std::string& prefix, const std::string& key, int& out) const {
    double v = 0.0;
    if (!number(map, prefix, key, v)) return false;
    const std::string field = prefix.empty() ? key : prefix + "." + key;
    if (v != std::floor(v)) fail(map[key], field, "expected an integer");
    // Casting a double outside int's range is undefined behaviour.
    if (v < -2147483648.0 || v > 2147483647.0) fail(map[key], field, "out of the integer range");
    out = static_cast<int>(v);
    return true;
  }

  bool boolean(const YAML::Node& map, const std::string& prefix, const std::string& key, bool& out) const {
    const YAML::Node n = map[key];
    if (!n) return false;
    try {
      out = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, prefix.empty() ? key : prefix + "." + key, "expected true or false");
    }
    return true;
  }

 private:
  std::string source_;
};

}  // namespace edgetrack::apps
