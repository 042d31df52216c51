#include "edgetrack/data/world.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace edgetrack::data {
namespace {

// splitmix64: a cheap, well-mixed hash, so the ground needs no stored state.
double unit_hash(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

constexpr std::array<double, 4> kWavelength = {0.7, 1.3, 2.9, 5.0};  // m
constexpr std::array<double, 4> kWeight = {0.35, 0.5, 0.6, 0.5};     // rms of the sum ~ 0.6
constexpr double kTwoPi = 6.283185307179586;

}  // namespace

double Ground::height(double x, double y) const {
  double z = z0 + slope_x * x + slope_y * y;
  if (roughness <= 0.0) return z;
  for (std::size_t k = 0; k < kWavelength.size(); ++k) {
    // Direction from two hashes (no trig: height() runs several times per ray).
    const double dx = unit_hash(seed * 16ULL + 3 * k) - 0.5;
    const double dy = unit_hash(seed * 16ULL + 3 * k + 1) - 0.5;
    const double phase = kTwoPi * unit_hash(seed * 16ULL + 3 * k + 2);
    const double u = (dx * x + dy * y) / std::max(1e-3, std::hypot(dx, dy));
    z += roughness * kWeight[k] * std::sin(kTwoPi * u / kWavelength[k] + phase);
  }
  return z;
}

Eigen::Vector2d Ground::gradient(double x, double y) const {
  constexpr double h = 0.05;  // m: smooths bumps shorter than a wheel
  return {(height(x + h, y) - height(x - h, y)) / (2 * h),
          (height(x, y + h) - height(x, y - h)) / (2 * h)};
}

const char* to_string(Material m) {
  switch (m) {
    case Material::Trunk:
      return "trunk";
    case Material::Post:
      return "post";
    case Material::Canopy:
      return "canopy";
    case Material::Branch:
      return "branch";
    case Material::Grass:
      return "grass";
    case Material::Wall:
      return "wall";
    case Material::Box:
      return "box";
    case Material::Leg:
      return "leg";
  }
  return "?";
}

}  // namespace edgetrack::data
