// fit_edge_curve: order -> robust penalised spline -> arc-length samples.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "edgetrack/perception/edge_fit.hpp"
#include "ordering.hpp"
#include "reference_arc.hpp"
#include "sampling.hpp"
#include "smoothing_spline.hpp"

namespace edgetrack::perception {
namespace {

EdgeFit invalid(std::string reason) {
  EdgeFit f;
  f.reason = std::move(reason);
  return f;
}

void require(bool ok, const char* field) {
  if (!ok) throw std::invalid_argument(std::string("EdgeFitConfig: bad ") + field);
}

void check(const EdgeFitConfig& c) {
  require(c.noise_sigma > 0.0 && std::isfinite(c.noise_sigma), "noise_sigma (must be > 0)");
  require(std::isfinite(c.smoothing), "smoothing (must be finite)");
  require(
      c.min_bandwidth > 0.0 && c.max_bandwidth >= c.min_bandwidth && std::isfinite(c.max_bandwidth),
      "min_bandwidth/max_bandwidth (need 0 < min <= max)");
  require(c.knot_spacing > 0.0 && std::isfinite(c.knot_spacing), "knot_spacing (must be > 0)");
  require(c.sample_step > 0.0 && std::isfinite(c.sample_step), "sample_step (must be > 0)");
  require(c.max_gap > 0.0, "max_gap (must be > 0)");
  require(c.extrapolate >= 0.0 && std::isfinite(c.extrapolate), "extrapolate (must be >= 0)");
  require(c.outlier_k > 0.0 && c.outlier_min >= 0.0, "outlier_k/outlier_min");
  require(c.min_points >= 3, "min_points (must be >= 3)");
}

// Stiffness of the first, robust fits through the ordered nodes (m), one
// Tukey reweighting each: stiff first, so a detour of the MST path is judged
// against a curve that cannot follow it; 2 m last, so an S-curve's far ends
// (0.3 m off a quadratic over 20 m of row) do not inflate the robust scale
// and hide the outliers near the robot.
// Without robust_fit: four passes at 8 m with residuals at the nodes' own
// chord-length parameters (the method up to session 7, kept for walls).
constexpr double kInitialBandwidths[] = {8.0, 4.0, 2.0, 2.0};
constexpr double kStiffBandwidths[] = {8.0, 8.0, 8.0, 8.0};
// Tukey biweight constant (95 % efficiency under Gaussian noise).
constexpr double kTukey = 4.685;
// Fewest inliers for Tukey weights: the MAD of fewer residuals is too rough a
// scale (of 4 it is the second largest), and a row's thin stretch with 3-4
// trunks then lost one to its weight (closed loop, rows-arc car seed 4: the
// estimate 24 cm off for 3 m).
constexpr std::ptrdiff_t kMinWeightedPoints = 10;
// Weight of a point inside the outlier gate but beyond the Tukey constant
// (only when outlier_min exceeds it): kept in the system, barely.
constexpr double kMinWeight = 1e-6;
// Measure-gate-refit rounds at most; 2 when the inliers settle at once (3
// without robust_fit, whose rounds start above the floor).
constexpr int kMaxRounds = 6;
// m; a point may precede its predecessor on the reference arc by this much
// (noise) before the arc is judged unable to parametrise the edge.
constexpr double kOrderTolerance = 0.5;
constexpr double kBaseFit = 3.0;

// Tukey's biweight of a residual t in units of the constant: 0 beyond 1.
double tukey(double t) { return t < 1.0 ? (1.0 - t * t) * (1.0 - t * t) : 0.0; }

// Distance of q to the curve point at u; beyond an end, to the end tangent
// (where a foot outside the domain lies).
double distance_at(const detail::CubicSpline2& spline, const Eigen::Vector2d& q, double u) {
  Eigen::Vector2d r, d1;
  spline.eval(u, &r, &d1);
  const double over = u - std::clamp(u, spline.u0(), spline.u1());
  return (q - (r + over * d1)).norm();
}

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

EdgeFit fit_edge_curve(const std::vector<Eigen::Vector2d>& points,
                       const Eigen::Vector2d& travel_direction, const EdgeFitConfig& config) {
  check(config);
  if (!travel_direction.allFinite() || travel_direction.norm() < 1e-12) {
    return invalid("travel direction is zero or not finite");
  }
  const Eigen::Vector2d travel = travel_direction.normalized();
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(points.size());
  for (const auto& p : points) {
    if (p.allFinite()) pts.push_back(p);
  }
  if (static_cast<int>(pts.size()) < config.min_points) {
    return invalid("too few points: " + std::to_string(pts.size()) + " finite, need " +
                   std::to_string(config.min_points));
  }

  // 1. Order: grid nodes of half a knot spacing (denser gains nothing: the
  //    spline cannot resolve it), MST longest path, first piece along travel.
  const detail::Ordering ord = detail::order_points(pts, travel, 0.5 * config.knot_spacing,
                                                    config.max_gap, config.min_points);
  if (!ord.ok) return invalid(ord.reason);
  const double sigma = config.noise_sigma;
  // Equivalent-kernel half-width h <-> penalty: lambda = density * h^(2q),
  // q = 3 the penalty order (Silverman 1984, "Spline smoothing: the
  // equivalent variable kernel method", Ann. Statist. 12).
  auto lambda_for = [](double h, double density) { return density * std::pow(h, 6.0); };

  // 2. Initial curve through the path nodes (weighted by their point count),
  //    graduated from stiff (h = 8 m) to 2 m (robust_fit; else 8 m
  //    throughout), and robust: Tukey-biweight IRLS (Beaton & Tukey 1974).
  //    The MST path may detour through a few far-row points when their
  //    spacing is like the row's; a stiff robust fit does not follow them.
  const double path_len = ord.node_u.back();
  if (!(path_len > 2.0 * config.knot_spacing))
    return invalid("degenerate: points span less than two knots");
  double wsum = 0.0;
  for (double w : ord.node_w) wsum += w;
  const double node_density = wsum / path_len;
  std::vector<double> node_w = ord.node_w;
  detail::SplineSolve fit;
  for (const double h : config.robust_fit ? kInitialBandwidths : kStiffBandwidths) {
    fit = detail::fit_smoothing_spline(ord.node_u, ord.nodes, node_w, 0.0, path_len,
                                       config.knot_spacing, lambda_for(h, node_density), 0.0, -1.0);
    if (fit.spline.empty()) return invalid("degenerate: initial spline is singular");
    // Residuals at the nodes' feet (normal distances): the chord-length
    // parameter of a node after a zigzag of the MST path through outliers is
    // shifted along the edge, and that shift is not a misfit.
    std::vector<double> res(ord.nodes.size());
    for (std::size_t k = 0; k < ord.nodes.size(); ++k) {
      const double u =
          config.robust_fit ? fit.spline.foot(ord.nodes[k], ord.node_u[k]) : ord.node_u[k];
      res[k] = distance_at(fit.spline, ord.nodes[k], u);
    }
    const double c = kTukey * std::max(sigma, 1.4826 * median(res));
    for (std::size_t k = 0; k < ord.nodes.size(); ++k) {
      const double t = res[k] / c;  // written out: robust_fit false stays bit-identical
      node_w[k] = t < 1.0 ? ord.node_w[k] * (1.0 - t * t) * (1.0 - t * t) : 0.0;
    }
  }

  // 3. Robust refit of all points: foot parameters, outlier gate, Tukey
  //    weights, Reinsch stiffness above a floor that halves each round down
  //    to min_bandwidth (graduated: outliers are judged against a stiffer
  //    curve first, corners regain their points once it may bend).
  std::vector<double> u_est = ord.point_u;
  std::vector<double> u_in, w_in;
  std::vector<Eigen::Vector2d> p_in;
  std::vector<double> dist(pts.size());
  std::vector<char> inlier(pts.size(), 0), prev_inlier;
  double ua = 0.0, ub = 0.0;
  // The rounds' floor starts at half the last initial pass with robust_fit
  // (the graduation from stiff was step 2's: with the default min_bandwidth
  // the rounds fit at the floor at once), at a quarter of it without.
  double floor_h = std::max(config.min_bandwidth, config.robust_fit
                                                      ? 0.5 * kInitialBandwidths[3]
                                                      : 0.25 * kStiffBandwidths[3]);
  bool fitted_at_floor = false;
  for (int round = 0; round < kMaxRounds; ++round) {
    std::vector<double> dists;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!std::isfinite(u_est[i])) {
        dist[i] = std::numeric_limits<double>::infinity();
        continue;
      }
      u_est[i] = fit.spline.foot(pts[i], u_est[i]);
      dist[i] = distance_at(fit.spline, pts[i], u_est[i]);
      dists.push_back(dist[i]);
    }
    // Robust scale of the residuals: 1.4826 * median |r| (MAD about 0).
    const double scale = 1.4826 * median(dists);
    const double gate = std::max(config.outlier_k * std::max(sigma, scale), config.outlier_min);
    prev_inlier = inlier;
    u_in.clear();
    w_in.clear();
    p_in.clear();
    ua = std::numeric_limits<double>::infinity();
    ub = -ua;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      inlier[i] = dist[i] <= gate;
    }
    // Converged: the current fit was made at the floor from exactly these
    // inliers (and dist holds their residuals to it).
    if (fitted_at_floor && inlier == prev_inlier) break;
    if (round + 1 == kMaxRounds) break;  // out of rounds: keep the last fit and its gate
    const bool weighted =
        config.robust_fit &&
        std::count(inlier.begin(), inlier.end(), 1) >= kMinWeightedPoints;
    double wsum_in = 0.0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!inlier[i]) continue;
      u_in.push_back(u_est[i]);
      p_in.push_back(pts[i]);
      // Tukey weights within the gate: a weed 3 sigma off the curve pulls a
      // third as hard as a trunk on it, and Reinsch's target below counts it
      // as a third of a point, so it cannot buy the curve the flexibility to
      // reach it. Off for walls with corners: there the true points the C2
      // curve cannot reach lose their pull, and the corner is cut by more
      // than twice as much.
      const double t = dist[i] / (kTukey * std::max(sigma, scale));
      w_in.push_back(!weighted ? 1.0 : t < 1.0 ? tukey(t) : kMinWeight);
      wsum_in += w_in.back();
      ua = std::min(ua, u_est[i]);
      ub = std::max(ub, u_est[i]);
    }
    if (static_cast<int>(u_in.size()) < config.min_points) {
      return invalid("too few inliers: " + std::to_string(u_in.size()) +
                     " within the outlier gate");
    }
    if (!(ub - ua > 2.0 * config.knot_spacing))
      return invalid("degenerate: inliers span less than two knots");
    // Parameters on the reference arc: residuals to it are then normal to
    // it, so the penalty shrinks only the (small) normal correction and not
    // a tangential reparametrisation (which would bend the geometry). Kept
    // only if the arc explains the points (RMS distance within
    // kBaseFit * max(sigma, 5 cm): an arc, not an S-curve or a corner, where
    // it would only distort the parametrisation) and keeps their order.
    const detail::BaseArc base = detail::reference_arc(fit.spline, ua, ub, p_in);
    bool use_base = base.active;
    if (use_base) {
      double ss = 0.0;
      for (const auto& q : p_in) ss += std::pow(base.distance(q), 2);
      use_base =
          std::sqrt(ss / static_cast<double>(p_in.size())) <= kBaseFit * std::max(sigma, 0.05);
    }
    std::vector<double> u_base;
    if (use_base) {
      u_base.resize(u_in.size());
      std::vector<std::pair<double, double>> order;
      for (std::size_t i = 0; i < u_in.size(); ++i) {
        u_base[i] = base.param(p_in[i]);
        order.emplace_back(u_in[i], u_base[i]);
      }
      std::sort(order.begin(), order.end());
      for (std::size_t i = 1; i < order.size() && use_base; ++i) {
        use_base = order[i].second > order[i - 1].second - kOrderTolerance;
      }
    }
    if (use_base) {
      ua = std::numeric_limits<double>::infinity();
      ub = -ua;
      for (std::size_t i = 0, k = 0; i < pts.size(); ++i) {
        if (inlier[i]) {
          u_est[i] = u_in[k] = u_base[k];
          ua = std::min(ua, u_in[k]);
          ub = std::max(ub, u_in[k]);
          ++k;
        } else if (std::isfinite(u_est[i])) {
          u_est[i] = base.param(pts[i]);
        }
      }
    }
    const double density = static_cast<double>(u_in.size()) / (ub - ua);
    const double lo =
        config.smoothing >= 0.0 ? std::max(config.smoothing, 1e-12) : lambda_for(floor_h, density);
    const double hi = std::max(lo, lambda_for(config.max_bandwidth, density));
    // Reinsch (1967): the smoothest curve whose residual sum is the one the
    // noise alone would give, N sigma^2, here weighted: sum w_i r_i^2 =
    // sigma^2 sum w_i (foot-point residuals are normal distances, so sigma
    // is the scatter across the edge).
    // Rounds above the floor only order and gate: one solve at the floor.
    const bool at_floor = floor_h <= config.min_bandwidth;
    const double target = config.smoothing >= 0.0 || !at_floor
                              ? -1.0
                              : wsum_in * sigma * sigma;
    detail::SplineSolve next =
        detail::fit_smoothing_spline(u_in, p_in, w_in, ua, ub, config.knot_spacing, lo, hi, target,
                                     use_base ? base : detail::BaseArc{});
    if (next.spline.empty()) return invalid("degenerate: spline system is singular");
    fit = std::move(next);
    fitted_at_floor = at_floor;
    floor_h = std::max(config.min_bandwidth, 0.5 * floor_h);
  }

  // 4. Arc-length samples with analytic heading and curvature, extended at
  //    constant curvature.
  detail::Samples samples =
      detail::sample_arc_length(fit.spline, fit.spline.u0(), fit.spline.u1(), config.sample_step);
  const std::size_t head = detail::extend_ends(&samples, config.extrapolate, config.sample_step);
  EdgeFit out;
  try {
    out.curve = data::Path2::from_samples(samples.points, samples.headings, samples.curvatures);
  } catch (const std::invalid_argument& e) {
    return invalid(std::string("degenerate: ") + e.what());
  }
  double ss = 0.0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!inlier[i]) continue;
    ss += dist[i] * dist[i];
    ++used;
  }
  out.valid = true;
  out.points_used = used;
  out.rms_residual = std::sqrt(ss / static_cast<double>(used));
  out.lambda = fit.lambda;
  out.first_s =
      static_cast<double>(head) * (head > 0 ? config.extrapolate / static_cast<double>(head) : 0.0);
  out.last_s = out.curve.length() - (head > 0 ? config.extrapolate : 0.0);
  return out;
}

}  // namespace edgetrack::perception
