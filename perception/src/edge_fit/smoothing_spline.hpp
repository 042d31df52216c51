#pragma once
// Parametric penalised cubic smoothing spline r(u) = (x(u), y(u)) on uniform
// knots, with the stiffness chosen from the noise level (Reinsch 1967).
// Private to perception/ (not installed).
#include <Eigen/Core>
#include <vector>

namespace edgetrack::perception::detail {

// Reference arc the spline is a correction of: the circle (line when
// curvature = 0) through `p` at u = u_ref with heading `heading`, u its arc
// length. The penalty acts on the correction only, so a row of constant
// curvature is not shrunk towards a quadratic (the parametric third
// derivative of a circle has norm c^2, and a stiff fit would flatten it by
// about h^6 c^5 in position).
struct BaseArc {
  double u_ref = 0.0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double heading = 0.0;
  double curvature = 0.0;
  bool active = false;
  void eval(double u, Eigen::Vector2d* r, Eigen::Vector2d* d1, Eigen::Vector2d* d2) const;
  // Arc-length parameter of the foot of q on the arc (within half a turn of p).
  double param(const Eigen::Vector2d& q) const;
  // Distance of q to the full circle (or line).
  double distance(const Eigen::Vector2d& q) const;
};

// r(u) = sum_j c_j B_j(u), uniform cubic B-splines on [u0, u1].
// C2 everywhere, so heading and curvature are continuous.
class CubicSpline2 {
 public:
  CubicSpline2() = default;
  CubicSpline2(double u0, double u1, Eigen::Matrix2Xd coefficients);

  double u0() const { return u0_; }
  double u1() const { return u1_; }
  bool empty() const { return c_.cols() == 0; }

  // Position and its first two derivatives with respect to u (u is clamped
  // to the domain: no polynomial extrapolation of the end pieces).
  void eval(double u, Eigen::Vector2d* r, Eigen::Vector2d* d1 = nullptr,
            Eigen::Vector2d* d2 = nullptr) const;

  // Foot point parameter of q, by safeguarded Newton from u_start; the
  // result may lie outside the domain (tangent extrapolation at the ends), so
  // a point beyond an end keeps an ordered parameter.
  double foot(const Eigen::Vector2d& q, double u_start) const;

 private:
  double u0_ = 0.0, u1_ = 1.0, h_ = 1.0;
  int intervals_ = 1;
  Eigen::Matrix2Xd c_;
};

struct SplineSolve {
  CubicSpline2 spline;
  double lambda = 0.0;  // penalty weight used
  double rss = 0.0;     // sum of squared residuals |p_i - r(u_i)|^2 (weighted)
};

// Minimises  sum_i w_i |p_i - r(u_i)|^2 + lambda * int |(r - base)'''(u)|^2 du.
// For uniform cubic B-splines the integral is exact as a third difference of
// the coefficients, int |r'''|^2 = h^-5 sum |Δ^3 c|^2 (Eilers & Marx 1996,
// "Flexible smoothing with B-splines and penalties", with the O'Sullivan
// weight), so the normal matrix is banded (half-bandwidth 3) and solved by a
// banded Cholesky in O(m) per solve. The null space of the penalty is the
// parametric quadratics: the stiff limit is the paper's poly2 in intrinsic
// form, and an arc of constant curvature is shrunk far less than by a
// second-derivative penalty (which pulls the curvature towards 0).
// `target_rss` > 0: lambda is searched in [lambda_min, lambda_max] so that the
// residual sum equals target_rss (Reinsch's discrepancy rule, RSS = N σ²);
// otherwise lambda = lambda_min is used as given.
// The base arc is folded into the returned spline by the cubic
// quasi-interpolant c_i = (-f(t_i - h) + 8 f(t_i) - f(t_i + h)) / 6 (de Boor,
// "A Practical Guide to Splines", ch. XII; exact for cubics, O(h^4): 1e-7 m
// for R = 20 m at h = 0.5 m), so evaluation needs no trigonometry.
// Returns an empty spline when the system is singular (too few distinct u).
SplineSolve fit_smoothing_spline(const std::vector<double>& u,
                                 const std::vector<Eigen::Vector2d>& p,
                                 const std::vector<double>& w, double u0, double u1,
                                 double knot_spacing, double lambda_min, double lambda_max,
                                 double target_rss, const BaseArc& base = {});

}  // namespace edgetrack::perception::detail
