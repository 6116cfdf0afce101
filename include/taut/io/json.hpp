// taut/io/json.hpp: the answer JSON of a query (docs/cli.md), its parser, and the graph summary.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "taut/grid.hpp"
#include "taut/homotopy.hpp"
#include "taut/path.hpp"
#include "taut/search.hpp"
#include "taut/world_frame.hpp"

namespace taut::io {

/// Keys keep the order of the format's description, so output is stable and reads naturally.
using Json = nlohmann::ordered_json;

/// @brief Everything an answer JSON holds: the query, its result, the graph and the timings.
struct AnswerInfo {
  std::string map_file;
  int width = 0;
  int height = 0;
  Cell start, goal;
  int k = 0;
  SearchKind search = SearchKind::best;
  QueryResult result;
  size_t graph_nodes = 0;
  size_t graph_edges = 0;
  /// Reading the map file and inflating it ("map" in "timing_ms"; left out when unset, as by a
  /// server that loaded its map once).
  std::optional<double> map_ms;
  double graph_ms = 0;  ///< building or loading the graph
  /// The whole command or request up to writing the answer: reading the map, the graph, the
  /// query and the rest (parsing, checks), so at least the sum of the other times.
  double total_ms = 0;
  /// Leave out "timing_ms" and "stats", so that the same query gives byte-identical output.
  bool include_timing = true;
  /// A map with a world frame (ROS maps): the answer also carries "frame" {"resolution",
  /// "origin": [x, y, yaw]} and, beside every path's "length", "length_world" (metres: the
  /// length times the resolution), and beside its "waypoints", "waypoints_world" in metres.
  std::optional<WorldFrame> frame;
  /// When set, every path also carries "class": its class signature
  /// (HomotopyWords::signature), after "length" (and "length_world").
  const HomotopyWords* words = nullptr;
};

/// @brief The answer object: {"map", "start", "goal", "k", "search", "status", "reachable",
/// "paths", "graph", "timing_ms", "stats"}: "timing_ms" is {"map" (when set), "graph",
/// "connect", "search", "total"}, "stats" is {"expansions", "peak_partial_paths",
/// "memory_bytes"} of QueryStats. Waypoints are in map units: corners are integers, cell
/// centres end in .5. Times are rounded to microseconds; world coordinates to nanometres.
Json answer_to_json(const AnswerInfo& info);

/// @brief The summary of `taut graph --json`.
struct GraphInfo {
  std::string map_file;
  int width = 0;
  int height = 0;
  size_t nodes = 0;
  size_t edges = 0;  ///< unordered pairs
  double build_ms = 0;
  bool loaded = false;  ///< read from a valid graph file instead of built
  std::string file;     ///< the graph file written or read; empty when there is none
  size_t file_bytes = 0;
};
/// {"map", "width", "height", "nodes", "edges", "build_ms", "loaded", "file", "file_bytes"};
/// "file" is null when no file was involved.
Json graph_to_json(const GraphInfo& info);

/// @brief Serialises with one key per line and arrays of numbers (or of number pairs) kept on
/// one line, so a path is one readable line. Deterministic; ends without a newline.
std::string format_json(const Json& value);

/// @brief An answer read back: what `taut check` needs, and the rest when present.
struct ParsedAnswer {
  std::string map_file;  ///< empty when absent
  int width = 0;
  int height = 0;
  Cell start, goal;
  int k = 0;           ///< 0 when absent
  std::string search;  ///< empty when absent
  std::string status;  ///< empty when absent
  /// Waypoints in doubled coordinates; length as the file states it (not recomputed).
  std::vector<Path> paths;
};

/// Deepest nesting of arrays and objects accepted in any JSON taut parses (an answer needs 5).
inline constexpr int kMaxJsonDepth = 64;

/// @brief Throws InputError "NAME:LINE: malformed JSON: nested deeper than N levels" when the
/// brackets of `text` (outside strings) nest deeper than `max_depth`; one pass, no allocation.
/// Call it before nlohmann::json::parse, whose recursion a deep value would overflow.
void check_json_depth(std::string_view text, const std::string& name,
                      int max_depth = kMaxJsonDepth);

/// @brief Parses an answer JSON; `name` is used in messages. Throws InputError on malformed JSON
/// or a missing or mistyped field, naming it: "answer.json: paths[2].waypoints[0] must be [x, y]".
ParsedAnswer parse_answer(std::string_view text, const std::string& name);
/// Reads and parses an answer file. Throws InputError.
ParsedAnswer read_answer(const std::string& path);

}  // namespace taut::io
