// Trajectory graph generation; docs/model.md (Modelling decisions, "Trajectory graph").
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/scenario/scenario.hpp"

namespace uavnav::scenario {
namespace {

constexpr int kMaxGraphTries = 500;              // whole-graph redraws
constexpr int kMaxPointAttemptsPerPoint = 2000;  // rejection-sampling draws per point
constexpr int kMaxPlacementFailures = 20;        // graph draws whose points could not be placed

double distance_m(const Point& a, const Point& b) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
}

// Disjoint-set forest for the connecting pass.
class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent_[std::max(a, b)] = std::min(a, b);
    return true;
  }

 private:
  std::vector<int> parent_;
};

struct Candidate {
  double length_m;
  int a;
  int b;
};

// Places points; false when rejection sampling runs out of attempts.
// Each point is uniform in the area subject to: >= min_separation_m from every placed point,
// and within one slot's flight of some placed point (of b itself for the first num_uavs), so
// that a connected graph in which b has num_uavs links exists for the linking pass to find.
bool place_points(const Config& config, Rng& rng, std::vector<Point>& points) {
  const auto& sc = config.scenario;
  const double max_link_m = config.propulsion.max_speed_mps * sc.slot_s;
  points.clear();
  points.push_back({sc.area_m / 2.0, sc.area_m / 2.0});  // b at the centre
  for (int p = 1; p < sc.num_points; ++p) {
    bool placed = false;
    for (int attempt = 0; attempt < kMaxPointAttemptsPerPoint && !placed; ++attempt) {
      const Point cand{rng.uniform(0.0, sc.area_m), rng.uniform(0.0, sc.area_m)};
      bool separated = true, reachable = false;
      for (size_t q = 0; q < points.size() && separated; ++q) {
        const double d = distance_m(cand, points[q]);
        separated = d >= sc.min_separation_m;
        if (d <= max_link_m && (p > sc.num_uavs || q == kBsPoint)) reachable = true;
      }
      placed = separated && reachable;
      if (placed) points.push_back(cand);
    }
    if (!placed) return false;
  }
  return true;
}

class GraphBuilder {
 public:
  GraphBuilder(const std::vector<Point>& points, int max_degree, double max_link_m)
      : points_(points),
        n_(static_cast<int>(points.size())),
        max_degree_(max_degree),
        max_link_m_(max_link_m),
        linked_(static_cast<size_t>(n_) * n_, 0),
        degree_(n_, 0) {}

  bool can_link(int a, int b) const {
    return a != b && !linked_[a * n_ + b] && degree_[a] < max_degree_ && degree_[b] < max_degree_ &&
           distance_m(points_[a], points_[b]) <= max_link_m_;
  }
  void link(int a, int b) {
    linked_[a * n_ + b] = linked_[b * n_ + a] = 1;
    ++degree_[a];
    ++degree_[b];
  }
  int degree(int p) const { return degree_[p]; }
  bool linked(int a, int b) const { return linked_[a * n_ + b] != 0; }

  // Points other than p by increasing distance (ties: lower index first).
  std::vector<int> by_distance(int p) const {
    std::vector<int> order;
    for (int q = 0; q < n_; ++q)
      if (q != p) order.push_back(q);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return distance_m(points_[p], points_[a]) < distance_m(points_[p], points_[b]);
    });
    return order;
  }

  std::vector<std::vector<Link>> adjacency() const {
    std::vector<std::vector<Link>> adj(n_);
    for (int a = 0; a < n_; ++a)
      for (int b = 0; b < n_; ++b)
        if (linked_[a * n_ + b]) adj[a].push_back({b, distance_m(points_[a], points_[b])});
    return adj;
  }

 private:
  const std::vector<Point>& points_;
  int n_;
  int max_degree_;
  double max_link_m_;
  std::vector<std::uint8_t> linked_;
  std::vector<int> degree_;
};

// One attempt at linking placed points; empty adjacency when it fails.
std::vector<std::vector<Link>> link_points(const Config& config, const std::vector<Point>& points) {
  const auto& sc = config.scenario;
  const int n = static_cast<int>(points.size());
  const double max_link_m = config.propulsion.max_speed_mps * sc.slot_s;
  GraphBuilder g(points, sc.max_degree, max_link_m);

  // 1. b first gets its num_uavs nearest feasible links (docs/model.md: b needs >= |U| links).
  for (int q : g.by_distance(kBsPoint)) {
    if (g.degree(kBsPoint) >= sc.num_uavs) break;
    if (g.can_link(kBsPoint, q)) g.link(kBsPoint, q);
  }
  // 2. Each point to its neighbours_per_point nearest points, where feasible.
  for (int p = 0; p < n; ++p) {
    const std::vector<int> order = g.by_distance(p);
    for (int k = 0; k < std::min<int>(sc.neighbours_per_point, static_cast<int>(order.size())); ++k)
      if (g.can_link(p, order[k])) g.link(p, order[k]);
  }
  // 3. Connect the components by the shortest feasible links (Kruskal-like).
  DisjointSets sets(n);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (g.linked(a, b)) sets.unite(a, b);
  std::vector<Candidate> candidates;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const double d = distance_m(points[a], points[b]);
      if (d <= max_link_m) candidates.push_back({d, a, b});
    }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.length_m < y.length_m; });
  for (const Candidate& c : candidates)
    if (sets.find(c.a) != sets.find(c.b) && g.can_link(c.a, c.b)) {
      g.link(c.a, c.b);
      sets.unite(c.a, c.b);
    }
  for (int p = 1; p < n; ++p)
    if (sets.find(p) != sets.find(0)) return {};
  if (g.degree(kBsPoint) < sc.num_uavs) return {};
  return g.adjacency();
}

}  // namespace

double TrajectoryGraph::link_length_m(int a, int b) const {
  for (const Link& l : adjacency[a])
    if (l.to == b) return l.length_m;
  return -1.0;
}

bool TrajectoryGraph::is_connected() const {
  const int n = num_points();
  if (n == 0) return true;
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  int count = 1;
  while (!stack.empty()) {
    const int p = stack.back();
    stack.pop_back();
    for (const Link& l : adjacency[p])
      if (!seen[l.to]) {
        seen[l.to] = 1;
        ++count;
        stack.push_back(l.to);
      }
  }
  return count == n;
}

int TrajectoryGraph::num_links() const {
  int sum = 0;
  for (const auto& adj : adjacency) sum += static_cast<int>(adj.size());
  return sum / 2;
}

std::string check_graph(const TrajectoryGraph& graph, const Config& config) {
  const auto& sc = config.scenario;
  std::ostringstream err;
  const int n = graph.num_points();
  if (n < 2) return "fewer than 2 points";
  if (static_cast<int>(graph.adjacency.size()) != n) return "adjacency size != number of points";
  if (graph.points[kBsPoint].x_m != graph.area_m / 2 ||
      graph.points[kBsPoint].y_m != graph.area_m / 2)
    return "b (point 0) is not at the centre of the area";
  if (graph.num_uavs() != sc.num_uavs) return "uav_altitudes_m.size() != scenario.num_uavs";
  for (double h : graph.uav_altitudes_m)
    if (!(h > 0.0)) return "UAV altitude must be positive";
  const double max_link_m = config.propulsion.max_speed_mps * sc.slot_s;
  for (int p = 0; p < n; ++p) {
    const auto& adj = graph.adjacency[p];
    if (graph.degree(p) > graph.max_degree) {
      err << "point " << p << " has degree " << graph.degree(p) << " > max_degree";
      return err.str();
    }
    for (size_t k = 0; k < adj.size(); ++k) {
      const Link& l = adj[k];
      if (l.to < 0 || l.to >= n || l.to == p) {
        err << "point " << p << " has an invalid link to " << l.to;
        return err.str();
      }
      if (k > 0 && adj[k - 1].to >= l.to) {
        err << "adjacency of point " << p << " is not sorted by neighbour index";
        return err.str();
      }
      if (graph.link_length_m(l.to, p) != l.length_m) {
        err << "link " << p << "-" << l.to << " is not symmetric";
        return err.str();
      }
      const double d = distance_m(graph.points[p], graph.points[l.to]);
      if (std::abs(d - l.length_m) > 1e-6 * std::max(1.0, d)) {
        err << "link " << p << "-" << l.to << " length " << l.length_m << " != distance " << d;
        return err.str();
      }
      if (l.length_m > max_link_m) {
        err << "link " << p << "-" << l.to << " (" << l.length_m
            << " m) is longer than max_speed_mps * slot_s = " << max_link_m << " m";
        return err.str();
      }
    }
  }
  if (!graph.is_connected()) return "graph is not connected";
  if (graph.degree(kBsPoint) < sc.num_uavs) return "b has fewer links than scenario.num_uavs";
  return "";
}

TrajectoryGraph generate_graph(const Config& config, std::uint64_t graph_seed) {
  const auto& sc = config.scenario;
  if (sc.num_points < 2 || sc.num_uavs < 1 || sc.max_degree < 1)
    throw ConfigError(
        "scenario.num_points must be >= 2, scenario.num_uavs and "
        "scenario.max_degree >= 1");
  if (sc.num_uavs > sc.num_points)
    throw ConfigError("scenario.num_uavs (" + std::to_string(sc.num_uavs) +
                      ") must not exceed scenario.num_points (" + std::to_string(sc.num_points) +
                      "): UAVs start at distinct points");
  if (sc.num_uavs > sc.max_degree || sc.num_uavs > sc.num_points - 1)
    throw ConfigError("b needs at least scenario.num_uavs (" + std::to_string(sc.num_uavs) +
                      ") links, but scenario.max_degree is " + std::to_string(sc.max_degree) +
                      " and scenario.num_points is " + std::to_string(sc.num_points));
  TrajectoryGraph graph;
  graph.area_m = sc.area_m;
  graph.max_degree = sc.max_degree;
  int placement_failures = 0;
  for (int attempt = 0; attempt < kMaxGraphTries; ++attempt) {
    Rng rng(derive_seed(graph_seed, Stream::kGraph, static_cast<std::uint64_t>(attempt)));
    if (!place_points(config, rng, graph.points)) {
      // Placement is far more often infeasible than unlucky: stop early.
      if (++placement_failures >= kMaxPlacementFailures) break;
      continue;
    }
    graph.adjacency = link_points(config, graph.points);
    if (graph.adjacency.empty()) continue;
    graph.uav_altitudes_m.resize(sc.num_uavs);
    for (double& h : graph.uav_altitudes_m)
      h = sc.uav_altitude_max_m > sc.uav_altitude_min_m
              ? rng.uniform(sc.uav_altitude_min_m, sc.uav_altitude_max_m)
              : sc.uav_altitude_min_m;
    return graph;
  }
  std::ostringstream msg;
  msg << "no trajectory graph found in bounded random draws (" << placement_failures
      << " could not place the points): scenario.num_points = " << sc.num_points
      << " in scenario.area_m = " << sc.area_m
      << " with scenario.min_separation_m = " << sc.min_separation_m
      << ", links <= propulsion.max_speed_mps * scenario.slot_s = "
      << config.propulsion.max_speed_mps * sc.slot_s
      << " m, scenario.max_degree = " << sc.max_degree
      << ", b needs scenario.num_uavs = " << sc.num_uavs
      << " links; lower num_points or min_separation_m, or raise area_m, max_degree or the "
         "link length";
  throw ConfigError(msg.str());
}

}  // namespace uavnav::scenario
