// bench_lib.cpp: query sets, method dispatch, answer checks, machine description, TSV files.
#include "bench_lib.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "taut/errors.hpp"
#include "taut/io/graph_file.hpp"
#include "taut/verify.hpp"

#ifndef TAUT_BUILD_TYPE
#define TAUT_BUILD_TYPE "unknown"
#endif

namespace taut::bench {

std::vector<Query> random_queries(const Grid& grid, int count, uint64_t seed) {
  const Regions regions(grid);
  const LineOfSight los(grid);
  std::mt19937_64 rng(seed);
  const auto random_cell = [&]() {
    return Cell{int(rng() % uint64_t(grid.width())), int(rng() % uint64_t(grid.height()))};
  };
  std::vector<Query> out;
  const uint64_t max_tries = 100000 + uint64_t(std::max(count, 0)) * 10000;
  for (uint64_t tries = 0; int(out.size()) < count; ++tries) {
    if (tries >= max_tries)
      throw std::runtime_error("found only " + std::to_string(out.size()) + " of " +
                               std::to_string(count) +
                               " start/goal pairs (free, connected, not in sight) in " +
                               std::to_string(max_tries) + " tries");
    const Cell s = random_cell(), g = random_cell();
    if (grid.blocked(s) || grid.blocked(g) || regions.label(s) != regions.label(g)) continue;
    if (los.legal(centre_point(s), centre_point(g))) continue;
    out.push_back({int(out.size()), s, g});
  }
  return out;
}

std::vector<Query> scenario_queries(const std::vector<io::ScenarioProblem>& problems, int count) {
  const size_t n = problems.size();
  const size_t want = count <= 0 ? n : std::min(n, size_t(count));
  std::vector<Query> out;
  for (size_t i = 0; i < want; ++i) {
    const io::ScenarioProblem& p = problems[i * n / want];
    out.push_back({int(i), p.start, p.goal});
  }
  return out;
}

const std::vector<std::string>& method_names() {
  static const std::vector<std::string> names = {"best", "paper", "hastar", "htheta", "rhcf"};
  return names;
}

bool monotone_in_k(const std::string& method) {
  return method != "paper";
}

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Builds *slot with make() on first use and records how long that took in ms.
template <class T, class Make>
const T& built_once(std::unique_ptr<T>& slot, double& ms, Make&& make) {
  if (!slot) {
    const auto t0 = std::chrono::steady_clock::now();
    slot = std::make_unique<T>(make());
    ms = ms_since(t0);
  }
  return *slot;
}

}  // namespace

MapContext::MapContext(std::string name, Grid grid, unsigned build_threads)
    : name_(std::move(name)), grid_(std::move(grid)), threads_(build_threads) {}

const TangentGraph& MapContext::graph() {
  return built_once(graph_, graph_ms_, [&] { return TangentGraph::build(grid_, {threads_}); });
}

const baselines::HomotopyAStar& MapContext::hastar() {
  return built_once(hastar_, hastar_ms_, [&] { return baselines::HomotopyAStar(grid_); });
}

const baselines::Rhcf& MapContext::rhcf() {
  return built_once(rhcf_, rhcf_ms_, [&] { return baselines::Rhcf(grid_); });
}

const HomotopyWords& MapContext::words() {
  if (!words_) words_ = std::make_unique<HomotopyWords>(grid_);
  return *words_;
}

MapContext::GraphSize MapContext::graph_size(const std::string& save_path) {
  std::filesystem::create_directories(std::filesystem::path(save_path).parent_path());
  io::save_graph(graph(), save_path);
  return {size_t(std::filesystem::file_size(save_path)), "file"};
}

QueryResult MapContext::run(const std::string& method, const Query& q, int k, double time_limit_ms,
                            uint64_t seed) {
  if (method == "best" || method == "paper") {
    QueryOptions o;
    o.k = k;
    o.search = method == "best" ? SearchKind::best : SearchKind::paper;
    o.budget.time_limit_ms = time_limit_ms;
    return find_paths(graph(), q.start, q.goal, o, workspace_);
  }
  baselines::BaselineOptions o;
  o.k = k;
  o.budget.time_limit_ms = time_limit_ms;
  o.seed = seed;
  if (method == "hastar") return hastar().find_paths(q.start, q.goal, o);
  if (method == "htheta")
    return hastar().find_paths(q.start, q.goal, o, baselines::GridMethod::htheta);
  if (method == "rhcf") return rhcf().find_paths(q.start, q.goal, o);
  throw std::invalid_argument("unknown method '" + method + "'");
}

std::string MapContext::check(const std::string& method, const Query& q, const QueryResult& r) {
  if (method == "best" || method == "paper") {
    const VerifyReport report = verify_answer(grid_, q.start, q.goal, r.paths);
    return report.ok() ? "ok" : report.problems.front();
  }
  if (!los_) los_ = std::make_unique<LineOfSight>(grid_);
  const HomotopyWords& hw = words();
  std::set<HomotopyWords::Word> seen;
  for (size_t i = 0; i < r.paths.size(); ++i) {
    const Path& p = r.paths[i];
    const std::string at = "path " + std::to_string(i) + ": ";
    if (p.points.size() < 2) return at + "fewer than two points";
    if (p.points.front() != centre_point(q.start) || p.points.back() != centre_point(q.goal))
      return at + "does not join the start and goal centres";
    double length = 0;
    for (size_t j = 1; j < p.points.size(); ++j) {
      if (!los_->legal(p.points[j - 1], p.points[j]))
        return at + "segment " + std::to_string(j) + " is not legal";
      length += map_length(p.points[j - 1], p.points[j]);
    }
    if (std::abs(length - p.length) > 1e-6 * std::max(1.0, length))
      return at + "stated length differs from the polyline's";
    if (!seen.insert(hw.word(p.points)).second)
      return at + "same homotopy class as an earlier path";
  }
  return "ok";
}

MachineInfo machine_info() {
  MachineInfo m;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const size_t colon = line.find(':');
    if (colon != std::string::npos) m.cpu = line.substr(line.find_first_not_of(" \t", colon + 1));
    break;
  }
  if (m.cpu.empty()) m.cpu = "unknown";
  m.cores = std::thread::hardware_concurrency();
#if defined(__clang__)
  m.compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
  m.compiler = "GCC " __VERSION__;
#else
  m.compiler = "unknown";
#endif
  m.build_type = TAUT_BUILD_TYPE;
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  m.date = buf;
  return m;
}

const std::vector<std::string>& run_columns() {
  static const std::vector<std::string> c = {
      "map",         "query",   "start_x",    "start_y",      "goal_x",   "goal_y",
      "method",      "k",       "status",     "paths",        "time_ms",  "shortest",
      "mean_length", "longest", "expansions", "peak_partial", "inferred", "check"};
  return c;
}

const std::vector<std::string>& graph_columns() {
  static const std::vector<std::string> c = {"map",
                                             "width",
                                             "height",
                                             "free_cells",
                                             "obstacles",
                                             "build_ms",
                                             "nodes",
                                             "edges",
                                             "graph_bytes",
                                             "graph_bytes_kind",
                                             "hastar_build_ms",
                                             "rhcf_build_ms",
                                             "voronoi_nodes",
                                             "voronoi_edges"};
  return c;
}

RunRow make_row(const std::string& map, const Query& q, const std::string& method, int k,
                const QueryResult& r, double time_ms) {
  RunRow row;
  row.map = map;
  row.query = q;
  row.method = method;
  row.k = k;
  row.status = std::string(to_string(r.status));
  row.paths = r.paths.size();
  row.time_ms = time_ms;
  if (!r.paths.empty()) {
    double sum = 0;
    row.shortest = r.paths.front().length;
    row.longest = r.paths.front().length;
    for (const Path& p : r.paths) {
      sum += p.length;
      row.shortest = std::min(row.shortest, p.length);
      row.longest = std::max(row.longest, p.length);
    }
    row.mean_length = sum / double(r.paths.size());
  }
  row.expansions = r.stats.expansions;
  row.peak_partial = r.stats.peak_partial_paths;
  return row;
}

RunRow derive_row(const RunRow& run, const QueryResult& r, int k, double total_ms) {
  std::vector<size_t> order(r.paths.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return r.paths[a].found_ms < r.paths[b].found_ms; });
  RunRow row = run;
  row.k = k;
  const bool reached = order.size() >= size_t(k);
  if (reached) order.resize(size_t(k));
  row.status = reached ? std::string(to_string(Status::k_reached)) : run.status;
  row.time_ms = reached ? r.paths[order.back()].found_ms : total_ms;
  row.paths = order.size();
  row.shortest = row.mean_length = row.longest = 0;
  if (!order.empty()) {
    double sum = 0;
    row.shortest = row.longest = r.paths[order.front()].length;
    for (size_t i : order) {
      sum += r.paths[i].length;
      row.shortest = std::min(row.shortest, r.paths[i].length);
      row.longest = std::max(row.longest, r.paths[i].length);
    }
    row.mean_length = sum / double(order.size());
  }
  return row;
}

namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

void write_run_row(std::ostream& out, const RunRow& r) {
  const bool any = r.paths > 0;
  out << r.map << '\t' << r.query.id << '\t' << r.query.start.x << '\t' << r.query.start.y << '\t'
      << r.query.goal.x << '\t' << r.query.goal.y << '\t' << r.method << '\t' << r.k << '\t'
      << r.status << '\t' << r.paths << '\t' << fixed(r.time_ms, 3) << '\t'
      << (any ? fixed(r.shortest, 4) : "-") << '\t' << (any ? fixed(r.mean_length, 4) : "-") << '\t'
      << (any ? fixed(r.longest, 4) : "-") << '\t' << r.expansions << '\t' << r.peak_partial << '\t'
      << (r.inferred ? 1 : 0) << '\t' << r.check << '\n';
}

size_t Table::column(const std::string& name, const std::string& file) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw InputError(file, 0, "no column '" + name + "' in the header");
  return size_t(it - columns.begin());
}

Table read_tsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the file");
  Table t;
  std::string line;
  int line_no = 0;
  const auto split = [](const std::string& s) {
    std::vector<std::string> f;
    size_t b = 0;
    while (true) {
      const size_t e = s.find('\t', b);
      f.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
      if (e == std::string::npos) break;
      b = e + 1;
    }
    return f;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {
      t.comments.push_back(line.substr(line.size() > 1 && line[1] == ' ' ? 2 : 1));
      continue;
    }
    std::vector<std::string> f = split(line);
    if (t.columns.empty()) {
      t.columns = std::move(f);
      continue;
    }
    if (f.size() != t.columns.size())
      throw InputError(path, line_no,
                       "expected " + std::to_string(t.columns.size()) +
                           " tab-separated fields, got " + std::to_string(f.size()));
    t.rows.push_back(std::move(f));
    t.row_lines.push_back(line_no);
  }
  if (t.columns.empty()) throw InputError(path, line_no, "no header line");
  return t;
}

}  // namespace taut::bench
