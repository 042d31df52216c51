// Penalised cubic smoothing spline with a banded solver and Reinsch's rule.
#include "smoothing_spline.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace edgetrack::perception::detail {
namespace {

constexpr int kBand = 3;  // half-bandwidth of the normal matrix of cubic B-splines

// Uniform cubic B-spline basis on local t in [0, 1] (de Boor), and its
// derivatives with respect to t.
void basis(double t, double b[4], double d1[4], double d2[4]) {
  const double s = 1.0 - t;
  b[0] = s * s * s / 6.0;
  b[1] = (3.0 * t * t * t - 6.0 * t * t + 4.0) / 6.0;
  b[2] = (-3.0 * t * t * t + 3.0 * t * t + 3.0 * t + 1.0) / 6.0;
  b[3] = t * t * t / 6.0;
  if (d1) {
    d1[0] = -0.5 * s * s;
    d1[1] = 0.5 * (3.0 * t * t - 4.0 * t);
    d1[2] = 0.5 * (-3.0 * t * t + 2.0 * t + 1.0);
    d1[3] = 0.5 * t * t;
  }
  if (d2) {
    d2[0] = s;
    d2[1] = 3.0 * t - 2.0;
    d2[2] = -3.0 * t + 1.0;
    d2[3] = t;
  }
}

// Symmetric positive definite band matrix, lower band stored as
// band(i - j, j) = A(i, j) for 0 <= i - j <= kBand. Cholesky in place
// (Golub & Van Loan, Alg. 4.3.5); false when not positive definite.
bool band_cholesky(Eigen::Matrix<double, kBand + 1, Eigen::Dynamic>& a) {
  const int m = static_cast<int>(a.cols());
  for (int j = 0; j < m; ++j) {
    double d = a(0, j);
    for (int k = std::max(0, j - kBand); k < j; ++k) d -= a(j - k, k) * a(j - k, k);
    if (!(d > 1e-300) || !std::isfinite(d)) return false;
    const double ljj = std::sqrt(d);
    a(0, j) = ljj;
    for (int i = j + 1; i <= std::min(m - 1, j + kBand); ++i) {
      double v = a(i - j, j);
      for (int k = std::max(0, i - kBand); k < j; ++k) v -= a(i - k, k) * a(j - k, k);
      a(i - j, j) = v / ljj;
    }
  }
  return true;
}

// Solves L L^T X = B for the two right-hand sides (rows of b), in place.
void band_solve(const Eigen::Matrix<double, kBand + 1, Eigen::Dynamic>& l, Eigen::Matrix2Xd& b) {
  const int m = static_cast<int>(l.cols());
  for (int i = 0; i < m; ++i) {
    Eigen::Vector2d v = b.col(i);
    for (int k = std::max(0, i - kBand); k < i; ++k) v -= l(i - k, k) * b.col(k);
    b.col(i) = v / l(0, i);
  }
  for (int i = m - 1; i >= 0; --i) {
    Eigen::Vector2d v = b.col(i);
    for (int k = i + 1; k <= std::min(m - 1, i + kBand); ++k) v -= l(k - i, i) * b.col(k);
    b.col(i) = v / l(0, i);
  }
}

}  // namespace

CubicSpline2::CubicSpline2(double u0, double u1, Eigen::Matrix2Xd coefficients)
    : u0_(u0), u1_(u1), c_(std::move(coefficients)) {
  intervals_ = std::max(1, static_cast<int>(c_.cols()) - 3);
  h_ = (u1_ - u0_) / intervals_;
}

void CubicSpline2::eval(double u, Eigen::Vector2d* r, Eigen::Vector2d* d1,
                        Eigen::Vector2d* d2) const {
  const double x = (std::clamp(u, u0_, u1_) - u0_) / h_;
  const int j = std::clamp(static_cast<int>(std::floor(x)), 0, intervals_ - 1);
  const double t = std::clamp(x - j, 0.0, 1.0);
  double b[4], db[4], ddb[4];
  basis(t, b, d1 ? db : nullptr, d2 ? ddb : nullptr);
  if (r) *r = c_.middleCols<4>(j) * Eigen::Vector4d(b[0], b[1], b[2], b[3]);
  if (d1) *d1 = c_.middleCols<4>(j) * Eigen::Vector4d(db[0], db[1], db[2], db[3]) / h_;
  if (d2) *d2 = c_.middleCols<4>(j) * Eigen::Vector4d(ddb[0], ddb[1], ddb[2], ddb[3]) / (h_ * h_);
}

double CubicSpline2::foot(const Eigen::Vector2d& q, double u_start) const {
  double u = u_start;
  const double max_step = 2.0 * h_;  // keeps Newton on the local branch of a curved edge
  for (int it = 0; it < 12; ++it) {
    const double uc = std::clamp(u, u0_, u1_);
    Eigen::Vector2d r, d1, d2;
    eval(uc, &r, &d1, &d2);
    const Eigen::Vector2d e = r - q;
    const double g = d1.dot(e);
    const double n2 = d1.squaredNorm();
    if (!(n2 > 1e-18)) return uc;
    double hess = n2 + d2.dot(e);
    if (hess < 0.1 * n2) hess = n2;  // Gauss-Newton where the full Hessian is not convex
    const double step = std::clamp(-g / hess, -max_step, max_step);
    // Beyond an end: the foot on the end tangent (ordered, linear in the overshoot).
    if (uc <= u0_ && step < 0.0) return u0_ - g / n2;
    if (uc >= u1_ && step > 0.0) return u1_ - g / n2;
    u = uc + step;
    if (std::abs(step) < 1e-7) break;  // 0.1 um: far below any noise here
  }
  return u;
}

SplineSolve fit_smoothing_spline(const std::vector<double>& u,
                                 const std::vector<Eigen::Vector2d>& p,
                                 const std::vector<double>& w, double u0, double u1,
                                 double knot_spacing, double lambda_min, double lambda_max,
                                 double target_rss, const BaseArc& base) {
  SplineSolve out;
  const std::size_t n = u.size();
  if (n < 3 || !(u1 > u0)) return out;
  const int k = std::max(1, static_cast<int>(std::ceil((u1 - u0) / knot_spacing)));
  const int m = k + 3;
  const double h = (u1 - u0) / k;

  // Data part B^T W B and B^T W p, assembled once for every lambda.
  Eigen::Matrix<double, kBand + 1, Eigen::Dynamic> btb = Eigen::MatrixXd::Zero(kBand + 1, m);
  Eigen::Matrix2Xd btp = Eigen::Matrix2Xd::Zero(2, m);
  std::vector<int> first(n);
  std::vector<Eigen::Vector4d> bval(n);
  std::vector<Eigen::Vector2d> q(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = (std::clamp(u[i], u0, u1) - u0) / h;
    const int j = std::clamp(static_cast<int>(std::floor(x)), 0, k - 1);
    double b[4];
    basis(std::clamp(x - j, 0.0, 1.0), b, nullptr, nullptr);
    first[i] = j;
    bval[i] = Eigen::Vector4d(b[0], b[1], b[2], b[3]);
    Eigen::Vector2d rb;
    base.eval(std::clamp(u[i], u0, u1), &rb, nullptr, nullptr);
    q[i] = p[i] - rb;  // the spline fits the correction to the reference arc
    for (int a = 0; a < 4; ++a) {
      btp.col(j + a) += w[i] * b[a] * q[i];
      for (int c = 0; c <= a; ++c) btb(a - c, j + c) += w[i] * b[a] * b[c];
    }
  }
  // Penalty h^-5 D3^T D3 (band), D3 row j = [-1 3 -3 1] on columns j..j+3.
  Eigen::Matrix<double, kBand + 1, Eigen::Dynamic> pen = Eigen::MatrixXd::Zero(kBand + 1, m);
  constexpr double d3[4] = {-1.0, 3.0, -3.0, 1.0};
  const double scale = 1.0 / std::pow(h, 5);
  for (int j = 0; j < k; ++j) {
    for (int a = 0; a < 4; ++a) {
      for (int c = 0; c <= a; ++c) pen(a - c, j + c) += scale * d3[a] * d3[c];
    }
  }

  auto solve = [&](double lambda, Eigen::Matrix2Xd* coef, double* rss) {
    Eigen::Matrix<double, kBand + 1, Eigen::Dynamic> a = btb + lambda * pen;
    if (!band_cholesky(a)) return false;
    *coef = btp;
    band_solve(a, *coef);
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d r = coef->middleCols<4>(first[i]) * bval[i];
      sum += w[i] * (q[i] - r).squaredNorm();
    }
    *rss = sum;
    return std::isfinite(sum);
  };

  Eigen::Matrix2Xd coef;
  double rss = 0.0;
  double lambda = lambda_min;
  if (!solve(lambda, &coef, &rss)) return out;
  if (target_rss > 0.0 && rss < target_rss) {
    // RSS(lambda) increases monotonically with lambda (Reinsch 1967): find
    // the root in log(lambda). Too rough even at lambda_min (a corner, or
    // noise larger than configured): keep lambda_min. Smoother than the noise
    // even at lambda_max (a straight row): keep lambda_max.
    Eigen::Matrix2Xd c_hi;
    double rss_hi = 0.0;
    if (!solve(lambda_max, &c_hi, &rss_hi) || !(rss_hi > 0.0)) {
      // stiff system not solvable (or an exact fit): keep lambda_min
    } else if (rss_hi <= target_rss) {
      lambda = lambda_max;
      coef = c_hi;
      rss = rss_hi;
    } else {
      // Illinois regula falsi (Dowell & Jarratt 1971) on
      // g(t) = log RSS(e^t) - log target, which is monotone and nearly
      // linear in t = log lambda: 3-6 solves to 2 % in RSS instead of ~18
      // bisection steps.
      double ta = std::log(lambda), tb = std::log(lambda_max);
      // (an exact fit at lambda_min counts as 1e-12 of the target, not log 0)
      double ga = std::log(std::max(rss, 1e-12 * target_rss) / target_rss);
      double gb = std::log(rss_hi / target_rss);
      int side = 0;
      for (int it = 0; it < 12; ++it) {
        const double t = (ta * gb - tb * ga) / (gb - ga);
        Eigen::Matrix2Xd c_mid;
        double rss_mid = 0.0;
        if (!solve(std::exp(t), &c_mid, &rss_mid)) break;
        const double g = std::log(rss_mid / target_rss);
        if (g <= 0.0 || std::abs(g) < 0.02) {  // within the noise (or 2 % of it): the answer so far
          lambda = std::exp(t);
          coef = std::move(c_mid);
          rss = rss_mid;
        }
        if (std::abs(g) < 0.02 || tb - ta < 1e-3) break;
        if (g <= 0.0) {
          ta = t;
          ga = g;
          if (side == -1) gb *= 0.5;
          side = -1;
        } else {
          tb = t;
          gb = g;
          if (side == +1) ga *= 0.5;
          side = +1;
        }
      }
    }
  }
  if (base.active) {
    // f on the knot grid u0 + k h, k = -2 .. m: coefficient i is centred on
    // k = i - 1 and uses its two neighbours.
    std::vector<Eigen::Vector2d> f(static_cast<std::size_t>(m) + 3);
    for (int g = -2; g <= m; ++g)
      base.eval(u0 + g * h, &f[static_cast<std::size_t>(g + 2)], nullptr, nullptr);
    for (int i = 0; i < m; ++i) {
      const std::size_t c = static_cast<std::size_t>(i + 1);  // index of k = i - 1
      coef.col(i) += (8.0 * f[c] - f[c - 1] - f[c + 1]) / 6.0;
    }
  }
  out.spline = CubicSpline2(u0, u1, std::move(coef));
  out.lambda = lambda;
  out.rss = rss;
  return out;
}

}  // namespace edgetrack::perception::detail
