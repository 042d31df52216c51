// Point ordering by the longest path of a Euclidean MST over grid nodes.
#include "ordering.hpp"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/linear_least_squares_fitting_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>

namespace edgetrack::perception::detail {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;

struct Node {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  int count = 0;
};

// Grid nodes: dense points (walls, hedges) collapse to one mean per cell, so
// the MST is O(length / cell) nodes however dense the scan; sparse trunk
// centres stay one node each.
std::vector<Node> grid_nodes(const std::vector<Eigen::Vector2d>& points, double cell,
                             std::vector<int>* node_of_point) {
  const std::size_t n = points.size();
  std::vector<std::pair<std::int64_t, std::int64_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    key[i] = {static_cast<std::int64_t>(std::floor(points[i].x() / cell)),
              static_cast<std::int64_t>(std::floor(points[i].y() / cell))};
  }
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  std::vector<Node> nodes;
  node_of_point->assign(n, -1);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = idx[k];
    if (k == 0 || key[i] != key[idx[k - 1]]) nodes.push_back({});
    nodes.back().centre += points[i];
    nodes.back().count += 1;
    (*node_of_point)[i] = static_cast<int>(nodes.size()) - 1;
  }
  for (Node& nd : nodes) nd.centre /= nd.count;
  return nodes;
}

// Prim's algorithm on the complete graph, O(M^2): parent[i] of each node
// (-1 for the root).
std::vector<int> prim_mst(const std::vector<Node>& nodes) {
  const std::size_t m = nodes.size();
  std::vector<int> parent(m, -1);
  std::vector<double> best(m, std::numeric_limits<double>::infinity());
  std::vector<char> done(m, 0);
  best[0] = 0.0;
  for (std::size_t it = 0; it < m; ++it) {
    std::size_t v = m;
    for (std::size_t i = 0; i < m; ++i) {
      if (!done[i] && (v == m || best[i] < best[v])) v = i;
    }
    done[v] = 1;
    for (std::size_t i = 0; i < m; ++i) {
      if (done[i]) continue;
      const double d = (nodes[i].centre - nodes[v].centre).squaredNorm();
      if (d < best[i]) {
        best[i] = d;
        parent[i] = static_cast<int>(v);
      }
    }
  }
  return parent;
}

// Farthest node from `src` along tree edges (weighted), with predecessors.
int farthest(const std::vector<std::vector<std::pair<int, double>>>& adj, int src,
             std::vector<int>* pred) {
  std::vector<double> dist(adj.size(), -1.0);
  pred->assign(adj.size(), -1);
  std::vector<int> stack{src};
  dist[src] = 0.0;
  int far = src;
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    if (dist[v] > dist[far]) far = v;
    for (const auto& [w, len] : adj[v]) {
      if (dist[w] >= 0.0) continue;
      dist[w] = dist[v] + len;
      (*pred)[w] = v;
      stack.push_back(w);
    }
  }
  return far;
}

// A far-row point or a stray return next to the last tree can make the
// longest path end with a long sideways hop. Drop an end node whose hop is
// longer than `min_hop` and turns more than 60 degrees from the least-squares
// line (CGAL) of the path nodes within 4 m before it; the dropped node's
// points are then judged by their residual to the fitted curve.
void prune_end(std::vector<int>* path, const std::vector<Node>& nodes, double min_hop) {
  for (int rep = 0; rep < 2 && path->size() > 3; ++rep) {
    const Eigen::Vector2d end = nodes[path->back()].centre;
    const Eigen::Vector2d prev = nodes[(*path)[path->size() - 2]].centre;
    const Eigen::Vector2d hop = end - prev;
    if (hop.norm() <= min_hop) return;
    std::vector<Kernel::Point_2> pts;
    for (std::size_t k = path->size() - 1; k-- > 0;) {
      const Eigen::Vector2d q = nodes[(*path)[k]].centre;
      if ((q - prev).norm() > 4.0 && pts.size() >= 2) break;
      pts.emplace_back(q.x(), q.y());
    }
    if (pts.size() < 2) return;
    Kernel::Line_2 line;
    Kernel::Point_2 centroid;
    CGAL::linear_least_squares_fitting_2(pts.begin(), pts.end(), line, centroid,
                                         CGAL::Dimension_tag<0>());
    const Kernel::Vector_2 d = line.to_vector();
    const Eigen::Vector2d dir = Eigen::Vector2d(d.x(), d.y()).normalized();
    if (!dir.allFinite()) return;
    if (std::abs(dir.dot(hop.normalized())) >= std::cos(60.0 * M_PI / 180.0)) return;
    path->pop_back();
  }
}

}  // namespace

Ordering order_points(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& travel,
                      double cell, double max_gap, int min_points) {
  Ordering out;
  std::vector<int> node_of_point;
  const std::vector<Node> nodes = grid_nodes(points, cell, &node_of_point);
  const std::size_t m = nodes.size();
  if (m < 2) {
    out.reason = "degenerate: all points within one " + std::to_string(cell) + " m cell";
    return out;
  }
  // MST, then cut the edges longer than max_gap: the components are the
  // single-linkage clusters at max_gap.
  const std::vector<int> parent = prim_mst(nodes);
  std::vector<std::vector<std::pair<int, double>>> adj(m);
  std::vector<int> comp(m, -1);
  for (std::size_t i = 0; i < m; ++i) {
    if (parent[i] < 0) continue;
    const double len = (nodes[i].centre - nodes[parent[i]].centre).norm();
    if (len > max_gap) continue;
    adj[i].push_back({parent[i], len});
    adj[parent[i]].push_back({static_cast<int>(i), len});
  }
  int ncomp = 0;
  for (std::size_t i = 0; i < m; ++i) {
    if (comp[i] >= 0) continue;
    std::vector<int> stack{static_cast<int>(i)};
    comp[i] = ncomp;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (const auto& e : adj[v]) {
        if (comp[e.first] < 0) {
          comp[e.first] = ncomp;
          stack.push_back(e.first);
        }
      }
    }
    ++ncomp;
  }
  // The first component along the travel direction that has enough points:
  // the structure the robot is at, not the next one beyond a wide gap.
  std::vector<int> count(ncomp, 0);
  std::vector<double> start(ncomp, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < m; ++i) {
    count[comp[i]] += nodes[i].count;
    start[comp[i]] = std::min(start[comp[i]], nodes[i].centre.dot(travel));
  }
  int chosen = -1;
  for (int c = 0; c < ncomp; ++c) {
    if (count[c] >= min_points && (chosen < 0 || start[c] < start[chosen])) chosen = c;
  }
  if (chosen < 0) {
    out.reason = "too few points: no group of " + std::to_string(min_points) +
                 " points without a gap wider than max_gap";
    return out;
  }
  int seed = -1;
  for (std::size_t i = 0; i < m && seed < 0; ++i) {
    if (comp[i] == chosen) seed = static_cast<int>(i);
  }
  std::vector<int> pred;
  const int a = farthest(adj, seed, &pred);
  const int b = farthest(adj, a, &pred);
  std::vector<int> path;
  for (int v = b; v >= 0; v = pred[v]) path.push_back(v);  // b ... a
  if (path.size() < 2) {
    out.reason = "degenerate: the points span a single cell";
    return out;
  }
  // Orient along travel by the end tangent (chord over the first/last ~1 m
  // of the path) that is most nearly parallel to travel: the robot is near
  // one end of what it sees, where the edge runs along its heading. The
  // end-to-end chord, or the sum of both ends, flips a row that bends by
  // more than 180 degrees (R = 10 m over 40 m). A U-turn seen from its middle
  // stays ambiguous.
  {
    auto end_tangent = [&](bool at_start) {
      const std::size_t n = path.size();
      const Eigen::Vector2d e0 = nodes[path[at_start ? 0 : n - 1]].centre;
      Eigen::Vector2d e1 = e0;
      for (std::size_t k = 1; k < n; ++k) {
        e1 = nodes[path[at_start ? k : n - 1 - k]].centre;
        if ((e1 - e0).norm() >= 1.0) break;
      }
      const Eigen::Vector2d d = at_start ? Eigen::Vector2d(e1 - e0) : Eigen::Vector2d(e0 - e1);
      return d.norm() > 0.0 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::Zero();
    };
    const double a0 = end_tangent(true).dot(travel), a1 = end_tangent(false).dot(travel);
    if ((std::abs(a0) >= std::abs(a1) ? a0 : a1) < 0.0) {
      std::reverse(path.begin(), path.end());
    }
  }
  const double min_hop = 2.0 * cell;
  prune_end(&path, nodes, min_hop);
  std::reverse(path.begin(), path.end());
  prune_end(&path, nodes, min_hop);
  std::reverse(path.begin(), path.end());

  std::vector<int> on_path(m, -1);
  for (std::size_t k = 0; k < path.size(); ++k) {
    on_path[path[k]] = static_cast<int>(k);
    out.nodes.push_back(nodes[path[k]].centre);
    out.node_w.push_back(nodes[path[k]].count);
    out.node_u.push_back(k == 0 ? 0.0
                                : out.node_u.back() + (out.nodes[k] - out.nodes[k - 1]).norm());
  }
  // Initial parameter of every point: its node's chord parameter (off-path
  // nodes: the closest path segment) plus its offset along that segment.
  std::vector<double> node_u(m, std::numeric_limits<double>::quiet_NaN());
  std::vector<Eigen::Vector2d> node_t(m, Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i < m; ++i) {
    if (comp[i] != chosen) continue;
    if (on_path[i] >= 0) {  // on the path: its own parameter, tangent from its neighbours
      const std::size_t k = static_cast<std::size_t>(on_path[i]);
      const std::size_t k0 = k == 0 ? 0 : k - 1, k1 = std::min(k + 1, out.nodes.size() - 1);
      node_u[i] = out.node_u[k];
      node_t[i] = (out.nodes[k1] - out.nodes[k0]).normalized();
      continue;
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k + 1 < out.nodes.size(); ++k) {
      const Eigen::Vector2d d = out.nodes[k + 1] - out.nodes[k];
      const double len = d.norm();
      const double t = std::clamp((nodes[i].centre - out.nodes[k]).dot(d) / (len * len), 0.0, 1.0);
      const double dist = (nodes[i].centre - out.nodes[k] - t * d).squaredNorm();
      if (dist < best) {
        best = dist;
        node_u[i] = out.node_u[k] + t * len;
        node_t[i] = d / len;
      }
    }
  }
  out.point_u.resize(points.size());
  for (std::size_t j = 0; j < points.size(); ++j) {
    const int i = node_of_point[j];
    out.point_u[j] = node_u[i] + (points[j] - nodes[i].centre).dot(node_t[i]);
  }
  out.ok = true;
  return out;
}

}  // namespace edgetrack::perception::detail
