// fuzz_graph_diff.cpp: differential target. A random small map (decoded from the input) gets its
// tangent graph both from the fast build and from the all-pairs reference; the two must be equal.
// Then a query on it: every answer must pass verify_answer, and when the map is small enough to
// enumerate, the best-first search must return exactly the K shortest classes.
//
// Input: start x, start y, goal x, goal y, K, flags; then the map (fuzz_common.hpp small_grid).
#include <algorithm>
#include <cmath>

#include "enumerate.hpp"
#include "fuzz_common.hpp"
#include "reference.hpp"
#include "taut/search.hpp"
#include "taut/tangent_graph.hpp"
#include "taut/verify.hpp"

namespace {

using namespace taut;

bool tied(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::max(a, b));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::Bytes in(data, size);
  const uint8_t sx = in.byte(), sy = in.byte(), gx = in.byte(), gy = in.byte();
  const int k = 1 + in.byte() % 12;
  const uint8_t flags = in.byte();
  const Grid grid = fuzz::small_grid(in, 10);

  const TangentGraph fast = TangentGraph::build(grid, {1u + (flags & 1)});
  const TangentGraph ref = test::build_reference(grid);
  fuzz::require(fast.node_count() == ref.node_count(), "node counts differ");
  fuzz::require(test::edge_list(fast) == test::edge_list(ref), "edge lists differ");

  Cell s{sx % grid.width(), sy % grid.height()}, g{gx % grid.width(), gy % grid.height()};
  if (!fuzz::free_cell(grid, s) || !fuzz::free_cell(grid, g)) return 0;
  QueryOptions o;
  o.k = k;
  o.search = (flags & 2) ? SearchKind::paper : SearchKind::best;
  o.budget.max_partial_paths = 200'000;
  const QueryResult r = find_paths(fast, s, g, o);
  const VerifyReport v = verify_answer(grid, s, g, r.paths);
  if (!v.ok()) fuzz::fail("answer fails verify_answer: " + v.problems.front());
  fuzz::require(r.paths.size() <= size_t(k), "more paths than K");
  fuzz::require(r.reachable || r.paths.empty(), "paths to an unreachable goal");
  if (r.status == Status::memory_limit) return 0;

  const test::Enumeration e = test::enumerate_taut_paths(grid, s, g, 2000);
  if (!e.complete) return 0;
  const size_t want = std::min(size_t(k), e.paths.size());
  fuzz::require(r.paths.size() == want, "found " + std::to_string(r.paths.size()) + " paths, " +
                                            std::to_string(want) + " classes exist within K");
  fuzz::require(r.status == (size_t(k) > e.paths.size() ? Status::exhausted : Status::k_reached),
                "wrong status");
  if (o.search == SearchKind::best)
    for (size_t i = 0; i < r.paths.size(); ++i)
      fuzz::require(
          tied(r.paths[i].length, e.paths[i].length),
          "rank " + std::to_string(i) + " is not the " + std::to_string(i) + "-th shortest class");
  return 0;
}
