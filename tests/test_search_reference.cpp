// test_search_reference.cpp: both searches against independent references: the exhaustive
// enumeration of simple taut paths on small maps, the answer verifier and a visibility-graph
// Dijkstra on the bundled maps, and the special cases of a query.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <queue>
#include <random>
#include <set>

#include "enumerate.hpp"
#include "reference.hpp"
#include "taut/homotopy.hpp"
#include "taut/io/movingai.hpp"
#include "taut/search.hpp"
#include "taut/verify.hpp"

namespace taut {
namespace {

constexpr double kTol = 1e-9;

// TAUT_REFERENCE_SCALE=N multiplies the number of random maps and scenario problems (default 1),
// for long sweeps outside the regular test run.
unsigned scale() {
  const char* v = std::getenv("TAUT_REFERENCE_SCALE");
  const int n = v ? std::atoi(v) : 1;
  return n > 0 ? unsigned(n) : 1u;
}
bool tied(double a, double b) {
  return std::abs(a - b) <= kTol * std::max(1.0, std::max(a, b));
}

std::string unit(int64_t v) {
  return (v & 1) ? std::to_string(v / 2) + ".5" : std::to_string(v / 2);
}
std::string show(const Path& p) {
  std::string s = std::to_string(p.length) + " [";
  for (size_t i = 0; i < p.points.size(); ++i)
    s += (i ? " (" : "(") + unit(p.points[i].x) + "," + unit(p.points[i].y) + ")";
  return s + "]";
}
std::string show(const std::vector<Path>& ps, size_t limit = 12) {
  std::string s;
  for (size_t i = 0; i < ps.size() && i < limit; ++i) s += "  " + show(ps[i]) + "\n";
  if (ps.size() > limit) s += "  ... " + std::to_string(ps.size() - limit) + " more\n";
  return s;
}
std::string cell(Cell c) {
  // Appended, not const char* + std::string&& (GCC 12's -Wrestrict false positive).
  std::string s = "(";
  s += std::to_string(c.x);
  s += ',';
  s += std::to_string(c.y);
  s += ')';
  return s;
}
std::string report(const VerifyReport& r) {
  std::string s;
  for (const auto& p : r.problems) s += "  " + p + "\n";
  return s;
}

using Key = std::vector<int64_t>;
Key key(const Path& p) {
  Key k;
  for (const Point& q : p.points) k.insert(k.end(), {q.x, q.y});
  return k;
}

// `got` must be exactly the first got.size() paths of the sorted reference `ref`, up to the order
// among equal lengths and the choice among paths tied at the cut. Returns "" or the differences.
std::string compare_prefix(const std::vector<Path>& got, const std::vector<Path>& ref) {
  std::string err;
  if (got.size() > ref.size()) return "more paths than the reference has\n";
  for (size_t i = 0; i < got.size(); ++i)
    if (!tied(got[i].length, ref[i].length)) {
      err += "rank " + std::to_string(i) + ": length " + std::to_string(got[i].length) +
             ", reference " + std::to_string(ref[i].length) + "\n";
      break;
    }
  if (got.empty()) return err;
  std::map<Key, size_t> in_ref;
  for (size_t i = 0; i < ref.size(); ++i) in_ref.emplace(key(ref[i]), i);
  std::set<Key> in_got;
  for (const Path& p : got) {
    in_got.insert(key(p));
    if (!in_ref.count(key(p))) err += "not a simple taut path of the reference: " + show(p) + "\n";
  }
  const double cut = ref[got.size() - 1].length;
  for (size_t i = 0; i < ref.size() && ref[i].length < cut && !tied(ref[i].length, cut); ++i)
    if (!in_got.count(key(ref[i]))) err += "missing reference path: " + show(ref[i]) + "\n";
  return err;
}

QueryResult query(const TangentGraph& g, Cell s, Cell t, int k, SearchKind kind,
                  size_t max_partial_paths = 20'000'000, uint64_t simple_bound_after = 64,
                  uint64_t bound_after_waiting = 4096, uint64_t vertex_bound_after = 64) {
  QueryOptions o;
  o.k = k;
  o.search = kind;
  o.budget.max_partial_paths = max_partial_paths;
  o.simple_bound_after = simple_bound_after;
  o.bound_after_waiting = bound_after_waiting;
  o.vertex_bound_after = vertex_bound_after;
  return find_paths(g, s, t, o);
}

// On the bundled maps some queries have far more partial paths than classes within reach (room
// maps: K = 20 can need millions). A deterministic cap keeps the tests fast; what the best-first
// search returns before the cap is still the true shortest prefix, so every check holds.
constexpr size_t kBundledCap = 300'000;

// ---------------------------------------------------------------------------------------------
// Small maps against the exhaustive enumeration.

struct Tally {
  size_t cases = 0, skipped = 0, paths = 0;
  size_t bounds = 0;         // simplicity-aware bounds the best-first searches computed
  size_t vertex_bounds = 0;  // of those, searched passing some vertices once at most
};

void check_against_enumeration(const Grid& grid, const TangentGraph& graph, Cell s, Cell g,
                               Tally& tally) {
  const test::Enumeration e = test::enumerate_taut_paths(grid, s, g, 1500);
  if (!e.complete) {
    ++tally.skipped;
    return;
  }
  ++tally.cases;
  tally.paths += e.paths.size();
  const int n = int(e.paths.size());
  const std::string where = "map\n" + io::format_movingai_map(grid) + "start " + cell(s) +
                            " goal " + cell(g) + ", " + std::to_string(n) + " taut paths\n";

  const std::set<int> best_ks = {1, 2, n / 2, n - 1, n, n + 3}, paper_ks = {2, n / 2, n + 3};
  // best with the simplicity-aware bound from the first expansion on (passing vertices once
  // at most from then on too), also for every path that waits for its edge's h, and as by
  // default.
  struct Run {
    SearchKind kind;
    uint64_t after, waiting, vertex;
  };
  for (const Run run : {Run{SearchKind::best, 0, 4096, 0}, Run{SearchKind::best, 0, 1, 64},
                        Run{SearchKind::best, 64, 4096, 64}, Run{SearchKind::paper, 64, 4096, 64}})
    for (int k : run.kind == SearchKind::best ? best_ks : paper_ks) {
      if (k < 1) continue;
      const SearchKind kind = run.kind;
      const QueryResult r =
          query(graph, s, g, k, kind, 20'000'000, run.after, run.waiting, run.vertex);
      tally.bounds += r.stats.simple_bounds;
      tally.vertex_bounds += r.stats.vertex_bounds;
      const std::string what =
          where + "search " + std::string(to_string(kind)) + " K=" + std::to_string(k) +
          " bound after " + std::to_string(run.after) + " waiting " + std::to_string(run.waiting) +
          " vertex " + std::to_string(run.vertex) + " status " + std::string(to_string(r.status)) +
          "\n";
      const VerifyReport v = verify_answer(grid, s, g, r.paths);
      EXPECT_TRUE(v.ok()) << what << report(v) << "answer:\n" << show(r.paths);
      EXPECT_TRUE(r.reachable) << what;
      EXPECT_EQ(r.paths.size(), size_t(std::min(k, n))) << what << "answer:\n"
                                                        << show(r.paths) << "reference:\n"
                                                        << show(e.paths);
      EXPECT_EQ(r.status, k > n ? Status::exhausted : Status::k_reached) << what;
      if (kind == SearchKind::best) {
        const std::string diff = compare_prefix(r.paths, e.paths);
        EXPECT_EQ(diff, "") << what << "answer:\n"
                            << show(r.paths) << "reference:\n"
                            << show(e.paths);
      } else {
        // The paper's search owes no order of discovery, only members of the set.
        std::set<Key> ref;
        for (const Path& p : e.paths) ref.insert(key(p));
        for (const Path& p : r.paths)
          EXPECT_TRUE(ref.count(key(p)))
              << what << "not a simple taut path: " << show(p) << "\nreference:\n"
              << show(e.paths);
        if (k > n) {
          EXPECT_EQ(compare_prefix(r.paths, e.paths), "") << what;
        }
      }
    }
}

std::vector<Cell> free_cells(const Grid& g) {
  std::vector<Cell> out;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (!g.blocked(x, y)) out.push_back({x, y});
  return out;
}

void check_map(const Grid& grid, int pairs, unsigned seed, Tally& tally) {
  const TangentGraph graph = TangentGraph::build(grid);
  const std::vector<Cell> cells = free_cells(grid);
  if (cells.size() < 2) return;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, cells.size() - 1);
  for (int i = 0; i < pairs; ++i) {
    const Cell s = cells[pick(rng)], g = cells[pick(rng)];
    if (s == g || graph.regions().label(s) != graph.regions().label(g)) continue;
    check_against_enumeration(grid, graph, s, g, tally);
    if (::testing::Test::HasFailure()) return;  // one precise report is worth more than many
  }
}

const std::vector<std::vector<std::string>> kHandMade = {
    {"........", "........", "..@@....", "..@@..@.", "........", ".....@..", "........",
     "........"},
    // A ring with an opening, a pinch pair and a lone cell.
    {".........", ".@@@@@...", ".@...@...", ".@.@.....", ".@...@...", ".@@@@@.@.", "......@..",
     "........."},
    // Corridors.
    {"..........", ".@@@@@@@@.", ".........."},
    {"..........", "@@@@.@@@@.", "..........", ".@@@@@.@@@", ".........."},
    // Diagonal chains and pinch points.
    {"........", ".@......", "..@.....", "...@..@.", "....@@..", "........", "..@...@.",
     "........"},
    // Rooms with doors.
    {"....@.....", "....@.....", "..........", "....@.....", "@@.@@@.@@@", "....@.....",
     "..........", "....@....."},
    // Collinear corners: cells in a row and a column.
    {"...........", ".@.@.@.@.@.", "...........", ".@.........", "...........", ".@.........",
     "..........."},
    // Symmetric lattices: many classes of exactly equal length, ties at every cut.
    {".......", ".......", "..@.@..", ".......", "..@.@..", ".......", "......."},
    {".........", ".@.@.@.@.", ".........", ".@.@.@.@.", "........."},
    {"........", "..@@@@..", "........", "..@@@@..", "........"},
};

TEST(SearchReference, HandMadeMapsMatchTheEnumeration) {
  Tally tally;
  unsigned seed = 1;
  for (const auto& rows : kHandMade) {
    check_map(test::grid_from_rows(rows), 16, seed++, tally);
    if (HasFailure()) return;
  }
  EXPECT_GT(tally.cases, 80u);
}

TEST(SearchReference, RandomMapsMatchTheEnumeration) {
  Tally tally;
  for (unsigned seed = 1; seed <= 36 * scale(); ++seed) {
    const int w = 8 + int(seed % 7), h = 8 + int((seed * 5) % 7);
    const double density = 0.08 + 0.03 * double(seed % 10);
    check_map(test::random_grid(w, h, density, seed), 8, seed, tally);
    if (HasFailure()) return;
  }
  EXPECT_GT(tally.cases, 150u);
  EXPECT_LT(tally.skipped, tally.cases);
  EXPECT_GT(tally.paths, 5000u);
  EXPECT_GT(tally.vertex_bounds, 0u);
}

// Start and goal next to each other (8-neighbours): every class but the straight one loops back,
// and proving that no further class exists is the common case.
void check_neighbours(const Grid& grid, int pairs, unsigned seed, Tally& tally) {
  const TangentGraph graph = TangentGraph::build(grid);
  const std::vector<Cell> cells = free_cells(grid);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, cells.size() - 1);
  std::uniform_int_distribution<int> dir(0, 7);
  const int dx[] = {1, 1, 0, -1, -1, -1, 0, 1}, dy[] = {0, 1, 1, 1, 0, -1, -1, -1};
  for (int i = 0; i < pairs * 4 && !cells.empty(); ++i) {
    const Cell s = cells[pick(rng)];
    const int d = dir(rng);
    const Cell g{s.x + dx[d], s.y + dy[d]};
    if (!grid.in_bounds(g) || grid.blocked(g)) continue;
    check_against_enumeration(grid, graph, s, g, tally);
    if (::testing::Test::HasFailure() || --pairs == 0) return;
  }
}

TEST(SearchReference, NeighbouringPairsMatchTheEnumeration) {
  Tally tally;
  unsigned seed = 1;
  for (const auto& rows : kHandMade) {
    check_neighbours(test::grid_from_rows(rows), 6, seed++, tally);
    if (HasFailure()) return;
  }
  for (unsigned m = 1; m <= 30 * scale(); ++m) {
    const int w = 9 + int(m % 6), h = 9 + int((m * 5) % 6);
    check_neighbours(test::random_grid(w, h, 0.06 + 0.02 * double(m % 8), 100 + m), 5, m, tally);
    if (HasFailure()) return;
  }
  EXPECT_GT(tally.cases, 120u);
  EXPECT_LT(tally.skipped, tally.cases);
  EXPECT_GT(tally.bounds, 100u);       // the bound was exercised, not only the plain heuristic
  EXPECT_GT(tally.vertex_bounds, 0u);  // and its search with vertices passed once at most
}

// Queries that made the plain heuristic explode (millions of partial paths, no answer within
// seconds): the answers now come out of a few hundred partial paths. Counts, not times.
TEST(SearchReference, LoopBacksDoNotExplode) {
  struct Case {
    const char* map;
    Cell s, g;
    int k;
    Status status;
    size_t paths;
  };
  const Case cases[] = {
      {"Berlin_1_256", {248, 136}, {248, 137}, 2, Status::exhausted, 1},
      {"Berlin_1_256", {209, 94}, {206, 94}, 10, Status::exhausted, 3},
      {"lak303d", {10, 113}, {11, 112}, 10, Status::k_reached, 10},
      {"lak303d", {10, 108}, {27, 107}, 10, Status::k_reached, 10},
      // Most of its continuations that avoid the path pass a vertex twice (round a small
      // obstacle and back through the same gap): searched again with it passed once.
      {"lak303d", {10, 121}, {16, 121}, 100, Status::k_reached, 100},
  };
  for (const Case& c : cases) {
    const Grid grid = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/" + c.map + ".map");
    const TangentGraph graph = TangentGraph::build(grid);
    const QueryResult r = query(graph, c.s, c.g, c.k, SearchKind::best, 50'000);
    const std::string what = std::string(c.map) + " " + cell(c.s) + " -> " + cell(c.g) +
                             " K=" + std::to_string(c.k) + ": " + std::string(to_string(r.status)) +
                             ", " + std::to_string(r.paths.size()) + " paths, " +
                             std::to_string(r.stats.peak_partial_paths) + " partial paths";
    EXPECT_EQ(r.status, c.status) << what;
    EXPECT_EQ(r.paths.size(), c.paths) << what;
    const VerifyReport v = verify_answer(grid, c.s, c.g, r.paths);
    EXPECT_TRUE(v.ok()) << what << "\n" << report(v);
    // The same answer with the bound tried from the first expansion on.
    const QueryResult eager = query(graph, c.s, c.g, c.k, SearchKind::best, 50'000, 0);
    ASSERT_EQ(eager.paths.size(), r.paths.size()) << what;
    for (size_t i = 0; i < r.paths.size(); ++i)
      EXPECT_TRUE(tied(eager.paths[i].length, r.paths[i].length)) << what << " rank " << i;
  }
}

// ---------------------------------------------------------------------------------------------
// Bundled maps: the verifier, an independent optimum, and prefixes.

using test::VisibilityGraph;

struct Bundled {
  const char* map;
  const char* scen;
};
const Bundled kBundled[] = {
    {"Berlin_1_256", "Berlin_1_256.map.scen"},
    {"random-64-64-20", "random-64-64-20-random-1.scen"},
    {"room-64-64-8", "room-64-64-8-random-1.scen"},
    {"maze-128-128-2", "maze-128-128-2-random-1.scen"},
    {"empty-48-48", "empty-48-48-random-1.scen"},
};

class BundledMaps : public ::testing::TestWithParam<Bundled> {};

// "MAP scenario line N: start (x,y) goal (x,y)", for failure messages.
std::string describe(const char* map, const io::ScenarioProblem& pr) {
  return std::string(map) + " scenario line " + std::to_string(pr.line) + ": start " +
         cell(pr.start) + " goal " + cell(pr.goal);
}

TEST_P(BundledMaps, AnswersVerifyAndTheFirstIsOptimal) {
  const std::string dir = TAUT_DATA_DIR;
  const Grid grid = io::read_movingai_map(dir + "/maps/" + GetParam().map + ".map");
  const auto problems = io::read_scenario(dir + "/scen/" + GetParam().scen);
  io::validate_scenario(problems, grid, GetParam().scen, std::string(GetParam().map) + ".map");
  const TangentGraph graph = TangentGraph::build(grid);
  const VisibilityGraph vg(grid);
  // Without an interior obstacle the free space is simply connected: one class per query.
  const bool one_class = HomotopyWords(grid).obstacle_count() == 0;

  const size_t count = 24 * scale(), step = std::max<size_t>(1, problems.size() / count);
  for (size_t i = 0; i < problems.size(); i += step) {
    const io::ScenarioProblem& pr = problems[i];
    const std::string what = describe(GetParam().map, pr);
    const double optimum = vg.shortest(pr.start, pr.goal);
    for (SearchKind kind : {SearchKind::best, SearchKind::paper}) {
      const QueryResult r = query(graph, pr.start, pr.goal, 20, kind, kBundledCap);
      const std::string w = what + " " + std::string(to_string(kind)) + " K=20";
      const VerifyReport v = verify_answer(grid, pr.start, pr.goal, r.paths);
      EXPECT_TRUE(v.ok()) << w << "\n" << report(v);
      ASSERT_FALSE(r.paths.empty()) << w;
      if (kind == SearchKind::best)
        EXPECT_TRUE(tied(r.paths[0].length, optimum)) << w << ": first length " << r.paths[0].length
                                                      << ", visibility graph " << optimum << "\n"
                                                      << show(r.paths[0]);
      else
        EXPECT_GE(r.paths[0].length, optimum * (1 - kTol)) << w;
      if (one_class && r.status != Status::memory_limit) {
        EXPECT_EQ(r.paths.size(), 1u) << w;
        EXPECT_EQ(r.status, Status::exhausted) << w;
      }
    }
    // The 8-connected optimum of the scenario bounds the any-angle one from above.
    EXPECT_LE(optimum, pr.optimal_length * (1 + 1e-6)) << what;
    if (HasFailure()) return;
  }
}

TEST_P(BundledMaps, BestKOneHundredIsThePrefixOfTwoHundred) {
  const std::string dir = TAUT_DATA_DIR;
  const Grid grid = io::read_movingai_map(dir + "/maps/" + GetParam().map + ".map");
  const auto problems = io::read_scenario(dir + "/scen/" + GetParam().scen);
  const TangentGraph graph = TangentGraph::build(grid);
  const size_t count = 4, step = std::max<size_t>(1, problems.size() / count);
  for (size_t i = step / 2; i < problems.size(); i += step) {
    const io::ScenarioProblem& pr = problems[i];
    const std::string what = describe(GetParam().map, pr);
    const QueryResult a = query(graph, pr.start, pr.goal, 100, SearchKind::best, kBundledCap);
    const QueryResult b = query(graph, pr.start, pr.goal, 200, SearchKind::best, kBundledCap);
    const VerifyReport v = verify_answer(grid, pr.start, pr.goal, b.paths);
    EXPECT_TRUE(v.ok()) << what << " K=200\n" << report(v);
    if (a.status != Status::memory_limit) {
      EXPECT_EQ(a.paths.size(), std::min<size_t>(100, b.paths.size())) << what;
    }
    EXPECT_EQ(compare_prefix(a.paths, b.paths), "") << what << " K=100 against K=200";
    if (HasFailure()) return;
  }
}

// The heuristic's backward search advances only as far as the search asks; a length bound makes
// it run to the end first (it needs the optimum). A bound that never binds must give the same
// answer, path for path, in the same order, with the same number of expansions.
TEST_P(BundledMaps, OnDemandHeuristicEqualsTheFullDijkstra) {
  const std::string dir = TAUT_DATA_DIR;
  const Grid grid = io::read_movingai_map(dir + "/maps/" + GetParam().map + ".map");
  const auto problems = io::read_scenario(dir + "/scen/" + GetParam().scen);
  const TangentGraph graph = TangentGraph::build(grid);
  const size_t count = 6, step = std::max<size_t>(1, problems.size() / count);
  for (size_t i = step / 3; i < problems.size(); i += step) {
    const io::ScenarioProblem& pr = problems[i];
    const std::string what = describe(GetParam().map, pr);
    QueryOptions lazy;
    lazy.k = 60;
    lazy.budget.max_partial_paths = kBundledCap;
    QueryOptions full = lazy;
    full.constraints.max_length_ratio = 1e9;
    const QueryResult a = find_paths(graph, pr.start, pr.goal, lazy);
    const QueryResult b = find_paths(graph, pr.start, pr.goal, full);
    ASSERT_EQ(a.paths.size(), b.paths.size()) << what;
    for (size_t j = 0; j < a.paths.size(); ++j) {
      EXPECT_EQ(a.paths[j].points, b.paths[j].points) << what << " rank " << j;
      EXPECT_EQ(a.paths[j].length, b.paths[j].length) << what << " rank " << j;
    }
    EXPECT_EQ(a.status, b.status) << what;
    if (a.status != Status::memory_limit) {
      EXPECT_EQ(a.stats.expansions, b.stats.expansions) << what;
    }
    if (HasFailure()) return;
  }
}

// The strongest check at full scale: the K-th length L of `best` bounds a depth-first
// enumeration, which must list exactly the paths returned (plus others tied at L).
TEST_P(BundledMaps, BestMatchesTheBoundedEnumeration) {
  const std::string dir = TAUT_DATA_DIR;
  const Grid grid = io::read_movingai_map(dir + "/maps/" + GetParam().map + ".map");
  const auto problems = io::read_scenario(dir + "/scen/" + GetParam().scen);
  const TangentGraph graph = TangentGraph::build(grid);
  const test::TautPathEnumerator enumerator(grid);
  const size_t count = 16 * scale(), step = std::max<size_t>(1, problems.size() / count);
  size_t compared = 0;
  for (size_t i = step / 3; i < problems.size(); i += step) {
    const io::ScenarioProblem& pr = problems[i];
    const std::string what = describe(GetParam().map, pr) + " best K=30";
    const QueryResult r = query(graph, pr.start, pr.goal, 30, SearchKind::best, kBundledCap);
    if (r.paths.empty()) continue;
    const test::Enumeration e = enumerator.paths(pr.start, pr.goal, 100'000, r.paths.back().length);
    ASSERT_TRUE(e.complete) << what;
    EXPECT_EQ(compare_prefix(r.paths, e.paths), "") << what << "\nanswer:\n"
                                                    << show(r.paths) << "reference:\n"
                                                    << show(e.paths);
    if (r.status == Status::exhausted) {
      EXPECT_EQ(r.paths.size(), e.paths.size()) << what;
    }
    ++compared;
    if (HasFailure()) return;
  }
  EXPECT_GE(compared, count / 2);
}

INSTANTIATE_TEST_SUITE_P(Maps, BundledMaps, ::testing::ValuesIn(kBundled), [](const auto& info) {
  std::string n = info.param.map;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});

// ---------------------------------------------------------------------------------------------
// Special cases.

TEST(SearchReferenceSpecial, StartSeesGoal) {
  const Grid grid = test::grid_from_rows(
      {".........", ".........", ".........", ".........", "...@@....", "........."});
  const TangentGraph graph = TangentGraph::build(grid);
  const Cell s{0, 0}, g{8, 2};
  for (SearchKind kind : {SearchKind::best, SearchKind::paper}) {
    const QueryResult r = query(graph, s, g, 10, kind);
    ASSERT_FALSE(r.paths.empty());
    EXPECT_TRUE(verify_answer(grid, s, g, r.paths).ok());
    const test::Enumeration e = test::enumerate_taut_paths(grid, s, g);
    EXPECT_EQ(r.paths.size(), e.paths.size());
    EXPECT_EQ(compare_prefix(r.paths, e.paths), "");
  }
  const QueryResult r = query(graph, s, g, 1, SearchKind::best);
  ASSERT_EQ(r.paths.size(), 1u);
  EXPECT_EQ(r.paths[0].points, (std::vector<Point>{{1, 1}, {17, 5}}));
}

TEST(SearchReferenceSpecial, StartNextToAWall) {
  // The start cell touches blocked cells on two sides; the path leaves along a wall.
  const Grid grid = test::grid_from_rows({"@@@@@@", "@.....", "@.@@..", "@.....", "......"});
  const TangentGraph graph = TangentGraph::build(grid);
  for (const Cell& g : {Cell{5, 3}, Cell{3, 1}, Cell{4, 2}, Cell{0, 4}}) {
    const test::Enumeration e = test::enumerate_taut_paths(grid, {1, 1}, g);
    for (SearchKind kind : {SearchKind::best, SearchKind::paper}) {
      const QueryResult r = query(graph, {1, 1}, g, 50, kind);
      EXPECT_TRUE(verify_answer(grid, {1, 1}, g, r.paths).ok()) << cell(g);
      EXPECT_EQ(compare_prefix(r.paths, e.paths), "") << cell(g);
      EXPECT_EQ(r.paths.size(), e.paths.size()) << cell(g);
    }
  }
}

TEST(SearchReferenceSpecial, StartEqualsGoal) {
  const Grid grid = test::grid_from_rows({".....", ".@...", "....."});
  const TangentGraph graph = TangentGraph::build(grid);
  for (SearchKind kind : {SearchKind::best, SearchKind::paper})
    for (int k : {1, 5}) {
      const QueryResult r = query(graph, {2, 2}, {2, 2}, k, kind);
      ASSERT_EQ(r.paths.size(), 1u);
      EXPECT_EQ(r.paths[0].points, (std::vector<Point>{{5, 5}, {5, 5}}));
      EXPECT_EQ(r.paths[0].length, 0.0);
      EXPECT_EQ(r.status, k == 1 ? Status::k_reached : Status::exhausted);
      EXPECT_TRUE(verify_answer(grid, {2, 2}, {2, 2}, r.paths).ok());
    }
}

TEST(SearchReferenceSpecial, UnreachableGoal) {
  // A walled-in pocket on a bundled map and on a tiny one.
  const Grid tiny = test::grid_from_rows({"..@..", "..@..", "..@.."});
  const TangentGraph tg = TangentGraph::build(tiny);
  for (SearchKind kind : {SearchKind::best, SearchKind::paper}) {
    const QueryResult r = query(tg, {0, 0}, {4, 2}, 10, kind);
    EXPECT_EQ(r.status, Status::exhausted);
    EXPECT_FALSE(r.reachable);
    EXPECT_TRUE(r.paths.empty());
    EXPECT_EQ(r.stats.expansions, 0u);
  }
  // random-64-64-20 is one free region: wall in one cell by blocking its four neighbours.
  Grid grid = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/random-64-64-20.map");
  const Cell pocket{20, 30}, outside{40, 50};
  ASSERT_FALSE(grid.blocked(pocket));
  ASSERT_FALSE(grid.blocked(outside));
  for (const Cell& n : {Cell{19, 30}, Cell{21, 30}, Cell{20, 29}, Cell{20, 31}})
    grid.set_blocked(n.x, n.y, true);
  const TangentGraph graph = TangentGraph::build(grid);
  ASSERT_NE(graph.regions().label(pocket), graph.regions().label(outside));
  for (SearchKind kind : {SearchKind::best, SearchKind::paper})
    for (const auto& [s, g] : {std::pair{pocket, outside}, std::pair{outside, pocket}}) {
      const QueryResult r = query(graph, s, g, 100, kind);
      EXPECT_EQ(r.status, Status::exhausted);
      EXPECT_FALSE(r.reachable);
      EXPECT_TRUE(r.paths.empty());
      EXPECT_EQ(r.stats.expansions, 0u);
    }
}

// room-64-64-8, scenario line 945: only 9 simple taut paths exist (the enumeration finds no
// more up to length 150), but proving that there is no 10th means exhausting the partial paths
// that wander off and can never come back simply. The nine must be exactly the enumerated ones.
TEST(SearchReferenceSpecial, FewClassesOnARoomMap) {
  const Grid grid = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/room-64-64-8.map");
  const TangentGraph graph = TangentGraph::build(grid);
  const Cell s{10, 27}, g{6, 3};
  const test::Enumeration e = test::enumerate_taut_paths(grid, s, g, 1000, 150);
  ASSERT_TRUE(e.complete);
  ASSERT_EQ(e.paths.size(), 9u);
  for (SearchKind kind : {SearchKind::best, SearchKind::paper}) {
    const QueryResult nine = query(graph, s, g, 9, kind);
    EXPECT_EQ(nine.status, Status::k_reached);
    EXPECT_EQ(compare_prefix(nine.paths, e.paths), "");
    const QueryResult ten = query(graph, s, g, 10, kind, 100'000);
    // best proves that no 10th class exists (the simplicity-aware bound drops every partial
    // path that cannot be completed simply); paper may run out of partial paths.
    if (kind == SearchKind::best) {
      EXPECT_EQ(ten.status, Status::exhausted) << to_string(ten.status);
    } else {
      EXPECT_TRUE(ten.status == Status::exhausted || ten.status == Status::memory_limit)
          << to_string(ten.status);
    }
    EXPECT_EQ(compare_prefix(ten.paths, e.paths), "");
    EXPECT_EQ(ten.paths.size(), 9u);
  }
}

TEST(SearchReferenceSpecial, KOne) {
  const Grid grid = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/room-64-64-8.map");
  const TangentGraph graph = TangentGraph::build(grid);
  const VisibilityGraph vg(grid);
  const auto problems =
      io::read_scenario(std::string(TAUT_DATA_DIR) + "/scen/room-64-64-8-random-1.scen");
  for (size_t i = 0; i < problems.size(); i += 97) {
    const auto& pr = problems[i];
    const QueryResult r = query(graph, pr.start, pr.goal, 1, SearchKind::best);
    ASSERT_EQ(r.paths.size(), 1u);
    EXPECT_EQ(r.status, Status::k_reached);
    EXPECT_TRUE(tied(r.paths[0].length, vg.shortest(pr.start, pr.goal))) << pr.line;
    const QueryResult p = query(graph, pr.start, pr.goal, 1, SearchKind::paper);
    ASSERT_EQ(p.paths.size(), 1u);
    EXPECT_TRUE(verify_answer(grid, pr.start, pr.goal, p.paths).ok()) << pr.line;
  }
}

TEST(SearchReferenceSpecial, KLargerThanTheNumberOfClasses) {
  // One interior obstacle: exactly two classes of simple taut paths.
  const Grid grid = test::grid_from_rows({".....", "..@..", ".....", "....."});
  const TangentGraph graph = TangentGraph::build(grid);
  for (SearchKind kind : {SearchKind::best, SearchKind::paper}) {
    const QueryResult r = query(graph, {0, 1}, {4, 1}, 1000, kind);
    EXPECT_EQ(r.status, Status::exhausted);
    EXPECT_EQ(r.paths.size(), 2u);
    EXPECT_EQ(compare_prefix(r.paths, test::enumerate_taut_paths(grid, {0, 1}, {4, 1}).paths), "");
  }
  // No interior obstacle: one class only.
  const Grid open = test::grid_from_rows({"@@@@@", "@...@", "@.@.@"});
  const QueryResult r = query(TangentGraph::build(open), {1, 1}, {3, 2}, 7, SearchKind::best);
  EXPECT_EQ(r.status, Status::exhausted);
  EXPECT_EQ(r.paths.size(), 1u);
  EXPECT_EQ(compare_prefix(r.paths, test::enumerate_taut_paths(open, {1, 1}, {3, 2}).paths), "");
}

}  // namespace
}  // namespace taut
