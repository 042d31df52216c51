// Fuzz target: meta.yaml through parse_meta(), which read_meta() (and so
// read_dataset()) calls on the file's text; then side_at() over the schedule.
// Expected: a DatasetMeta with finite numbers and a y_d whose sign agrees
// with the side, or a DatasetError naming the field.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_bytes.hpp"
#include "meta.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using edgetrack::fuzz::fail;
  try {
    const auto m = edgetrack::data::parse_meta(std::string(reinterpret_cast<const char*>(data), size));
    const auto& p = m.sensor_pose;
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.roll) &&
          std::isfinite(p.pitch) && std::isfinite(p.yaw) && std::isfinite(m.y_d))) {
      fail("parse_meta returned a non-finite number");
    }
    if ((m.y_d > 0.0) != (m.side == edgetrack::control::Side::Right)) fail("y_d sign vs side");
    for (const auto& c : m.side_schedule) {
      const auto at = edgetrack::data::side_at(m, c.stamp);
      if ((at.y_d > 0.0) != (at.side == edgetrack::control::Side::Right)) fail("schedule y_d vs side");
    }
  } catch (const edgetrack::data::DatasetError&) {
  }
  return 0;
}
