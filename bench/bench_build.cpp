// bench_build.cpp: tangent-graph build time per map (Google Benchmark), single thread and all.
#include <benchmark/benchmark.h>

#include <string>

#include "taut/io/movingai.hpp"
#include "taut/tangent_graph.hpp"

namespace {

const char* kMaps[] = {"Berlin_1_256",  "Boston_2_256", "Milan_2_256",  "Moscow_2_256",
                       "Sydney_1_256",  "Denver_2_512", "London_2_512", "Paris_0_512",
                       "Berlin_0_1024", "London_2_1024"};

void BM_Build(benchmark::State& state, std::string name, unsigned threads) {
  const taut::Grid grid =
      taut::io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/" + name + ".map");
  size_t edges = 0;
  for (auto _ : state) {
    const taut::TangentGraph g = taut::TangentGraph::build(grid, {threads});
    edges = g.edge_count();
    benchmark::DoNotOptimize(edges);
  }
  state.counters["edges"] = double(edges);
}

int register_all() {
  for (const char* m : kMaps) {
    benchmark::RegisterBenchmark((std::string("build/") + m + "/threads:1").c_str(), BM_Build, m,
                                 1u)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("build/") + m + "/threads:2").c_str(), BM_Build, m,
                                 2u)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("build/") + m + "/threads:all").c_str(), BM_Build, m,
                                 0u)
        ->Unit(benchmark::kMillisecond);
  }
  return 0;
}
const int registered = register_all();

}  // namespace

BENCHMARK_MAIN();
