// summary.cpp: aggregates of runs.tsv, the Markdown summary and the hand-written SVG figures.
#include "summary.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "bench_lib.hpp"
#include "taut/errors.hpp"
#include "taut/io/svg.hpp"

namespace taut::bench {

using io::xml_escape;

namespace {

struct Run {
  std::string map;
  int query = 0;
  std::string method;
  int k = 0;
  std::string status;
  size_t paths = 0;
  double time_ms = 0;
  double shortest = NAN;
  double mean_length = NAN;
};

double parse_number(const std::string& s, const std::string& file, int line,
                    const std::string& column) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size())
    throw InputError(file, line, "column " + column + ": expected a number, got '" + s + "'");
  return v;
}

std::vector<Run> load_runs(const std::string& path, Table* table_out = nullptr) {
  Table t = read_tsv(path);
  const size_t c_map = t.column("map", path), c_query = t.column("query", path),
               c_method = t.column("method", path), c_k = t.column("k", path),
               c_status = t.column("status", path), c_paths = t.column("paths", path),
               c_time = t.column("time_ms", path), c_short = t.column("shortest", path),
               c_mean = t.column("mean_length", path);
  std::vector<Run> runs;
  for (size_t i = 0; i < t.rows.size(); ++i) {
    const auto& f = t.rows[i];
    const int line = t.row_lines[i];
    Run r;
    r.map = f[c_map];
    r.query = int(parse_number(f[c_query], path, line, "query"));
    r.method = f[c_method];
    r.k = int(parse_number(f[c_k], path, line, "k"));
    r.status = f[c_status];
    r.paths = size_t(parse_number(f[c_paths], path, line, "paths"));
    r.time_ms = parse_number(f[c_time], path, line, "time_ms");
    if (r.paths > 0) {
      r.shortest = parse_number(f[c_short], path, line, "shortest");
      r.mean_length = parse_number(f[c_mean], path, line, "mean_length");
    }
    runs.push_back(std::move(r));
  }
  if (table_out) *table_out = std::move(t);
  return runs;
}

// Known methods in taut-bench's order, then any others alphabetically.
std::vector<std::string> ordered_methods(const std::vector<Run>& runs) {
  std::set<std::string> present;
  for (const Run& r : runs) present.insert(r.method);
  std::vector<std::string> out;
  for (const std::string& m : method_names())
    if (present.erase(m)) out.push_back(m);
  out.insert(out.end(), present.begin(), present.end());
  return out;
}

std::vector<Cellwise> aggregate_runs(const std::vector<Run>& all, const std::string& map) {
  std::vector<Run> runs;
  for (const Run& r : all)
    if (map.empty() || r.map == map) runs.push_back(r);
  std::map<std::pair<std::string, int>, double> best_shortest;  // (map, query) -> length
  for (const Run& r : runs)
    if (r.method == "best" && r.paths > 0)
      best_shortest.emplace(std::pair{r.map, r.query}, r.shortest);
  std::vector<Cellwise> out;
  std::set<int> ks;
  for (const Run& r : runs) ks.insert(r.k);
  for (const std::string& m : ordered_methods(runs))
    for (int k : ks) {
      Cellwise c;
      c.method = m;
      c.k = k;
      size_t with_paths = 0;
      double time_sum = 0, per_path_sum = 0, paths_sum = 0, ratio_sum = 0, mean_ratio_sum = 0;
      size_t success = 0;
      for (const Run& r : runs) {
        if (r.method != m || r.k != k) continue;
        ++c.runs;
        time_sum += r.time_ms;
        paths_sum += double(r.paths);
        if (r.status == "k_reached") ++success;
        if (r.paths > 0) {
          ++with_paths;
          per_path_sum += r.time_ms / double(r.paths);
          const auto it = best_shortest.find({r.map, r.query});
          if (it != best_shortest.end() && it->second > 0) {
            ++c.ratio_runs;
            ratio_sum += r.shortest / it->second;
            mean_ratio_sum += r.mean_length / it->second;
          }
        }
      }
      if (c.runs == 0) continue;
      c.mean_time_ms = time_sum / double(c.runs);
      c.success_rate = double(success) / double(c.runs);
      c.mean_paths = paths_sum / double(c.runs);
      c.mean_ms_per_path = with_paths ? per_path_sum / double(with_paths) : NAN;
      c.mean_shortest_ratio = c.ratio_runs ? ratio_sum / double(c.ratio_runs) : NAN;
      c.mean_length_ratio = c.ratio_runs ? mean_ratio_sum / double(c.ratio_runs) : NAN;
      out.push_back(c);
    }
  return out;
}

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// Mean times: two decimals below 100 ms, one below 10 s, none above.
std::string fmt_ms(double v) {
  if (!std::isfinite(v)) return "-";
  return fmt(v, v < 100 ? 2 : v < 10000 ? 1 : 0);
}

const char* color_of(const std::string& method) {
  static const std::map<std::string, const char*> colors = {{"best", "#1b9e77"},
                                                            {"paper", "#d95f02"},
                                                            {"hastar", "#7570b3"},
                                                            {"htheta", "#e7298a"},
                                                            {"rhcf", "#66a61e"}};
  const auto it = colors.find(method);
  return it == colors.end() ? "#666666" : it->second;
}

// Legend names: what each method is, at a glance.
std::string display_name(const std::string& method) {
  static const std::map<std::string, std::string> names = {{"best", "best (tangent, K shortest)"},
                                                           {"paper", "paper (tangent, Alg. 11)"},
                                                           {"hastar", "HA* (8-grid)"},
                                                           {"htheta", "HTheta* (any-angle)"},
                                                           {"rhcf", "RHCF (Voronoi walks)"}};
  const auto it = names.find(method);
  return it == names.end() ? method : it->second;
}

// Line styles differ by more than colour, and earlier lines are drawn wider, so that lines lying
// on top of each other (all methods at 100 %) stay visible.
const char* dash_of(size_t i) {
  static const char* dashes[] = {"", "9,4", "3,3", "12,4,3,4", "6,3"};
  return dashes[i % 5];
}

std::string marker(size_t i, double x, double y, const char* col) {
  char buf[256];
  switch (i % 5) {
    case 1:
      std::snprintf(buf, sizeof buf,
                    "<rect x=\"%.1f\" y=\"%.1f\" width=\"8\" height=\"8\" fill=\"%s\"/>", x - 4,
                    y - 4, col);
      break;
    case 2:
      std::snprintf(buf, sizeof buf, "<path d=\"M%.1f,%.1f l5,9 h-10 z\" fill=\"%s\"/>", x, y - 5.5,
                    col);
      break;
    case 3:
      std::snprintf(buf, sizeof buf, "<path d=\"M%.1f,%.1f l5,5 l-5,5 l-5,-5 z\" fill=\"%s\"/>", x,
                    y - 5, col);
      break;
    case 4:
      std::snprintf(buf, sizeof buf,
                    "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"white\" stroke=\"%s\" "
                    "stroke-width=\"2\"/>",
                    x, y, col);
      break;
    default:
      std::snprintf(buf, sizeof buf, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4.5\" fill=\"%s\"/>", x,
                    y, col);
  }
  return buf;
}

struct Series {
  std::string name;
  std::vector<std::pair<double, double>> points;  // (K, value); non-finite values skipped
};

struct ChartSpec {
  std::string title, x_label, y_label;
  bool log_y = true;
  double y_min = 0, y_max = 100;  // linear axis range
  std::function<std::string(double)> y_tick;
  double h_line = NAN;  // a dashed reference line (the time limit)
  std::string h_line_label;
};

std::string ms_tick(double v) {
  char buf[32];
  if (v >= 1000)
    std::snprintf(buf, sizeof buf, "%g s", v / 1000);
  else
    std::snprintf(buf, sizeof buf, "%g ms", v);
  return buf;
}

// A line chart with a logarithmic K axis, readable without the text: title, axis labels with
// units, grid lines, one coloured line with markers per method, a legend on the right.
std::string line_chart(const ChartSpec& spec, const std::vector<Series>& series,
                       const std::vector<int>& ks) {
  const double W = 820, H = 460, left = 86, right = 210, top = 48, bottom = 64;
  const double pw = W - left - right, ph = H - top - bottom;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" viewBox=\"0 0 " << W << ' ' << H << "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << left + pw / 2 << "\" y=\"28\" text-anchor=\"middle\" font-size=\"16\" "
    << "font-weight=\"bold\">" << xml_escape(spec.title) << "</text>\n";
  if (ks.empty()) {
    s << "<text x=\"" << W / 2 << "\" y=\"" << H / 2
      << "\" text-anchor=\"middle\">no data</text>\n";
    s << "</svg>\n";
    return s.str();
  }
  const double kx0 = std::log(double(ks.front())), kx1 = std::log(double(ks.back()));
  const double span = kx1 > kx0 ? kx1 - kx0 : 1.0;
  const auto X = [&](double k) {
    const double pad = 0.06 * span;
    return left + (std::log(k) - kx0 + pad) / (span + 2 * pad) * pw;
  };
  double lo = spec.y_min, hi = spec.y_max;
  if (spec.log_y) {
    double vmin = INFINITY, vmax = -INFINITY;
    for (const Series& se : series)
      for (const auto& [k, v] : se.points)
        if (std::isfinite(v) && v > 0) {
          vmin = std::min(vmin, v);
          vmax = std::max(vmax, v);
        }
    if (std::isfinite(spec.h_line) && spec.h_line > 0) vmax = std::max(vmax, spec.h_line);
    if (!std::isfinite(vmin)) vmin = vmax = 1;
    lo = std::pow(10.0, std::floor(std::log10(vmin)));
    hi = std::pow(10.0, std::ceil(std::log10(vmax)));
    if (hi <= lo) hi = lo * 10;
  }
  const auto Y = [&](double v) {
    const double t = spec.log_y
                         ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                         : (v - lo) / (hi - lo);
    const double pad = spec.log_y ? 0.0 : 0.04;  // keep 0 % and 100 % off the frame
    return top + (1 - pad - t * (1 - 2 * pad)) * ph;
  };
  // Grid and ticks.
  s << "<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
  std::vector<double> yticks;
  if (spec.log_y)
    for (double v = lo; v <= hi * 1.0001; v *= 10) yticks.push_back(v);
  else
    for (double v = lo; v <= hi + 1e-9; v += (hi - lo) / 5) yticks.push_back(v);
  for (double v : yticks)
    s << "<line x1=\"" << left << "\" y1=\"" << Y(v) << "\" x2=\"" << left + pw << "\" y2=\""
      << Y(v) << "\"/>\n";
  for (int k : ks)
    s << "<line x1=\"" << X(k) << "\" y1=\"" << top << "\" x2=\"" << X(k) << "\" y2=\"" << top + ph
      << "\"/>\n";
  s << "</g>\n";
  s << "<g font-size=\"12\" fill=\"#333333\">\n";
  for (double v : yticks)
    s << "<text x=\"" << left - 8 << "\" y=\"" << Y(v) + 4 << "\" text-anchor=\"end\">"
      << xml_escape(spec.y_tick(v)) << "</text>\n";
  for (int k : ks)
    s << "<text x=\"" << X(k) << "\" y=\"" << top + ph + 18 << "\" text-anchor=\"middle\">" << k
      << "</text>\n";
  s << "</g>\n";
  s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"#333333\"/>\n";
  s << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 18 << "\" text-anchor=\"middle\">"
    << xml_escape(spec.x_label) << "</text>\n";
  s << "<text transform=\"translate(22," << top + ph / 2 << ") rotate(-90)\" "
    << "text-anchor=\"middle\">" << xml_escape(spec.y_label) << "</text>\n";
  if (std::isfinite(spec.h_line) && spec.h_line >= lo && spec.h_line <= hi) {
    s << "<line x1=\"" << left << "\" y1=\"" << Y(spec.h_line) << "\" x2=\"" << left + pw
      << "\" y2=\"" << Y(spec.h_line) << "\" stroke=\"#999999\" stroke-dasharray=\"6,4\"/>\n";
    s << "<text x=\"" << left + pw - 6 << "\" y=\"" << Y(spec.h_line) - 6
      << "\" text-anchor=\"end\" font-size=\"11\" fill=\"#666666\">"
      << xml_escape(spec.h_line_label) << "</text>\n";
  }
  // Series and legend.
  double ly = top + 10;
  for (size_t si = 0; si < series.size(); ++si) {
    const Series& se = series[si];
    const char* col = color_of(se.name);
    const double width = std::max(1.5, 5.0 - 0.8 * double(si));
    const std::string dash =
        *dash_of(si) ? std::string(" stroke-dasharray=\"") + dash_of(si) + "\"" : std::string();
    std::string d;
    for (const auto& [k, v] : se.points) {
      if (!std::isfinite(v) || (spec.log_y && v <= 0)) continue;
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s%.1f,%.1f", d.empty() ? "M" : " L", X(k), Y(v));
      d += buf;
    }
    if (!d.empty())
      s << "<path d=\"" << d << "\" fill=\"none\" stroke=\"" << col << "\" stroke-width=\"" << width
        << "\"" << dash << " stroke-opacity=\"0.9\"/>\n";
    for (const auto& [k, v] : se.points) {
      if (!std::isfinite(v) || (spec.log_y && v <= 0)) continue;
      s << marker(si, X(k), Y(v), col) << '\n';
    }
    const double lx = left + pw + 14;
    s << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 30 << "\" y2=\"" << ly
      << "\" stroke=\"" << col << "\" stroke-width=\"" << width << "\"" << dash << "/>\n";
    s << marker(si, lx + 15, ly, col) << '\n';
    s << "<text x=\"" << lx + 38 << "\" y=\"" << ly + 4 << "\" font-size=\"12\">"
      << xml_escape(display_name(se.name)) << "</text>\n";
    ly += 22;
  }
  s << "</svg>\n";
  return s.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw InputError(path, 0, "cannot write the file");
}

// What every part of the summary reads: the runs and what they span.
struct Summary {
  std::string dir;
  Table runs_table;
  std::vector<Run> runs;
  std::vector<std::string> methods, maps;
  std::vector<int> ks;
  std::map<std::string, std::set<int>> queries_per_map;
  double time_limit_ms = NAN;
  std::vector<Cellwise> all;  // aggregated over every map

  const Cellwise* find(const std::vector<Cellwise>& v, const std::string& m, int k) const {
    for (const Cellwise& c : v)
      if (c.method == m && c.k == k) return &c;
    return nullptr;
  }
};

Summary load_summary(const std::string& dir) {
  namespace fs = std::filesystem;
  Summary s;
  s.dir = dir;
  s.runs = load_runs((fs::path(dir) / "runs.tsv").string(), &s.runs_table);
  s.methods = ordered_methods(s.runs);
  std::set<int> kset;
  for (const Run& r : s.runs) {
    if (std::find(s.maps.begin(), s.maps.end(), r.map) == s.maps.end()) s.maps.push_back(r.map);
    kset.insert(r.k);
    s.queries_per_map[r.map].insert(r.query);
  }
  s.ks.assign(kset.begin(), kset.end());
  for (const std::string& c : s.runs_table.comments)
    if (c.rfind("time_limit_ms:", 0) == 0) s.time_limit_ms = std::atof(c.c_str() + 14);
  s.all = aggregate_runs(s.runs, "");
  return s;
}

// The title, what the runs span, and the machine and settings they recorded.
void write_header(std::ostringstream& md, const Summary& s) {
  md << "# taut benchmark summary\n\n";
  size_t query_count = 0;
  for (const auto& [m, q] : s.queries_per_map) query_count += q.size();
  md << "Made by `taut-bench summarize` from `runs.tsv`: " << s.runs.size() << " runs, "
     << s.maps.size() << " map" << (s.maps.size() == 1 ? "" : "s") << ", " << query_count
     << " start/goal pairs, methods ";
  for (size_t i = 0; i < s.methods.size(); ++i) md << (i ? ", " : "") << "`" << s.methods[i] << "`";
  md << ", K in {";
  for (size_t i = 0; i < s.ks.size(); ++i) md << (i ? ", " : "") << s.ks[i];
  md << "}. Means are over every map and pair; a run stopped by the time limit counts with its "
        "time (about the limit), so those means are lower bounds.\n\n";
  md << "## Machine and settings\n\n```\n";
  for (const std::string& c : s.runs_table.comments) md << c << '\n';
  md << "```\n\n";
}

// Table I, from DIR/graphs.tsv when there is one: the maps and their graphs.
void write_table_one(std::ostringstream& md, const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string graphs_path = (fs::path(dir) / "graphs.tsv").string();
  if (fs::exists(graphs_path)) {
    const Table g = read_tsv(graphs_path);
    const auto col = [&](const char* name) { return g.column(name, graphs_path); };
    const size_t c_map = col("map"), c_w = col("width"), c_h = col("height"),
                 c_free = col("free_cells"), c_obs = col("obstacles"), c_build = col("build_ms"),
                 c_nodes = col("nodes"), c_edges = col("edges"), c_bytes = col("graph_bytes"),
                 c_ha = col("hastar_build_ms"), c_rh = col("rhcf_build_ms"),
                 c_vn = col("voronoi_nodes"), c_ve = col("voronoi_edges");
    // graph_bytes_kind came later; files without it measured the memory.
    const size_t c_kind = size_t(std::find(g.columns.begin(), g.columns.end(), "graph_bytes_kind") -
                                 g.columns.begin());
    md << "## Table I: the maps and their graphs\n\n";
    md << "| map | size | free cells | obstacles | tangent graph build (ms) | nodes | edges | "
          "graph size (KiB) | HA* tables (ms) | Voronoi build (ms) | Voronoi nodes | Voronoi "
          "edges |\n";
    md << "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n";
    std::set<std::string> kinds;
    for (size_t i = 0; i < g.rows.size(); ++i) {
      const auto& f = g.rows[i];
      kinds.insert(c_kind < f.size() ? f[c_kind] : std::string("memory"));
      const double bytes = parse_number(f[c_bytes], graphs_path, g.row_lines[i], "graph_bytes");
      md << "| " << f[c_map] << " | " << f[c_w] << "x" << f[c_h] << " | " << f[c_free] << " | "
         << f[c_obs] << " | " << f[c_build] << " | " << f[c_nodes] << " | " << f[c_edges] << " | "
         << fmt(bytes / 1024.0, 1) << " | " << f[c_ha] << " | " << f[c_rh] << " | " << f[c_vn]
         << " | " << f[c_ve] << " |\n";
    }
    const bool in_file = kinds.count("file"), in_memory = kinds.count("memory");
    const char* size_is =
        !in_memory ? "the size of the graph file (`graphs/MAP.tgraph`)"
        : !in_file ? "the size of the graph's arrays (nodes, adjacency, edge lengths, taut "
                     "successor ranges) in memory: this build has no graph file writer"
                   : "the size of the graph file where `graph_bytes_kind` is `file`, else of the "
                     "graph's arrays in memory";
    md << "\nThe graph size is " << size_is
       << ". Build times are of one build on this machine; "
          "HA* tables are the crossing letters of every 8-grid step, the Voronoi graph is RHCF's "
          "preprocessing; `-` = not built (method not run).\n\n";
  }
}

// One K-by-method table of `cells`, after `before` (its heading and figure).
void write_grid(std::ostringstream& md, const Summary& s, const std::string& before,
                const std::vector<Cellwise>& cells,
                const std::function<std::string(const Cellwise&)>& cell) {
  md << before << "| K |";
  for (const std::string& m : s.methods) md << ' ' << m << " |";
  md << "\n|--:|";
  for (size_t i = 0; i < s.methods.size(); ++i) md << "--:|";
  md << '\n';
  for (int k : s.ks) {
    md << "| " << k << " |";
    for (const std::string& m : s.methods) {
      const Cellwise* c = s.find(cells, m, k);
      md << ' ' << (c ? cell(*c) : "-") << " |";
    }
    md << '\n';
  }
  md << '\n';
}

// The tables over all maps (time, success, time per path, paths, lengths against `best`), then
// one per map.
void write_result_tables(std::ostringstream& md, const Summary& s) {
  const auto table = [&](const std::string& title, const std::string& note,
                         const std::string& figure,
                         std::function<std::string(const Cellwise&)> cell) {
    const std::string image = figure.empty() ? "" : "![" + title + "](" + figure + ")\n\n";
    write_grid(md, s, "## " + title + "\n\n" + image, s.all, cell);
    if (!note.empty()) md << note << "\n\n";
  };
  table("Mean time to find K paths (ms)",
        "Over all runs of the method at that K; runs cut by the limit count at their time.",
        "time_vs_k.svg", [](const Cellwise& c) { return fmt_ms(c.mean_time_ms); });
  table("Success rate: K paths within the limit (%)",
        "A run succeeds when its status is `k_reached`. `exhausted` counts as a failure: fewer "
        "than K classes exist (exact methods) or RHCF gave up.",
        "success_vs_k.svg", [](const Cellwise& c) { return fmt(100 * c.success_rate, 1); });
  table("Mean time per path found (ms)", "time_ms / paths, over the runs that found a path.",
        "time_per_path_vs_k.svg", [](const Cellwise& c) { return fmt_ms(c.mean_ms_per_path); });
  table("Mean number of paths found", "", "",
        [](const Cellwise& c) { return fmt(c.mean_paths, 1); });
  if (std::find(s.methods.begin(), s.methods.end(), "best") != s.methods.end()) {
    table("Shortest path found, relative to the optimal any-angle path",
          "The method's shortest path divided by `best`'s first path (the optimal any-angle "
          "path), averaged over the pairs where both found one.",
          "", [](const Cellwise& c) { return fmt(c.mean_shortest_ratio, 3); });
    table("Mean path length, relative to the optimal any-angle path",
          "The mean length of the method's paths divided by `best`'s first path, averaged over "
          "the same pairs: how long the K distinct paths are.",
          "", [](const Cellwise& c) { return fmt(c.mean_length_ratio, 3); });
  }

  if (s.maps.size() > 1) {
    md << "## Per map: mean time in ms (success rate in %)\n\n";
    for (const std::string& map : s.maps) {
      write_grid(md, s, "### " + map + "\n\n", aggregate_runs(s.runs, map), [](const Cellwise& c) {
        return fmt_ms(c.mean_time_ms) + " (" + fmt(100 * c.success_rate, 0) + ")";
      });
    }
  }
}

// The figures (time, success and time per path against K); the paths written.
std::vector<std::string> write_figures(const Summary& s) {
  namespace fs = std::filesystem;
  const auto series_of = [&](std::function<double(const Cellwise&)> value) {
    std::vector<Series> out;
    for (const std::string& m : s.methods) {
      Series line{m, {}};
      for (int k : s.ks)
        if (const Cellwise* c = s.find(s.all, m, k)) line.points.push_back({double(k), value(*c)});
      out.push_back(std::move(line));
    }
    return out;
  };
  std::vector<std::string> written;
  const auto figure = [&](const std::string& name, const ChartSpec& spec,
                          std::function<double(const Cellwise&)> value) {
    const std::string path = (fs::path(s.dir) / name).string();
    write_file(path, line_chart(spec, series_of(value), s.ks));
    written.push_back(path);
  };
  ChartSpec t{"Mean time to find K paths",
              "K (number of paths asked for, log scale)",
              "mean time (log scale)",
              true,
              0,
              0,
              ms_tick,
              s.time_limit_ms,
              "time limit"};
  figure("time_vs_k.svg", t, [](const Cellwise& c) { return c.mean_time_ms; });
  ChartSpec sr{"Success rate: K paths within the time limit",
               "K (number of paths asked for, log scale)",
               "runs with K paths (%)",
               false,
               0,
               100,
               [](double v) { return fmt(v, 0) + " %"; },
               NAN,
               ""};
  figure("success_vs_k.svg", sr, [](const Cellwise& c) { return 100 * c.success_rate; });
  ChartSpec pp{"Mean time per path found",
               "K (number of paths asked for, log scale)",
               "time per path (log scale)",
               true,
               0,
               0,
               ms_tick,
               NAN,
               ""};
  figure("time_per_path_vs_k.svg", pp, [](const Cellwise& c) { return c.mean_ms_per_path; });

  return written;
}

}  // namespace

std::vector<Cellwise> aggregate(const std::string& runs_tsv, const std::string& map) {
  return aggregate_runs(load_runs(runs_tsv), map);
}

std::vector<std::string> summarize(const std::string& dir) {
  namespace fs = std::filesystem;
  const Summary s = load_summary(dir);
  std::ostringstream md;
  write_header(md, s);
  write_table_one(md, dir);
  write_result_tables(md, s);
  std::vector<std::string> written = write_figures(s);
  const std::string md_path = (fs::path(dir) / "summary.md").string();
  write_file(md_path, md.str());
  written.insert(written.begin(), md_path);
  return written;
}

}  // namespace taut::bench
