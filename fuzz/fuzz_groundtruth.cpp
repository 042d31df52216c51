// Fuzz target: groundtruth.csv through parse_groundtruth(), which
// read_dataset() calls once poses.csv is read. The first byte gives the
// number of poses (0..15, stamps 0.0, 0.1, ...: the seeds use the same), the
// rest is the file.
// Expected: one row per pose with finite states, or a DatasetError.
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_bytes.hpp"
#include "tables.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  edgetrack::fuzz::Bytes bytes(data, size);
  std::vector<edgetrack::data::StampedPose> poses(bytes.u8() % 16U);
  for (std::size_t i = 0; i < poses.size(); ++i) poses[i].stamp = 0.1 * static_cast<double>(i);
  std::istringstream is(bytes.rest());
  try {
    const auto rows = edgetrack::data::parse_groundtruth(is, poses);
    if (rows.size() != poses.size()) edgetrack::fuzz::fail("groundtruth rows != poses");
    for (const auto& r : rows) {
      if (!std::isfinite(r.stamp)) edgetrack::fuzz::fail("non-finite groundtruth stamp");
      if (r.state && !(std::isfinite(r.state->s) && std::isfinite(r.state->y) &&
                       std::isfinite(r.state->theta) && std::isfinite(r.state->curvature))) {
        edgetrack::fuzz::fail("non-finite groundtruth state");
      }
    }
  } catch (const edgetrack::data::DatasetError&) {
  }
  return 0;
}
