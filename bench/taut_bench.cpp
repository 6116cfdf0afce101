// taut_bench.cpp: taut-bench, the paper's evaluation as one command: every method on every map,
// query and K, one TSV row per run, Table I per map, then summary.md and SVG figures.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include "bench_lib.hpp"
#include "summary.hpp"
#include "taut/errors.hpp"

#ifndef TAUT_VERSION
#define TAUT_VERSION "unknown"
#endif
#ifndef TAUT_DATA_DIR
#define TAUT_DATA_DIR "data"
#endif

namespace {

using namespace taut;
using namespace taut::bench;
namespace fs = std::filesystem;

const std::vector<std::string> kPaperMaps = {"Berlin_1_256", "Denver_2_512", "Boston_2_256",
                                             "Milan_2_256",  "Moscow_2_256", "London_2_512",
                                             "Sydney_1_256", "Paris_0_512"};

struct Settings {
  std::vector<std::string> maps = kPaperMaps;
  std::string map_dir = std::string(TAUT_DATA_DIR) + "/maps";
  std::string scen_dir;
  int queries = 100;
  uint64_t seed = 1;
  std::vector<int> ks = {10, 20, 30, 40, 80, 160, 320};
  std::vector<std::string> methods = method_names();
  int grid_k_max = 80;
  double time_limit_s = 10;
  int repetitions = 1;
  std::string out = "bench-out";
  bool check = false;
  bool infer = true;
  unsigned build_threads = 1;
  bool summary = true;
  bool quick = false;
  int shard = 1, shards = 1;  // --shard I/N: the units u (0-based) with u % N == I - 1
  bool resume = false;
};

// The comment keys that must agree for --resume (and for scripts/merge_runs.py --shards, which
// also allows the shard to differ): what decides which rows a run writes.
const std::vector<std::string> kSettingKeys = {
    "maps",        "queries",       "k",     "methods",   "grid_k_max", "time_limit_ms",
    "repetitions", "build_threads", "infer", "rhcf_seed", "shard"};

std::string setting(const std::vector<std::string>& comments, const std::string& key) {
  for (const std::string& c : comments)
    if (c.rfind(key + ": ", 0) == 0) return c.substr(key.size() + 2);
  return "";
}

// A TSV file of a previous run as its lines: comments (without "# "), the header, and every
// complete row (a last line without its newline, or of the wrong width, was cut by a stop and
// is left out).
struct PreviousTsv {
  std::vector<std::string> comments, rows;
  std::string header;
};
PreviousTsv read_previous(const std::string& path) {
  PreviousTsv t;
  std::ifstream in(path, std::ios::binary);
  if (!in) return t;
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  size_t width = 0;
  for (size_t at = 0; at < text.size();) {
    const size_t nl = text.find('\n', at);
    if (nl == std::string::npos) break;  // cut in the middle of a line
    const std::string line = text.substr(at, nl - at);
    at = nl + 1;
    if (line.rfind("# ", 0) == 0) {
      t.comments.push_back(line.substr(2));
    } else if (t.header.empty()) {
      t.header = line;
      width = size_t(std::count(line.begin(), line.end(), '\t'));
    } else if (!line.empty() && size_t(std::count(line.begin(), line.end(), '\t')) == width) {
      t.rows.push_back(line);
    }
  }
  return t;
}

std::string field(const std::string& row, size_t index) {
  size_t at = 0;
  for (size_t i = 0; i < index; ++i) at = row.find('\t', at) + 1;
  return row.substr(at, row.find('\t', at) - at);
}

std::string join(const auto& v, const char* sep = ",") {
  std::ostringstream s;
  bool first = true;
  for (const auto& x : v) {
    s << (first ? "" : sep) << x;
    first = false;
  }
  return s.str();
}

std::string duration(double seconds) {
  char buf[32];
  const long s = long(seconds + 0.5);
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  return buf;
}

// A one-line progress bar on stderr, redrawn in place; only used on a terminal.
class Progress {
 public:
  Progress(size_t total, bool enabled) : total_(total), enabled_(enabled), t0_(clock::now()) {}
  void update(size_t done, const std::string& what) {
    if (!enabled_) return;
    const double el = std::chrono::duration<double>(clock::now() - t0_).count();
    const int width = 30;
    const int fill = total_ ? int(double(done) / double(total_) * width) : width;
    std::string bar(size_t(fill), '#');
    bar.resize(width, '-');
    const double eta = done ? el / double(done) * double(total_ - done) : 0;
    std::fprintf(stderr, "\r[%s] %3d%% %zu/%zu  %s  %s elapsed, ~%s left\x1b[K", bar.c_str(),
                 total_ ? int(100.0 * double(done) / double(total_)) : 100, done, total_,
                 what.c_str(), duration(el).c_str(), duration(eta).c_str());
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  using clock = std::chrono::steady_clock;
  size_t total_;
  bool enabled_;
  clock::time_point t0_;
};

std::string map_path(const Settings& s, const std::string& m) {
  if (m.find('/') != std::string::npos || m.ends_with(".map")) return m;
  return (fs::path(s.map_dir) / (m + ".map")).string();
}
std::string map_name(const std::string& m) {
  std::string n = fs::path(m).filename().string();
  if (n.ends_with(".map")) n.resize(n.size() - 4);
  return n;
}

std::vector<int> ks_for(const Settings& s, const std::string& method) {
  std::vector<int> out;
  for (int k : s.ks)
    if (!(method == "hastar" || method == "htheta") || k <= s.grid_k_max) out.push_back(k);
  return out;
}

int run_bench(const Settings& s, const std::string& command_line) {
  fs::create_directories(s.out);
  const std::string runs_path = (fs::path(s.out) / "runs.tsv").string();
  const std::string graphs_path = (fs::path(s.out) / "graphs.tsv").string();
  // --resume: the finished units of the previous run in this directory are kept (read before
  // the files are written again).
  PreviousTsv old_runs, old_graphs;
  if (s.resume) {
    old_runs = read_previous(runs_path);
    old_graphs = read_previous(graphs_path);
  }

  const MachineInfo mi = machine_info();
  std::vector<std::string> comments = {
      "taut-bench " TAUT_VERSION,
      "command: " + command_line,
      "date: " + mi.date,
      "cpu: " + mi.cpu,
      "cores: " + std::to_string(mi.cores),
      "compiler: " + mi.compiler,
      "build_type: " + mi.build_type,
      "maps: " + join(s.maps),
      s.scen_dir.empty()
          ? "queries: " + std::to_string(s.queries) + " random pairs per map, seed " +
                std::to_string(s.seed) + " (both free, one region, not in sight)"
          : "queries: " + (s.queries > 0 ? std::to_string(s.queries) : std::string("all")) +
                " problems per map spread over " + s.scen_dir + "/MAP.map.scen",
      "k: " + join(s.ks),
      "methods: " + join(s.methods),
      "grid_k_max: " + std::to_string(s.grid_k_max) + " (hastar and htheta only up to this K)",
      "time_limit_ms: " + std::to_string(int64_t(s.time_limit_s * 1000)),
      "repetitions: " + std::to_string(s.repetitions) + " (time_ms is the median)",
      "build_threads: " + std::to_string(s.build_threads),
      std::string("infer: ") +
          (s.infer ? "on (every method but paper runs once per query, at its largest K; the row of "
                     "a smaller K is the moment its K-th path was found, inferred = 1)"
                   : "off (one run per K)"),
      "rhcf_seed: " + std::to_string(s.seed),
      "shard: " + std::to_string(s.shard) + "/" + std::to_string(s.shards) +
          " (the (map, query) units u, counted from 0 over the maps in order, with u % " +
          std::to_string(s.shards) + " = " + std::to_string(s.shard - 1) + ")",
  };
  // The units (map, query) already complete in the previous runs.tsv: every row of each.
  std::set<std::pair<std::string, std::string>> done_units;
  std::vector<std::string> kept_rows, kept_graphs;
  if (s.resume && !old_runs.header.empty()) {
    for (const std::string& key : kSettingKeys)
      if (setting(old_runs.comments, key) != setting(comments, key))
        throw InputError(runs_path, 0,
                         "--resume: made with other settings (" + key + ": '" +
                             setting(old_runs.comments, key) + "' there, '" +
                             setting(comments, key) + "' now)");
    if (old_runs.header != join(run_columns(), "\t"))
      throw InputError(runs_path, 0, "--resume: other columns than this taut-bench writes");
    size_t rows_per_unit = 0;
    for (const std::string& method : s.methods) rows_per_unit += ks_for(s, method).size();
    std::map<std::pair<std::string, std::string>, size_t> count;
    for (const std::string& r : old_runs.rows) ++count[{field(r, 0), field(r, 1)}];
    for (const auto& [unit, n] : count)
      if (n == rows_per_unit) done_units.insert(unit);
    for (const std::string& r : old_runs.rows)
      if (done_units.count({field(r, 0), field(r, 1)})) kept_rows.push_back(r);
    if (old_graphs.header == join(graph_columns(), "\t")) kept_graphs = old_graphs.rows;
    comments.push_back("resumed: " + std::to_string(done_units.size()) +
                       " finished (map, query) units kept from the previous runs.tsv");
  }
  std::set<std::string> graphs_done;
  for (const std::string& r : kept_graphs) graphs_done.insert(field(r, 0));

  // Each file is written whole under a temporary name and renamed into place, then appended
  // to: a stop while a resumed run rewrites it cannot lose the rows it keeps.
  const auto start_file = [&](const std::string& path, const std::vector<std::string>& columns,
                              const std::vector<std::string>& rows) {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      for (const std::string& c : comments) f << "# " << c << '\n';
      f << join(columns, "\t") << '\n';
      for (const std::string& r : rows) f << r << '\n';
      if (!f.flush()) throw InputError(s.out, 0, "cannot write runs.tsv and graphs.tsv there");
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw InputError(path, 0, "cannot write file: " + ec.message());
  };
  start_file(runs_path, run_columns(), kept_rows);
  start_file(graphs_path, graph_columns(), kept_graphs);
  std::ofstream runs(runs_path, std::ios::binary | std::ios::app),
      graphs(graphs_path, std::ios::binary | std::ios::app);
  if (!runs || !graphs) throw InputError(s.out, 0, "cannot write runs.tsv and graphs.tsv there");

  // Load everything first so that a bad map or scenario fails before hours of work.
  std::vector<std::pair<Grid, std::vector<Query>>> inputs;
  for (const std::string& m : s.maps) {
    Grid grid = io::read_movingai_map(map_path(s, m));
    std::vector<Query> qs;
    if (!s.scen_dir.empty()) {
      const std::string scen = (fs::path(s.scen_dir) / (map_name(m) + ".map.scen")).string();
      const auto problems = io::read_scenario(scen);
      io::validate_scenario(problems, grid, scen, map_name(m) + ".map");
      qs = scenario_queries(problems, s.queries);
    } else {
      qs = random_queries(grid, s.queries, s.seed);
    }
    inputs.emplace_back(std::move(grid), std::move(qs));
  }
  // This run's units: the shard's share, less those finished before.
  std::vector<std::vector<bool>> todo(inputs.size());
  size_t total = 0, unit = 0;
  for (size_t mi_ = 0; mi_ < inputs.size(); ++mi_) {
    const std::string name = map_name(s.maps[mi_]);
    for (const Query& q : inputs[mi_].second) {
      const bool mine = int(unit++ % size_t(s.shards)) == s.shard - 1;
      todo[mi_].push_back(mine && !done_units.count({name, std::to_string(q.id)}));
      if (todo[mi_].back())
        for (const std::string& method : s.methods) total += ks_for(s, method).size();
    }
  }
  Progress progress(total, isatty(STDERR_FILENO));
  size_t done = 0;
  const double limit_ms = s.time_limit_s * 1000;
  const auto wall0 = std::chrono::steady_clock::now();

  for (size_t mi_ = 0; mi_ < s.maps.size(); ++mi_) {
    const std::string name = map_name(s.maps[mi_]);
    if (std::find(todo[mi_].begin(), todo[mi_].end(), true) == todo[mi_].end()) continue;
    MapContext ctx(name, inputs[mi_].first, s.build_threads);
    const std::vector<Query>& qs = inputs[mi_].second;
    const auto uses = [&](const char* m) {
      return std::find(s.methods.begin(), s.methods.end(), m) != s.methods.end();
    };
    progress.update(done, name + ": building");
    // The tangent graph is always built: Table I reports it.
    ctx.graph();
    if (uses("hastar") || uses("htheta")) ctx.hastar();
    if (uses("rhcf")) ctx.rhcf();
    const Grid& grid = ctx.grid();
    const int64_t free_cells = int64_t(grid.width()) * grid.height() - grid.blocked_count();
    const auto ms_or_dash = [](bool built, double ms) {
      if (!built) return std::string("-");
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.1f", ms);
      return std::string(buf);
    };
    char build_ms[32];
    std::snprintf(build_ms, sizeof build_ms, "%.1f", ctx.graph_build_ms());
    const bool rh = uses("rhcf"), ha = uses("hastar") || uses("htheta");
    const MapContext::GraphSize size =
        ctx.graph_size((fs::path(s.out) / "graphs" / (name + ".tgraph")).string());
    if (!graphs_done.count(name)) {  // a resumed run keeps the row it has
      graphs << name << '\t' << grid.width() << '\t' << grid.height() << '\t' << free_cells << '\t'
             << ctx.words().obstacle_count() << '\t' << build_ms << '\t' << ctx.graph().node_count()
             << '\t' << ctx.graph().edge_count() << '\t' << size.bytes << '\t' << size.kind << '\t'
             << ms_or_dash(ha, ctx.hastar_build_ms()) << '\t' << ms_or_dash(rh, ctx.rhcf_build_ms())
             << '\t' << (rh ? std::to_string(ctx.rhcf().node_count()) : "-") << '\t'
             << (rh ? std::to_string(ctx.rhcf().edge_count()) : "-") << '\n';
    }
    graphs.flush();

    for (size_t qi = 0; qi < qs.size(); ++qi) {
      if (!todo[mi_][qi]) continue;
      const Query& q = qs[qi];
      for (const std::string& method : s.methods) {
        const std::vector<int> ks = ks_for(s, method);
        // A monotone method runs once, at the largest K; the row of each K comes from the time
        // its K-th path was found (derive_row). Paper's layer width is K: one run per K.
        const bool once = s.infer && monotone_in_k(method);
        for (size_t ki = 0; ki < ks.size(); ki = once ? ks.size() : ki + 1) {
          const int k_run = once ? ks.back() : ks[ki];
          progress.update(done, name + " q" + std::to_string(q.id) + " " + method +
                                    " K=" + std::to_string(k_run));
          std::vector<std::vector<double>> times(ks.size());
          QueryResult r;
          for (int rep = 0; rep < s.repetitions; ++rep) {
            const auto t0 = std::chrono::steady_clock::now();
            r = ctx.run(method, q, k_run, limit_ms, s.seed);
            const double ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count();
            for (size_t j = once ? 0 : ki; j <= (once ? ks.size() - 1 : ki); ++j)
              times[j].push_back(once ? derive_row(RunRow{}, r, ks[j], ms).time_ms : ms);
          }
          const std::string check = s.check ? ctx.check(method, q, r) : "-";
          if (check != "-" && check != "ok")
            std::fprintf(stderr, "\ntaut-bench: CHECK FAILED %s q%d %s K=%d: %s\n", name.c_str(),
                         q.id, method.c_str(), k_run, check.c_str());
          for (size_t j = once ? 0 : ki; j <= (once ? ks.size() - 1 : ki); ++j) {
            std::sort(times[j].begin(), times[j].end());
            const double median = times[j][times[j].size() / 2];
            RunRow row = make_row(name, q, method, k_run, r, median);
            if (once) {
              row = derive_row(row, r, ks[j], median);
              row.inferred = ks[j] != k_run;
            }
            row.check = check;
            write_run_row(runs, row);
            ++done;
          }
          runs.flush();
        }
      }
    }
    if (!isatty(STDERR_FILENO))
      std::fprintf(
          stderr, "taut-bench: %s done (%zu/%zu runs, %s)\n", name.c_str(), done, total,
          duration(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count())
              .c_str());
  }
  progress.update(done, "done");
  progress.finish();
  std::printf("taut-bench: wrote %s and %s\n", runs_path.c_str(), graphs_path.c_str());
  return 0;
}

void print_summary(const std::string& dir) {
  for (const std::string& f : summarize(dir)) std::printf("taut-bench: wrote %s\n", f.c_str());
  const std::vector<Cellwise> all = aggregate((fs::path(dir) / "runs.tsv").string());
  std::printf("%-8s %5s %6s %12s %9s %12s %8s\n", "method", "K", "runs", "mean_ms", "success",
              "ms_per_path", "paths");
  for (const Cellwise& c : all)
    std::printf("%-8s %5d %6zu %12.2f %8.1f%% %12.3f %8.1f\n", c.method.c_str(), c.k, c.runs,
                c.mean_time_ms, 100 * c.success_rate, c.mean_ms_per_path, c.mean_paths);
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  CLI::App app{
      "taut-bench: the paper's evaluation (tangent searches best and paper against HA*, HTheta* "
      "and RHCF) as one command. Writes DIR/runs.tsv (one row per map, query, method and K), "
      "DIR/graphs.tsv (Table I), DIR/summary.md and DIR/*.svg. Defaults reproduce the paper: "
      "eight city maps, 100 random pairs each, K in {10,...,320}, 10 s per query."};
  app.set_version_flag("--version", TAUT_VERSION);
  std::string k_list, method_list, map_list;
  app.add_flag("--quick", s.quick,
               "CI mode: Berlin_1_256, 10 pairs, K in {10,40,160}, 2 s limit (explicit options "
               "still win)");
  app.add_option("--out", s.out, "output directory")->capture_default_str();
  app.add_option("--maps", map_list,
                 "comma-separated map names (looked up in --map-dir) or .map paths");
  app.add_option("--map-dir", s.map_dir, "where map names are looked up")->capture_default_str();
  app.add_option("--scen", s.scen_dir,
                 "take the pairs from DIR/MAP.map.scen (spread evenly) instead of random ones");
  app.add_option("--queries", s.queries, "pairs per map (with --scen: 0 = all)")
      ->capture_default_str();
  app.add_option("--seed", s.seed, "seed of the random pairs and of RHCF")->capture_default_str();
  app.add_option("-k,--k", k_list, "comma-separated K values");
  app.add_option("--methods", method_list, "comma-separated: best,paper,hastar,htheta,rhcf");
  app.add_option("--grid-k-max", s.grid_k_max, "largest K run with hastar and htheta")
      ->capture_default_str();
  app.add_option("--time-limit", s.time_limit_s, "seconds per query")->capture_default_str();
  app.add_option("--repetitions", s.repetitions, "runs per row; time_ms is their median")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--build-threads", s.build_threads,
                 "threads of the tangent graph build timed for Table I (0 = all)")
      ->capture_default_str();
  app.add_flag(
      "--check", s.check,
      "check every answer: ends, legal segments, lengths, distinct classes (column check)");
  bool no_infer = false, no_summary = false;
  app.add_flag("--no-infer", no_infer,
               "run every K separately (default: every method but paper runs once at its largest "
               "K and the row of a smaller K is the time its K-th path was found)");
  app.add_flag("--no-summary", no_summary, "do not write summary.md and the figures");
  std::string shard_text;
  app.add_option("--shard", shard_text,
                 "run only share I of N (I in 1..N) of the (map, query) units, round robin; "
                 "scripts/merge_runs.py --shards merges the N outputs")
      ->type_name("I/N");
  app.add_flag("--resume", s.resume,
               "keep the finished (map, query) units of --out's runs.tsv (same settings) and run "
               "only the others");
  std::string summarize_dir;
  CLI::App* sum =
      app.add_subcommand("summarize", "turn DIR/runs.tsv into DIR/summary.md and figures");
  sum->add_option("dir", summarize_dir, "a taut-bench output directory")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  const auto split = [](const std::string& text) {
    std::vector<std::string> out;
    std::stringstream ss(text);
    for (std::string item; std::getline(ss, item, ',');)
      if (!item.empty()) out.push_back(item);
    return out;
  };
  try {
    if (*sum) {
      print_summary(summarize_dir);
      return 0;
    }
    if (s.quick) {
      if (!app.count("--maps")) s.maps = {"Berlin_1_256"};
      if (!app.count("--queries")) s.queries = 10;
      if (!app.count("--k")) s.ks = {10, 40, 160};
      if (!app.count("--time-limit")) s.time_limit_s = 2;
      if (!app.count("--out")) s.out = "bench-quick";
    }
    if (!map_list.empty()) s.maps = split(map_list);
    if (!k_list.empty()) {
      s.ks.clear();
      for (const std::string& k : split(k_list)) {
        size_t used = 0;
        int v = 0;
        try {
          v = std::stoi(k, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != k.size() || v < 1) {
          std::fprintf(stderr, "taut-bench: --k: '%s' is not a positive integer\n", k.c_str());
          return 2;
        }
        s.ks.push_back(v);
      }
      std::sort(s.ks.begin(), s.ks.end());
      s.ks.erase(std::unique(s.ks.begin(), s.ks.end()), s.ks.end());
    }
    if (!method_list.empty()) {
      s.methods = split(method_list);
      for (const std::string& m : s.methods)
        if (std::find(method_names().begin(), method_names().end(), m) == method_names().end()) {
          std::fprintf(stderr, "taut-bench: --methods: unknown method '%s' (known: %s)\n",
                       m.c_str(), join(method_names()).c_str());
          return 2;
        }
    }
    if (s.maps.empty() || s.ks.empty() || s.methods.empty() || s.time_limit_s <= 0 ||
        (s.scen_dir.empty() && s.queries < 1)) {
      std::fprintf(stderr,
                   "taut-bench: need at least one map, K and method, a positive time limit and "
                   "(without --scen) at least one query\n");
      return 2;
    }
    if (!shard_text.empty()) {
      const size_t slash = shard_text.find('/');
      int i = 0, n = 0;
      size_t used_i = 0, used_n = 0;
      try {
        if (slash != std::string::npos) {
          i = std::stoi(shard_text.substr(0, slash), &used_i);
          n = std::stoi(shard_text.substr(slash + 1), &used_n);
        }
      } catch (const std::exception&) {
        used_i = 0;
      }
      if (slash == std::string::npos || used_i != slash || used_i == 0 ||
          used_n != shard_text.size() - slash - 1 || n < 1 || i < 1 || i > n) {
        std::fprintf(stderr, "taut-bench: --shard: '%s' is not I/N with 1 <= I <= N\n",
                     shard_text.c_str());
        return 2;
      }
      s.shard = i;
      s.shards = n;
    }
    s.infer = !no_infer;
    s.summary = !no_summary;
    std::string command_line;
    for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
    const int rc = run_bench(s, command_line);
    if (rc == 0 && s.summary) print_summary(s.out);
    return rc;
  } catch (const InputError& e) {
    std::fprintf(stderr, "taut-bench: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "taut-bench: %s\n", e.what());
    return 3;
  }
}
