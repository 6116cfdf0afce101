// taut/query.hpp: the query contract every front end keeps (the `taut` program, the viewer's
// server, the Python module and the baselines): the text forms of a cell, a keep-out rectangle
// and a search kind, what makes a cell a query end, and each option's range and default, with
// one set of messages (docs/cli.md, "The query contract").
//
// Every check throws std::invalid_argument whose message starts with the name it is given, so
// each front end names the option as its users spell it ("--max-turn", "max_turn"); a front end
// that reports errors its own way (an exit code, an HTTP 400, a Python ValueError) catches it
// and keeps the message.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "taut/grid.hpp"
#include "taut/search.hpp"

namespace taut::query {

/// Runs `check` (any of the checks below) and rethrows its std::invalid_argument as the front
/// end's own error, `Error(message)`, the message kept: `query::as<UsageError>([&] { ... })`.
template <class Error, class F>
auto as(F&& check) -> decltype(check()) {
  try {
    return check();
  } catch (const std::invalid_argument& e) {
    throw Error(e.what());
  }
}

/// Paths wanted when the caller does not say (QueryOptions::k).
inline constexpr int kDefaultK = 10;
/// The largest memory budget, in MiB (16 TiB): more does not fit the counters' arithmetic.
inline constexpr long long kMaxMemoryMb = 1LL << 24;

// ---- text forms (the CLI's arguments, the server's parameters) ----

/// "X,Y": two whole numbers 0..Grid::kMaxSide (column, row, as in MovingAI .scen files).
Cell parse_cell(std::string_view text, std::string_view name);
/// "X0,Y0,X1,Y1": four whole numbers (inclusive cell bounds), then check_rect.
AvoidRect parse_rect(std::string_view text, std::string_view name);
/// "best" or "paper".
SearchKind parse_search(std::string_view text, std::string_view name);

// ---- the ends ----

/// Why cell `c` cannot be a query end of `grid` ("is outside the 7x5 map", "is a blocked
/// cell"), or an empty string when it can (a free cell of the map).
std::string end_problem(const Grid& grid, Cell c);
/// Throws `what` + " " + end_problem(...) when `c` is not a free cell; `what` names the end as
/// the caller spelled it ("--start 7,2", "start (7, 2)").
void check_end(const Grid& grid, Cell c, std::string_view what);

// ---- the ranges: each returns the value as QueryOptions holds it ----

/// k: at least 1.
int check_k(long long k, std::string_view name);
/// An option given without k and with a length bound asks for every class within the bound.
inline bool all_classes(bool k_given, double max_length_ratio) {
  return !k_given && max_length_ratio > 0;
}
/// The time budget in ms: 0 (none) or a positive number.
double check_time_limit(double ms, std::string_view name);
/// The memory budget in MiB: 0 (none) .. kMaxMemoryMb.
size_t check_max_memory(long long mb, std::string_view name);
/// The cap on stored partial paths: 0 (none) or a positive number.
size_t check_max_partial(long long n, std::string_view name);
/// The turning angle at a bend, when given: in (0, 180] degrees. Leaving it out turns the
/// constraint off (QueryOptions holds 0); 0 itself is refused, as it would forbid every bend
/// rather than none.
double check_max_turn(double degrees, std::string_view name);
/// The length bound, when given: at least 1 (times the optimal length). Leaving it out turns it
/// off (QueryOptions holds 0).
double check_max_length_ratio(double ratio, std::string_view name);
/// A keep-out rectangle: X0 <= X1 and Y0 <= Y1 (in cells, or in metres before they become
/// cells); `what` names it with its text.
void check_rect(double x0, double y0, double x1, double y1, std::string_view what);
inline void check_rect(const AvoidRect& r, std::string_view what) {
  check_rect(r.x0, r.y0, r.x1, r.y1, what);
}
/// --min-obstacle: an area (finite, >= 0) in units of which one cell measures `cell_area` (1
/// for cells; resolution^2 for square metres). Obstacles of fewer cells than the result are
/// small: cells < area / cell_area exactly when cells < ceil(area / cell_area). Saturates at
/// 2^50 cells, beyond any map's.
size_t min_obstacle_cells(double area, double cell_area, std::string_view name);

/// The checks find_paths makes (the ends, k, the length bound, the rectangles) with the field
/// names of QueryOptions; the baselines make them too.
void validate(const Grid& grid, Cell start, Cell goal, const QueryOptions& options);

}  // namespace taut::query
