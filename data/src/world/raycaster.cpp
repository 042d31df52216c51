// Uniform-grid ray casting (Amanatides & Woo 1987 traversal in x-y).
#include "edgetrack/data/raycaster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace edgetrack::data {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Footprint (x-y bounding box) and z range of a primitive.
void bounds(const Primitive& p, Eigen::Vector2d& lo, Eigen::Vector2d& hi, double& zlo,
            double& zhi) {
  switch (p.kind) {
    case ShapeKind::Cylinder:
      lo = p.a.head<2>().array() - p.radius;
      hi = p.a.head<2>().array() + p.radius;
      zlo = p.a.z();
      zhi = p.b.z();
      return;
    case ShapeKind::Box: {
      const double c = std::abs(std::cos(p.yaw)), s = std::abs(std::sin(p.yaw));
      const Eigen::Vector2d e(c * p.half.x() + s * p.half.y(), s * p.half.x() + c * p.half.y());
      lo = p.a.head<2>() - e;
      hi = p.a.head<2>() + e;
      zlo = p.a.z();
      zhi = p.b.z();
      return;
    }
    case ShapeKind::Capsule:
      lo = p.a.head<2>().cwiseMin(p.b.head<2>()).array() - p.radius;
      hi = p.a.head<2>().cwiseMax(p.b.head<2>()).array() + p.radius;
      zlo = std::min(p.a.z(), p.b.z()) - p.radius;
      zhi = std::max(p.a.z(), p.b.z()) + p.radius;
      return;
    case ShapeKind::Ellipsoid:
      lo = p.a.head<2>() - p.half.head<2>();
      hi = p.a.head<2>() + p.half.head<2>();
      zlo = p.a.z() - p.half.z();
      zhi = p.a.z() + p.half.z();
      return;
  }
}

}  // namespace

RayCaster::RayCaster(const World& world, const RayCasterConfig& config)
    : world_(&world), cell_(config.cell_size) {
  if (!(cell_ > 0.0)) throw std::invalid_argument("RayCaster: cell_size must be > 0");
  const auto& prims = world.primitives;
  Eigen::Vector2d lo(kInf, kInf), hi(-kInf, -kInf);
  zlo_ = kInf;
  zhi_ = -kInf;
  std::vector<Eigen::Vector4d> boxes(prims.size());
  for (std::size_t i = 0; i < prims.size(); ++i) {
    Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
    double z0 = 0.0, z1 = 0.0;
    bounds(prims[i], a, b, z0, z1);
    boxes[i] << a, b;
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
    zlo_ = std::min(zlo_, z0);
    zhi_ = std::max(zhi_, z1);
  }
  if (prims.empty()) {
    lo.setZero();
    hi.setOnes();
    zlo_ = zhi_ = 0.0;
  }
  lo_ = lo.array() - cell_;
  nx_ = static_cast<int>(std::ceil((hi.x() - lo_.x()) / cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((hi.y() - lo_.y()) / cell_)) + 1;
  const auto cell_of = [&](double v, double o, int n) {
    return std::clamp(static_cast<int>(std::floor((v - o) / cell_)), 0, n - 1);
  };
  // Two passes (count, fill) give a compact CSR layout: one allocation.
  std::vector<std::uint32_t> count(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < prims.size(); ++i) {
      const Eigen::Vector4d& b = boxes[i];
      for (int cy = cell_of(b[1], lo_.y(), ny_); cy <= cell_of(b[3], lo_.y(), ny_); ++cy) {
        for (int cx = cell_of(b[0], lo_.x(), nx_); cx <= cell_of(b[2], lo_.x(), nx_); ++cx) {
          const std::size_t c = static_cast<std::size_t>(cy) * nx_ + cx;
          if (pass == 0) {
            ++count[c + 1];
          } else {
            items_[cell_start_[c] + count[c]++] = static_cast<std::uint32_t>(i);
          }
        }
      }
    }
    if (pass == 0) {
      cell_start_.assign(count.size(), 0);
      for (std::size_t c = 1; c < count.size(); ++c) cell_start_[c] = cell_start_[c - 1] + count[c];
      items_.resize(cell_start_.back());
      std::fill(count.begin(), count.end(), 0);
    }
  }
  mailbox_.assign(prims.size(), 0);
}

std::optional<double> RayCaster::ground_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                            double t_max) const {
  const Ground& g = world_->ground;
  // f(t) = height above ground along the ray; linear for the plane part.
  const double f0 = o.z() - g.height(o.x(), o.y());
  const double f1 = d.z() - g.slope_x * d.x() - g.slope_y * d.y();
  if (f0 <= 0.0 || f1 >= -1e-9) return std::nullopt;
  double t = -f0 / f1;
  // Roughness: a few secant-like steps with the plane's slope; exact enough
  // for bumps of a few centimetres at the angles a robot's LiDAR sees.
  for (int k = 0; k < 4 && g.roughness > 0.0; ++k) {
    const Eigen::Vector3d q = o + t * d;
    const double step = (q.z() - g.height(q.x(), q.y())) / f1;
    t -= step;
    if (std::abs(step) < 1e-4) break;  // 0.1 mm: far below the range noise
  }
  if (!(t > 0.0) || t > t_max) return std::nullopt;
  return t;
}

std::optional<RayHit> RayCaster::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                      double t_max, std::mt19937_64& rng) const {
  std::optional<RayHit> best;
  double t_end = t_max;
  if (const auto tg = ground_hit(o, d, t_max)) {
    best = RayHit{*tg, -1};
    t_end = *tg;
  }
  // Clip to the z range and the x-y box that hold primitives.
  double t0 = 0.0, t1 = t_end;
  const auto clip = [&](double oc, double dc, double lo, double hi) {
    if (std::abs(dc) < 1e-12) return oc >= lo && oc <= hi;
    double a = (lo - oc) / dc, b = (hi - oc) / dc;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  if (!clip(o.z(), d.z(), zlo_, zhi_) || !clip(o.x(), d.x(), lo_.x(), lo_.x() + nx_ * cell_) ||
      !clip(o.y(), d.y(), lo_.y(), lo_.y() + ny_ * cell_)) {
    return best;
  }
  if (++ray_id_ == 0) {  // wrapped: reset the mailbox
    std::fill(mailbox_.begin(), mailbox_.end(), 0);
    ray_id_ = 1;
  }
  const Eigen::Vector3d p = o + t0 * d;
  int cx = std::clamp(static_cast<int>(std::floor((p.x() - lo_.x()) / cell_)), 0, nx_ - 1);
  int cy = std::clamp(static_cast<int>(std::floor((p.y() - lo_.y()) / cell_)), 0, ny_ - 1);
  const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
  const double dtx = std::abs(d.x()) > 1e-12 ? cell_ / std::abs(d.x()) : kInf;
  const double dty = std::abs(d.y()) > 1e-12 ? cell_ / std::abs(d.y()) : kInf;
  const double bx = lo_.x() + (cx + (sx > 0 ? 1 : 0)) * cell_;
  const double by = lo_.y() + (cy + (sy > 0 ? 1 : 0)) * cell_;
  double tx = std::abs(d.x()) > 1e-12 ? (bx - o.x()) / d.x() : kInf;
  double ty = std::abs(d.y()) > 1e-12 ? (by - o.y()) / d.y() : kInf;
  double best_t = best ? best->t : kInf;
  const auto& prims = world_->primitives;
  std::exponential_distribution<double> unit_exp(1.0);
  while (true) {
    const std::size_t c = static_cast<std::size_t>(cy) * nx_ + cx;
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const std::uint32_t i = items_[k];
      if (mailbox_[i] == ray_id_) continue;
      mailbox_[i] = ray_id_;
      const Primitive& prim = prims[i];
      const auto iv = intersect(prim, o, d);
      if (!iv || iv->t_out <= 0.0) continue;
      double t = std::max(iv->t_in, 0.0);
      if (prim.extinction > 0.0) {
        t += unit_exp(rng) / prim.extinction;
        if (t > iv->t_out) continue;  // the beam went through
      } else if (iv->t_in <= 0.0) {
        continue;  // origin inside a solid: ignore it (sensor inside foliage, say)
      }
      if (t < best_t && t <= t_max) {
        best_t = t;
        best = RayHit{t, static_cast<int>(i)};
      }
    }
    const double t_exit = std::min(tx, ty);
    if (best_t <= t_exit || t_exit > t1) break;
    if (tx < ty) {
      cx += sx;
      tx += dtx;
      if (cx < 0 || cx >= nx_) break;
    } else {
      cy += sy;
      ty += dty;
      if (cy < 0 || cy >= ny_) break;
    }
  }
  return best;
}

const EdgePiece& active_piece(const World& world, double route_distance) {
  if (world.pieces.empty()) throw std::logic_error("World has no edge piece");
  std::size_t k = 0;
  for (std::size_t i = 0; i < world.pieces.size(); ++i) {
    if (world.pieces[i].route_start <= route_distance) k = i;
  }
  return world.pieces[k];
}

}  // namespace edgetrack::data
