// bench_update.cpp: the incremental graph update (graph_update.hpp) against a rebuild in the same
// run. Blocks of 1, 8x8, 16x16 and 64x64 cells at random free places (a free top-left cell; the
// block's free cells become blocked) on London_2_512 and London_2_1024, cycling through 16
// places; "free" undoes each block on the graph that has it. "reuse" makes each result in the
// memory of the one before (update_graph's spare, as a replanning loop would), "fresh" in new
// memory (as the allocator gives it; glibc mostly returns the pages just freed). Each starts with
// one untimed round over the places. "threads:1" keeps the update on the calling thread; the
// others let a large update use a second one (update_graph's threads = 0), so the times are
// wall-clock times. Quote medians:
//   bench_update --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// "walk" is a rolling costmap: an obstacle of the block's size moving from place to place (64
// places, each update blocks the next and frees the one before), each result made in the memory
// of the graph before the one it updates. Its counters are percentiles over every update of the
// run (p50, p90, p99, max, in ms: the slowest ones matter to a robot) and, per update, how many
// lists moved out of their slots, how many of those into slots freed before, and the lists
// moved together again (a full pass).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "taut/graph_update.hpp"
#include "taut/io/movingai.hpp"
#include "taut/tangent_graph.hpp"

namespace {

constexpr int kPlaces = 16;

struct Fixture {
  taut::TangentGraph graph;
  // Per block side: the cells each place blocks.
  std::map<int, std::vector<std::vector<taut::Cell>>> blocks;
  // Per block side: the graph with each place's block (for the "free" direction), made lazily.
  std::map<int, std::vector<taut::TangentGraph>> blocked;
};

Fixture& fixture(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Fixture>> all;
  auto& f = all[name];
  if (!f) {
    f = std::make_unique<Fixture>();
    const taut::Grid grid =
        taut::io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/" + name + ".map");
    f->graph = taut::TangentGraph::build(grid);
    for (const int side : {1, 8, 16, 64}) {
      std::mt19937 rng(unsigned(side) * 7919u);
      auto& list = f->blocks[side];
      while (list.size() < kPlaces) {
        const int x0 = int(rng() % unsigned(grid.width() - side + 1));
        const int y0 = int(rng() % unsigned(grid.height() - side + 1));
        if (grid.blocked(x0, y0)) continue;
        std::vector<taut::Cell> cells;
        for (int y = y0; y < y0 + side; ++y)
          for (int x = x0; x < x0 + side; ++x)
            if (!grid.blocked(x, y)) cells.push_back({x, y});
        list.push_back(std::move(cells));
      }
    }
  }
  return *f;
}

void BM_Update(benchmark::State& state, std::string name, int side, bool undo, bool reuse,
               unsigned threads) {
  Fixture& f = fixture(name);
  const auto& places = f.blocks[side];
  auto& blocked = f.blocked[side];
  if (undo && blocked.empty())
    for (const auto& cells : places) blocked.push_back(taut::update_graph(f.graph, cells, {}));
  size_t i = 0;
  taut::UpdateStats stats, total;
  taut::TangentGraph spare;  // with `reuse`: the previous result, as a replanning loop has one
  // One untimed round over the places first: the allocator's first fresh pages (page faults,
  // tens of ms on a small VM) are not an update's cost in a running loop.
  for (size_t p = 0; p < places.size(); ++p) {
    taut::TangentGraph* s = reuse ? &spare : nullptr;
    taut::TangentGraph g = undo ? taut::update_graph(blocked[p], {}, places[p], nullptr, s, threads)
                                : taut::update_graph(f.graph, places[p], {}, nullptr, s, threads);
    if (reuse) spare = std::move(g);
  }
  for (auto _ : state) {
    const size_t p = i++ % places.size();
    taut::TangentGraph* s = reuse ? &spare : nullptr;
    taut::TangentGraph g = undo ? taut::update_graph(blocked[p], {}, places[p], &stats, s, threads)
                                : taut::update_graph(f.graph, places[p], {}, &stats, s, threads);
    benchmark::DoNotOptimize(g.edge_count());
    if (reuse) spare = std::move(g);
    total.rescanned_nodes += stats.rescanned_nodes;
    total.cone_scans += stats.cone_scans;
    total.changed_lists += stats.changed_lists;
  }
  const double n = double(std::max<size_t>(1, i));
  state.counters["edges"] = double(f.graph.edge_count());
  state.counters["rescanned"] = double(total.rescanned_nodes) / n;
  state.counters["cone_scans"] = double(total.cone_scans) / n;
  state.counters["changed_lists"] = double(total.changed_lists) / n;
}

// The moving obstacle's places: `count` blocks, each clear of the one before it (the last of
// the first), their free cells.
std::vector<std::vector<taut::Cell>> walk_places(const taut::Grid& grid, int side, size_t count) {
  std::mt19937 rng(unsigned(side) * 104729u);
  std::vector<std::vector<taut::Cell>> places;
  const auto apart = [side](const taut::Cell& a, const taut::Cell& b) {
    return std::abs(a.x - b.x) >= side || std::abs(a.y - b.y) >= side;
  };
  std::vector<taut::Cell> corners;
  while (places.size() < count) {
    const taut::Cell c{int(rng() % unsigned(grid.width() - side + 1)),
                       int(rng() % unsigned(grid.height() - side + 1))};
    if (grid.blocked(c) || (!corners.empty() && !apart(c, corners.back())) ||
        (places.size() + 1 == count && !apart(c, corners.front())))
      continue;
    std::vector<taut::Cell> cells;
    for (int y = c.y; y < c.y + side; ++y)
      for (int x = c.x; x < c.x + side; ++x)
        if (!grid.blocked(x, y)) cells.push_back({x, y});
    corners.push_back(c);
    places.push_back(std::move(cells));
  }
  return places;
}

void BM_Walk(benchmark::State& state, std::string name, int side) {
  Fixture& f = fixture(name);
  const auto places = walk_places(f.graph.grid(), side, 64);
  taut::TangentGraph cur = f.graph, spare;
  size_t i = 0;
  const auto step = [&](taut::UpdateStats* stats) {
    const size_t p = i++ % places.size();
    const auto& before = places[(p + places.size() - 1) % places.size()];
    taut::TangentGraph next = taut::update_graph(
        cur, places[p], i == 1 ? std::vector<taut::Cell>{} : before, stats, &spare);
    spare = std::move(cur);
    cur = std::move(next);
  };
  for (size_t k = 0; k < places.size(); ++k) step(nullptr);  // one untimed round
  std::vector<double> ms;
  taut::UpdateStats stats, total;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    step(&stats);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(t);
    ms.push_back(1e3 * t);
    total.moved_lists += stats.moved_lists;
    total.refilled_slots += stats.refilled_slots;
    total.compactions += stats.compactions;
  }
  std::sort(ms.begin(), ms.end());
  const auto at = [&](double q) {
    return ms.empty() ? 0.0 : ms[size_t(q * double(ms.size() - 1))];
  };
  const double n = double(std::max<size_t>(1, ms.size()));
  state.counters["p50"] = at(0.5);
  state.counters["p90"] = at(0.9);
  state.counters["p99"] = at(0.99);
  state.counters["max"] = at(1.0);
  state.counters["moved"] = double(total.moved_lists) / n;
  state.counters["refilled"] = double(total.refilled_slots) / n;
  state.counters["compactions"] = double(total.compactions) / n;
}

void BM_Rebuild(benchmark::State& state, std::string name, unsigned threads) {
  Fixture& f = fixture(name);
  for (auto _ : state) {
    const taut::TangentGraph g = taut::TangentGraph::build(f.graph.grid(), {threads});
    benchmark::DoNotOptimize(g.edge_count());
  }
  state.counters["edges"] = double(f.graph.edge_count());
}

int register_all() {
  for (const char* m : {"London_2_512", "London_2_1024"}) {
    for (const unsigned threads : {1u, 0u})
      benchmark::RegisterBenchmark(
          (std::string("rebuild/") + m + (threads ? "/threads:1" : "/threads:all")).c_str(),
          BM_Rebuild, m, threads)
          ->Unit(benchmark::kMillisecond);
    for (const int side : {1, 8, 16, 64})
      for (const bool undo : {false, true})
        for (const int variant : {0, 1, 2}) {  // reuse, reuse on one thread, fresh
          const bool reuse = variant < 2;
          const unsigned threads = variant == 1 ? 1 : 0;
          benchmark::RegisterBenchmark(
              (std::string("update/") + m + "/" + std::to_string(side) + "x" +
               std::to_string(side) + (undo ? "/free" : "/block") + (reuse ? "/reuse" : "/fresh") +
               (threads == 1 ? "/threads:1" : ""))
                  .c_str(),
              BM_Update, m, side, undo, reuse, threads)
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime();
        }
    for (const int side : {1, 8, 16, 64})
      benchmark::RegisterBenchmark((std::string("update/") + m + "/" + std::to_string(side) + "x" +
                                    std::to_string(side) + "/walk")
                                       .c_str(),
                                   BM_Walk, m, side)
          ->Unit(benchmark::kMillisecond)
          ->UseManualTime()
          ->MinTime(2.0);
  }
  return 0;
}
const int registered = register_all();

}  // namespace

BENCHMARK_MAIN();
