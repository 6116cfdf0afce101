// bench_query.cpp: query time with the graph already built (Google Benchmark), and the
// paper-style mean over random connected problems on the paper's eight maps (--paper-mean).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "bench_lib.hpp"
#include "taut/io/movingai.hpp"
#include "taut/search.hpp"
#include "taut/trajectory.hpp"

namespace {

const taut::TangentGraph& graph_of(const std::string& name) {
  static std::map<std::string, taut::TangentGraph> cache;  // benchmark-local, single thread
  auto it = cache.find(name);
  if (it == cache.end()) {
    const taut::Grid grid =
        taut::io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/" + name + ".map");
    it = cache.emplace(name, taut::TangentGraph::build(grid)).first;
  }
  return it->second;
}

void BM_BerlinPaperProblem(benchmark::State& state, taut::SearchKind kind) {
  const taut::TangentGraph& g = graph_of("Berlin_1_256");
  taut::QueryOptions opt;
  opt.k = int(state.range(0));
  opt.search = kind;
  taut::Workspace ws;
  size_t found = 0;
  uint64_t expansions = 0;
  double connect = 0;
  size_t stored = 0;
  for (auto _ : state) {
    const taut::QueryResult r = taut::find_paths(g, {59, 72}, {109, 214}, opt, ws);
    found = r.paths.size();
    expansions = r.stats.expansions;
    connect += r.stats.connect_ms;
    stored = r.stats.peak_partial_paths;
  }
  state.counters["paths"] = double(found);
  state.counters["expansions"] = double(expansions);
  state.counters["stored"] = double(stored);
  state.counters["connect_ms"] = connect / double(state.iterations());
}
BENCHMARK_CAPTURE(BM_BerlinPaperProblem, best, taut::SearchKind::best)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Arg(320)
    ->Arg(400)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BerlinPaperProblem, paper, taut::SearchKind::paper)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Arg(320)
    ->Arg(400)
    ->Unit(benchmark::kMillisecond);

// A trajectory per class (docs/trajectories.md): all 320 paths of the Berlin query, clearance
// R = 1 and turning radius RHO = 2 cells, samples every 0.25 cells, on range(0) threads. The
// paths are found once, outside the timing; the planner (rings, rays) is made once per map.
void BM_BerlinTrajectories(benchmark::State& state) {
  const taut::TangentGraph& g = graph_of("Berlin_1_256");
  taut::QueryOptions opt;
  opt.k = 320;
  const taut::QueryResult r = taut::find_paths(g, {59, 72}, {109, 214}, opt);
  const taut::TrajectoryPlanner planner(g.grid());
  taut::TrajectoryOptions o;
  o.clearance = 1;
  o.min_turn_radius = 2;
  o.sample_spacing = 0.25;
  size_t infeasible = 0, samples = 0;
  for (auto _ : state) {
    const std::vector<taut::Trajectory> ts = planner.plan_all(r.paths, o, unsigned(state.range(0)));
    infeasible = 0;
    samples = 0;
    for (const taut::Trajectory& t : ts) {
      infeasible += !t.feasible();
      samples += t.samples.size();
    }
    benchmark::DoNotOptimize(ts.data());
  }
  state.counters["paths"] = double(r.paths.size());
  state.counters["infeasible"] = double(infeasible);
  state.counters["samples"] = double(samples);
  // Seconds per trajectory (shown with an SI prefix: 44u is 44 microseconds).
  state.counters["per_path"] =
      benchmark::Counter(double(r.paths.size()), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}
BENCHMARK(BM_BerlinTrajectories)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The constraint machinery: the default query (every extra test compiled out) against the same
// query with constraints that are set but never bind (so the same paths come out).
void BM_ConstraintMachinery(benchmark::State& state) {
  const taut::TangentGraph& g = graph_of("Berlin_1_256");
  taut::QueryOptions opt;
  opt.k = 320;
  if (state.range(0)) {
    opt.constraints.max_turn_deg = 179.999;
    opt.constraints.max_length_ratio = 1000;
    opt.constraints.avoid = {{0, 0, 0, 0}};  // a blocked corner cell of Berlin
  }
  taut::Workspace ws;
  size_t found = 0;
  for (auto _ : state) found = taut::find_paths(g, {59, 72}, {109, 214}, opt, ws).paths.size();
  state.counters["paths"] = double(found);
}
BENCHMARK(BM_ConstraintMachinery)
    ->ArgName("constraints_set")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

// The paper's figure: the mean time of K paths over `count` random connected problems per map
// (both free, one region, start not seeing the goal: taut-bench's pairs, same seed), for best
// and, as the baseline run in the same process, paper. Times are the median of `reps` runs.
int paper_mean(int k, int count, int reps) {
  const char* maps[] = {"Berlin_1_256", "Denver_2_512", "Boston_2_256", "Milan_2_256",
                        "Moscow_2_256", "London_2_512", "Sydney_1_256", "Paris_0_512"};
  const taut::bench::MachineInfo mi = taut::bench::machine_info();
  std::printf("# %s, %u cores, %s, %s; K=%d, %d problems per map (seed 1), median of %d runs\n",
              mi.cpu.c_str(), mi.cores, mi.compiler.c_str(), mi.build_type.c_str(), k, count, reps);
  std::printf(
      "map\tproblems\tk\tbest_mean_ms\tbest_median_ms\tbest_max_ms\tmean_paths\t"
      "paper_mean_ms\tpaper_over_best\n");
  double all_best = 0, all_paper = 0;
  size_t all = 0;
  for (const char* name : maps) {
    const taut::TangentGraph& g = graph_of(name);
    taut::Workspace ws;
    std::vector<double> best_ms;
    double paths = 0, paper_sum = 0;
    const auto time_of = [&](taut::SearchKind kind, taut::Cell a, taut::Cell b, size_t* found) {
      taut::QueryOptions opt;
      opt.k = k;
      opt.search = kind;
      std::vector<double> t;
      for (int r = 0; r < reps; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const taut::QueryResult res = taut::find_paths(g, a, b, opt, ws);
        t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                        .count());
        if (found) *found = res.paths.size();
      }
      std::sort(t.begin(), t.end());
      return t[t.size() / 2];
    };
    for (const taut::bench::Query& q : taut::bench::random_queries(g.grid(), count, 1)) {
      size_t found = 0;
      best_ms.push_back(time_of(taut::SearchKind::best, q.start, q.goal, &found));
      paper_sum += time_of(taut::SearchKind::paper, q.start, q.goal, nullptr);
      paths += double(found);
    }
    std::vector<double> sorted = best_ms;
    std::sort(sorted.begin(), sorted.end());
    double sum = 0;
    for (double v : best_ms) sum += v;
    all_best += sum;
    all_paper += paper_sum;
    all += best_ms.size();
    std::printf("%s\t%d\t%d\t%.3f\t%.3f\t%.3f\t%.1f\t%.3f\t%.2f\n", name, count, k,
                sum / double(best_ms.size()), sorted[sorted.size() / 2], sorted.back(),
                paths / double(best_ms.size()), paper_sum / double(best_ms.size()),
                paper_sum / sum);
  }
  std::printf("all\t%zu\t%d\t%.3f\t-\t-\t-\t%.3f\t%.2f\n", all, k, all_best / double(all),
              all_paper / double(all), all_paper / all_best);
  return 0;
}

// A set of problems run at every K of `ks`, each with a time limit; prints the percentiles of
// the query time (connect + search) per K (and per map width with by_width), the
// status counts and the slowest queries, and optionally every query to a TSV.
struct ProblemSet {
  std::vector<int> ks;
  // Per scenario file: the `shortest` problems of smallest optimal length, or (sampled > 0)
  // `sampled` problems at evenly spaced positions of the file.
  int shortest = 50, sampled = 0;
  int pairs = 0;          // seeded pairs of neighbouring free cells (8-neighbours) per map
  int min_width = 0;      // only maps at least this wide
  bool by_width = false;  // percentiles per map width too
  int reps = 1;           // runs per query, the fastest counted
  double limit_ms = 1000;
  std::string only;  // only maps whose name contains this
  const char* rows_tsv = nullptr;
};

// The short queries, where a heuristic that ignores simplicity explodes (--robust): the
// `shortest` problems of smallest optimal length of every scenario file in data/scen and `pairs`
// neighbouring pairs per map. The large maps (--large): problems sampled evenly from the
// scenario files of the maps 512 cells wide or more.
int run_set(const ProblemSet& set) {
  namespace fs = std::filesystem;
  const std::string dir = TAUT_DATA_DIR;
  const std::vector<int>& ks = set.ks;
  const double limit_ms = set.limit_ms;
  const char* rows_tsv = set.rows_tsv;
  struct Problem {
    std::string map, origin;
    taut::Cell start, goal;
  };
  std::map<std::string, std::vector<Problem>> by_map;
  std::map<std::string, int> width_of;
  std::vector<fs::path> scens;
  for (const auto& f : fs::directory_iterator(dir + "/scen"))
    if (f.path().extension() == ".scen") scens.push_back(f.path());
  std::sort(scens.begin(), scens.end());
  for (const fs::path& f : scens) {
    std::vector<taut::io::ScenarioProblem> ps = taut::io::read_scenario(f.string());
    if (ps.empty() || ps.front().map_width < set.min_width) continue;
    if (set.sampled > 0) {
      if (ps.size() > size_t(set.sampled)) {
        std::vector<taut::io::ScenarioProblem> picked;
        for (size_t i = 0; i < size_t(set.sampled); ++i)
          picked.push_back(ps[i * ps.size() / size_t(set.sampled)]);
        ps = std::move(picked);
      }
    } else {
      std::stable_sort(ps.begin(), ps.end(), [](const auto& a, const auto& b) {
        return a.optimal_length < b.optimal_length;
      });
      if (ps.size() > size_t(set.shortest)) ps.resize(size_t(set.shortest));
    }
    for (const auto& p : ps) {
      const std::string name = fs::path(p.map).stem().string();
      if (!set.only.empty() && name.find(set.only) == std::string::npos) continue;
      width_of[name] = p.map_width;
      by_map[name].push_back(
          {name, f.filename().string() + ":" + std::to_string(p.line), p.start, p.goal});
    }
  }
  const taut::bench::MachineInfo mi = taut::bench::machine_info();
  std::printf(
      "# %s, %u cores, %s, %s; %d %s problems per scenario file, %d neighbouring "
      "pairs per map, time limit %.0f ms, the fastest of %d runs each\n",
      mi.cpu.c_str(), mi.cores, mi.compiler.c_str(), mi.build_type.c_str(),
      set.sampled > 0 ? set.sampled : set.shortest, set.sampled > 0 ? "evenly sampled" : "shortest",
      set.pairs, limit_ms, std::max(1, set.reps));
  struct Row {
    double ms;
    std::string map, origin;
    taut::Cell start, goal;
    int k, width;
    taut::Status status;
    size_t paths;
    uint64_t bounds, bound_steps, expansions;
  };
  std::map<int, std::vector<Row>> rows;
  for (auto& [name, problems] : by_map) {
    const taut::Grid grid = taut::io::read_movingai_map(dir + "/maps/" + name + ".map");
    const taut::TangentGraph g = taut::TangentGraph::build(grid);
    // Neighbouring pairs from a seed of the map's name (splitmix64: the same on every system).
    uint64_t state = 0x9E3779B97F4A7C15ull;
    for (char c : name) state = (state ^ uint64_t(uint8_t(c))) * 0x100000001B3ull;
    auto next = [&state] {
      uint64_t z = (state += 0x9E3779B97F4A7C15ull);
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      return z ^ (z >> 31);
    };
    for (int made = 0, tries = 0; made < set.pairs && tries < 1000000; ++tries) {
      const taut::Cell a{int(next() % uint64_t(grid.width())),
                         int(next() % uint64_t(grid.height()))};
      const int d = int(next() % 8), dx[] = {1, 1, 0, -1, -1, -1, 0, 1},
                dy[] = {0, 1, 1, 1, 0, -1, -1, -1};
      const taut::Cell b{a.x + dx[d], a.y + dy[d]};
      if (!grid.in_bounds(a) || !grid.in_bounds(b) || grid.blocked(a) || grid.blocked(b)) continue;
      problems.push_back({name, "pair " + std::to_string(made), a, b});
      ++made;
    }
    // One untimed query first: the workspace's per-edge arrays get their pages then (a fresh
    // process pays that once; `taut paths` reports it in its own timing).
    taut::Workspace ws;
    if (!problems.empty()) {
      taut::QueryOptions warm;
      warm.k = 2;
      warm.budget.time_limit_ms = limit_ms;
      (void)taut::find_paths(g, problems.front().start, problems.front().goal, warm, ws);
    }
    for (int k : ks)
      for (const Problem& p : problems) {
        taut::QueryOptions opt;
        opt.k = k;
        opt.budget.time_limit_ms = limit_ms;
        // The fastest of `reps` runs (the answer is the same each time): on a shared machine a
        // single run measures the other jobs as much as the query.
        taut::QueryResult r;
        double ms = 0;
        for (int rep = 0; rep < std::max(1, set.reps); ++rep) {
          const auto t0 = std::chrono::steady_clock::now();
          r = taut::find_paths(g, p.start, p.goal, opt, ws);
          const double t =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
          ms = rep == 0 ? t : std::min(ms, t);
        }
        rows[k].push_back({ms, name, p.origin, p.start, p.goal, k, grid.width(), r.status,
                           r.paths.size(), r.stats.simple_bounds, r.stats.simple_bound_steps,
                           r.stats.expansions});
      }
  }
  auto pct = [](const std::vector<double>& v, double q) {
    return v.empty() ? 0.0 : v[std::min(v.size() - 1, size_t(q * double(v.size())))];
  };
  std::set<int> widths;
  for (const auto& [name, w] : width_of) widths.insert(w);
  std::printf(
      "k\twidth\tqueries\tk_reached\texhausted\tother\tp50_ms\tp90_ms\tp99_ms\tmax_ms\t"
      "over_100ms\n");
  for (auto& [k, rs] : rows) {
    // Every map, then each width on its own when there are several.
    std::vector<int> groups{0};
    if (set.by_width && widths.size() > 1)
      groups.insert(groups.end(), widths.begin(), widths.end());
    for (int w : groups) {
      std::vector<double> t;
      size_t reached = 0, exhausted = 0, other = 0, slow = 0;
      for (const Row& r : rs) {
        if (w != 0 && r.width != w) continue;
        t.push_back(r.ms);
        reached += r.status == taut::Status::k_reached;
        exhausted += r.status == taut::Status::exhausted;
        other += r.status != taut::Status::k_reached && r.status != taut::Status::exhausted;
        slow += r.ms > 100;
      }
      if (t.empty()) continue;
      std::sort(t.begin(), t.end());
      std::printf("%d\t%s\t%zu\t%zu\t%zu\t%zu\t%.3f\t%.3f\t%.3f\t%.3f\t%zu\n", k,
                  w == 0 ? "all" : std::to_string(w).c_str(), t.size(), reached, exhausted, other,
                  pct(t, 0.5), pct(t, 0.9), pct(t, 0.99), t.back(), slow);
    }
  }
  // Every query, for a comparison of two runs query by query (bench/compare_robust.py).
  if (rows_tsv) {
    std::FILE* f = std::fopen(rows_tsv, "wx");  // a new file only
    if (!f) {
      std::fprintf(stderr, "bench_query: cannot create %s (it must not exist)\n", rows_tsv);
      return 1;
    }
    std::fprintf(f,
                 "map\tproblem\tstart\tgoal\tk\tstatus\tpaths\tbounds\tbound_steps\texpansions\t"
                 "ms\n");
    for (const auto& [k, rs] : rows)
      for (const Row& r : rs)
        std::fprintf(f, "%s\t%s\t%d,%d\t%d,%d\t%d\t%s\t%zu\t%llu\t%llu\t%llu\t%.3f\n",
                     r.map.c_str(), r.origin.c_str(), r.start.x, r.start.y, r.goal.x, r.goal.y, k,
                     std::string(taut::to_string(r.status)).c_str(), r.paths,
                     (unsigned long long)r.bounds, (unsigned long long)r.bound_steps,
                     (unsigned long long)r.expansions, r.ms);
    std::fclose(f);
  }
  for (auto& [k, rs] : rows) {
    std::sort(rs.begin(), rs.end(), [](const Row& a, const Row& b) { return a.ms > b.ms; });
    std::printf("# slowest at K=%d\nmap\tproblem\tstart\tgoal\tstatus\tpaths\tbounds\tms\n", k);
    for (size_t i = 0; i < rs.size() && i < 8; ++i) {
      const Row& r = rs[i];
      std::printf("%s\t%s\t%d,%d\t%d,%d\t%s\t%zu\t%llu\t%.3f\n", r.map.c_str(), r.origin.c_str(),
                  r.start.x, r.start.y, r.goal.x, r.goal.y,
                  std::string(taut::to_string(r.status)).c_str(), r.paths,
                  (unsigned long long)r.bounds, r.ms);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--robust") == 0) {
      // --robust [MAP_SUBSTRING [TIME_LIMIT_MS [SHORTEST [PAIRS [ROWS_TSV]]]]]
      const std::string only = i + 1 < argc ? argv[i + 1] : "";
      const double limit = i + 2 < argc ? std::atof(argv[i + 2]) : 1000;
      const int shortest = i + 3 < argc ? std::atoi(argv[i + 3]) : 50;
      const int pairs = i + 4 < argc ? std::atoi(argv[i + 4]) : 20;
      const char* rows = i + 5 < argc ? argv[i + 5] : nullptr;
      ProblemSet set;
      set.ks = {2, 10, 100};
      set.only = only;
      set.limit_ms = limit > 0 ? limit : 1000;
      set.shortest = shortest;
      set.pairs = pairs;
      set.rows_tsv = rows;
      return run_set(set);
    }
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--large") == 0) {
      // --large [MAP_SUBSTRING [SAMPLES [REPS [ROWS_TSV]]]]
      ProblemSet set;
      set.ks = {10, 320};
      set.only = i + 1 < argc ? argv[i + 1] : "";
      const int sampled = i + 2 < argc ? std::atoi(argv[i + 2]) : 100;
      set.sampled = sampled > 0 ? sampled : 100;
      const int reps = i + 3 < argc ? std::atoi(argv[i + 3]) : 3;
      set.reps = reps > 0 ? reps : 3;
      set.rows_tsv = i + 4 < argc ? argv[i + 4] : nullptr;
      set.min_width = 512;
      set.by_width = true;
      set.limit_ms = 10000;
      return run_set(set);
    }
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--paper-mean") == 0) {
      const int k = i + 1 < argc ? std::atoi(argv[i + 1]) : 320;
      const int reps = i + 2 < argc ? std::atoi(argv[i + 2]) : 3;
      return paper_mean(k > 0 ? k : 320, 100, reps > 0 ? reps : 3);
    }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
