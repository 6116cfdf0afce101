// viewer/responses.hpp (private): the bodies and heads of the API's answers: JSON with errors
// that never fail on bytes, the map's and the graph's bodies, bodies made once (and gzipped
// once), the headers every answer carries.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "server.hpp"
#include "server_http.hpp"
#include "taut/io/json.hpp"
#include "taut/tangent_graph.hpp"

namespace taut::viewer {

/// The JSON's text; never throws on bytes that are not UTF-8 (they become U+FFFD).
std::string dump_safe(const io::Json& j);
/// {"error": message} and a newline.
std::string error_body(const std::string& message);
Reply json_reply(int status, std::string body);
Reply error_reply(int status, const std::string& message);

/// /api/map's body: the map's size, frame, graph and limits, and its rows as text.
std::string map_json(const Grid& grid, const TangentGraph& graph, const ServedMap& map,
                     const ServeLimits& lim);
/// /api/graph's body: every edge once as [x0, y0, x1, y1], an even sample past `cap`.
std::string graph_json(const TangentGraph& graph, size_t cap);
/// Every byte sequence that is not UTF-8 replaced by '?', so every answer can carry the name.
std::string utf8_or_replaced(const std::string& s);
/// ASCII case-insensitive equality.
bool iequals(std::string_view a, std::string_view b);

using Body = std::shared_ptr<const std::string>;

/// A body made once, with its gzip made once too when that is worth it.
struct StaticBody {
  std::string content_type;
  Body plain, gzip;
};
StaticBody make_static(std::string content_type, std::string body);
/// The request lists gzip in Accept-Encoding and does not refuse it with q=0.
bool accepts_gzip(const HttpRequest& req);
/// The headers every answer carries.
void security_headers(HttpResponse& r);
HttpResponse json_response(int status, std::string body);
HttpResponse error_response(int status, const std::string& message);
/// An HTTP response as ViewerServer::handle's Reply (status, type, download name, body).
Reply reply_of(const HttpResponse& r);

}  // namespace taut::viewer
