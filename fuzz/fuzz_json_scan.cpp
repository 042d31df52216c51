// Fuzz target: a JSON range/bearing scan (the format of
// ../shared/data/real/laser-line-extraction) through
// importer::parse_json_scan(), which `edgetrack import` calls on each file
// (import/src/file_sources.cpp). Built only when the importer library exists
// (fuzz/CMakeLists.txt). Expected: finite points, or an ImportError.
#include <cstdint>
#include <string_view>

#include "edgetrack/import/conversions.hpp"
#include "fuzz_bytes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto scan = edgetrack::importer::parse_json_scan(text, "scan.json");
    for (const auto& p : scan.points) {
      if (!p.allFinite()) edgetrack::fuzz::fail("parse_json_scan returned a non-finite point");
    }
  } catch (const edgetrack::importer::ImportError&) {
    // a clear error naming the file and field: the expected outcome
  }
  return 0;
}
