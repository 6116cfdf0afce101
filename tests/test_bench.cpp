// test_bench.cpp: taut-bench's query sets, its TSV output (one row per run, the documented
// columns, the machine in the header) and the summary's numbers on a small hand-made TSV.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "bench_lib.hpp"
#include "summary.hpp"
#include "taut/errors.hpp"
#include "taut/io/movingai.hpp"

namespace taut::bench {
namespace {

namespace fs = std::filesystem;

const std::string kData = TAUT_TEST_DATA;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / ("taut_bench_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(BenchQueries, RandomPairsAreFreeConnectedOutOfSightAndSeeded) {
  const Grid grid = io::read_movingai_map(kData + "/bench_tiny.map");
  const Regions regions(grid);
  const LineOfSight los(grid);
  const std::vector<Query> a = random_queries(grid, 20, 7), b = random_queries(grid, 20, 7);
  ASSERT_EQ(a.size(), 20u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, int(i));
    EXPECT_FALSE(grid.blocked(a[i].start));
    EXPECT_FALSE(grid.blocked(a[i].goal));
    EXPECT_EQ(regions.label(a[i].start), regions.label(a[i].goal));
    EXPECT_FALSE(los.legal(centre_point(a[i].start), centre_point(a[i].goal)));
    EXPECT_EQ(a[i].start, b[i].start);
    EXPECT_EQ(a[i].goal, b[i].goal);
  }
  EXPECT_NE(random_queries(grid, 20, 8)[0].start, a[0].start);
  // An open map has no pair out of sight.
  EXPECT_THROW(random_queries(Grid(8, 8), 1, 1), std::runtime_error);
}

TEST(BenchQueries, ScenarioProblemsAreSpreadEvenly) {
  std::vector<io::ScenarioProblem> p(10);
  for (int i = 0; i < 10; ++i) p[size_t(i)].start = {i, 0};
  const std::vector<Query> q = scenario_queries(p, 4);
  ASSERT_EQ(q.size(), 4u);
  EXPECT_EQ(q[0].start.x, 0);
  EXPECT_EQ(q[1].start.x, 2);
  EXPECT_EQ(q[2].start.x, 5);
  EXPECT_EQ(q[3].start.x, 7);
  EXPECT_EQ(scenario_queries(p, 0).size(), 10u);
  EXPECT_EQ(scenario_queries(p, 50).size(), 10u);
}

// The row of a smaller K from a run at a larger one: the first K paths found, not the K
// shortest; the time the K-th was found; with fewer than K, the run's status and total time.
TEST(BenchDerive, RowOfSmallerKIsTheFirstKFound) {
  QueryResult r;
  r.status = Status::time_limit;
  for (const auto& [len, ms] : {std::pair{3.0, 2.0}, {4.0, 3.0}, {5.0, 1.0}}) {
    Path p;
    p.points = {{1, 1}, {3, 3}};
    p.length = len;
    p.found_ms = ms;
    r.paths.push_back(p);
  }
  RunRow run = make_row("m", Query{}, "best", 9, r, 10.0);
  const RunRow two = derive_row(run, r, 2, 10.0);
  EXPECT_EQ(two.k, 2);
  EXPECT_EQ(two.status, "k_reached");
  EXPECT_EQ(two.paths, 2u);
  EXPECT_DOUBLE_EQ(two.time_ms, 2.0);
  EXPECT_DOUBLE_EQ(two.shortest, 3.0);
  EXPECT_DOUBLE_EQ(two.mean_length, 4.0);
  EXPECT_DOUBLE_EQ(two.longest, 5.0);
  const RunRow four = derive_row(run, r, 4, 10.0);
  EXPECT_EQ(four.status, "time_limit");
  EXPECT_EQ(four.paths, 3u);
  EXPECT_DOUBLE_EQ(four.time_ms, 10.0);
  EXPECT_DOUBLE_EQ(four.mean_length, 4.0);
}

// What derive_row relies on: for every method but paper, the first K paths a run at a larger K
// finds are exactly the answer of a run at K, and found_ms is the order they were found in.
TEST(BenchDerive, MonotoneMethodsFindTheRunAtKFirst) {
  MapContext ctx("bench_tiny", io::read_movingai_map(kData + "/bench_tiny.map"), 1);
  const auto key = [](const std::vector<Path>& paths) {
    std::set<std::vector<std::pair<int64_t, int64_t>>> out;
    for (const Path& p : paths) {
      std::vector<std::pair<int64_t, int64_t>> pts;
      for (const Point& q : p.points) pts.emplace_back(q.x, q.y);
      out.insert(pts);
    }
    return out;
  };
  for (const std::string& method : method_names()) {
    if (!monotone_in_k(method)) continue;
    for (const Query& q : random_queries(ctx.grid(), 6, 11)) {
      const QueryResult big = ctx.run(method, q, 8, 0, 1);
      std::vector<Path> by_time = big.paths;
      std::stable_sort(by_time.begin(), by_time.end(),
                       [](const Path& a, const Path& b) { return a.found_ms < b.found_ms; });
      for (int k = 1; k <= 5; ++k) {
        const QueryResult small = ctx.run(method, q, k, 0, 1);
        const std::vector<Path> first(by_time.begin(),
                                      by_time.begin() + std::min<ptrdiff_t>(k, ssize(by_time)));
        EXPECT_EQ(key(small.paths), key(first)) << method << " q" << q.id << " K=" << k;
        EXPECT_EQ(small.paths.size(), first.size()) << method << " q" << q.id << " K=" << k;
      }
    }
  }
  EXPECT_FALSE(monotone_in_k("paper"));
}

TEST(BenchTsv, ReaderNamesTheBadLine) {
  const fs::path d = fresh_dir("bad");
  std::ofstream(d / "runs.tsv") << "# c\nmap\tk\nA\t1\nB\n";
  try {
    read_tsv((d / "runs.tsv").string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
  }
  std::ofstream(d / "runs.tsv", std::ios::trunc)
      << "map\tquery\tmethod\tk\tstatus\tpaths\ttime_ms\t"
         "shortest\tmean_length\nA\t0\tbest\tten\tok\t1"
         "\t1\t1\t1\n";
  EXPECT_THROW(summarize(d.string()), InputError);
  EXPECT_THROW(summarize((d / "missing").string()), InputError);
}

// The whole program on a tiny map: one row per (query, method, K), the documented columns, the
// machine in the header, every answer checked, Table I and the summary written.
TEST(BenchProgram, WritesOneCheckedRowPerRun) {
  const fs::path out = fresh_dir("run");
  const std::string cmd = std::string(TAUT_BENCH_EXE) + " --maps " + kData +
                          "/bench_tiny.map --queries 3 --k 2,4 --time-limit 20 --check --out " +
                          out.string() + " > " + (out / "stdout.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp((out / "stdout.txt").string());
  const Table t = read_tsv((out / "runs.tsv").string());
  EXPECT_EQ(t.columns, run_columns());
  for (const char* c : {"map", "query", "method", "k", "time_ms", "paths", "status", "shortest",
                        "mean_length", "peak_partial"})
    EXPECT_NE(std::find(t.columns.begin(), t.columns.end(), c), t.columns.end()) << c;
  ASSERT_EQ(t.rows.size(), 3u * 5 * 2);
  std::set<std::tuple<std::string, std::string, std::string>> seen;
  const size_t c_query = t.column("query", ""), c_method = t.column("method", ""),
               c_k = t.column("k", ""), c_check = t.column("check", ""),
               c_status = t.column("status", ""), c_paths = t.column("paths", ""),
               c_map = t.column("map", "");
  std::map<std::string, int> per_method;
  for (const auto& r : t.rows) {
    EXPECT_EQ(r[c_map], "bench_tiny");
    EXPECT_TRUE(seen.insert({r[c_query], r[c_method], r[c_k]}).second) << "duplicate run";
    EXPECT_EQ(r[c_check], "ok") << r[c_method] << " query " << r[c_query];
    EXPECT_EQ(r[c_status], "k_reached") << r[c_method] << " query " << r[c_query];
    EXPECT_EQ(r[c_paths], r[c_k]);
    ++per_method[r[c_method]];
  }
  for (const std::string& m : method_names()) EXPECT_EQ(per_method[m], 6) << m;
  // The machine and the settings, in the header comments.
  for (const char* key : {"date: ", "cpu: ", "cores: ", "compiler: ", "build_type: ",
                          "time_limit_ms: 20000", "k: 2,4"}) {
    bool found = false;
    for (const std::string& c : t.comments) found = found || c.rfind(key, 0) == 0;
    EXPECT_TRUE(found) << key;
  }
  const Table g = read_tsv((out / "graphs.tsv").string());
  EXPECT_EQ(g.columns, graph_columns());
  ASSERT_EQ(g.rows.size(), 1u);
  EXPECT_EQ(g.rows[0][g.column("width", "")], "24");
  for (const char* f :
       {"summary.md", "time_vs_k.svg", "success_vs_k.svg", "time_per_path_vs_k.svg"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

TEST(BenchProgram, UsageErrorsExitWithTwo) {
  const std::string exe = TAUT_BENCH_EXE;
  const auto rc = [](const std::string& c) {
    const int s = std::system((c + " > /dev/null 2>&1").c_str());
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  };
  EXPECT_EQ(rc(exe + " --methods best,astar"), 2);
  EXPECT_EQ(rc(exe + " --k 10,x"), 2);
  EXPECT_EQ(rc(exe + " --no-such-option"), 2);
  EXPECT_EQ(rc(exe + " --maps /no/such.map --out " + fresh_dir("missing").string()), 3);
  EXPECT_EQ(rc(exe + " summarize /no/such/dir"), 3);
}

// ---- the summary against numbers worked out by hand from tests/data/bench_small ----

TEST(BenchSummary, AggregatesOfTheKnownTsv) {
  const std::vector<Cellwise> all = aggregate(kData + "/bench_small/runs.tsv");
  ASSERT_EQ(all.size(), 4u);
  const auto at = [&](const std::string& m, int k) {
    for (const Cellwise& c : all)
      if (c.method == m && c.k == k) return c;
    ADD_FAILURE() << m << " " << k;
    return Cellwise{};
  };
  EXPECT_EQ(all[0].method, "best");  // taut-bench's order, then K
  EXPECT_EQ(all[0].k, 10);
  EXPECT_EQ(all[3].method, "hastar");
  EXPECT_EQ(all[3].k, 20);
  const Cellwise b10 = at("best", 10), b20 = at("best", 20);
  EXPECT_DOUBLE_EQ(b10.mean_time_ms, 3.0);  // (1 + 2 + 3 + 6) / 4
  EXPECT_DOUBLE_EQ(b20.mean_time_ms, 6.0);  // (3 + 5 + 7 + 9) / 4
  EXPECT_DOUBLE_EQ(b10.success_rate, 1.0);
  EXPECT_NEAR(b10.mean_ms_per_path, 0.3, 1e-12);  // (0.1 + 0.2 + 0.3 + 0.6) / 4
  EXPECT_NEAR(b20.mean_ms_per_path, 0.3, 1e-12);  // (0.15 + 0.25 + 0.35 + 0.45) / 4
  EXPECT_NEAR(b10.mean_shortest_ratio, 1.0, 1e-12);
  EXPECT_NEAR(b10.mean_length_ratio, 1.125, 1e-12);  // (1.1 + 1.2 + 1.1 + 1.1) / 4
  const Cellwise h10 = at("hastar", 10), h20 = at("hastar", 20);
  EXPECT_EQ(h10.runs, 4u);
  EXPECT_DOUBLE_EQ(h10.mean_time_ms, 295.0);  // (100 + 50 + 1000 + 30) / 4
  EXPECT_DOUBLE_EQ(h20.mean_time_ms, 700.0);  // (1000 + 200 + 1000 + 600) / 4
  EXPECT_DOUBLE_EQ(h10.success_rate, 0.75);
  EXPECT_DOUBLE_EQ(h20.success_rate, 0.25);       // time_limit, memory_limit are failures
  EXPECT_NEAR(h10.mean_ms_per_path, 6.0, 1e-12);  // (10 + 5 + 3) / 3
  EXPECT_NEAR(h20.mean_ms_per_path, (1000.0 / 12 + 10 + 37.5) / 3, 1e-12);  // 43.61
  EXPECT_DOUBLE_EQ(h10.mean_paths, 7.5);
  EXPECT_DOUBLE_EQ(h20.mean_paths, 12.0);
  EXPECT_EQ(h10.ratio_runs, 3u);
  EXPECT_NEAR(h10.mean_shortest_ratio, (1.1 + 1.1 + 1.2) / 3, 1e-12);
  EXPECT_NEAR(h20.mean_length_ratio, (1.5 + 1.4 + 1.5) / 3, 1e-12);
  const std::vector<Cellwise> a = aggregate(kData + "/bench_small/runs.tsv", "A");
  ASSERT_EQ(a.size(), 4u);
  EXPECT_DOUBLE_EQ(a[2].mean_time_ms, 75.0);  // hastar K=10 on A
  EXPECT_DOUBLE_EQ(a[3].success_rate, 0.5);
}

TEST(BenchSummary, MarkdownHasTheHandWorkedNumbers) {
  const fs::path d = fresh_dir("summary");
  fs::copy_file(kData + "/bench_small/runs.tsv", d / "runs.tsv");
  fs::copy_file(kData + "/bench_small/graphs.tsv", d / "graphs.tsv");
  const std::vector<std::string> files = summarize(d.string());
  EXPECT_EQ(files.size(), 4u);
  const std::string md = slurp((d / "summary.md").string());
  const auto has = [&](const std::string& line) {
    EXPECT_NE(md.find(line + "\n"), std::string::npos) << "missing line: " << line << "\n" << md;
  };
  has("Made by `taut-bench summarize` from `runs.tsv`: 16 runs, 2 maps, 4 start/goal pairs, "
      "methods `best`, `hastar`, K in {10, 20}. Means are over every map and pair; a run stopped "
      "by the time limit counts with its time (about the limit), so those means are lower "
      "bounds.");
  // Table I.
  has("| A | 64x32 | 1500 | 7 | 12.5 | 300 | 2000 | 100.0 | 3.5 | - | - | - |");
  has("| B | 128x128 | 12000 | 40 | 80.0 | 1200 | 9000 | 50.0 | 20.0 | - | - | - |");
  // Mean time, success, time per path, paths, shortest and mean length ratios: K = 10 then 20.
  has("| 10 | 3.00 | 295.0 |");
  has("| 20 | 6.00 | 700.0 |");
  has("| 10 | 100.0 | 75.0 |");
  has("| 20 | 100.0 | 25.0 |");
  has("| 10 | 0.30 | 6.00 |");
  has("| 20 | 0.30 | 43.61 |");
  has("| 10 | 10.0 | 7.5 |");
  has("| 20 | 20.0 | 12.0 |");
  has("| 10 | 1.000 | 1.133 |");
  has("| 10 | 1.125 | 1.313 |");
  has("| 20 | 1.225 | 1.467 |");
  // Per map.
  has("### A");
  has("| 10 | 1.50 (100) | 75.00 (100) |");
  has("| 20 | 4.00 (100) | 600.0 (50) |");
  has("| 10 | 4.50 (100) | 515.0 (50) |");
  has("| 20 | 8.00 (100) | 800.0 (0) |");
  has("time_limit_ms: 1000");  // the header comments, in the settings block
  // The figures: SVG with the legend and the time-limit line.
  const std::string svg = slurp((d / "time_vs_k.svg").string());
  EXPECT_EQ(svg.rfind("<svg ", 0), 0u);
  EXPECT_NE(svg.find("HA* (8-grid)"), std::string::npos);
  EXPECT_NE(svg.find("best (tangent, K shortest)"), std::string::npos);
  EXPECT_NE(svg.find("time limit"), std::string::npos);
  EXPECT_NE(svg.find(">1 s<"), std::string::npos);
}

}  // namespace
}  // namespace taut::bench
