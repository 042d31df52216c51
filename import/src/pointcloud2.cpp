// sensor_msgs/PointCloud2 bytes -> points (sensor frame).
#include <cmath>
#include <cstring>

#include "edgetrack/import/conversions.hpp"

namespace edgetrack::importer {
namespace {

constexpr std::uint8_t kFloat32 = 7, kFloat64 = 8;

[[noreturn]] void fail(const std::string& where, const std::string& field, const std::string& why) {
  throw ImportError(where + ": field '" + field + "' " + why);
}

bool host_is_big_endian() {
  const std::uint16_t one = 1;
  std::uint8_t b = 0;
  std::memcpy(&b, &one, 1);
  return b == 0;
}

template <typename T>
double load(const std::uint8_t* p, bool swap) {
  std::uint8_t buf[sizeof(T)];
  std::memcpy(buf, p, sizeof(T));
  if (swap) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(buf[i], buf[sizeof(T) - 1 - i]);
  }
  T v;
  std::memcpy(&v, buf, sizeof(T));
  return static_cast<double>(v);
}

struct Accessor {
  std::uint32_t offset = 0;
  bool is_double = false;
};

Accessor find(const PointCloud2View& c, const char* name, const std::string& where) {
  for (const auto& f : c.fields) {
    if (f.name != name) continue;
    if (f.datatype != kFloat32 && f.datatype != kFloat64) {
      fail(where, std::string("fields.") + name,
           "has datatype " + std::to_string(f.datatype) +
               " (only FLOAT32 = 7 and FLOAT64 = 8 are supported)");
    }
    const std::uint64_t width = f.datatype == kFloat64 ? 8 : 4;
    if (static_cast<std::uint64_t>(f.offset) + width > c.point_step) {
      fail(where, std::string("fields.") + name,
           "offset " + std::to_string(f.offset) + " lies outside point_step " +
               std::to_string(c.point_step));
    }
    return {f.offset, f.datatype == kFloat64};
  }
  fail(where, std::string("fields.") + name, "is missing (a cloud needs x, y and z)");
}

}  // namespace

std::vector<Eigen::Vector3f> pointcloud2_to_points(const PointCloud2View& c,
                                                   const std::string& where,
                                                   const RangeLimits& limits, BeamStats* stats) {
  const Accessor ax = find(c, "x", where), ay = find(c, "y", where), az = find(c, "z", where);
  if (c.point_step == 0 && c.width > 0) fail(where, "point_step", "is 0");
  const std::uint64_t row_bytes = static_cast<std::uint64_t>(c.width) * c.point_step;
  if (c.row_step < row_bytes) {
    fail(where, "row_step",
         std::to_string(c.row_step) + " < width x point_step = " + std::to_string(row_bytes));
  }
  const std::uint64_t need = static_cast<std::uint64_t>(c.height) * c.row_step;
  if (need > c.size || (c.size > 0 && c.data == nullptr)) {
    fail(where, "data",
         "holds " + std::to_string(c.size) + " bytes, height x row_step needs " +
             std::to_string(need));
  }
  const bool swap = c.is_bigendian != host_is_big_endian();
  BeamStats s;
  std::vector<Eigen::Vector3f> out;
  out.reserve(static_cast<std::size_t>(c.height) * c.width);
  for (std::uint32_t r = 0; r < c.height; ++r) {
    for (std::uint32_t k = 0; k < c.width; ++k) {
      const std::uint8_t* p = c.data + static_cast<std::size_t>(r) * c.row_step +
                              static_cast<std::size_t>(k) * c.point_step;
      auto get = [&](const Accessor& a) {
        return a.is_double ? load<double>(p + a.offset, swap) : load<float>(p + a.offset, swap);
      };
      const Eigen::Vector3d q(get(ax), get(ay), get(az));
      if (!q.allFinite()) {
        ++s.non_finite;
        continue;
      }
      const double range = q.norm();
      if (range == 0.0 || range < limits.min || (limits.max > 0.0 && range > limits.max)) {
        ++s.out_of_range;  // (0,0,0): no return
        continue;
      }
      out.push_back(q.cast<float>());
    }
  }
  s.kept = out.size();
  if (stats) *stats += s;
  return out;
}

}  // namespace edgetrack::importer
