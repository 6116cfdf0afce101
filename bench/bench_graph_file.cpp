// bench_graph_file.cpp: loading a saved tangent graph against building it (Google Benchmark).
// The graph file must load at least 5x faster than TangentGraph::build: each load/ row
// reports build_ms (single thread), load_ms (from the file, page cache warm) and their ratio.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "taut/io/graph_file.hpp"
#include "taut/io/movingai.hpp"
#include "taut/tangent_graph.hpp"

namespace {

const char* kMaps[] = {"Berlin_1_256",  "Boston_2_256", "Milan_2_256",  "Moscow_2_256",
                       "Sydney_1_256",  "Denver_2_512", "London_2_512", "Paris_0_512",
                       "Berlin_0_1024", "London_2_1024"};

taut::Grid read_map(const std::string& name) {
  return taut::io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/" + name + ".map");
}

// The best of a few wall-clock runs in ms: the same measure for building and loading, so that
// the ratio is fair on a shared machine (the best run is the one least disturbed).
template <class F>
double best_ms(int runs, F&& f) {
  double best = 1e30;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(
        best,
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

void BM_Build(benchmark::State& state, std::string name) {
  const taut::Grid grid = read_map(name);
  for (auto _ : state) {
    const taut::TangentGraph g = taut::TangentGraph::build(grid, {1});
    benchmark::DoNotOptimize(g.edge_count());
  }
}

// Reading the file from disk (page cache) and validating it: what `taut paths --graph` pays.
void BM_Load(benchmark::State& state, std::string name) {
  const taut::Grid grid = read_map(name);
  const taut::TangentGraph built = taut::TangentGraph::build(grid, {1});
  const std::string path = "/tmp/taut_bench_" + name + ".tgraph";
  taut::io::save_graph(built, path);
  size_t edges = 0;
  for (auto _ : state) {
    const taut::TangentGraph g = taut::io::load_graph(path, grid);
    edges = g.edge_count();
    benchmark::DoNotOptimize(edges);
  }
  const double build = best_ms(5, [&] {
    const taut::TangentGraph g = taut::TangentGraph::build(grid, {1});
    benchmark::DoNotOptimize(g.edge_count());
  });
  const double load = best_ms(20, [&] {
    const taut::TangentGraph g = taut::io::load_graph(path, grid);
    benchmark::DoNotOptimize(g.edge_count());
  });
  state.counters["edges"] = double(edges);
  state.counters["bytes"] = double(taut::io::encode_graph(built).size());
  state.counters["build_ms"] = build;
  state.counters["load_ms"] = load;
  state.counters["build_over_load"] = build / load;  // must be at least 5
  std::remove(path.c_str());
}

// Only the checks and the assembly, from bytes already in memory.
void BM_Decode(benchmark::State& state, std::string name) {
  const taut::Grid grid = read_map(name);
  const std::string bytes = taut::io::encode_graph(taut::TangentGraph::build(grid, {1}));
  for (auto _ : state) {
    const taut::TangentGraph g = taut::io::decode_graph(bytes, grid, name);
    benchmark::DoNotOptimize(g.edge_count());
  }
}

void BM_Save(benchmark::State& state, std::string name) {
  const taut::Grid grid = read_map(name);
  const taut::TangentGraph g = taut::TangentGraph::build(grid, {1});
  for (auto _ : state) {
    const std::string bytes = taut::io::encode_graph(g);
    benchmark::DoNotOptimize(bytes.data());
  }
}

int register_all() {
  for (const char* m : kMaps) {
    benchmark::RegisterBenchmark((std::string("build/") + m).c_str(), BM_Build, m)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("load/") + m).c_str(), BM_Load, m)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("decode/") + m).c_str(), BM_Decode, m)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("encode/") + m).c_str(), BM_Save, m)
        ->Unit(benchmark::kMillisecond);
  }
  return 0;
}
const int registered = register_all();

}  // namespace

BENCHMARK_MAIN();
