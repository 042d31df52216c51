#pragma once
// For readers that only take a path: the fuzz bytes go to a temporary file,
// one per process (libFuzzer's -jobs run several), removed at exit.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_bytes.hpp"

namespace edgetrack::fuzz {

class TempFile {
 public:
  explicit TempFile(const std::string& ext)
      : path_((std::filesystem::temp_directory_path() /
               ("edgetrack-fuzz-" + ext + "-" + std::to_string(::getpid()) + "." + ext))
                  .string()) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  // Overwrites the file with the bytes; returns its path.
  const std::string& write(const std::uint8_t* data, std::size_t size) const {
    std::ofstream os(path_, std::ios::binary | std::ios::trunc);
    os.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!os) fail("cannot write the temporary input file");
    return path_;
  }

 private:
  std::string path_;
};

}  // namespace edgetrack::fuzz
