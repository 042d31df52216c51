#include "edgetrack/perception/edge_tracker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace edgetrack::perception {
namespace {

using Clock = std::chrono::steady_clock;

// A cell index as a hash-key part, in unsigned arithmetic: shifting a
// negative index or overflowing is UB (UBSan, fuzz_scan2edge), a wrap only
// merges two far cells. Casting a huge or non-finite double is UB too: clamped.
std::uint64_t cell_index(double v, double inv) {
  const double c = std::floor(v * inv);
  return static_cast<std::uint64_t>(std::isfinite(c) ? static_cast<std::int64_t>(std::clamp(c, -1e18, 1e18)) : 0);
}

std::int64_t cell_key(double x, double y, double inv) {
  return static_cast<std::int64_t>((cell_index(x, inv) << 32U) ^ (cell_index(y, inv) & 0xFFFFFFFFU));
}

// One point per cell (the first): a dense 3D scan costs rays per cell, not
// per point, and the raw points kept still are real measurements.
void thin(std::vector<Eigen::Vector3f>& pts, double cell) {
  std::unordered_set<std::int64_t> seen;
  seen.reserve(pts.size());
  const double inv = 1.0 / cell;
  std::size_t kept = 0;
  for (const auto& p : pts) {
    const std::uint64_t key = static_cast<std::uint64_t>(cell_key(p.x(), p.y(), inv)) * 31U + cell_index(p.z(), inv);
    if (seen.insert(static_cast<std::int64_t>(key)).second) pts[kept++] = p;
  }
  pts.resize(kept);
}

// One ray per direction cell (about `angle` rad) from `origin`: the rays
// that only clear free space need not be denser than the voxels they cross.
void thin_directions(std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& origin, double angle) {
  std::unordered_set<std::int64_t> seen;
  seen.reserve(pts.size());
  const float inv = static_cast<float>(1.0 / angle);
  std::size_t kept = 0;
  for (const auto& p : pts) {
    const Eigen::Vector3f d = p - origin;
    const float n = d.norm();
    if (!(n > 1e-3f)) continue;
    const Eigen::Vector3f u = d * (inv / n);
    const auto ix = static_cast<std::int64_t>(std::floor(u.x())) & 0xFFFF;
    const auto iy = static_cast<std::int64_t>(std::floor(u.y())) & 0xFFFF;
    const auto iz = static_cast<std::int64_t>(std::floor(u.z())) & 0xFFFF;
    if (seen.insert((ix << 32) | (iy << 16) | iz).second) pts[kept++] = p;
  }
  pts.resize(kept);
}

// The free-space rays cast to points outside the ROI are thinned to one per
// TrackerConfig::clear_angle_2d / clear_angle_3d (a voxel missed by one
// scan's rays is crossed by a later scan's).

double ms_since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

bool finite(const data::Pose3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.roll) &&
         std::isfinite(p.pitch) && std::isfinite(p.yaw);
}

// m the reference point may lie before the first edge point, the points
// spanning `span` m along the curve.
double back_limit(const ValidityConfig& v, double span) {
  return v.back_margin_span > 0.0 ? std::min(v.back_margin, v.back_margin_span * span)
                                  : v.back_margin;
}

// Arc length of `p` on `curve`, continued along the end's tangent past either
// end, where the projection stops. Without it a robot 5 m behind the first
// trunk sat at the start of Γ's 3 m extension (fit.extrapolate) and passed
// validity.back_margin's 4 m test.
double along_extended(const data::Path2& curve, const data::Projection& proj,
                      const Eigen::Vector2d& p) {
  if (proj.inside) return proj.state.s;
  const double h = curve.heading(proj.state.s);
  return proj.state.s + (p - proj.foot).dot(Eigen::Vector2d(std::cos(h), std::sin(h)));
}

// Robot-frame coordinates (x forward, y left) of an odom point.
Eigen::Vector2d to_robot(const Eigen::Vector2d& p, const data::Pose2& robot) {
  const double c = std::cos(robot.yaw), s = std::sin(robot.yaw);
  const Eigen::Vector2d d = p - Eigen::Vector2d(robot.x, robot.y);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

// How far off the consensus quadratic a point may lie, x metres along the
// robot: tight beside it, where a weed 20-30 cm off the row must fall
// outside, wider far along, where a quadratic no longer follows an S-curve
// and a small heading error has moved the far trunks.
struct ConsensusGate {
  double threshold = 0.0;  // m at the robot...
  double growth = 0.0;     // ...plus this times x^2 (m per m^2)
  double at(double x) const { return threshold + growth * x * x; }
};

// y = q0 + q1 x + q2 x^2 and its slope.
double poly2(const Eigen::Vector3d& q, double x) { return q(0) + q(1) * x + q(2) * x * x; }
double slope2(const Eigen::Vector3d& q, double x) { return q(1) + 2.0 * q(2) * x; }

// While tracking: the previous Γ beside the robot, robot frame. The row
// there moves a few cm and a fraction of a degree per scan.
struct ConsensusPrior {
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  double heading = 0.0;  // rad, Γ's direction at `at` (any multiple of 2 pi: compared modulo pi)
  double gate = 0.0;     // m: a quadratic passes this close to `at` (0: any)
  double angle = 0.0;    // rad: and its line turns at most this from `heading` (0: any)
  double jump_distance = 0.0;  // m: a quadratic passing farther than this from `at` is a jump...
  bool hold_allowed = false;   // ...which may still be held back this scan...
  int min_points = 3;          // ...by a quadratic of the prior's with this many points
  double offset(const Eigen::Vector3d& q) const { return std::abs(poly2(q, at.x()) - at.y()); }
  bool admits(const Eigen::Vector3d& q) const {
    if (gate > 0.0 && offset(q) > gate) return false;
    // A line, not a direction: atan is within +-pi/2, Γ may point either way.
    return angle <= 0.0 || std::abs(std::remainder(std::atan(slope2(q, at.x())) - heading, M_PI)) <= angle;
  }
};

// The edge points of one consensus in the robot frame, with their votes
// (1/(1 + (x/length)^2), length > 0: near trunks outvote far weeds) and the
// gate at each (computed once: the search is ~n^4).
struct ConsensusPoints {
  std::vector<Eigen::Vector2d> r;
  std::vector<double> vote, limit;
  double total_votes = 0.0;
  bool inlier(const Eigen::Vector3d& q, std::size_t i) const {
    return std::abs(r[i].y() - poly2(q, r[i].x())) <= limit[i];
  }
};

ConsensusPoints consensus_points(const std::vector<Eigen::Vector2d>& pts, const data::Pose2& robot,
                                 const ConsensusGate& gate, double length) {
  const std::size_t n = pts.size();
  ConsensusPoints c{std::vector<Eigen::Vector2d>(n), std::vector<double>(n, 1.0),
                    std::vector<double>(n), 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    c.r[i] = to_robot(pts[i], robot);
    if (length > 0.0) c.vote[i] = 1.0 / (1.0 + (c.r[i].x() / length) * (c.r[i].x() / length));
    c.limit[i] = gate.at(c.r[i].x());
  }
  for (double v : c.vote) c.total_votes += v;
  return c;
}

// The quadratic with the most votes (ties: the smaller summed residual).
struct BestQuadratic {
  double votes = 0.0, cost = 1e18;
  int count = 0;  // its inliers
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  // More votes, or as many and the smaller summed residual.
  bool outvotes(const BestQuadratic& o) const {
    return votes > o.votes + 1e-9 || (votes > o.votes - 1e-9 && cost < o.cost);
  }
  void offer(double v, double c, int k, const Eigen::Vector3d& cand) {
    const BestQuadratic b{v, c, k, cand};
    if (b.outvotes(*this)) *this = b;
  }
};

// One search over every triple (|2c| <= max_curvature) keeps two winners:
// among the quadratics the prior admits, and among all.
struct QuadraticSearch {
  BestQuadratic with_prior, any;
};

struct ScoredQuadratic {
  BestQuadratic q;
  bool admitted = false;  // by the prior
};

// Of the quadratics within `tie` of `best`'s votes, the one with the most
// points (then the most votes, then the least residual). Never across half
// the votes: a majority winner is replaced only by another majority. A
// winner without a majority is re-picked too, and it is the one the jump
// test measures (quadratic_consensus).
BestQuadratic most_points_among_ties(const std::vector<ScoredQuadratic>& all,
                                     const BestQuadratic& best, double tie, double total_votes,
                                     bool admitted_only) {
  const bool majority = 2.0 * best.votes >= total_votes;
  const double floor = std::max((1.0 - tie) * best.votes, majority ? 0.5 * total_votes : 0.0);
  BestQuadratic pick = best;
  for (const ScoredQuadratic& k : all) {
    if ((admitted_only && !k.admitted) || k.q.votes < floor) continue;
    if (k.q.count > pick.count || (k.q.count == pick.count && k.q.outvotes(pick))) pick = k.q;
  }
  return pick;
}

QuadraticSearch search_quadratics(const ConsensusPoints& c, double max_curvature,
                                  const ConsensusPrior* prior, double tie) {
  QuadraticSearch out;
  const std::vector<Eigen::Vector2d>& r = c.r;
  const std::size_t n = r.size();
  // Only for the ties: the quadratics that may still come within `tie` of
  // a winner. A winner's votes only grow (but for the 1e-9 by which a
  // cheaper one may take its place: hence the margin), so a quadratic below
  // (1 - tie) of a running best can never be a tie; dropping those keeps a
  // short list (every triple's score was up to 9880 entries, 550 kB, at 40
  // points). The tie rule's own floor still decides.
  std::vector<ScoredQuadratic> scored;
  std::size_t prune_at = 64;
  auto may_tie = [&](const ScoredQuadratic& k) {
    constexpr double margin = 1e-6;
    return k.q.votes >= (1.0 - tie) * out.any.votes - margin ||
           (k.admitted && k.q.votes >= (1.0 - tie) * out.with_prior.votes - margin);
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        const double x0 = r[i].x(), x1 = r[j].x(), x2 = r[k].x();
        if (std::min({std::abs(x0 - x1), std::abs(x1 - x2), std::abs(x0 - x2)}) < 0.5) continue;
        Eigen::Matrix3d a;
        a << 1, x0, x0 * x0, 1, x1, x1 * x1, 1, x2, x2 * x2;
        const Eigen::Vector3d q = a.colPivHouseholderQr().solve(Eigen::Vector3d(r[i].y(), r[j].y(), r[k].y()));
        if (!q.allFinite() || std::abs(2.0 * q(2)) > max_curvature) continue;
        double votes = 0.0, cost = 0.0;
        int count = 0;
        for (std::size_t m = 0; m < n; ++m) {
          const Eigen::Vector2d& p = r[m];
          const double e = std::abs(p.y() - poly2(q, p.x()));
          if (e <= c.limit[m]) {
            votes += c.vote[m];
            cost += e;
            ++count;
          }
        }
        const bool admitted = prior && prior->admits(q);
        out.any.offer(votes, cost, count, q);
        if (admitted) out.with_prior.offer(votes, cost, count, q);
        if (tie > 0.0) {
          const ScoredQuadratic candidate{{votes, cost, count, q}, admitted};
          if (may_tie(candidate)) scored.push_back(candidate);
          if (scored.size() >= prune_at) {
            // Stable: the tie rule keeps the first of equals, as over all triples.
            scored.erase(std::remove_if(scored.begin(), scored.end(),
                                        [&](const auto& e) { return !may_tie(e); }),
                         scored.end());
            prune_at = std::max<std::size_t>(64, 2 * scored.size());
          }
        }
      }
    }
  }
  if (tie > 0.0) {
    if (out.any.count > 0)
      out.any = most_points_among_ties(scored, out.any, tie, c.total_votes, false);
    if (out.with_prior.count > 0)
      out.with_prior = most_points_among_ties(scored, out.with_prior, tie, c.total_votes, true);
  }
  return out;
}

// Whether the prior's best quadratic may hold back a far jump this scan. Held
// by a quadratic whose points all lie behind the robot, the scan would be
// past the structure's end anyway: the jump is taken. (Holding it too,
// invalid rather than on the weeds, was worse on fresh seeds: rows-straight
// seed 31 5.4 -> 10.5 cm.)
bool holds_jump(const ConsensusPoints& c, const BestQuadratic& with_prior,
                const ConsensusPrior& prior) {
  bool reaches = false;
  for (std::size_t i = 0; i < c.r.size() && !reaches; ++i)
    reaches = c.r[i].x() >= 0.0 && c.inlier(with_prior.q, i);
  return prior.hold_allowed && with_prior.count >= std::max(3, prior.min_points) && reaches;
}

// Robust gate before any least-squares fit: the largest set of edge points
// within the gate of one quadratic y = a + b x + c x^2 in the robot frame
// (|2c| <= max_curvature), found by trying every triple (few points: cheap
// and deterministic). Weeds and branch tips beside the row, which a
// least-squares curve would bend towards, fall outside. A quadratic, so that
// a curved row keeps all its trunks. Votes weigh 1/(1 + (x/length)^2)
// (length > 0): of two sets of the same size, the one with the trunks beside
// the robot wins (the set of far weeds used to win such ties on cost); of
// two within `tie` of each other's votes, the one with more points.
// `jump`: whether, the prior's quadratics holding no majority, the best of
// all (majority or not) jumps far off the prior, and whether the prior held
// it back; Skipped: too few or too many points for a consensus. `gated`:
// false when no quadratic held half the votes and the points are returned
// as given, for the fit to sort out.
enum class Jump { Skipped, None, Held, Taken };
struct Consensus {
  std::vector<Eigen::Vector2d> points;
  Jump jump = Jump::Skipped;
  bool gated = false;
};

Consensus quadratic_consensus(const std::vector<Eigen::Vector2d>& pts, const data::Pose2& robot,
                              const ConsensusGate& gate, double max_curvature, double length,
                              double tie, const ConsensusPrior* prior = nullptr) {
  const std::size_t n = pts.size();
  if (n < 4 || n > 40) return {pts, Jump::Skipped, false};
  Consensus out{{}, Jump::None, true};
  const ConsensusPoints c = consensus_points(pts, robot, gate, length);
  const QuadraticSearch found = search_quadratics(c, max_curvature, prior, tie);
  // No clear consensus: with a prior, try without it, unless the best
  // quadratic then jumps far off it and the jump is still held back; else
  // leave it to the fit.
  bool use_prior = prior && 2.0 * found.with_prior.votes >= c.total_votes;
  if (prior && !use_prior && prior->jump_distance > 0.0 &&
      prior->offset(found.any.q) > prior->jump_distance) {
    use_prior = holds_jump(c, found.with_prior, *prior);
    out.jump = use_prior ? Jump::Held : Jump::Taken;
  }
  const BestQuadratic& best = use_prior ? found.with_prior : found.any;
  if (!use_prior && 2.0 * best.votes < c.total_votes) {
    out.points = pts;
    out.gated = false;
    return out;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (c.inlier(best.q, i)) out.points.push_back(pts[i]);
  }
  return out;
}

// The points within `gate` of `curve` where they lie along it (past its
// ends: kept), unless fewer than `min_points` would be left.
std::vector<Eigen::Vector2d> near_curve(std::vector<Eigen::Vector2d> pts, const data::Path2& curve,
                                        double gate, int min_points) {
  std::vector<Eigen::Vector2d> near;
  for (const auto& p : pts) {
    const auto proj = curve.project({p.x(), p.y(), 0.0});
    if (!proj.inside || std::abs(proj.state.y) <= gate) near.push_back(p);
  }
  return static_cast<int>(near.size()) >= min_points ? near : pts;
}

}  // namespace

// A weed past a row's last trunk would otherwise be the row going on; a
// chain without a rhythm (canopy blobs, a 3D view with one trunk ahead)
// keeps its last point.
double detail::structure_end(const std::vector<double>& sorted_s, double tolerance) {
  const std::size_t n = sorted_s.size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  if (tolerance <= 0.0 || n < 4) return sorted_s.back();
  std::vector<double> steps(n - 2);  // before the last one
  for (std::size_t i = 1; i + 1 < n; ++i) steps[i - 1] = sorted_s[i] - sorted_s[i - 1];
  // With an even count the upper of the two middle steps: a longer median
  // judges fewer last steps off the rhythm.
  std::vector<double> sorted = steps;
  const auto mid = sorted.begin() + static_cast<long>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  const double median = *mid;
  if (!(median > 0.0)) return sorted_s.back();
  auto off_rhythm = [&](double step) {
    const double r = step / median;
    return std::abs(r - std::max(1.0, std::round(r))) > tolerance;
  };
  for (double step : steps) {
    if (off_rhythm(step)) return sorted_s.back();
  }
  // Only a last step between one and two of the row's steps, off both: a
  // shorter one is a post between two trees, a longer one may be a gap of
  // missing trees (their jitter adds up: rows-gaps seed 11's last tree,
  // 3.7 median steps past the one before).
  const double last = (sorted_s[n - 1] - sorted_s[n - 2]) / median;
  return last > 1.0 + tolerance && last < 2.0 - tolerance ? sorted_s[n - 2] : sorted_s.back();
}

// A loop through three returns round the scanner gave θ̃ ≈ ±175°; a wall
// crossing the heading line ahead, extended back, put a left-side robot at
// y = +4.3 m (docs/real_data.md). Whatever their fit, neither is the row.
const char* detail::implausible_edge(const control::FrenetState& at_robot, control::Side side,
                                     double max_curvature) {
  const double c = std::abs(at_robot.curvature);
  if (!std::isfinite(c) || (max_curvature > 0.0 && c > max_curvature))
    return "implausible curvature at the robot";
  if (!(std::abs(at_robot.theta) < 0.5 * M_PI)) return "edge runs against the travel direction";
  if (!((side == control::Side::Right ? 1.0 : -1.0) * at_robot.y > 0.0))
    return "edge on the wrong side of the robot";
  return nullptr;
}

const char* to_string(Method m) {
  switch (m) {
    case Method::EdgeTrack: return "edgetrack";
    case Method::Poly2: return "poly2";
    case Method::Line: return "line";
  }
  return "?";
}

Method method_from_string(const std::string& name) {
  if (name == "edgetrack") return Method::EdgeTrack;
  if (name == "poly2") return Method::Poly2;
  if (name == "line") return Method::Line;
  throw std::invalid_argument("unknown method '" + name + "' (edgetrack|poly2|line)");
}

EdgeTracker::EdgeTracker(const TrackerConfig& config, const data::Pose3& sensor_in_base, bool sensor_3d)
    : config_(config), sensor_in_base_(sensor_in_base), sensor_3d_(sensor_3d) {
  if (sensor_3d_) {
    config_.map.resolution = config_.resolution_3d;
    config_.map.columns = config_.columns_3d;
    // The band stacks canopy sections of different radii: their outer rim
    // is the widest section's, not a circle (arc-3d 5.71 -> 12.43 cm with it).
    config_.model.canopy_envelope_bin_deg = 0.0;
    // The band's merged canopy bases are nearer the row as faces than as
    // blobs (session 17: arc-3d 5.85 -> 7.22 cm, foliage-3d 52.6 -> 78.5 cm
    // with the straightness test).
    config_.model.segment_min_inliers = 0.0;
  }
  map_ = fusion::LocalMap(config_.map);
}

void EdgeTracker::reset() {
  filtered_.reset();
  map_.clear();
  has_last_ = tracking_ = has_s_ = acquired_ = false;
  track_.since.reset();
  jump_.since.reset();
}

double EdgeTracker::consensus_curvature_limit() const {
  const double r_min = config_.selection.chain_min_radius;
  return config_.validity.consensus_max_curvature > 0.0 ? config_.validity.consensus_max_curvature
         : r_min > 0.0                                   ? 1.0 / r_min
                                                         : 0.1;
}

bool EdgeTracker::jump_hold_allowed(double stamp) const {
  const ValidityConfig& v = config_.validity;
  if (!(v.consensus_jump_hold > 0.0 && v.consensus_jump_hold_time > 0.0) || !track_.since)
    return false;
  // Counted in scans, this one included: the jump waits fewer scans than
  // the track had lasted when it began (a one-scan track holds none back).
  const int began = jump_.since ? jump_.scan : consensus_scans_;
  if (!(consensus_scans_ - began + 1 < began - track_.scan)) return false;
  return !jump_.since || (consensus_travel_ - jump_.travel < v.consensus_jump_hold &&
                          stamp - *jump_.since < v.consensus_jump_hold_time);
}

EdgeFit EdgeTracker::fit(const std::vector<Eigen::Vector2d>& points, const data::Pose2& robot) const {
  switch (config_.method) {
    case Method::Poly2: return fit_poly2(points, robot, config_.fit);
    case Method::Line: return fit_line(points, robot, config_.line_threshold, config_.fit);
    case Method::EdgeTrack: break;
  }
  return fit_edge_curve(points, Eigen::Vector2d(std::cos(robot.yaw), std::sin(robot.yaw)), config_.fit);
}

std::vector<Eigen::Vector2d> EdgeTracker::select(const std::vector<StructureModel>& models,
                                                 const data::Pose2& robot, control::Side side,
                                                 double y_d, bool& short_retry,
                                                 int skip_groups) const {
  short_retry = false;
  const SelectionConfig& c = config_.selection;
  const double sign = side == control::Side::Left ? 1.0 : -1.0;
  // The previous Γ guides only while it was on this side: after a side
  // switch (the indoor course) the old structure says nothing about the new.
  const bool tracking = tracking_ && (last_y_ > 0.0) == (side == control::Side::Right);
  struct Cand {
    Eigen::Vector2d r;  // robot frame
    Eigen::Vector2d p;  // odom
    double n = 1.0;     // merged candidates
    int segment = -1;   // the segment model it samples (-1: a trunk or post)
    double prior = std::numeric_limits<double>::infinity();  // m off the previous Γ, beside it
  };
  // How much a segment lies across the structure: the less of its angle to
  // the robot's heading and, where the segment is near the previous Γ, to Γ
  // there (a structure that turned a corner stays "along" while the robot
  // turns with it).
  auto across = [&](const StructureModel& m) {
    const Eigen::Vector2d d = m.b - m.a;
    if (d.norm() < 1e-6) return 0.0;
    const Eigen::Vector2d u = d.normalized();
    auto sin_to = [&](double h) { return std::abs(u.x() * std::sin(h) - u.y() * std::cos(h)); };
    double s = sin_to(robot.yaw);
    if (tracking) {
      const auto proj = last_curve_.project({m.centre.x(), m.centre.y(), 0.0});
      if (std::abs(proj.state.y) <= c.gate + c.turn_connect) s = std::min(s, sin_to(last_curve_.heading(proj.state.s)));
    }
    return s;
  };
  // The side ends at the robot's heading line bent like a row of twice the
  // tightest radius. Seen from the inside of an R 20 m curve, a row 1.4 m
  // beside the robot crosses the heading line 7.35 m ahead and behind: the
  // straight boundary cut its trunks there (held-out S-curves: a chain
  // short of trunks, episodes up to 44 cm). Bent at R 40 m, the boundary
  // keeps that row in for 9.9 m, nearly all of `behind`; the full bend let
  // more of the far side in (suite scurve-2d 2.16 against 2.07 cm).
  const double side_bend =
      c.stretch_follows_bend && c.chain_min_radius > 0.0 ? 0.25 / c.chain_min_radius : 0.0;
  // Trunks and posts only: a wall's segment ahead, across the heading line,
  // is a corner for the turn logic below, not more of the row.
  auto in_stretch = [&](const Eigen::Vector2d& r, bool trunk) {
    const double side_limit = trunk ? -side_bend * r.x() * r.x() : 0.0;
    return r.x() >= -c.behind && r.x() <= c.ahead && sign * r.y() > side_limit;
  };
  // Candidates on the side, in the searched stretch; two centres closer than
  // merge_distance are one trunk split in two clusters. Segments across the
  // structure are kept apart: only a corner may chain them (below).
  std::vector<Cand> all;
  std::vector<std::size_t> crossing;
  for (std::size_t mi = 0; mi < models.size(); ++mi) {
    const StructureModel& m = models[mi];
    const bool segment = m.kind == StructureModel::Kind::Segment;
    if (segment && across(m) > std::sin(c.segment_max_angle)) {
      crossing.push_back(mi);
      continue;
    }
    for (const auto& p : m.edge_points) {
      const Eigen::Vector2d r = to_robot(p, robot);
      if (!in_stretch(r, !segment)) continue;
      bool merged = false;
      for (auto& k : all) {
        if ((k.p - p).norm() < c.merge_distance) {
          k.n += 1.0;
          k.p += (p - k.p) / k.n;
          k.r += (r - k.r) / k.n;
          merged = true;
          break;
        }
      }
      if (!merged) all.push_back({r, p, 1.0, segment ? static_cast<int>(mi) : -1});
    }
  }

  if (tracking && c.chain_prior_tolerance > 0.0) {
    for (auto& k : all) {
      const auto proj = last_curve_.project({k.p.x(), k.p.y(), 0.0});
      if (proj.inside) k.prior = std::abs(proj.state.y);
    }
  }
  // Seed: the laterally nearest group of candidates near the robot (within
  // seed_length along it), no farther than |y_d| (or the last |y|) + margin:
  // the followed row, never the next one, which is row_gap or more further
  // and beyond that reach. With skip_groups, the group after that many
  // nearer ones (estimate(): seed_fallback_groups). Each scan seeds afresh,
  // so one bad fit does not carry over.
  std::vector<const Cand*> chain;
  const double reach = std::max(std::abs(y_d), tracking ? std::abs(last_y_) : 0.0) + c.lateral_margin;
  std::vector<const Cand*> seeds;
  for (const auto& k : all) {
    // Seeds on the side proper: a weed across the heading line is nearer.
    if (std::abs(k.r.x()) <= c.seed_length && sign * k.r.y() > 0.0 && sign * k.r.y() <= reach)
      seeds.push_back(&k);
  }
  std::sort(seeds.begin(), seeds.end(),
            [&](const Cand* a, const Cand* b) { return sign * a->r.y() < sign * b->r.y(); });
  auto gap_before = [&](std::size_t i) {
    return sign * (seeds[i]->r.y() - seeds[i - 1]->r.y()) > c.row_gap;
  };
  std::size_t first = 0;  // the chosen group's nearest seed
  for (int g = 0; g < skip_groups; ++g) {
    do ++first;
    while (first < seeds.size() && !gap_before(first));
    if (first >= seeds.size()) return {};
  }
  for (std::size_t i = first; i < seeds.size(); ++i) {
    if (i > first && gap_before(i)) break;
    chain.push_back(seeds[i]);
  }
  if (chain.empty() && tracking) {
    // A gap of missing trees around the robot: continue from the previous Γ
    // (extended past its end with a growing gate).
    const Eigen::Vector2d end = last_curve_.point(last_curve_.length());
    const double h = last_curve_.heading(last_curve_.length());
    const Eigen::Vector2d t(std::cos(h), std::sin(h));
    for (const auto& k : all) {
      const auto proj = last_curve_.project({k.p.x(), k.p.y(), 0.0});
      const double beyond = std::max(0.0, (k.p - end).dot(t));
      if (std::abs(proj.state.y) <= c.gate + c.gate_growth * beyond) chain.push_back(&k);
    }
  }
  std::vector<Eigen::Vector2d> out;
  if (chain.empty()) return out;
  // Then chain along the row, ahead and behind, each step predicted along
  // the principal axis of the last few points: a curved row is followed, gaps of missing trees are
  // bridged, and a previous Γ that went wrong cannot hide the trees ahead.
  std::sort(chain.begin(), chain.end(), [](const Cand* a, const Cand* b) { return a->r.x() < b->r.x(); });
  auto taken = [&](const Cand* k) { return std::find(chain.begin(), chain.end(), k) != chain.end(); };
  bool turned = false;
  // The next candidate along the row from the chain's end, the `skip` last
  // points left out (then it must lie beyond them).
  auto step = [&](bool forward, std::size_t skip) -> const Cand* {
    const std::size_t n = chain.size() - skip;
    auto at = [&](std::size_t i) { return forward ? chain[chain.size() - 1 - skip - i] : chain[skip + i]; };
    const Cand* end_pt = at(0);
    // Direction: principal axis of the last few points at this end (two
    // points alone turn a trunk centre's noise into a wrong heading).
    Eigen::Vector2d dir(forward ? 1.0 : -1.0, 0.0);
    if (tracking && c.chain_direction_from_previous) {
      const auto along = last_curve_.project({end_pt->p.x(), end_pt->p.y(), 0.0});
      const double h = last_curve_.heading(along.state.s) - robot.yaw;
      dir = Eigen::Vector2d(std::cos(h), std::sin(h));
      if (dir.x() * (forward ? 1.0 : -1.0) < 0.0) dir = -dir;
    }
    double lever = 0.0;  // m from the points' mean, where the axis is the row's tangent, to the end
    const std::size_t last = std::min<std::size_t>(n, 4);
    if (last >= 2) {
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (std::size_t i = 0; i < last; ++i) mean += at(i)->r;
      mean /= static_cast<double>(last);
      Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
      for (std::size_t i = 0; i < last; ++i) {
        const Eigen::Vector2d d = at(i)->r - mean;
        cov += d * d.transpose();
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
      Eigen::Vector2d axis = eig.eigenvectors().col(1);
      // Oriented along travel; past a corner, along the chain's own last
      // steps (the structure may run across the robot's heading there).
      const Eigen::Vector2d span = at(0)->r - at(last - 1)->r;
      if (axis.dot(turned && forward ? span : dir) < 0.0) axis = -axis;
      // Trust it only when the points span some length along the row.
      if (eig.eigenvalues()(1) > 0.5) {
        dir = axis;
        // At most half a chain step: after long gap steps the mean lies far
        // back and the allowance would reach row_gap for any step.
        if (c.chain_bend_from_mean) lever = std::clamp((end_pt->r - mean).dot(dir), 0.0, 0.5 * c.chain_step);
      }
    }
    double beyond = 0.2;  // past the skipped points
    for (std::size_t i = 0; i < skip; ++i) {
      const Cand* k = forward ? chain[chain.size() - 1 - i] : chain[i];
      beyond = std::max(beyond, (k->r - end_pt->r).dot(dir) + 0.2);
    }
    const Cand* best = nullptr;
    double best_cost = 1e9;
    for (const auto& k : all) {
      const Eigen::Vector2d d = k.r - end_pt->r;
      const double along = d.dot(dir);
      if (along <= beyond || along > c.chain_step || taken(&k)) continue;
      const double off = std::abs(dir.x() * d.y() - dir.y() * d.x());
      // A row of radius R leaves its tangent at the points' mean by u²/(2R),
      // u from the mean; measured from the end point, `lever` ahead of it,
      // that is ((lever + along)² - lever²)/(2R) (on an R 25 m row a missing
      // tree, a 5 m step, is 0.5 m off the axis; the axis is the chord of the
      // last points, so an S-curve's next trunk is off by the lever's share
      // too: without it the chain stopped at the bend, noisy-2d 5.7 cm).
      const double bend =
          c.chain_min_radius > 0.0 ? (2.0 * lever * along + along * along) / (2.0 * c.chain_min_radius) : 0.0;
      // At most row_gap, wherever the step lands: the next row is farther.
      if (off > std::min(c.row_gap, c.chain_tolerance + c.chain_tolerance_per_m * along + bend)) continue;
      const double cost = along + 4.0 * off;
      if (cost < best_cost) {
        best_cost = cost;
        best = &k;
      }
    }
    // Behind the robot only: there the previous Γ went through trunks the
    // robot has passed and seen for many scans; ahead it may be a few
    // scans old or extrapolated (arc-3d with forward steps too: 8.72 ->
    // 8.90 cm, a wrong trunk taken at the row's start). And only from an
    // end on the previous Γ itself: past a row's end a weed beside it,
    // seeded, would chain back to the row's trunks and keep the estimate
    // valid (test Follow.ARowsLastTrunkEndsTheEstimate).
    if (best || forward || !(end_pt->prior <= c.chain_prior_tolerance)) return best;
    for (const auto& k : all) {
      const double along = (k.r - end_pt->r).dot(dir);
      const bool on_previous = k.prior <= c.chain_prior_tolerance;
      if (!on_previous || along <= beyond || along > c.chain_step || taken(&k)) continue;
      const double cost = along + 4.0 * k.prior;
      if (cost < best_cost) {
        best_cost = cost;
        best = &k;
      }
    }
    return best;
  };
  auto grow = [&](bool forward) {
    for (;;) {
      const Cand* best = step(forward, 0);
      // A dead end may be a weed beside the row: the row may go on from the
      // point before it (the consensus below drops the weed). Before the
      // row has ever been seen, from two points: a robot standing beside a
      // trunk, with a weed in front of the row and the next trunk beyond a
      // gap, would otherwise never start. Once acquired, three: past a
      // row's end a leftover trunk and a weed would re-acquire a row.
      const std::size_t retry_from = acquired_ ? 3 : 2;
      if (!best && !turned && chain.size() >= retry_from) {
        best = step(forward, 1);
        if (best && chain.size() == 2) short_retry = true;
      }
      if (!best) return;
      if (forward) {
        chain.push_back(best);
      } else {
        chain.insert(chain.begin(), best);
      }
    }
  };
  grow(true);
  // A structure that turns: where the chain ends on a segment, a crossing
  // segment starting at that segment's end and leading away from the robot
  // continues it (then the chain grows on from its far end).
  std::deque<Cand> corner;  // stable addresses for the chain's pointers
  for (int turn = 0; turn < c.max_turns; ++turn) {
    const Cand* end_pt = chain.back();
    if (end_pt->segment < 0) break;
    const StructureModel& f = models[static_cast<std::size_t>(end_pt->segment)];
    const Eigen::Vector2d e = (f.a - end_pt->p).norm() < (f.b - end_pt->p).norm() ? f.a : f.b;
    if ((e - end_pt->p).norm() > c.turn_connect) break;
    std::size_t best = models.size();
    double best_d = c.turn_connect;
    for (std::size_t& mi : crossing) {
      if (mi >= models.size()) continue;  // already chained
      const StructureModel& t = models[mi];
      const bool a_near = (t.a - e).norm() <= (t.b - e).norm();
      const Eigen::Vector2d& near = a_near ? t.a : t.b;
      const Eigen::Vector2d& far = a_near ? t.b : t.a;
      const double d = (near - e).norm();
      if (d > best_d || sign * (to_robot(far, robot).y() - to_robot(near, robot).y()) <= 0.0) continue;
      best_d = d;
      best = mi;
    }
    if (best == models.size()) break;
    const StructureModel& t = models[best];
    *std::find(crossing.begin(), crossing.end(), best) = models.size();
    const bool from_a = (t.a - e).norm() <= (t.b - e).norm();
    for (std::size_t i = 0; i < t.edge_points.size(); ++i) {
      const Eigen::Vector2d& p = t.edge_points[from_a ? i : t.edge_points.size() - 1 - i];
      const Eigen::Vector2d r = to_robot(p, robot);
      if (in_stretch(r, false) && (p - e).norm() > 1e-6) {
        corner.push_back({r, p, 1.0, static_cast<int>(best)});
        chain.push_back(&corner.back());
      }
    }
    if (chain.back()->segment != static_cast<int>(best)) break;  // nothing of it in the stretch
    turned = true;
    grow(true);
  }
  grow(false);
  for (const Cand* k : chain) out.push_back(k->p);
  return out;
}

EdgeEstimate EdgeTracker::process(const ScanInput& in) {
  EdgeEstimate out = estimate(in);
  if (!out.valid) filtered_.reset();
  return out;
}

void EdgeTracker::filter(EdgeEstimate& out, const EdgeFit& fit, const data::Pose2& robot, double stamp,
                         control::Side side) {
  const StateFilterConfig& c = config_.filter;
  // Without odometry (accumulate off) the poses say nothing about motion.
  if (!(c.length > 0.0) || !config_.accumulate) return;
  if (filtered_ && side == filtered_->side) {
    const Filtered& prev = *filtered_;
    const control::FrenetState before = fit.curve.project({prev.pose.x, prev.pose.y, prev.pose.yaw}).state;
    const double dy = prev.state.y - before.y;
    const double dtheta = std::remainder(prev.state.theta - before.theta, 2.0 * M_PI);
    if (std::abs(dy) < c.max_jump && std::abs(dtheta) < c.max_turn) {
      // By travel, and by time: a standing robot's state still follows its scans.
      const double travel = std::hypot(robot.x - prev.pose.x, robot.y - prev.pose.y);
      const double w = std::exp(-std::max(travel / c.length, (stamp - prev.stamp) / c.time));
      out.state.y += w * dy;
      out.state.theta = std::remainder(out.state.theta + w * dtheta, 2.0 * M_PI);
      out.state.curvature += w * (prev.state.curvature - before.curvature);
    }
  }
  filtered_ = Filtered{out.state, robot, stamp, side};
}

EdgeEstimate EdgeTracker::estimate(const ScanInput& in) {
  EdgeEstimate out;
  out.stamp = in.stamp;
  auto clock = Clock::now();
  const auto start = clock;
  if (!in.points || !std::isfinite(in.stamp) || !finite(in.base_in_odom)) {
    out.status = "invalid input (no scan, or a non-finite stamp or pose)";
    return out;
  }
  if (has_last_ && !(in.stamp > last_stamp_)) {
    out.status = "time went backwards: scan ignored";
    return out;
  }
  const data::Pose3& base = in.base_in_odom;
  std::string note;
  if (has_last_ && std::hypot(base.x - last_pose_.x, base.y - last_pose_.y) > config_.max_pose_jump) {
    reset();
    note = "pose jump: map reset; ";
  }
  has_last_ = true;
  last_stamp_ = in.stamp;
  last_pose_ = base;
  const data::Pose2 robot{base.x, base.y, base.yaw};

  // Scan -> base (ground removal happens there: z is up) -> odom.
  const Eigen::Isometry3d t_bs = sensor_in_base_.isometry();
  const Eigen::Isometry3d t_ob = base.isometry();
  const Eigen::Matrix3f r_bs = t_bs.linear().cast<float>();
  const Eigen::Vector3f o_bs = t_bs.translation().cast<float>();
  // Region of interest, applied before insertion (rays to what is never used
  // cost the most): the stretch the selection searches, both sides, up to
  // the followed structure and a margin beyond it. The base frame's x, y are
  // the robot frame's, so the test needs no transform.
  const SelectionConfig& sel = config_.selection;
  const double half_width = std::abs(in.y_d) + sel.lateral_margin + config_.roi_extra_width;
  auto in_box = [&](double x, double y) {
    return x >= -sel.behind - 1.0 && x <= sel.ahead + 1.0 && std::abs(y) <= half_width;
  };
  std::vector<Eigen::Vector3f> pts, outside;
  pts.reserve(in.points->size());
  for (const auto& p : *in.points) {
    if (p.allFinite()) pts.push_back(r_bs * p + o_bs);
  }
  out.times.transform = ms_since(clock);
  // The ground plane from the whole scan (the ROI alone, a narrow strip
  // under canopies, measured worse on foliage-3d and slope-3d); only the
  // height band goes on, which also keeps rays to far ground out of the
  // free-space clearing below.
  if (sensor_3d_) pts = remove_ground(pts, config_.ground).kept;
  std::size_t kept = 0;
  for (const auto& q : pts) {
    if (in_box(q.x(), q.y())) {
      pts[kept++] = q;
    } else {
      outside.push_back(q);
    }
  }
  pts.resize(kept);
  out.times.ground = ms_since(clock);
  thin_directions(outside, o_bs, sensor_3d_ ? config_.clear_angle_3d : config_.clear_angle_2d);
  const Eigen::Matrix3f r_ob = t_ob.linear().cast<float>();
  const Eigen::Vector3f o_ob = t_ob.translation().cast<float>();
  for (auto& p : pts) p = r_ob * p + o_ob;
  for (auto& p : outside) p = r_ob * p + o_ob;
  auto in_roi = [&](double x, double y) {
    const Eigen::Vector2d r = to_robot({x, y}, robot);
    return in_box(r.x(), r.y());
  };
  if (sensor_3d_) thin(pts, config_.map.resolution);
  const Eigen::Vector3d origin = t_ob * t_bs.translation();

  // Cluster on one point per voxel (cheap), fit models on the raw points of
  // each cluster's voxels (a circle on a 10 cm trunk needs them).
  std::vector<Eigen::Vector2d> xy;                    // what is clustered
  std::vector<std::vector<Eigen::Vector2d>> members;  // raw points behind each xy
  std::vector<std::vector<double>> member_z;          // their heights, for canopy slices (3D)
  const bool heights = sensor_3d_ && config_.model.canopy_slice_3d > 0.0;
  const Eigen::Vector3d robot_xyz(base.x, base.y, base.z);
  if (config_.accumulate) {
    map_.insert(pts, origin);
    map_.clear_along(outside, origin, config_.clear_range);
    // Voxels of one vertical column become one point: clustering is 2D.
    std::unordered_map<std::int64_t, std::size_t> column;
    const double inv = 1.0 / std::max(config_.map.resolution, config_.cluster.cell);
    std::vector<double> weight;
    for (const auto& v : map_.occupied_voxels(robot_xyz, config_.roi_radius)) {
      if (!in_roi(v.mean.x(), v.mean.y())) continue;
      const auto [it, fresh] = column.emplace(cell_key(v.mean.x(), v.mean.y(), inv), xy.size());
      if (fresh) {
        xy.emplace_back(v.mean.x(), v.mean.y());
        members.emplace_back();
        member_z.emplace_back();
        weight.push_back(1.0);
      } else {
        const std::size_t k = it->second;
        weight[k] += 1.0;
        xy[k] += (Eigen::Vector2d(v.mean.x(), v.mean.y()) - xy[k]) / weight[k];
      }
      auto& raw = members[it->second];
      for (const auto& p : v.raw) raw.emplace_back(p.x(), p.y());
      if (heights) {
        auto& z = member_z[it->second];
        for (const auto& p : v.raw) z.push_back(p.z());
      }
    }
  } else {
    for (const auto& p : pts) {
      const Eigen::Vector2d q(p.x(), p.y());
      xy.push_back(q);
      members.push_back({q});
      if (heights) member_z.push_back({static_cast<double>(p.z())});
    }
  }
  out.times.map = ms_since(clock);

  std::vector<int> support(members.size());
  for (std::size_t i = 0; i < members.size(); ++i) support[i] = static_cast<int>(members[i].size());
  const auto clusters = euclidean_clusters(xy, config_.cluster, &support);
  out.times.cluster = ms_since(clock);
  std::vector<StructureModel> models;
  std::vector<Eigen::Vector2d> cluster_pts;
  std::vector<double> cluster_z;
  for (const auto& idx : clusters) {
    cluster_pts.clear();
    cluster_z.clear();
    for (int i : idx) {
      const auto& m = members[static_cast<std::size_t>(i)];
      cluster_pts.insert(cluster_pts.end(), m.begin(), m.end());
      if (heights) {
        const auto& z = member_z[static_cast<std::size_t>(i)];
        cluster_z.insert(cluster_z.end(), z.begin(), z.end());
      }
    }
    // RANSAC cost grows with the points; a few hundred describe a trunk.
    const auto max_model =
        static_cast<std::size_t>(std::max(3, sensor_3d_ ? config_.model_max_points_3d : config_.model_max_points));
    if (cluster_pts.size() > max_model) {
      const double stride = static_cast<double>(cluster_pts.size()) / static_cast<double>(max_model);
      for (std::size_t k = 0; k < max_model; ++k) {
        const auto from = static_cast<std::size_t>(static_cast<double>(k) * stride);
        cluster_pts[k] = cluster_pts[from];
        if (heights) cluster_z[k] = cluster_z[from];
      }
      cluster_pts.resize(max_model);
      if (heights) cluster_z.resize(max_model);
    }
    // Segments across the travel direction are the selection's business
    // (a corner may continue the structure, a branch may not).
    for (StructureModel& m : fit_structures(cluster_pts, origin.head<2>(), config_.model,
                                            heights ? &cluster_z : nullptr)) {
      models.push_back(std::move(m));
    }
  }
  std::vector<Eigen::Vector2d> candidates;
  for (const auto& m : models) candidates.insert(candidates.end(), m.edge_points.begin(), m.edge_points.end());
  out.map_points = std::move(xy);
  out.times.model = ms_since(clock);

  bool short_retry = false;
  out.edge_points = select(models, robot, in.side, in.y_d, short_retry);
  for (int g = 1; g <= config_.selection.seed_fallback_groups &&
                  static_cast<int>(out.edge_points.size()) < config_.validity.min_points;
       ++g) {
    bool retry = false;
    auto further = select(models, robot, in.side, in.y_d, retry, g);
    if (further.empty()) break;  // no group that far out
    if (further.size() > out.edge_points.size()) {
      out.edge_points = std::move(further);
      short_retry = retry;
    }
  }
  out.candidates = std::move(candidates);
  out.times.select = ms_since(clock);
  if (static_cast<int>(out.edge_points.size()) < config_.validity.min_points) {
    tracking_ = false;
    out.status = note + "no structure found on the " + control::to_string(in.side);
    out.times.total = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return out;
  }
  if (config_.validity.consensus_threshold > 0.0) {
    // While tracking, a quadratic that puts the row beside the robot further
    // than the gate from the previous Γ, or turns it by more than the
    // angle, is a weed's, not the row's.
    const ValidityConfig& v = config_.validity;
    const Eigen::Vector2d here(robot.x, robot.y);
    consensus_travel_ += (here - consensus_xy_).norm();
    consensus_xy_ = here;
    ++consensus_scans_;
    std::optional<ConsensusPrior> prior;
    const bool same_side = (last_y_ > 0.0) == (in.side == control::Side::Right);
    if (tracking_ && same_side && (v.consensus_prior_gate > 0.0 || v.consensus_prior_angle > 0.0)) {
      const auto foot = last_curve_.project({robot.x, robot.y, robot.yaw});
      if (foot.inside) {
        prior = ConsensusPrior{to_robot(foot.foot, robot),
                               last_curve_.heading(foot.state.s) - robot.yaw,
                               v.consensus_prior_gate,
                               v.consensus_prior_angle,
                               v.consensus_jump,
                               jump_hold_allowed(in.stamp),
                               v.min_points};
      }
    }
    if (!prior) track_.since.reset();  // this scan's Γ starts a new track
    Consensus consensus = quadratic_consensus(out.edge_points, robot,
                                              {v.consensus_threshold, v.consensus_threshold_growth},
                                              consensus_curvature_limit(), v.consensus_length,
                                              v.consensus_tie_votes, prior ? &*prior : nullptr);
    const Jump jump = consensus.jump;
    const Span now{in.stamp, consensus_travel_, consensus_scans_};
    if (jump == Jump::None || jump == Jump::Taken) jump_.since.reset();
    if (jump == Jump::Held && !jump_.since) jump_ = now;
    if (jump == Jump::Taken || !track_.since) track_ = now;
    // Without a majority the points go to the fit, but not those a row
    // cannot have moved to since the previous scan.
    if (prior && jump == Jump::None && !consensus.gated && v.consensus_fallback_gate > 0.0)
      consensus.points = near_curve(std::move(consensus.points), last_curve_,
                                    v.consensus_fallback_gate, v.min_points);
    if (static_cast<int>(consensus.points.size()) >= config_.validity.min_points)
      out.edge_points = std::move(consensus.points);
  }
  EdgeFit f = fit(out.edge_points, robot);
  // Robust refit: points far off the first fit (a weed, a branch tip, the
  // near face of a canopy) are dropped, by a MAD-scaled threshold.
  for (int pass = 0; pass < 2 && f.valid; ++pass) {
    std::vector<double> res;
    res.reserve(out.edge_points.size());
    for (const auto& p : out.edge_points) res.push_back(std::abs(f.curve.project({p.x(), p.y(), 0.0}).state.y));
    std::vector<double> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    const double mad = 1.4826 * sorted[sorted.size() / 2];
    const double limit = std::max(config_.validity.outlier_min, 3.0 * mad);
    std::vector<Eigen::Vector2d> inliers;
    for (std::size_t k = 0; k < res.size(); ++k) {
      if (res[k] <= limit) inliers.push_back(out.edge_points[k]);
    }
    if (inliers.size() == out.edge_points.size() ||
        static_cast<int>(inliers.size()) < config_.validity.min_points) {
      break;
    }
    out.edge_points = std::move(inliers);
    f = fit(out.edge_points, robot);
  }
  out.times.fit = ms_since(clock);
  if (!f.valid || f.rms_residual > config_.validity.max_rms) {
    tracking_ = false;
    out.status = note + (f.valid ? "edge fit residual too large" : "edge fit failed: " + f.reason);
    out.times.total = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return out;
  }
  out.curve = f.curve;
  out.has_curve = true;
  const auto proj = f.curve.project({robot.x, robot.y, robot.yaw});
  // A curve no row has is not kept as the previous Γ either: the next scan
  // would gate its candidates and its consensus around it.
  const char* implausible =
      detail::implausible_edge(proj.state, in.side, config_.validity.max_curvature);
  tracking_ = !implausible;
  if (!implausible) last_curve_ = f.curve;

  std::vector<double> along;
  along.reserve(out.edge_points.size());
  for (const auto& p : out.edge_points)
    along.push_back(f.curve.project({p.x(), p.y(), 0.0}).state.s);
  std::sort(along.begin(), along.end());
  // No points: both NaN, and the tests below call the scan invalid.
  const double s_first = along.empty() ? std::numeric_limits<double>::quiet_NaN() : along.front();
  const double s_last = detail::structure_end(along, config_.validity.end_step_tolerance);
  const double s = along_extended(f.curve, proj, {robot.x, robot.y});
  // s continues across scans although each Γ has its own origin; not
  // through a Γ that is not the structure (the next valid scan measures
  // from the last pose such a curve did not move).
  if (!implausible) {
    if (has_s_) {
      const double prev = along_extended(
          f.curve, f.curve.project({last_xy_.x(), last_xy_.y(), robot.yaw}), last_xy_);
      s_out_ += s - prev;
    } else {
      s_out_ = 0.0;
      has_s_ = true;
    }
    last_xy_ = {robot.x, robot.y};
  }
  if (implausible) {
    out.status = note + implausible;
  } else if (!(s <= s_last + config_.validity.front_margin)) {
    out.status = note + "past the end of the structure";
  } else if (!(s >= s_first - back_limit(config_.validity, along.back() - s_first))) {
    out.status = note + "structure not reached yet";
  } else {
    out.valid = true;
    // The two-point retry stays allowed until a valid scan's chain did
    // without it (the robot has driven on, the next trunks are in view).
    if (!short_retry) acquired_ = true;
    out.state = proj.state;
    filter(out, f, robot, in.stamp, in.side);
    out.state.s = s_out_;
    last_y_ = out.state.y;
    out.status = note + "ok";
    const auto n = static_cast<double>(out.edge_points.size());
    const double spread = config_.fit.noise_sigma > 0 ? f.rms_residual / (3.0 * config_.fit.noise_sigma) : 0.0;
    out.confidence = std::min(1.0, n / 8.0) * std::exp(-spread * spread);
  }
  out.times.total = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return out;
}

}  // namespace edgetrack::perception
