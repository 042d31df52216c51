#pragma once
// Decoding fuzz bytes into numbers (no FuzzedDataProvider: the replay
// executables also build with GCC). Exhausted input reads as zeros.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace edgetrack::fuzz {

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  bool empty() const { return n_ == 0; }
  std::size_t left() const { return n_; }
  std::uint8_t u8() {
    if (n_ == 0) return 0;
    --n_;
    return *p_++;
  }
  std::int16_t i16() {
    const auto lo = static_cast<unsigned>(u8());
    const auto hi = static_cast<unsigned>(u8());
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | (hi << 8U)));
  }
  // i16 x scale, with the extremes mapped to NaN and +-inf so that every
  // reader of these numbers meets non-finite values too.
  double real(double scale) {
    const std::int16_t v = i16();
    if (v == std::numeric_limits<std::int16_t>::min()) return std::numeric_limits<double>::quiet_NaN();
    if (v == std::numeric_limits<std::int16_t>::max()) return std::numeric_limits<double>::infinity();
    if (v == -std::numeric_limits<std::int16_t>::max()) return -std::numeric_limits<double>::infinity();
    return v * scale;
  }
  std::string rest() {
    std::string s(reinterpret_cast<const char*>(p_), n_);
    p_ += n_;
    n_ = 0;
    return s;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

// A broken invariant (not an expected, clearly reported error): abort so that
// libFuzzer keeps the input and the replay test fails.
[[noreturn]] inline void fail(const char* what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
  std::abort();
}

}  // namespace edgetrack::fuzz
