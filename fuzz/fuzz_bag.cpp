// Fuzz target: a ROS 1 bag through importer::read_bag(), as `edgetrack import`
// reads one: the structural check of import/src/bag_check.cpp, then Debian's
// rosbag_storage and the LaserScan / PointCloud2 / Odometry / tf conversions,
// with the default options (the only scan topic, odometry or /tf when there).
// read_bag() only takes a path (rosbag opens files), so the bytes go to a
// temporary file (one per process: libFuzzer's -jobs run several).
// Expected: scans with finite points, or an ImportError. Anything else (a
// crash, a sanitizer report, another exception type) is a bug.
// Seeds: small bags written by fuzz/seed_bag.cpp (uncompressed, bz2, lz4).
#include <cstdint>
#include <string>

#include "edgetrack/import/sources.hpp"
#include "fuzz_bytes.hpp"
#include "fuzz_file.hpp"

namespace {

// Checks every scan as it streams by (the sink the importer writes from).
class CheckingSink : public edgetrack::importer::ScanSink {
 public:
  void begin(const edgetrack::importer::SourceInfo&) override {}
  void add(edgetrack::importer::RecordedScan&& scan) override {
    for (const auto& p : scan.points) {
      if (!p.allFinite()) edgetrack::fuzz::fail("read_bag returned a non-finite point");
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const edgetrack::fuzz::TempFile file("bag");
  const std::string& path = file.write(data, size);
  try {
    CheckingSink sink;
    edgetrack::importer::read_bag(path, edgetrack::importer::ImportOptions{}, sink);
  } catch (const edgetrack::importer::ImportError&) {
    // a clear error naming the file (and record, topic, message, field)
  }
  return 0;
}
