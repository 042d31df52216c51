// Fuzz target: poses.csv (and truth_poses.csv, same parser) through
// parse_poses(), which read_dataset() calls on the opened file.
// Expected: poses with finite numbers and strictly increasing stamps, or a
// DatasetError naming the file and line.
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_bytes.hpp"
#include "tables.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream is(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const auto poses = edgetrack::data::parse_poses(is, "poses.csv");
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const auto& p = poses[i].pose;
      if (!std::isfinite(poses[i].stamp) || !std::isfinite(p.x) || !std::isfinite(p.y) ||
          !std::isfinite(p.z) || !std::isfinite(p.roll) || !std::isfinite(p.pitch) ||
          !std::isfinite(p.yaw)) {
        edgetrack::fuzz::fail("parse_poses returned a non-finite number");
      }
      if (i > 0 && !(poses[i].stamp > poses[i - 1].stamp)) {
        edgetrack::fuzz::fail("parse_poses returned stamps that do not increase");
      }
    }
  } catch (const edgetrack::data::DatasetError&) {
  }
  return 0;
}
