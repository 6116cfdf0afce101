// taut.cpp: the taut command-line program: `graph`, `paths` (one query or a scenario batch),
// `check`, `serve` (apps/serve.cpp) and `replay` (timed map changes, docs/dynamic.md). A thin
// layer over the library; options and exit codes are documented in docs/cli.md.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "taut/errors.hpp"
#include "taut/graph_update.hpp"
#include "taut/io/graph_file.hpp"
#include "taut/io/json.hpp"
#include "taut/io/map_loader.hpp"
#include "taut/io/movingai.hpp"
#include "taut/io/replay.hpp"
#include "taut/io/svg.hpp"
#include "taut/io/trajectory_json.hpp"
#include "taut/query.hpp"
#include "taut/search.hpp"
#include "taut/tangent_graph.hpp"
#include "taut/trajectory.hpp"
#include "taut/verify.hpp"
#include "taut/world_frame.hpp"

#include "serve.hpp"

#ifndef TAUT_VERSION
#define TAUT_VERSION "unknown"
#endif

namespace {

using namespace taut;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Exit codes (docs/cli.md).
constexpr int kOk = 0;        // success; for `paths` at least one path, for `check` all hold
constexpr int kNoPath = 1;    // no path exists (paths) or the answer fails a check (check)
constexpr int kUsage = 2;     // bad command line
constexpr int kBadInput = 3;  // unreadable or malformed input, start or goal outside or blocked

/// A command-line mistake found after parsing; main prints it and exits with kUsage.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Control characters (from a file name an answer gives, say) are escaped as in InputError, so a
// warning stays one line and cannot drive the terminal.
std::string escaped(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    if (u >= 0x20 && u != 0x7f) {
      out.push_back(ch);
    } else {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\x%02x", u);
      out += esc;
    }
  }
  return out;
}

void warn(const std::string& message) {
  std::cerr << "taut: warning: " << escaped(message) << "\n";
}

// Each command's options take their last value when repeated (CLI11's own message for a
// repeated option is "At Most 1 required but received 2"); given_once refuses the repetition.
void take_last(CLI::App* cmd) {
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

void given_once(const CLI::App& cmd) {
  for (const CLI::Option* opt : cmd.get_options()) {
    if (opt->get_expected_min() == 0 || opt->get_items_expected_max() > 1)
      continue;  // flags, --avoid
    if (opt->count() > 1)
      throw UsageError(opt->get_name() + " given " + std::to_string(opt->count()) +
                       " times: give it once");
  }
}

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string cell_text(Cell c) {
  return std::to_string(c.x) + "," + std::to_string(c.y);
}

// Writes text to a file, or to stdout for "-". Throws InputError naming the file.
void write_output(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text << std::flush;
    return;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, 0, "cannot write file");
  out << text;
  out.close();
  if (!out) throw InputError(path, 0, "error while writing file");
}

// A check of the query contract (taut/query.hpp), its message kept as a usage error.
template <class F>
auto usage_check(F&& check) -> decltype(check()) {
  return query::as<UsageError>(std::forward<F>(check));
}

// "X,Y" with whole numbers, as in .scen files (X = column, Y = row).
Cell parse_cell(const std::string& text, const std::string& option) {
  return usage_check([&] { return query::parse_cell(text, option); });
}

// "X,Y" in metres (any finite numbers), for --frame world.
WorldPoint parse_world(const std::string& text, const std::string& option) {
  const size_t comma = text.find(',');
  double v[2] = {0, 0};
  bool ok = comma != std::string::npos;
  for (int i = 0; i < 2 && ok; ++i) {
    const char* b = text.data() + (i == 0 ? 0 : comma + 1);
    const char* e = text.data() + (i == 0 ? comma : text.size());
    if (b != e && *b == '+') ++b;
    const auto r = std::from_chars(b, e, v[i]);
    ok = b != e && r.ec == std::errc() && r.ptr == e && std::isfinite(v[i]);
  }
  if (!ok) throw UsageError(option + ": expected X,Y in metres, found '" + text + "'");
  return {v[0], v[1]};
}

// A query end given in metres: the cell under it, which must be a free cell of the map.
Cell world_end(const io::LoadedMap& map, const std::string& text, const std::string& option) {
  const WorldPoint w = parse_world(text, option);
  const Cell c = map.frame->to_cell(w.x, w.y);
  const std::string where = option + " " + text + " m";
  if (!map.grid.in_bounds(c))
    throw InputError(map.path, 0,
                     where + " is outside the map: it would be cell " + cell_text(c) + " of a " +
                         std::to_string(map.grid.width()) + "x" +
                         std::to_string(map.grid.height()) + " map");
  if (map.grid.blocked(c))
    throw InputError(map.path, 0, where + " lies in cell " + cell_text(c) + ", a blocked cell");
  return c;
}

// A query end must be a free cell of the map: bad input (exit 3), naming option and map.
void check_end(const Grid& grid, Cell c, const std::string& option, const std::string& map) {
  const std::string problem = query::end_problem(grid, c);
  if (!problem.empty()) throw InputError(map, 0, option + " " + cell_text(c) + " " + problem);
}

// ---- map options: every command that reads a map adds them here, in this one place ----

struct MapArgs {
  std::string path;
  io::MapLoadOptions options;
  std::string unknown = "blocked";
};

void add_map_options(CLI::App& cmd, MapArgs& args) {
  cmd.add_option("MAP", args.path, "Map file (MovingAI .map, or ROS map_server .yaml)")
      ->required()
      ->type_name("FILE");
  cmd.add_option("--inflate", args.options.inflate,
                 "Clearance R: also block every cell whose centre is within R of a blocked "
                 "cell's centre (cells; metres with a ROS map)")
      ->type_name("R")
      ->default_str("0");
  cmd.add_option("--unknown", args.unknown, "ROS maps: unknown cells are free or blocked")
      ->check(CLI::IsMember({"free", "blocked"}))
      ->default_str("blocked");
}

io::LoadedMap load_map(const MapArgs& args) {
  if (!std::isfinite(args.options.inflate) || args.options.inflate < 0)
    throw UsageError("--inflate must be a radius >= 0, found " +
                     format("%g", args.options.inflate));
  if (fs::is_directory(args.path)) throw InputError(args.path, 0, "is a directory, not a map file");
  io::MapLoadOptions options = args.options;
  options.unknown = args.unknown == "free" ? io::UnknownCells::free : io::UnknownCells::blocked;
  return io::load_map(args.path, options);
}

// ---- the graph: built, or loaded from a valid cache file ----

struct GraphArgs {
  std::string cache;
  unsigned threads = 0;
  bool strict = false;
  uint64_t max_graph_mb = 1024;
};

void add_graph_options(CLI::App& cmd, GraphArgs& args) {
  cmd.add_option("--graph", args.cache,
                 "Graph cache file: loaded when valid for this map, else rebuilt and rewritten")
      ->type_name("FILE");
  // Bounded: each thread gets its own scan buffers, allocated before the build starts.
  cmd.add_option("--threads", args.threads,
                 "Threads for building the graph, and for updating it in replay (0: all cores)")
      ->type_name("N")
      ->check(CLI::Range(0u, 1024u))
      ->default_str("0");
  cmd.add_flag("--strict", args.strict,
               "A stale or corrupt --graph file is an error (exit 3) instead of a warning");
  cmd.add_option("--max-graph-mb", args.max_graph_mb,
                 "Memory budget of the tangent graph in MB (0: none); a larger graph is refused "
                 "before it is built")
      ->type_name("MB")
      ->check(CLI::Range(uint64_t{0}, uint64_t{1} << 24))
      ->default_str("1024");
}

struct ObtainedGraph {
  TangentGraph graph;
  double ms = 0;  // building or loading
  bool loaded = false;
  std::string file;  // the cache read or written, if any
  size_t file_bytes = 0;
};

size_t file_size_or_zero(const std::string& path) {
  std::error_code ec;
  const auto n = fs::file_size(path, ec);
  return ec ? 0 : size_t(n);
}

// Builds the graph within the --max-graph-mb budget; a graph above it or a failed allocation is
// an InputError naming the map.
TangentGraph build_graph(const Grid& grid, const GraphArgs& args, const std::string& map) {
  try {
    return TangentGraph::build(grid, {args.threads, args.max_graph_mb << 20});
  } catch (const GraphTooLarge& e) {
    const uint64_t mb = (e.bytes() + (1 << 20) - 1) >> 20;
    if (e.directed_edges > std::numeric_limits<EdgeId>::max())
      throw InputError(map, 0,
                       "the tangent graph has " + std::to_string(e.directed_edges / 2) +
                           " edges, more than 32-bit edge ids can hold");
    // The scan stops at the budget at a point that depends on the threads' timing: the
    // message then names the budget only, so that it is the same every time.
    if (e.lower_bound)
      throw InputError(map, 0,
                       "the tangent graph (" + std::to_string(e.nodes) +
                           " nodes) would take more than the budget of " +
                           std::to_string(args.max_graph_mb) +
                           " MB (raise it with --max-graph-mb)");
    throw InputError(map, 0,
                     "the tangent graph would take about " + std::to_string(mb) + " MB (" +
                         std::to_string(e.nodes) + " nodes, about " +
                         std::to_string(e.directed_edges / 2) + " edges), above the budget of " +
                         std::to_string(args.max_graph_mb) + " MB (raise it with --max-graph-mb)");
  } catch (const std::bad_alloc&) {
    throw InputError(map, 0, "out of memory while building the tangent graph");
  }
}

ObtainedGraph obtain_graph(const Grid& grid, const GraphArgs& args, const std::string& map) {
  ObtainedGraph out;
  // Only a missing file or a graph file may be written: anything else is refused before the
  // graph is built or loaded (a map given as --graph would be destroyed).
  if (!args.cache.empty()) io::graph_write_target(args.cache);
  if (!args.cache.empty() && fs::exists(args.cache)) {
    const auto t0 = Clock::now();
    try {
      out.graph = io::load_graph(args.cache, grid);
      out.ms = ms_since(t0);
      out.loaded = true;
      out.file = args.cache;
      out.file_bytes = file_size_or_zero(args.cache);
      return out;
    } catch (const InputError& e) {
      if (args.strict) throw;
      warn(std::string(e.what()) + "; rebuilding the graph");
    }
  }
  const auto t0 = Clock::now();
  out.graph = build_graph(grid, args, map);
  out.ms = ms_since(t0);
  if (!args.cache.empty()) {
    try {
      io::save_graph(out.graph, args.cache);
      out.file = args.cache;
      out.file_bytes = file_size_or_zero(args.cache);
    } catch (const InputError& e) {
      warn(std::string(e.what()) + "; the graph is not cached");
    }
  }
  return out;
}

// ---- taut graph ----

struct GraphCommand {
  MapArgs map;
  GraphArgs graph;
  std::string output;
  std::string verify;
  bool json = false;
};

void add_graph_command(CLI::App& app, GraphCommand& c) {
  CLI::App* cmd = app.add_subcommand("graph", "Build the tangent graph of a map and save it");
  take_last(cmd);
  add_map_options(*cmd, c.map);
  cmd->add_option("-o,--output", c.output, "Write the graph file here")->type_name("FILE");
  cmd->add_option("--verify", c.verify,
                  "Check every node, edge and successor range of this graph file against a "
                  "fresh build of the map")
      ->type_name("FILE");
  add_graph_options(*cmd, c.graph);
  cmd->add_flag("--json", c.json, "Print one JSON object (nodes, edges, time, file) on stdout");
}

// taut graph MAP --verify FILE: the file against a fresh build, array by array.
int run_verify(const GraphCommand& c) {
  if (!c.output.empty() || !c.graph.cache.empty())
    throw UsageError("--verify checks a graph file: leave out -o and --graph");
  const io::LoadedMap map = load_map(c.map);
  const auto t0 = Clock::now();
  const TangentGraph loaded = io::load_graph(c.verify, map.grid);
  const TangentGraph built = build_graph(map.grid, c.graph, map.path);
  const std::string diff = io::compare_graphs(loaded, built);
  if (!diff.empty())
    throw InputError(c.verify, 0, "differs from a fresh build of " + map.path + ": " + diff);
  std::cout << c.verify << ": ok, " << loaded.node_count() << " nodes, " << loaded.edge_count()
            << " edges and every successor range equal a fresh build of " << map.path << " ("
            << format("%.3f", ms_since(t0)) << " ms)\n";
  return kOk;
}

int run_graph(const GraphCommand& c) {
  if (!c.verify.empty()) return run_verify(c);
  // -o is checked before anything is built: only a missing file or a graph file is replaced.
  if (!c.output.empty()) io::graph_write_target(c.output);
  const io::LoadedMap map = load_map(c.map);
  ObtainedGraph g = obtain_graph(map.grid, c.graph, map.path);
  if (!c.output.empty() &&
      !(g.loaded && fs::exists(c.output) && fs::equivalent(c.output, g.file))) {
    io::save_graph(g.graph, c.output);
    g.file = c.output;
    g.file_bytes = file_size_or_zero(c.output);
  }
  io::GraphInfo info;
  info.map_file = map.path;
  info.width = map.grid.width();
  info.height = map.grid.height();
  info.nodes = g.graph.node_count();
  info.edges = g.graph.edge_count();
  info.build_ms = g.ms;
  info.loaded = g.loaded;
  info.file = g.file;
  info.file_bytes = g.file_bytes;
  if (c.json) {
    std::cout << io::format_json(io::graph_to_json(info)) << "\n";
  } else {
    std::cout << map.path << ": " << info.width << "x" << info.height << ", " << info.nodes
              << " nodes, " << info.edges << " edges, " << (g.loaded ? "loaded" : "built") << " in "
              << format("%.3f", g.ms) << " ms";
    if (!g.file.empty())
      std::cout << (g.loaded ? ", from " : ", wrote ") << g.file << " (" << g.file_bytes
                << " bytes)";
    std::cout << "\n";
  }
  return kOk;
}

// ---- taut paths ----

struct PathsCommand {
  MapArgs map;
  GraphArgs graph;
  std::string start, goal;
  std::string frame = "grid";
  int k = 10;
  std::string search = "best";
  double time_limit_ms = Budget::kDefaultTimeLimitMs;
  uint64_t max_memory_mb = Budget::kDefaultMemoryMb;
  long long max_partial = 0;
  double max_turn = 0, max_length_ratio = 0;
  double min_obstacle = 0;
  std::vector<std::string> avoid;
  std::string json, svg, scen, tsv;
  bool svg_graph = false;
  double svg_crop = 0;
  bool no_timing = false;
  long long first = -1;
  // --smooth: a trajectory per path (docs/trajectories.md); cells, or metres with a ROS map.
  bool smooth = false;
  double clearance = 0, min_turn_radius = 0, sample_spacing = 0, max_speed = 0, max_accel = 0;
  CLI::App* cmd = nullptr;
};

void add_paths_command(CLI::App& app, PathsCommand& c) {
  CLI::App* cmd = app.add_subcommand("paths", "Find up to K topologically distinct paths");
  take_last(cmd);
  c.cmd = cmd;
  add_map_options(*cmd, c.map);
  cmd->add_option("--start", c.start, "Start cell X,Y (column,row, as in .scen files)")
      ->type_name("X,Y");
  cmd->add_option("--goal", c.goal, "Goal cell X,Y")->type_name("X,Y");
  cmd->add_option("--frame", c.frame,
                  "grid: --start/--goal are cells; world: metres X,Y in a ROS map's frame")
      ->check(CLI::IsMember({"grid", "world"}))
      ->default_str("grid");
  cmd->add_option("-k,--k", c.k,
                  "Number of paths wanted (>= 1; with --max-length-ratio and no -k: all classes "
                  "within the bound)")
      ->type_name("K")
      ->default_str("10");
  cmd->add_option("--search", c.search, "best (K shortest classes, in order) or paper")
      ->check(CLI::IsMember({"best", "paper"}))
      ->default_str("best");
  add_graph_options(*cmd, c.graph);
  cmd->add_option("--time-limit", c.time_limit_ms,
                  "Search time budget in ms (0: none); the paths found so far are returned")
      ->type_name("MS")
      ->default_str(format("%g", Budget::kDefaultTimeLimitMs));
  cmd->add_option("--max-memory", c.max_memory_mb,
                  "Memory budget of the search in MiB beyond the graph (0: none); the paths "
                  "found so far are returned")
      ->type_name("MB")
      ->check(CLI::Range(uint64_t{0}, uint64_t{1} << 24))
      ->default_str(std::to_string(Budget::kDefaultMemoryMb));
  cmd->add_option("--max-partial", c.max_partial,
                  "Cap on stored partial paths (0: none), a limit that does not depend on the "
                  "machine")
      ->type_name("N")
      ->default_str("0");
  cmd->add_option("--max-turn", c.max_turn,
                  "Edge-transfer constraint: turning angle at every bend at most DEG degrees")
      ->type_name("DEG");
  cmd->add_option("--max-length-ratio", c.max_length_ratio,
                  "Iteration constraint: every path at most R times the optimal length")
      ->type_name("R");
  cmd->add_option("--min-obstacle", c.min_obstacle,
                  "Paths that differ only around obstacles smaller than AREA count as one class, "
                  "the shortest kept (cells; m^2 with a ROS map; measured after --inflate)")
      ->type_name("AREA");
  cmd->add_option("--avoid", c.avoid,
                  "Point-transfer constraint (repeatable): no segment meets the cell rectangle "
                  "X0,Y0,X1,Y1 (inclusive)")
      ->type_name("X0,Y0,X1,Y1")
      ->take_all()
      ->allow_extra_args(false);
  cmd->add_option("--json", c.json, "Write the answer JSON to FILE, or to stdout with -")
      ->type_name("FILE");
  cmd->add_option("--svg", c.svg, "Draw the map and the paths to FILE")->type_name("FILE");
  cmd->add_flag("--svg-graph", c.svg_graph, "Also draw the tangent graph's edges in the SVG");
  cmd->add_option("--svg-crop", c.svg_crop,
                  "Draw only the free area of the map (its bounding box, with the paths) plus "
                  "this margin (cells; metres with --frame world)")
      ->type_name("MARGIN");
  cmd->add_flag("--no-timing", c.no_timing,
                "Leave timing_ms out of the JSON (byte-identical output for the same query)");
  cmd->add_option("--scen", c.scen, "Batch mode: run the problems of this scenario file")
      ->type_name("FILE");
  cmd->add_option("--first", c.first, "Batch mode: only the first N problems")->type_name("N");
  cmd->add_option("--tsv", c.tsv, "Batch mode: write the TSV rows to FILE instead of stdout")
      ->type_name("FILE");
  cmd->add_flag("--smooth", c.smooth,
                "A trajectory per path: clear by --clearance, turning radius at least "
                "--min-turn-radius, in the path's class (docs/trajectories.md)");
  cmd->add_option("--clearance", c.clearance,
                  "--smooth: distance R kept from every occupied cell (cells; metres with a ROS "
                  "map)")
      ->type_name("R")
      ->default_str("0");
  cmd->add_option("--min-turn-radius", c.min_turn_radius,
                  "--smooth: smallest turning radius RHO (cells; metres with a ROS map)")
      ->type_name("RHO")
      ->default_str("0");
  cmd->add_option("--sample-spacing", c.sample_spacing,
                  "--smooth: distance between samples along the curve (cells; metres with a ROS "
                  "map; default 0.25 cells)")
      ->type_name("D");
  cmd->add_option("--max-speed", c.max_speed,
                  "--smooth: time stamps from a trapezoidal profile with this top speed (cells/s; "
                  "m/s with a ROS map)")
      ->type_name("V");
  cmd->add_option("--max-accel", c.max_accel,
                  "--smooth: acceleration of the profile (cells/s^2; m/s^2 with a ROS map; needs "
                  "--max-speed)")
      ->type_name("A");
}

// The --smooth options in map units (cells): metres divided by the resolution on a ROS map.
TrajectoryOptions trajectory_options(const PathsCommand& c, const io::LoadedMap* map) {
  const double unit = map && map->frame ? 1 / map->frame->resolution : 1;
  TrajectoryOptions o;
  o.clearance = c.clearance * unit;
  o.min_turn_radius = c.min_turn_radius * unit;
  o.sample_spacing = c.cmd->count("--sample-spacing") ? c.sample_spacing * unit : 0.25;
  o.max_speed = c.max_speed * unit;
  o.max_accel = c.max_accel * unit;
  return o;
}

void validate_smooth_usage(const PathsCommand& c, const io::LoadedMap* map) {
  const char* smooth_only[] = {"--clearance", "--min-turn-radius", "--sample-spacing",
                               "--max-speed", "--max-accel"};
  for (const char* name : smooth_only)
    if (!c.smooth && c.cmd->count(name)) throw UsageError(std::string(name) + " needs --smooth");
  if (!c.smooth) return;
  if (!c.scen.empty()) throw UsageError("--smooth answers one query: leave it out with --scen");
  if (!map) return;  // the ranges are checked in cells, once the map says what a metre is
  try {
    validate(trajectory_options(c, map));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--smooth: ") + e.what() +
                     (map && map->frame ? " (after converting metres to cells)" : ""));
  }
}

AvoidRect parse_rect(const std::string& text) {
  return usage_check([&] { return query::parse_rect(text, "--avoid"); });
}

// --avoid X0,Y0,X1,Y1 in metres (--frame world): four finite numbers, X0 < X1 and Y0 < Y1.
struct WorldRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

WorldRect parse_world_rect(const std::string& text) {
  double v[4] = {0, 0, 0, 0};
  size_t at = 0;
  bool ok = true;
  for (int i = 0; i < 4 && ok; ++i) {
    const size_t end = i < 3 ? text.find(',', at) : text.size();
    if (end == std::string::npos) {
      ok = false;
      break;
    }
    const char* b = text.data() + at;
    const char* e = text.data() + end;
    if (b != e && *b == '+') ++b;
    const auto r = std::from_chars(b, e, v[i]);
    ok = b != e && r.ec == std::errc() && r.ptr == e && std::isfinite(v[i]);
    at = end + 1;
  }
  if (!ok)
    throw UsageError("--avoid: expected X0,Y0,X1,Y1 in metres (--frame world), found '" + text +
                     "'");
  if (!(v[0] < v[2] && v[1] < v[3]))
    throw UsageError("--avoid " + text +
                     ": in metres X0 must be below X1 and Y0 below Y1 (a rectangle with an "
                     "inside)");
  return {v[0], v[1], v[2], v[3]};
}

// The keep-out rectangles in cells: as given (--frame grid), or the cells covering each
// rectangle in metres (--frame world, WorldFrame::cells_covering).
std::vector<AvoidRect> avoid_cells(const std::vector<std::string>& avoid, bool world,
                                   const io::LoadedMap* map) {
  std::vector<AvoidRect> out;
  for (const std::string& a : avoid) {
    if (!world) {
      out.push_back(parse_rect(a));
      continue;
    }
    const WorldRect w = parse_world_rect(a);
    if (!map) continue;  // checking the syntax only
    const CellBox b = map->frame->cells_covering(w.x0, w.y0, w.x1, w.y1);
    if (b.empty()) throw UsageError("--avoid " + a + " m covers no cell of " + map->path);
    out.push_back({b.x0, b.y0, b.x1, b.y1});
  }
  return out;
}

// --min-obstacle in cells: an area in m^2 on a map with a world frame, else cells.
size_t min_obstacle_cells(const PathsCommand& c, const io::LoadedMap& map) {
  const double cell_area = map.frame ? map.frame->resolution * map.frame->resolution : 1.0;
  return usage_check(
      [&] { return query::min_obstacle_cells(c.min_obstacle, cell_area, "--min-obstacle"); });
}

// The options as the query contract takes them (taut/query.hpp); validate_paths_usage has
// checked each range already.
QueryOptions query_options(const PathsCommand& c, const std::vector<AvoidRect>& avoid) {
  return usage_check([&] {
    QueryOptions q;
    q.k = query::check_k(c.k, "-k");
    q.unlimited_k = query::all_classes(c.cmd->count("-k") != 0, c.max_length_ratio);
    q.search = query::parse_search(c.search, "--search");
    q.budget.time_limit_ms = query::check_time_limit(c.time_limit_ms, "--time-limit");
    q.budget.max_memory_mb = query::check_max_memory((long long)c.max_memory_mb, "--max-memory");
    q.budget.max_partial_paths = query::check_max_partial(c.max_partial, "--max-partial");
    if (c.cmd->count("--max-turn"))
      q.constraints.max_turn_deg = query::check_max_turn(c.max_turn, "--max-turn");
    if (c.cmd->count("--max-length-ratio"))
      q.constraints.max_length_ratio =
          query::check_max_length_ratio(c.max_length_ratio, "--max-length-ratio");
    q.constraints.avoid = avoid;
    return q;
  });
}

void validate_paths_usage(const PathsCommand& c) {
  usage_check([&] { query::check_k(c.k, "-k"); });
  usage_check([&] { query::check_time_limit(c.time_limit_ms, "--time-limit"); });
  if (c.cmd->count("--max-partial")) {
    // CLI11 saturates an integer beyond long long to its largest value instead of refusing it.
    const std::string text = c.cmd->get_option("--max-partial")->as<std::string>();
    long long v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size())
      throw UsageError("Could not convert: --max-partial = " + text + " (see taut --help)");
  }
  usage_check([&] {
    query::check_max_partial(c.max_partial, "--max-partial");
    if (c.cmd->count("--max-turn")) query::check_max_turn(c.max_turn, "--max-turn");
    if (c.cmd->count("--max-length-ratio"))
      query::check_max_length_ratio(c.max_length_ratio, "--max-length-ratio");
    query::min_obstacle_cells(c.min_obstacle, 1, "--min-obstacle");
  });
  avoid_cells(c.avoid, c.frame == "world", nullptr);
  if (c.scen.empty()) {
    if (c.start.empty()) throw UsageError("--start X,Y is required (or --scen FILE)");
    if (c.goal.empty()) throw UsageError("--goal X,Y is required (or --scen FILE)");
    if (c.cmd->count("--first")) throw UsageError("--first needs --scen FILE");
    if (!c.tsv.empty()) throw UsageError("--tsv needs --scen FILE");
    if (c.frame == "grid") {
      parse_cell(c.start, "--start");
      parse_cell(c.goal, "--goal");
    } else {
      parse_world(c.start, "--start");
      parse_world(c.goal, "--goal");
    }
  } else {
    if (c.frame == "world") throw UsageError("--frame world is for --start/--goal, not --scen");
    if (!c.start.empty() || !c.goal.empty())
      throw UsageError("--scen runs the scenario's problems: leave out --start and --goal");
    if (!c.json.empty() || !c.svg.empty())
      throw UsageError("--json and --svg answer one query: leave them out with --scen");
    if (c.cmd->count("--first") && c.first < 0)
      throw UsageError("--first must be at least 0, found " + std::to_string(c.first));
  }
  validate_smooth_usage(c, nullptr);
  if (c.svg_graph && c.svg.empty()) throw UsageError("--svg-graph needs --svg FILE");
  if (c.cmd->count("--svg-crop")) {
    if (c.svg.empty()) throw UsageError("--svg-crop needs --svg FILE");
    if (!(c.svg_crop >= 0 && c.svg_crop <= 1e6))
      throw UsageError(
          "--svg-crop must be a margin of 0 to 1e6 (cells, or metres with --frame "
          "world), found " +
          format("%g", c.svg_crop));
  }
}

// The --svg-crop margin in whole cells: metres with --frame world, rounded up.
int crop_margin_cells(const PathsCommand& c, const io::LoadedMap& map) {
  const double cells = c.frame == "world" ? c.svg_crop / map.frame->resolution : c.svg_crop;
  return int(std::min(std::ceil(cells - 1e-9), double(Grid::kMaxSide)));
}

// Where the batch's rows go: stdout, or the --tsv file, each row flushed when its problem ends,
// so that a run stopped at any point (killed, out of time) keeps every row it finished.
class RowWriter {
 public:
  explicit RowWriter(const std::string& tsv) : path_(tsv) {
    if (to_stdout()) return;
    file_.open(tsv, std::ios::binary | std::ios::trunc);
    if (!file_) throw InputError(tsv, 0, "cannot write file");
  }
  bool to_stdout() const { return path_.empty() || path_ == "-"; }
  void row(const std::string& line) {
    if (to_stdout()) {
      std::cout << line << std::flush;
      return;
    }
    file_ << line;
    file_.flush();
    if (!file_) throw InputError(path_, 0, "error while writing file");
  }
  void close() {
    if (to_stdout()) return;
    file_.close();
    if (!file_) throw InputError(path_, 0, "error while writing file");
  }

 private:
  std::string path_;
  std::ofstream file_;
};

int run_batch(const PathsCommand& c, const io::LoadedMap& map, const ObtainedGraph& g,
              const std::vector<AvoidRect>& avoid) {
  // --first N reads N problems only: a bad line after them is never looked at.
  const std::vector<io::ScenarioProblem> problems =
      io::read_scenario(c.scen, c.first >= 0 ? size_t(c.first) : SIZE_MAX);
  io::validate_scenario(problems, map.grid, c.scen, map.path);
  QueryOptions q = query_options(c, avoid);
  q.min_obstacle_cells = min_obstacle_cells(c, map);
  RowWriter rows(c.tsv);
  // Progress on stderr only for a person watching it, and not over rows on the same terminal.
  const bool progress = isatty(STDERR_FILENO) && !(rows.to_stdout() && isatty(STDOUT_FILENO));
  const auto t_batch = Clock::now();
  Workspace workspace;
  rows.row(
      "id\tstart\tgoal\tk\tpaths\tstatus\tshortest\tlongest\tconnect_ms\tsearch_ms"
      "\ttotal_ms\texpansions\n");
  size_t with_paths = 0;
  double total = 0;
  for (size_t i = 0; i < problems.size(); ++i) {
    const auto& p = problems[i];
    const auto t0 = Clock::now();
    const QueryResult r = find_paths(g.graph, p.start, p.goal, q, workspace);
    const double ms = ms_since(t0);
    total += ms;
    with_paths += !r.paths.empty();
    rows.row(std::to_string(i) + "\t" + cell_text(p.start) + "\t" + cell_text(p.goal) + "\t" +
             (query::all_classes(c.cmd->count("-k") != 0, c.max_length_ratio)
                  ? std::string("all")
                  : std::to_string(c.k)) +
             "\t" + std::to_string(r.paths.size()) + "\t" + std::string(to_string(r.status)) +
             "\t" + (r.paths.empty() ? "-" : format("%.6f", r.paths.front().length)) + "\t" +
             (r.paths.empty() ? "-" : format("%.6f", r.paths.back().length)) + "\t" +
             format("%.3f", r.stats.connect_ms) + "\t" + format("%.3f", r.stats.search_ms) + "\t" +
             format("%.3f", ms) + "\t" + std::to_string(r.stats.expansions) + "\n");
    if (progress)
      std::cerr << "\rtaut: " << (i + 1) << "/" << problems.size() << " problems, " << with_paths
                << " with paths, " << format("%.1f", ms_since(t_batch) / 1000) << " s"
                << std::flush;
  }
  if (progress) std::cerr << "\n";
  rows.close();
  if (!rows.to_stdout())
    std::cout << c.scen << ": " << problems.size() << " problems, " << with_paths
              << " with paths, mean "
              << format("%.3f", problems.empty() ? 0 : total / problems.size())
              << " ms per query; wrote " << c.tsv << "\n";
  return with_paths == problems.size() ? kOk : kNoPath;
}

int run_paths(const PathsCommand& c) {
  const auto t_total = Clock::now();
  validate_paths_usage(c);
  const auto t_map = Clock::now();
  const io::LoadedMap map = load_map(c.map);
  const double map_ms = ms_since(t_map);
  const bool world = c.frame == "world";
  std::optional<Cell> start, goal;
  if (world && !map.frame)
    throw UsageError("--frame world needs a map with a world frame (a ROS map_server .yaml); " +
                     map.path + " is a " + map.kind + " map");
  if (c.scen.empty() && world) {
    start = world_end(map, c.start, "--start");
    goal = world_end(map, c.goal, "--goal");
  } else if (c.scen.empty()) {
    start = parse_cell(c.start, "--start");
    goal = parse_cell(c.goal, "--goal");
    check_end(map.grid, *start, "--start", map.path);
    check_end(map.grid, *goal, "--goal", map.path);
  }
  const std::vector<AvoidRect> avoid = avoid_cells(c.avoid, world, &map);
  validate_smooth_usage(c, &map);
  const ObtainedGraph g = obtain_graph(map.grid, c.graph, map.path);
  if (!c.scen.empty()) return run_batch(c, map, g, avoid);

  io::AnswerInfo a;
  a.map_file = map.path;
  a.width = map.grid.width();
  a.height = map.grid.height();
  a.start = *start;
  a.goal = *goal;
  a.k = query::all_classes(c.cmd->count("-k") != 0, c.max_length_ratio) ? 0 : c.k;
  a.search = query::parse_search(c.search, "--search");
  QueryOptions q = query_options(c, avoid);
  q.min_obstacle_cells = min_obstacle_cells(c, map);
  a.result = find_paths(g.graph, *start, *goal, q);
  a.graph_nodes = g.graph.node_count();
  a.graph_edges = g.graph.edge_count();
  a.map_ms = map_ms;
  a.graph_ms = g.ms;
  a.total_ms = ms_since(t_total);
  a.include_timing = !c.no_timing;
  a.frame = map.frame;
  const QueryResult& r = a.result;
  std::vector<Trajectory> smooth;
  const TrajectoryOptions to = trajectory_options(c, &map);
  if (c.smooth)
    smooth =
        TrajectoryPlanner(map.grid, q.min_obstacle_cells).plan_all(r.paths, to, c.graph.threads);

  if (!c.json.empty()) {
    const HomotopyWords words(map.grid);
    a.words = &words;
    io::Json answer = io::answer_to_json(a);
    if (c.smooth) io::add_trajectories(answer, smooth, to.sample_spacing, map.frame);
    write_output(c.json, io::format_json(answer) + "\n");
    a.words = nullptr;
  }
  if (!c.svg.empty()) {
    io::SvgOptions so;
    so.title = fs::path(map.path).filename().string();
    if (c.svg_graph) so.graph = &g.graph;
    so.as_read = &map.grid_as_read();
    so.unknown = &map.unknown;
    so.avoid = avoid;
    so.frame = map.frame;
    if (c.cmd->count("--svg-crop"))
      so.crop = io::svg_crop_box(map.grid_as_read(), &map.unknown, *start, *goal, r.paths, avoid,
                                 crop_margin_cells(c, map));
    write_output(c.svg, io::answer_to_svg(map.grid, *start, *goal, r.paths, so));
  }
  if (c.json != "-") {
    std::cout << map.path << ": " << a.width << "x" << a.height << ", " << a.graph_nodes
              << " nodes, " << a.graph_edges << " edges (graph " << (g.loaded ? "loaded" : "built")
              << " in " << format("%.3f", g.ms) << " ms)\n";
    for (size_t i = 0; world && i < avoid.size(); ++i)
      std::cout << "--avoid " << c.avoid[i] << " m: cells " << avoid[i].x0 << "," << avoid[i].y0
                << " to " << avoid[i].x1 << "," << avoid[i].y1 << "\n";
    std::cout << r.paths.size() << (r.paths.size() == 1 ? " path" : " paths") << " from ("
              << cell_text(a.start) << ") to (" << cell_text(a.goal) << "), search " << c.search
              << ", status " << to_string(r.status) << ", "
              << format("%.3f", r.stats.connect_ms + r.stats.search_ms) << " ms\n";
    if (!r.reachable) std::cout << "no path: the goal lies in another free region than the start\n";
    if (!r.paths.empty())
      std::cout << (map.frame ? "rank  length      metres      bends" : "rank  length      bends")
                << (c.smooth ? "  trajectory\n" : "\n");
    for (size_t i = 0; i < r.paths.size(); ++i) {
      char line[128];
      const size_t bends = r.paths[i].points.size() >= 2 ? r.paths[i].points.size() - 2 : 0;
      if (map.frame)
        std::snprintf(line, sizeof line, "%-5zu %-11.4f %-11.4f %zu\n", i, r.paths[i].length,
                      r.paths[i].length * map.frame->resolution, bends);
      else
        std::snprintf(line, sizeof line, "%-5zu %-11.4f %zu\n", i, r.paths[i].length, bends);
      std::string text = line;
      if (c.smooth) {
        text.pop_back();
        text.resize(std::max<size_t>(text.size(), map.frame ? 37 : 25), ' ');
        const Trajectory& t = smooth[i];
        text += t.feasible()
                    ? format("%.4f", t.length) +
                          (map.frame ? format(" (%.4f m)", t.length * map.frame->resolution)
                                     : std::string())
                    : std::string("infeasible: ") + to_string(t.issue);
        text += "\n";
      }
      std::cout << text;
    }
  }
  return r.paths.empty() ? kNoPath : kOk;
}

// ---- taut check ----

struct CheckCommand {
  MapArgs map;
  std::string answer;
};

void add_check_command(CLI::App& app, CheckCommand& c) {
  CLI::App* cmd = app.add_subcommand("check", "Verify an answer JSON (its own or anyone's)");
  take_last(cmd);
  add_map_options(*cmd, c.map);
  cmd->add_option("ANSWER", c.answer, "Answer JSON, as written by taut paths --json")
      ->required()
      ->type_name("FILE");
}

int run_check(const CheckCommand& c) {
  const io::LoadedMap map = load_map(c.map);
  if (fs::is_directory(c.answer)) throw InputError(c.answer, 0, "is a directory, not a JSON file");
  const io::ParsedAnswer a = io::read_answer(c.answer);
  if (!a.map_file.empty() && fs::path(a.map_file).filename() != fs::path(map.path).filename())
    warn(c.answer + " names map " + fs::path(a.map_file).filename().string() +
         ", checking it against " + fs::path(map.path).filename().string());
  std::vector<std::string> problems;
  if (a.width != map.grid.width() || a.height != map.grid.height()) {
    problems.push_back("the answer is for a " + std::to_string(a.width) + "x" +
                       std::to_string(a.height) + " map, " + map.path + " is " +
                       std::to_string(map.grid.width()) + "x" + std::to_string(map.grid.height()));
  } else {
    if (a.k > 0 && a.paths.size() > size_t(a.k))
      problems.push_back("the answer has " + std::to_string(a.paths.size()) +
                         " paths, more than k = " + std::to_string(a.k));
    const VerifyReport report = verify_answer(map.grid, a.start, a.goal, a.paths);
    problems.insert(problems.end(), report.problems.begin(), report.problems.end());
  }
  for (const std::string& p : problems) std::cout << c.answer << ": " << p << "\n";
  if (problems.empty()) {
    std::cout << c.answer << ": ok, " << a.paths.size()
              << (a.paths.size() == 1 ? " path" : " paths") << " from (" << cell_text(a.start)
              << ") to (" << cell_text(a.goal) << ") verified on " << map.path << "\n";
    return kOk;
  }
  std::cerr << "taut: " << c.answer << ": " << problems.size()
            << (problems.size() == 1 ? " problem" : " problems") << " found\n";
  return kNoPath;
}

// ---- taut serve (the server is apps/serve.cpp and src/viewer/server.cpp) ----

struct ServeCommand {
  MapArgs map;
  GraphArgs graph;
  app::ServeArgs serve;
};

void add_serve_command(CLI::App& app, ServeCommand& c) {
  CLI::App* cmd = app.add_subcommand("serve", "Serve the interactive viewer (docs/viewer.md)");
  add_map_options(*cmd, c.map);
  add_graph_options(*cmd, c.graph);
  app::add_serve_options(*cmd, c.serve);
}

int run_serve(const ServeCommand& c) {
  const io::LoadedMap map = load_map(c.map);
  ObtainedGraph g = obtain_graph(map.grid, c.graph, map.path);
  return app::run_server(c.serve, std::make_shared<const TangentGraph>(std::move(g.graph)),
                         {map.path, map.frame, g.ms});
}

// ---- taut replay: timed map changes and queries (docs/dynamic.md) ----

struct ReplayCommand {
  MapArgs map;
  GraphArgs graph;
  std::string changes;
  std::string output = "-";
  std::string save;
  bool check = false;
  bool no_timing = false;
};

void add_replay_command(CLI::App& app, ReplayCommand& c) {
  CLI::App* cmd = app.add_subcommand(
      "replay", "Apply a file of timed map changes to the graph and answer its queries");
  take_last(cmd);
  add_map_options(*cmd, c.map);
  cmd->add_option("CHANGES", c.changes, "The replay file (docs/dynamic.md)")
      ->required()
      ->type_name("FILE");
  add_graph_options(*cmd, c.graph);
  cmd->add_option("-o,--output", c.output, "Write the TSV rows here (default -: stdout)")
      ->type_name("FILE");
  cmd->add_option("--save-graph", c.save,
                  "After the last step, write the updated graph file (valid for the changed map)")
      ->type_name("FILE");
  cmd->add_flag("--check", c.check,
                "After every change, compare the updated graph with a fresh build (slow); a "
                "difference is exit 1");
  cmd->add_flag("--no-timing", c.no_timing, "Write 0 for the times (reproducible output)");
}

int run_replay(const ReplayCommand& c) {
  if (!c.save.empty()) io::graph_write_target(c.save);
  const io::LoadedMap map = load_map(c.map);
  const std::vector<io::ReplayStep> steps =
      io::read_replay(c.changes, map.grid.width(), map.grid.height());
  ObtainedGraph obtained = obtain_graph(map.grid, c.graph, map.path);
  TangentGraph graph = std::move(obtained.graph), spare;
  std::ofstream file;
  if (c.output != "-") {
    file.open(c.output, std::ios::binary | std::ios::trunc);
    if (!file) throw InputError(c.output, 0, "cannot write the TSV file");
  }
  std::ostream& out = c.output == "-" ? std::cout : file;
  const auto ms = [&](double v) { return format("%.3f", c.no_timing ? 0.0 : v); };
  out << "step\tline\ttime\tkind\tcells\tupdate_ms\tnodes\tedges\tstatus\tpaths\tshortest"
         "\tquery_ms\n";
  Workspace workspace;
  int exit_code = kOk;
  for (size_t i = 0; i < steps.size(); ++i) {
    const io::ReplayStep& s = steps[i];
    out << i << "\t" << s.line << "\t" << format("%g", s.time) << "\t";
    if (s.kind != io::ReplayStep::Kind::query) {
      const bool block = s.kind == io::ReplayStep::Kind::block;
      const std::span<const Cell> none;
      UpdateStats stats;
      const auto t0 = Clock::now();
      TangentGraph next = update_graph(graph, block ? s.cells : none, block ? none : s.cells,
                                       &stats, &spare, c.graph.threads);
      const double update_ms = ms_since(t0);
      spare = std::move(graph);  // nothing runs on it any more: the next update's memory
      graph = std::move(next);
      out << (block ? "block" : "free") << "\t" << stats.changed_cells << "\t" << ms(update_ms)
          << "\t" << graph.node_count() << "\t" << graph.edge_count() << "\t\t\t\t\n";
      if (c.check) {
        const std::string diff =
            graph_difference(graph, build_graph(graph.grid(), c.graph, map.path));
        if (!diff.empty()) {
          std::cerr << "taut: " << c.changes << ":" << s.line
                    << ": the updated graph differs from a fresh build: " << diff << "\n";
          exit_code = kNoPath;
        }
      }
      continue;
    }
    out << "query\t\t\t" << graph.node_count() << "\t" << graph.edge_count() << "\t";
    if (graph.grid().blocked(s.start) || graph.grid().blocked(s.goal)) {
      out << (graph.grid().blocked(s.start) ? "start_blocked" : "goal_blocked") << "\t0\t\t"
          << ms(0) << "\n";
      continue;
    }
    QueryOptions options;
    options.k = s.k;
    const auto t0 = Clock::now();
    const QueryResult r = find_paths(graph, s.start, s.goal, options, workspace);
    const double query_ms = ms_since(t0);
    out << (r.reachable ? std::string(to_string(r.status)) : std::string("unreachable")) << "\t"
        << r.paths.size() << "\t"
        << (r.paths.empty() ? std::string() : format("%.6f", r.paths[0].length)) << "\t"
        << ms(query_ms) << "\n";
  }
  out.flush();
  if (!out) throw InputError(c.output == "-" ? "stdout" : c.output, 0, "write failed");
  if (!c.save.empty()) io::save_graph(graph, c.save);
  return exit_code;
}

// CLI11's messages can span lines; the house rule is one line on stderr.
std::string one_line(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "taut: many topologically distinct any-angle paths on grid maps.\n"
      "Exit codes: 0 ok, 1 no path (check: answer fails), 2 usage error, 3 bad input.",
      "taut"};
  app.set_version_flag("--version", std::string("taut ") + TAUT_VERSION);
  app.require_subcommand(1);
  GraphCommand graph;
  PathsCommand paths;
  CheckCommand check;
  add_graph_command(app, graph);
  add_paths_command(app, paths);
  add_check_command(app, check);
  ServeCommand serve;
  add_serve_command(app, serve);
  ReplayCommand replay;
  add_replay_command(app, replay);

  // CLI11 would only say that a subcommand is required; name the word it did not know.
  if (argc > 1 && argv[1][0] != '-') {
    const std::string first = argv[1];
    const std::vector<CLI::App*> commands = app.get_subcommands([](CLI::App*) { return true; });
    std::string names;
    bool known = false;
    for (size_t i = 0; i < commands.size(); ++i) {
      known = known || commands[i]->get_name() == first;
      names += (i == 0 ? "" : i + 1 == commands.size() ? " or " : ", ") + commands[i]->get_name();
    }
    if (!known) {
      std::cerr << "taut: unknown command '" << first << "' (expected " << names
                << "; see taut --help)\n";
      return kUsage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "taut: " << one_line(e.what()) << " (see taut --help)\n";
    return kUsage;
  }
  try {
    for (const CLI::App* cmd : app.get_subcommands()) given_once(*cmd);
    if (app.got_subcommand("graph")) return run_graph(graph);
    if (app.got_subcommand("paths")) return run_paths(paths);
    if (app.got_subcommand("check")) return run_check(check);
    if (app.got_subcommand("serve")) return run_serve(serve);
    if (app.got_subcommand("replay")) return run_replay(replay);
  } catch (const UsageError& e) {
    std::cerr << "taut: " << one_line(e.what()) << "\n";
    return kUsage;
  } catch (const InputError& e) {
    std::cerr << "taut: " << one_line(e.what()) << "\n";
    return kBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "taut: out of memory\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "taut: " << one_line(e.what()) << "\n";
    return kBadInput;
  }
  return kUsage;
}
