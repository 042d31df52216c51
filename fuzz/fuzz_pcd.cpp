// Fuzz target: a PCD scan through our loader, data::read_scan() (the header
// checks of pcd.cpp, then PCL's reader), exactly as scan2edge and view read
// every scan. read_scan() only takes a path, so the bytes go to a temporary
// file (one per process: libFuzzer's -jobs run several).
// Expected: the points, or a DatasetError. Anything else (a crash, a
// sanitizer report, another exception type, a non-finite point) is a bug.
#include <cstdint>
#include <string>

#include "edgetrack/data/dataset.hpp"
#include "fuzz_bytes.hpp"
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const edgetrack::fuzz::TempFile file("pcd");
  const std::string& path = file.write(data, size);
  try {
    for (const auto& p : edgetrack::data::read_scan(path)) {
      if (!p.allFinite()) edgetrack::fuzz::fail("read_scan returned a non-finite point");
    }
  } catch (const edgetrack::data::DatasetError&) {
    // a clear error naming the file: the expected outcome for bad input
  }
  return 0;
}
