// bench_lib.hpp: the pieces of taut-bench: query sets, method dispatch, answer checks, the
// machine description and the TSV files it writes and reads.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "baselines/hastar.hpp"
#include "baselines/rhcf.hpp"
#include "taut/geometry.hpp"
#include "taut/grid.hpp"
#include "taut/homotopy.hpp"
#include "taut/io/movingai.hpp"
#include "taut/search.hpp"
#include "taut/tangent_graph.hpp"

namespace taut::bench {

/// @brief One start/goal pair of a map; `id` numbers the pairs of the map from 0.
struct Query {
  int id = 0;
  Cell start, goal;
};

/// `count` random pairs from `seed`: both cells free, in one free region, not in sight of each
/// other (so every answer bends). Throws std::runtime_error when the map has too few such pairs.
std::vector<Query> random_queries(const Grid& grid, int count, uint64_t seed);
/// `count` problems spread evenly over a scenario file (all of them when count <= 0 or larger).
std::vector<Query> scenario_queries(const std::vector<io::ScenarioProblem>& problems, int count);

/// The methods taut-bench knows, in its default order.
const std::vector<std::string>& method_names();
/// True for the methods whose work for K is a prefix of their work for a larger K (all but
/// paper, whose layer width is K), so a time-out at K implies one at every larger K.
bool monotone_in_k(const std::string& method);

/// @brief A map with the structures each method needs, built on first use and timed.
class MapContext {
 public:
  MapContext(std::string name, Grid grid, unsigned build_threads);
  const std::string& name() const { return name_; }
  const Grid& grid() const { return grid_; }
  const TangentGraph& graph();
  const baselines::HomotopyAStar& hastar();
  const baselines::Rhcf& rhcf();
  const HomotopyWords& words();
  /// Build times in milliseconds (0 until built).
  double graph_build_ms() const { return graph_ms_; }
  double hastar_build_ms() const { return hastar_ms_; }
  double rhcf_build_ms() const { return rhcf_ms_; }
  /// @brief The size of the tangent graph as stored: the graph is saved to `save_path` and `kind`
  /// is "file" (runs written before the graph file existed said "memory": the bytes of the
  /// arrays; summary.cpp still reads them).
  struct GraphSize {
    size_t bytes = 0;
    std::string kind;
  };
  GraphSize graph_size(const std::string& save_path);

  /// Runs one method on one query; throws std::invalid_argument for an unknown method.
  QueryResult run(const std::string& method, const Query& q, int k, double time_limit_ms,
                  uint64_t seed);
  /// "ok", or what is wrong with the answer. The tangent methods' answers get the full
  /// verify_answer (taut, simple, sorted, distinct); the baselines' (not taut) get the checks
  /// that apply to them: the ends, legal segments, the stated lengths, distinct classes.
  std::string check(const std::string& method, const Query& q, const QueryResult& r);

 private:
  std::string name_;
  Grid grid_;
  unsigned threads_;
  std::unique_ptr<TangentGraph> graph_;
  std::unique_ptr<baselines::HomotopyAStar> hastar_;
  std::unique_ptr<baselines::Rhcf> rhcf_;
  std::unique_ptr<HomotopyWords> words_;
  std::unique_ptr<LineOfSight> los_;
  Workspace workspace_;
  double graph_ms_ = 0, hastar_ms_ = 0, rhcf_ms_ = 0;
};

/// @brief The machine a benchmark ran on.
struct MachineInfo {
  std::string cpu;  ///< model name from /proc/cpuinfo
  unsigned cores = 0;
  std::string compiler;
  std::string build_type;
  std::string date;  ///< UTC, ISO 8601
};
MachineInfo machine_info();

/// Columns of runs.tsv, in order.
const std::vector<std::string>& run_columns();

/// @brief One row of runs.tsv: one (map, query, method, K) run.
struct RunRow {
  std::string map;
  Query query;
  std::string method;
  int k = 0;
  std::string status;
  size_t paths = 0;
  double time_ms = 0;
  double shortest = 0, mean_length = 0, longest = 0;  ///< map units; unused when paths == 0
  uint64_t expansions = 0;
  size_t peak_partial = 0;
  bool inferred = false;  ///< not run at this K: derived from a run at a larger K (derive_row)
  std::string check = "-";
};
/// The row of a result.
RunRow make_row(const std::string& map, const Query& q, const std::string& method, int k,
                const QueryResult& r, double time_ms);
/// @brief The row of K derived from `run`, the row of result `r` of a run at a larger K by a
/// method whose work for K is a prefix of its work for a larger K (monotone_in_k): the first K
/// paths found (Path::found_ms), the time the K-th was found, status k_reached; with fewer than
/// K paths, all of them, `total_ms` and the run's status.
RunRow derive_row(const RunRow& run, const QueryResult& r, int k, double total_ms);
void write_run_row(std::ostream& out, const RunRow& row);

/// Columns of graphs.tsv (Table I), in order.
const std::vector<std::string>& graph_columns();

/// @brief A TSV file: '#' comment lines, a header line, rows.
struct Table {
  std::vector<std::string> comments;  ///< without the leading "# "
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> row_lines;  ///< line number of each row in the file
  /// Index of a column; throws InputError naming `file` when it is missing.
  size_t column(const std::string& name, const std::string& file) const;
};
/// Reads a TSV file. Throws InputError (unreadable, no header, a row of the wrong width).
Table read_tsv(const std::string& path);

}  // namespace taut::bench
