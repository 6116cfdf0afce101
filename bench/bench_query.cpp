// bench_query.cpp: query time with the graph already built (Google Benchmark), and the
// paper-style mean over random connected problems on the paper's eight maps (--paper-mean).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

#include "bench_lib.hpp"
#include "taut/io/movingai.hpp"
#include "taut/search.hpp"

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

}  // namespace

int main(int argc, char** argv) {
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
