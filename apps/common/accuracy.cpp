#include "accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "edgetrack/control/laws.hpp"

namespace edgetrack::apps {

std::vector<double> travel_distance(const data::Dataset& d) {
  const auto& poses = d.truth_poses.size() == d.poses.size() ? d.truth_poses : d.poses;
  std::vector<double> out(poses.size(), 0.0);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    out[i] = out[i - 1] + std::hypot(poses[i].pose.x - poses[i - 1].pose.x, poses[i].pose.y - poses[i - 1].pose.y);
  }
  return out;
}

Score score(const std::vector<perception::EdgeEstimate>& est, const std::vector<data::GroundTruthRow>& truth,
            const std::vector<double>& travel, double skip) {
  Score s;
  double sy = 0.0, st = 0.0, sc = 0.0;
  const std::size_t n = std::min({est.size(), truth.size(), travel.size()});
  for (std::size_t i = 0; i < n; ++i) {
    if (travel[i] < skip || !truth[i].state) continue;
    ++s.scored;
    if (!est[i].valid) continue;
    ++s.valid;
    const auto& t = *truth[i].state;
    const auto& e = est[i].state;
    const double ey = e.y - t.y;
    const double et = control::wrap_angle(e.theta - t.theta);
    const double ec = e.curvature - t.curvature;
    sy += ey * ey;
    st += et * et;
    sc += ec * ec;
    s.max_y = std::max(s.max_y, std::abs(ey));
  }
  std::vector<bool> has_truth(n), valid(n);
  for (std::size_t i = 0; i < n; ++i) {
    has_truth[i] = truth[i].state.has_value();
    valid[i] = est[i].valid;
  }
  s.row_end = row_end_validity(has_truth, valid, travel);
  if (s.scored) s.valid_fraction = static_cast<double>(s.valid) / static_cast<double>(s.scored);
  if (s.valid) {
    const double v = static_cast<double>(s.valid);
    s.rms_y = std::sqrt(sy / v);
    s.rms_theta = std::sqrt(st / v);
    s.rms_curvature = std::sqrt(sc / v);
  }
  return s;
}

RowEndValidity row_end_validity(const std::vector<bool>& has_truth, const std::vector<bool>& valid,
                                const std::vector<double>& travel) {
  RowEndValidity out;
  const std::size_t n = std::min({has_truth.size(), valid.size(), travel.size()});
  std::size_t last = n;  // the truth's last scan with a structure
  for (std::size_t i = n; i-- > 0;) {
    if (has_truth[i]) {
      last = i;
      break;
    }
  }
  if (last == n || travel[n - 1] - travel[last] < kRowEndRun) return out;
  out.found = true;
  for (std::size_t i = last + 1; i < n; ++i) {
    if (valid[i]) out.valid_past_end = travel[i] - travel[last];
  }
  out.valid_at_data_end = valid[n - 1];
  return out;
}

std::string format_past_end(const RowEndValidity& r) {
  if (!r.found) return "—";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%.2f", r.valid_at_data_end ? ">" : "", r.valid_past_end);
  return buf;
}

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const double pos = q * static_cast<double>(v.size() - 1);
    const auto i = static_cast<std::size_t>(pos);
    const double f = pos - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
  };
  p.median = at(0.5);
  p.p95 = at(0.95);
  p.p99 = at(0.99);
  return p;
}

}  // namespace edgetrack::apps
