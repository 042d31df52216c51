// Fuzz target: a PCD scan through our loader, data::read_scan() (the header
// checks of pcd.cpp, then PCL's reader), exactly as scan2edge and view read
// every scan. read_scan() only takes a path, so the bytes go to a temporary
// file (one per process: libFuzzer's -jobs run several).
// Expected: the points, or a DatasetError. Anything else (a crash, a
// sanitizer report, another exception type, a non-finite point) is a bug.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "edgetrack/data/dataset.hpp"
#include "fuzz_bytes.hpp"

namespace {

struct TempFile {
  std::string path = (std::filesystem::temp_directory_path() /
                      ("edgetrack-fuzz-pcd-" + std::to_string(::getpid()) + ".pcd"))
                         .string();
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

const std::string& temp_path() {
  static const TempFile file;
  return file.path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = temp_path();
  {
    std::ofstream os(path, std::ios::binary | std::ios::trunc);
    os.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!os) edgetrack::fuzz::fail("cannot write the temporary PCD file");
  }
  try {
    for (const auto& p : edgetrack::data::read_scan(path)) {
      if (!p.allFinite()) edgetrack::fuzz::fail("read_scan returned a non-finite point");
    }
  } catch (const edgetrack::data::DatasetError&) {
    // a clear error naming the file: the expected outcome for bad input
  }
  return 0;
}
