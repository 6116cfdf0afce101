// viewer/request.cpp: the API's parameters (request.hpp).
#include "request.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <map>
#include <utility>

#include "taut/query.hpp"

namespace taut::viewer {

long long parse_integer(std::string_view text, long long lo, long long hi,
                        const std::string& what) {
  long long v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size())
    throw BadRequest(what + ": expected a whole number, found '" + std::string(text) + "'");
  if (v < lo || v > hi)
    throw BadRequest(what + " must be in " + std::to_string(lo) + ".." + std::to_string(hi) +
                     ", found " + std::to_string(v));
  return v;
}

double parse_number(std::string_view text, const std::string& what) {
  double v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() ||
      !std::isfinite(v))
    throw BadRequest(what + ": expected a number, found '" + std::string(text) + "'");
  return v;
}

std::string cell_text(Cell c) {
  return std::to_string(c.x) + "," + std::to_string(c.y);
}

namespace {

// A check of the query contract (taut/query.hpp), its message kept for the 400.
template <class F>
auto contract(F&& check) -> decltype(check()) {
  return query::as<BadRequest>(std::forward<F>(check));
}

Cell parse_end(std::string_view text, const std::string& what, const Grid& grid) {
  const Cell c = contract([&] { return query::parse_cell(text, what); });
  const std::string problem = query::end_problem(grid, c);
  if (!problem.empty()) throw BadRequest(what + " " + cell_text(c) + " " + problem);
  return c;
}

}  // namespace

PathsRequest parse_paths_request(const Params& params, const Grid& grid, const ServeLimits& lim) {
  static const std::vector<std::string_view> known = {
      "start",         "goal",  "k",          "search", "max_turn",  "max_length_ratio",
      "min_obstacle",  "avoid", "time_limit", "smooth", "clearance", "min_turn_radius",
      "sample_spacing"};
  std::map<std::string_view, std::string_view> one;
  std::vector<std::string_view> avoid;
  for (const auto& [key, value] : params) {
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw BadRequest("unknown parameter '" + key +
                       "' (expected start, goal, k, search, max_turn, max_length_ratio, "
                       "min_obstacle, avoid, time_limit, smooth, clearance, min_turn_radius, "
                       "sample_spacing)");
    if (key == "avoid") {
      avoid.push_back(value);
    } else if (!one.emplace(key, value).second) {
      throw BadRequest("parameter '" + key + "' given twice");
    }
  }
  const auto get = [&](std::string_view key) -> const std::string_view* {
    const auto it = one.find(key);
    return it == one.end() ? nullptr : &it->second;
  };

  PathsRequest r;
  const std::string_view* start = get("start");
  const std::string_view* goal = get("goal");
  if (!start) throw BadRequest("start=X,Y is required");
  if (!goal) throw BadRequest("goal=X,Y is required");
  r.start = parse_end(*start, "start", grid);
  r.goal = parse_end(*goal, "goal", grid);

  QueryOptions& q = r.options;
  q.k = query::kDefaultK;
  if (const auto* k = get("k")) {
    const long long v = parse_integer(*k, LLONG_MIN, LLONG_MAX, "k");
    q.k = contract([&] { return query::check_k(v, "k"); });
    if (q.k > lim.max_k)
      throw BadRequest("k must be at most " + std::to_string(lim.max_k) +
                       " (the server's --max-k), found " + std::to_string(v));
  }
  if (const auto* s = get("search"))
    q.search = contract([&] { return query::parse_search(*s, "search"); });
  if (const auto* t = get("max_turn")) {
    const double v = parse_number(*t, "max_turn");
    q.constraints.max_turn_deg = contract([&] { return query::check_max_turn(v, "max_turn"); });
  }
  if (const auto* m = get("max_length_ratio")) {
    const double v = parse_number(*m, "max_length_ratio");
    q.constraints.max_length_ratio =
        contract([&] { return query::check_max_length_ratio(v, "max_length_ratio"); });
  }
  if (const auto* m = get("min_obstacle")) {
    const double v = parse_number(*m, "min_obstacle");
    q.min_obstacle_cells =
        contract([&] { return query::min_obstacle_cells(v, 1, "min_obstacle"); });
  }
  if (avoid.size() > lim.max_avoid)
    throw BadRequest("at most " + std::to_string(lim.max_avoid) + " avoid rectangles, found " +
                     std::to_string(avoid.size()));
  for (const std::string_view a : avoid)
    q.constraints.avoid.push_back(contract([&] { return query::parse_rect(a, "avoid"); }));
  q.budget.time_limit_ms = lim.max_time_limit_ms;
  if (const auto* t = get("time_limit")) {
    q.budget.time_limit_ms = parse_number(*t, "time_limit");
    if (!(q.budget.time_limit_ms > 0) || q.budget.time_limit_ms > lim.max_time_limit_ms)
      throw BadRequest("time_limit must be more than 0 and at most " +
                       std::to_string(int(lim.max_time_limit_ms)) + " ms");
  }
  q.budget.max_memory_mb = lim.max_memory_mb;
  // Trajectories (docs/trajectories.md), in cells: smooth=1 with clearance, min_turn_radius
  // and sample_spacing (default 0.25); the options' own ranges apply.
  const bool smooth = get("smooth") && *get("smooth") == "1";
  if (get("smooth") && *get("smooth") != "1" && *get("smooth") != "0")
    throw BadRequest("smooth must be 0 or 1");
  for (const char* key : {"clearance", "min_turn_radius", "sample_spacing"})
    if (get(key) && !smooth) throw BadRequest(std::string(key) + " needs smooth=1");
  if (smooth) {
    TrajectoryOptions o;
    if (const auto* v = get("clearance")) o.clearance = parse_number(*v, "clearance");
    if (const auto* v = get("min_turn_radius"))
      o.min_turn_radius = parse_number(*v, "min_turn_radius");
    if (const auto* v = get("sample_spacing"))
      o.sample_spacing = parse_number(*v, "sample_spacing");
    try {
      validate(o);
    } catch (const std::invalid_argument& e) {
      throw BadRequest(e.what());
    }
    // Tighter than the library's ranges, so that one request's curves stay small and quick.
    if (o.sample_spacing < 0.05) throw BadRequest("sample_spacing must be at least 0.05 cells");
    if (o.clearance > 64 || o.min_turn_radius > 64)
      throw BadRequest("clearance and min_turn_radius must be at most 64 cells");
    r.smooth = o;
  }
  return r;
}

bool loopback_name(std::string_view host) {
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  std::string h(host);
  std::transform(h.begin(), h.end(), h.begin(), [](unsigned char ch) { return std::tolower(ch); });
  if (h == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, h.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, h.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;
}

std::string_view host_of_header(std::string_view header) {
  if (!header.empty() && header.front() == '[') {
    const size_t close = header.find(']');
    return close == std::string_view::npos ? header : header.substr(0, close + 1);
  }
  const size_t colon = header.find(':');
  return colon == std::string_view::npos ? header : header.substr(0, colon);
}

}  // namespace taut::viewer
