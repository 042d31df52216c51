// Fuzz target: scan2edge on arbitrary point sets. The bytes decode into a
// tracker setup and a short sequence of scans, each with its own odometry
// pose and stamp, fed to perception::EdgeTracker::process() as
// `edgetrack scan2edge` does (apps/cmd_scan2edge.cpp). Stamps may stand
// still or go backwards, poses and points may be NaN, infinite or huge.
// Expected: an estimate for every scan; a valid one is finite with a
// confidence in [0, 1]. A crash, a sanitizer report, an exception or a NaN
// in a valid estimate is a bug.
//
// Layout: flags (bit 0: 3D sensor, bit 1: structure on the right, bit 2:
// scan by scan, bits 3-4: method), |y_d|, the sensor pose (6 x i16), then
// per scan: dt (i8 x 0.02 s), the pose (6 x i16 / 256: m and rad, extremes
// NaN/inf), a point count (u8), a scale exponent (u8: 2^(e mod 24) / 4096 m),
// and the points (3 x i16 each).
#include <cmath>
#include <cstdint>
#include <vector>

#include "edgetrack/perception/edge_tracker.hpp"
#include "fuzz_bytes.hpp"

namespace {

using edgetrack::fuzz::Bytes;
using edgetrack::fuzz::fail;
namespace perception = edgetrack::perception;

constexpr std::size_t kMaxScans = 24;  // keeps one input well under a second

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t flags = in.u8();
  const bool is_3d = (flags & 1U) != 0;
  const bool right = (flags & 2U) != 0;
  perception::TrackerConfig config;
  config.accumulate = (flags & 4U) == 0;
  const perception::Method methods[] = {perception::Method::EdgeTrack, perception::Method::Poly2,
                                        perception::Method::Line, perception::Method::EdgeTrack};
  config.method = methods[(flags >> 3U) & 3U];
  const double y_mag = 0.3 + in.u8() / 64.0;  // 0.3 .. 4.3 m
  const double y_d = right ? y_mag : -y_mag;
  // The sensor mount comes from a validated meta.yaml in the app: finite.
  edgetrack::data::Pose3 mount;
  mount.x = in.i16() / 8192.0;
  mount.y = in.i16() / 8192.0;
  mount.z = in.i16() / 8192.0;
  mount.roll = in.i16() / 32768.0;
  mount.pitch = in.i16() / 32768.0;
  mount.yaw = in.i16() / 8192.0;

  perception::EdgeTracker tracker(config, mount, is_3d);
  double stamp = 0.0;
  std::vector<Eigen::Vector3f> points;
  for (std::size_t k = 0; k < kMaxScans && !in.empty(); ++k) {
    stamp += static_cast<std::int8_t>(in.u8()) * 0.02;
    edgetrack::data::Pose3 pose;
    pose.x = in.real(1.0 / 256.0);
    pose.y = in.real(1.0 / 256.0);
    pose.z = in.real(1.0 / 4096.0);
    pose.roll = in.real(1.0 / 16384.0);
    pose.pitch = in.real(1.0 / 16384.0);
    pose.yaw = in.real(1.0 / 4096.0);
    const std::size_t n = in.u8();
    const double scale = std::ldexp(1.0, in.u8() % 24) / 4096.0;
    points.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const double x = in.real(scale), y = in.real(scale), z = in.real(scale / 16.0);
      points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    }
    perception::ScanInput scan{stamp, &points, pose,
                               right ? edgetrack::control::Side::Right : edgetrack::control::Side::Left,
                               y_d};
    const perception::EdgeEstimate e = tracker.process(scan);
    if (e.valid) {
      const auto& s = e.state;
      if (!(std::isfinite(s.s) && std::isfinite(s.y) && std::isfinite(s.theta) &&
            std::isfinite(s.curvature))) {
        fail("valid estimate with a non-finite Frenet state");
      }
      if (!(e.confidence >= 0.0 && e.confidence <= 1.0)) fail("confidence outside [0, 1]");
    }
  }
  return 0;
}
