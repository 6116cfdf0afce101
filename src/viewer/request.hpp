// viewer/request.hpp (private): what the API's parameters mean: numbers, the query of
// /api/paths checked by the query contract (taut/query.hpp) and the server's limits, and the Host
// header's name. Every refusal is a BadRequest, answered with 400 and its message.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "server.hpp"
#include "taut/grid.hpp"
#include "taut/search.hpp"
#include "taut/trajectory.hpp"

namespace taut::viewer {

/// A request the API refuses: answered with 400 and {"error": message}.
struct BadRequest : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A whole number in [lo, hi], nothing else in the text.
long long parse_integer(std::string_view text, long long lo, long long hi, const std::string& what);
/// A finite number, nothing else in the text.
double parse_number(std::string_view text, const std::string& what);
/// "X,Y", as the messages name a cell.
std::string cell_text(Cell c);

// One query's parameters, checked against the map and the limits.
struct PathsRequest {
  Cell start, goal;
  QueryOptions options;
  std::optional<TrajectoryOptions> smooth;  // smooth=1: a trajectory per path (cells)
};

/// The parameters of /api/paths and /api/paths.svg, checked against the map and the limits.
PathsRequest parse_paths_request(const Params& params, const Grid& grid, const ServeLimits& lim);

/// "localhost" or a loopback address, optionally in brackets (IPv6 in a Host header).
bool loopback_name(std::string_view host);
/// The host part of a Host header ("127.0.0.1:8080", "[::1]:8080", "localhost").
std::string_view host_of_header(std::string_view header);

}  // namespace taut::viewer
