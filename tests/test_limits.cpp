// test_limits.cpp: the budgets of a query hold. The cap on partial paths bounds what the search
// stores (and so its memory), and a time limit stops it within a bounded number of steps once
// it has passed. Never asserted: how much was found, or how fast the machine is.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>

#include "reference.hpp"
#include "taut/io/movingai.hpp"
#include "taut/search.hpp"
#include "taut/tangent_graph.hpp"

namespace taut {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_UNDEFINED__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

const TangentGraph& berlin() {
  static const TangentGraph g = TangentGraph::build(
      io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/Berlin_1_256.map"));
  return g;
}

size_t max_out_degree(const TangentGraph& g) {
  size_t d = 0;
  for (NodeId u = 0; u < g.node_count(); ++u)
    d = std::max<size_t>(d, g.end_edge(u) - g.first_edge(u));
  return d;
}

long max_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

const Cell kStart{59, 72}, kGoal{109, 214};  // the query of docs/cli.md

// The search checks the cap before each expansion, so it stores at most the cap, plus what one
// expansion adds (an out-degree and the goal), plus the start's first segments.
TEST(Limits, PartialPathCapHolds) {
  const TangentGraph& g = berlin();
  for (SearchKind kind : {SearchKind::best, SearchKind::paper})
    for (size_t cap : {1u, 100u, 5000u, 200000u}) {
      QueryOptions o;
      o.k = 1'000'000;
      o.search = kind;
      o.budget.max_partial_paths = cap;
      const QueryResult r = find_paths(g, kStart, kGoal, o);
      const std::string what = std::string(to_string(kind)) + " cap " + std::to_string(cap);
      EXPECT_EQ(r.status, Status::memory_limit) << what;
      const size_t slack = max_out_degree(g) + 1 + r.stats.start_neighbours + 1;
      EXPECT_LE(r.stats.peak_partial_paths, cap + slack) << what;
      EXPECT_LE(r.paths.size(), r.stats.peak_partial_paths) << what;
    }
}

// Memory follows the cap, not K: with a cap of a million partial paths the process grows by at
// most ~150 bytes per partial path (the arena entry is 40 bytes, a queue entry 16, both in
// vectors that may have doubled), plus 64 MB for everything else.
TEST(Limits, ResidentMemoryFollowsTheCap) {
  const TangentGraph& g = berlin();
  const long before_kb = max_rss_kb();
  QueryOptions o;
  o.k = 100'000'000;
  o.budget.max_partial_paths = 1'000'000;
  const QueryResult r = find_paths(g, kStart, kGoal, o);
  const long grown_kb = max_rss_kb() - before_kb;
  EXPECT_EQ(r.status, Status::memory_limit);
  // ASan keeps freed blocks in a quarantine (256 MB by default) and pads every block.
  const long bound_kb =
      long(o.budget.max_partial_paths * 150 / 1024) + (kSanitized ? 640 : 64) * 1024;
  EXPECT_LE(grown_kb, bound_kb) << "peak partial paths " << r.stats.peak_partial_paths;
  RecordProperty("rss_growth_kb", int(grown_kb));
}

// A query stops within a bounded amount of work once its time limit has passed, counted in
// calls of its iteration constraint, not in milliseconds: the first call waits until the limit
// has certainly passed (the query's clock started before it), and from then on the search reads
// the clock at most 32 polls later (one poll a partial path taken; each expansion calls the
// constraint at most once per successor and for the goal). The start's first segments are all
// made before the first poll. Deterministic on any machine, loaded or sanitized.
TEST(Limits, TimeLimitHolds) {
  using Clock = std::chrono::steady_clock;
  const TangentGraph& g = berlin();
  for (SearchKind kind : {SearchKind::best, SearchKind::paper}) {
    QueryOptions o;
    o.k = 100'000'000;
    o.search = kind;
    o.budget.time_limit_ms = 1;
    o.budget.max_partial_paths = size_t(1) << 31;
    size_t calls = 0;
    o.constraints.partial = [&](const std::vector<Point>&, double) {
      if (calls++ == 0) {
        const auto first = Clock::now();
        while (Clock::now() - first <= std::chrono::milliseconds(2)) {
        }
      }
      return true;
    };
    const QueryResult r = find_paths(g, kStart, kGoal, o);
    EXPECT_EQ(r.status, Status::time_limit) << to_string(kind);
    const size_t bound = r.stats.start_neighbours + 33 * (max_out_degree(g) + 2);
    EXPECT_LE(calls, bound) << to_string(kind) << ": " << r.stats.expansions << " expansions";
    RecordProperty(std::string("calls_after_limit_") + std::string(to_string(kind)), int(calls));
  }
}

// On a big dense graph the exact heuristic (a backward search over every directed edge) can take
// longer than a short limit: it once took 126 ms here (76 thousand nodes, 2.9 million edges)
// against a limit of 5 ms, and allocating its values once overran it too. The limit covers it:
// with a limit of a nanosecond, passed before the search first reads the clock, the backward
// search stops within 32 polls (one queue entry each, settling at most an out-degree of edges),
// where the whole heuristic settles far more. With a length bound the heuristic runs whole in
// the connection of start and goal; without, it advances during the search. Counted in settled
// edges, not milliseconds.
TEST(Limits, TimeLimitCoversTheHeuristic) {
  Grid grid = test::random_grid(512, 512, 0.1, 7);
  grid.set_blocked(0, 0, false);
  grid.set_blocked(511, 511, false);
  const TangentGraph g = TangentGraph::build(grid);
  const uint64_t bound = 33 * uint64_t(max_out_degree(g));
  QueryOptions whole;
  whole.k = 1;
  whole.constraints.max_length_ratio = 1.5;
  const QueryResult full = find_paths(g, {0, 0}, {511, 511}, whole);
  ASSERT_TRUE(full.reachable);
  EXPECT_GT(full.stats.heuristic_steps, 100 * bound) << "the whole heuristic is not long here";
  for (SearchKind kind : {SearchKind::best, SearchKind::paper})
    for (const double ratio : {0.0, 1.5}) {
      if (kind == SearchKind::paper && ratio == 0) continue;  // no heuristic
      QueryOptions o;
      o.k = 100'000'000;
      o.search = kind;
      o.constraints.max_length_ratio = ratio;
      o.unlimited_k = ratio > 0;
      o.budget.time_limit_ms = 1e-6;
      const QueryResult r = find_paths(g, {0, 0}, {511, 511}, o);
      const std::string what = std::string(to_string(kind)) + " ratio " + std::to_string(ratio);
      EXPECT_EQ(r.status, Status::time_limit) << what;
      EXPECT_LE(r.stats.heuristic_steps, bound) << what;
      RecordProperty(
          "heuristic_steps_" + std::string(to_string(kind)) + (ratio > 0 ? "_bounded" : ""),
          int(r.stats.heuristic_steps));
    }
  RecordProperty("heuristic_steps_whole", int(full.stats.heuristic_steps));
  RecordProperty("heuristic_steps_bound", int(bound));
}

}  // namespace
}  // namespace taut
