// Range/bearing scans in JSON (nlohmann-json) -> points (sensor frame, z = 0).
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "edgetrack/import/conversions.hpp"

namespace edgetrack::importer {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& name, const std::string& field, const std::string& why) {
  throw ImportError(name + ": field '" + field + "' " + why);
}

const json& array_field(const json& doc, const char* key, const std::string& name) {
  const auto it = doc.find(key);
  if (it == doc.end()) fail(name, key, "is missing");
  if (!it->is_array()) fail(name, key, "is not an array");
  return *it;
}

// A number, or NaN for null (JSON has no NaN; writers put null there).
double element(const json& a, std::size_t i, const char* key, const std::string& name) {
  const json& v = a[i];
  if (v.is_null()) return std::nan("");
  if (!v.is_number())
    fail(name, std::string(key) + "[" + std::to_string(i) + "]", "is not a number");
  return v.get<double>();
}

std::optional<double> optional_number(const json& doc, const char* key, const std::string& name) {
  const auto it = doc.find(key);
  if (it == doc.end()) return std::nullopt;
  if (!it->is_number() || !std::isfinite(it->get<double>()))
    fail(name, key, "is not a finite number");
  return it->get<double>();
}

}  // namespace

JsonScan parse_json_scan(std::string_view text, const std::string& name,
                         const RangeLimits& limits) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    throw ImportError(name + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  } catch (const json::exception& e) {
    // e.g. out_of_range 406: a number such as 1e980 that overflows a double
    // (found by fuzz_json_scan; kept in fuzz/corpus/json_scan/)
    throw ImportError(name + ": unreadable JSON: " + e.what());
  }
  if (!doc.is_object())
    throw ImportError(name + ": expected an object {\"ranges\": [...], \"bearings\": [...]}");
  const json& ranges = array_field(doc, "ranges", name);
  const json& bearings = array_field(doc, "bearings", name);
  if (ranges.size() != bearings.size()) {
    fail(name, "ranges",
         "has " + std::to_string(ranges.size()) + " elements, 'bearings' has " +
             std::to_string(bearings.size()));
  }
  const double lo = optional_number(doc, "range_min", name).value_or(0.0);
  const double hi = optional_number(doc, "range_max", name).value_or(INFINITY);
  JsonScan out;
  if (const auto st = optional_number(doc, "stamp", name)) {
    out.has_stamp = true;
    out.stamp = *st;
  }
  out.points.reserve(ranges.size());
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double b = element(bearings, i, "bearings", name);
    if (!std::isfinite(b)) fail(name, "bearings[" + std::to_string(i) + "]", "is not finite");
    const double r = element(ranges, i, "ranges", name);
    if (!std::isfinite(r)) {
      ++out.stats.non_finite;
      continue;
    }
    if (r < lo || r > hi || r < limits.min || (limits.max > 0.0 && r > limits.max) || r <= 0.0) {
      ++out.stats.out_of_range;
      continue;
    }
    // A range beyond float (points are float) would become inf: out of range
    // (found by fuzz_json_scan: a range of 1e300 with no range_max).
    const Eigen::Vector3f p(static_cast<float>(r * std::cos(b)), static_cast<float>(r * std::sin(b)), 0.0f);
    if (!p.allFinite()) {
      ++out.stats.out_of_range;
      continue;
    }
    out.points.push_back(p);
  }
  out.stats.kept = out.points.size();
  return out;
}

}  // namespace edgetrack::importer
