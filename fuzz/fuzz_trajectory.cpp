// fuzz_trajectory.cpp: trajectories of the paths of a random small map (decoded from the input),
// with a random clearance, turning radius and spacing. Every trajectory returned must start and
// end at the path's ends, keep the clearance from every occupied square (recomputed here in
// floating point, brute force), step at most the spacing and bend at most 1/RHO; an infeasible
// class has a reason and no samples. Nothing may crash or hang.
//
// Input: start x, start y, goal x, goal y, K, R, RHO, spacing, flags; then the map
// (fuzz_common.hpp small_grid, up to 12 x 12).
#include <algorithm>
#include <cmath>

#include "fuzz_common.hpp"
#include "taut/search.hpp"
#include "taut/tangent_graph.hpp"
#include "taut/trajectory.hpp"

namespace {

using namespace taut;

struct V {
  double x, y;
};

double seg_point(V p, V a, V b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  const double u =
      len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0;
  return std::hypot(p.x - a.x - u * dx, p.y - a.y - u * dy);
}

// Distance from segment ab to the closed square of cell (x, y): 0 when an end is inside or the
// segment crosses an edge, else the least end-to-square and corner-to-segment distance.
double seg_square(V a, V b, int x, int y) {
  auto box = [&](V p) {
    return std::hypot(std::max({x - p.x, 0.0, p.x - x - 1}), std::max({y - p.y, 0.0, p.y - y - 1}));
  };
  if (box(a) == 0 || box(b) == 0) return 0;
  const V c[4] = {
      {double(x), double(y)}, {x + 1.0, double(y)}, {x + 1.0, y + 1.0}, {double(x), y + 1.0}};
  auto o = [](V p, V q, V r) { return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x); };
  for (int i = 0; i < 4; ++i) {
    const V d = c[i], e = c[(i + 1) % 4];
    if ((o(a, b, d) > 0) != (o(a, b, e) > 0) && (o(d, e, a) > 0) != (o(d, e, b) > 0)) return 0;
  }
  double best = std::min(box(a), box(b));
  for (const V& k : c) best = std::min(best, seg_point(k, a, b));
  return best;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::Bytes in(data, size);
  const uint8_t sx = in.byte(), sy = in.byte(), gx = in.byte(), gy = in.byte();
  const int k = 1 + in.byte() % 8;
  TrajectoryOptions o;
  o.clearance = in.byte() / 64.0;
  o.min_turn_radius = in.byte() / 32.0;
  o.sample_spacing = (1 + in.byte()) / 64.0;
  const uint8_t flags = in.byte();
  const Grid grid = fuzz::small_grid(in, 12);

  Cell s{sx % grid.width(), sy % grid.height()}, g{gx % grid.width(), gy % grid.height()};
  if (!fuzz::free_cell(grid, s) || !fuzz::free_cell(grid, g)) return 0;
  const TangentGraph graph = TangentGraph::build(grid);
  QueryOptions q;
  q.k = k;
  q.budget.max_partial_paths = 200'000;
  const QueryResult r = find_paths(graph, s, g, q);
  const TrajectoryPlanner planner(grid);
  const std::vector<Trajectory> ts = planner.plan_all(r.paths, o, 1 + (flags & 1));
  fuzz::require(ts.size() == r.paths.size(), "one trajectory per path");
  for (size_t i = 0; i < ts.size(); ++i) {
    const Trajectory& t = ts[i];
    const Path& p = r.paths[i];
    if (!t.feasible()) {
      fuzz::require(t.samples.empty() && !t.detail.empty(), "an infeasible class says why");
      continue;
    }
    fuzz::require(!t.samples.empty(), "a trajectory has samples");
    const TrajectorySample& a = t.samples.front();
    const TrajectorySample& b = t.samples.back();
    fuzz::require(a.x == p.points.front().x / 2.0 && a.y == p.points.front().y / 2.0 &&
                      b.x == p.points.back().x / 2.0 && b.y == p.points.back().y / 2.0,
                  "a trajectory runs from the start's centre to the goal's");
    for (size_t j = 0; j < t.samples.size(); ++j) {
      const TrajectorySample& u = t.samples[j];
      const TrajectorySample& v = t.samples[j + 1 < t.samples.size() ? j + 1 : j];
      const V pu{u.x, u.y}, pv{v.x, v.y};
      fuzz::require(
          std::min({u.x, u.y, grid.width() - u.x, grid.height() - u.y}) >= o.clearance - 1e-9,
          "a sample keeps the clearance from the map's edge");
      // A chord is at most its arc; rounding each coordinate to 2^-20 adds up to 2^-20 * sqrt(2).
      fuzz::require(std::hypot(v.x - u.x, v.y - u.y) <= o.sample_spacing + 2e-6,
                    "samples are at most the spacing apart");
      fuzz::require(
          o.min_turn_radius == 0 || std::abs(u.curvature) <= (1 + 1e-12) / o.min_turn_radius,
          "curvature at most 1 / RHO");
      for (int y = 0; y < grid.height(); ++y)
        for (int x = 0; x < grid.width(); ++x)
          if (grid.blocked(x, y))
            fuzz::require(seg_square(pu, pv, x, y) >= o.clearance - 1e-9,
                          "a sample segment keeps the clearance from every occupied square");
    }
  }
  return 0;
}
