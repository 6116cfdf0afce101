// query.cpp: the query contract of taut/query.hpp: text forms, ends, ranges, one set of
// messages.
#include "taut/query.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace taut::query {

namespace {

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

[[noreturn]] void fail(std::string_view name, const std::string& rest) {
  throw std::invalid_argument(std::string(name) + rest);
}

// Whole numbers separated by commas, exactly `count` of them, each in [lo, hi]; nothing else
// (no sign but a leading '-', no spaces, no hexadecimal). False when the text is not that.
bool parse_whole_numbers(std::string_view text, size_t count, long long lo, long long hi,
                         long long* out) {
  size_t at = 0;
  for (size_t i = 0; i < count; ++i) {
    const size_t end = i + 1 < count ? text.find(',', at) : text.size();
    if (end == std::string_view::npos) return false;
    const char* b = text.data() + at;
    const char* e = text.data() + end;
    const auto r = std::from_chars(b, e, out[i]);
    if (b == e || r.ec != std::errc() || r.ptr != e || out[i] < lo || out[i] > hi) return false;
    at = end + 1;
  }
  return true;
}

}  // namespace

Cell parse_cell(std::string_view text, std::string_view name) {
  long long v[2];
  if (!parse_whole_numbers(text, 2, 0, Grid::kMaxSide, v))
    fail(name, ": expected X,Y with whole numbers 0.." + std::to_string(Grid::kMaxSide) +
                   " (column,row), found '" + std::string(text) + "'");
  return {int(v[0]), int(v[1])};
}

AvoidRect parse_rect(std::string_view text, std::string_view name) {
  long long v[4];
  if (!parse_whole_numbers(text, 4, INT32_MIN, INT32_MAX, v))
    fail(name, ": expected X0,Y0,X1,Y1 (four whole numbers), found '" + std::string(text) + "'");
  const AvoidRect r{int(v[0]), int(v[1]), int(v[2]), int(v[3])};
  check_rect(r, std::string(name) + " " + std::string(text));
  return r;
}

SearchKind parse_search(std::string_view text, std::string_view name) {
  if (text == "best") return SearchKind::best;
  if (text == "paper") return SearchKind::paper;
  fail(name, " must be 'best' or 'paper', found '" + std::string(text) + "'");
}

std::string end_problem(const Grid& grid, Cell c) {
  if (!grid.in_bounds(c))
    return "is outside the " + std::to_string(grid.width()) + "x" + std::to_string(grid.height()) +
           " map";
  if (grid.blocked(c)) return "is a blocked cell";
  return {};
}

void check_end(const Grid& grid, Cell c, std::string_view what) {
  const std::string problem = end_problem(grid, c);
  if (!problem.empty()) fail(what, " " + problem);
}

int check_k(long long k, std::string_view name) {
  if (k < 1) fail(name, " must be at least 1, found " + std::to_string(k));
  if (k > INT32_MAX)
    fail(name, " must be at most " + std::to_string(INT32_MAX) + ", found " + std::to_string(k));
  return int(k);
}

double check_time_limit(double ms, std::string_view name) {
  if (!(ms >= 0))
    fail(name, " must be 0 (none) or a positive number of ms, found " + number_text(ms));
  return ms;
}

size_t check_max_memory(long long mb, std::string_view name) {
  if (mb < 0 || mb > kMaxMemoryMb)
    fail(name, " must be 0 (none) to " + std::to_string(kMaxMemoryMb) + " MiB (16 TiB), found " +
                   std::to_string(mb));
  return size_t(mb);
}

size_t check_max_partial(long long n, std::string_view name) {
  if (n < 0)
    fail(name,
         " must be 0 (none) or a positive number of partial paths, found " + std::to_string(n));
  return size_t(n);
}

double check_max_turn(double degrees, std::string_view name) {
  if (!(degrees > 0 && degrees <= 180))
    fail(name, " must be in (0, 180] degrees, found " + number_text(degrees));
  return degrees;
}

double check_max_length_ratio(double ratio, std::string_view name) {
  if (!(ratio >= 1)) fail(name, " must be at least 1, found " + number_text(ratio));
  return ratio;
}

void check_rect(double x0, double y0, double x1, double y1, std::string_view what) {
  if (x0 > x1 || y0 > y1) fail(what, ": X0 must not exceed X1, nor Y0 exceed Y1");
}

size_t min_obstacle_cells(double area, double cell_area, std::string_view name) {
  if (!std::isfinite(area) || area < 0)
    fail(name, " must be an area >= 0, found " + number_text(area));
  constexpr size_t kCap = size_t{1} << 50;
  const double cells = area / cell_area;
  return cells >= double(kCap) ? kCap : size_t(std::ceil(cells));
}

void validate(const Grid& grid, Cell start, Cell goal, const QueryOptions& options) {
  for (const auto& [c, what] : {std::pair{start, "start"}, std::pair{goal, "goal"}})
    check_end(grid, c,
              std::string(what) + " (" + std::to_string(c.x) + "," + std::to_string(c.y) + ")");
  const Constraints& cs = options.constraints;
  if (options.unlimited_k && cs.max_length_ratio <= 0)
    throw std::invalid_argument("asking for all classes needs a length bound (max_length_ratio)");
  if (!options.unlimited_k) check_k(options.k, "k");
  if (cs.max_length_ratio > 0) check_max_length_ratio(cs.max_length_ratio, "max_length_ratio");
  for (const AvoidRect& r : cs.avoid) check_rect(r, "avoid rectangle");
}

}  // namespace taut::query
