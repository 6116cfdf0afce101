// viewer/responses.cpp: the bodies and heads of the API's answers (responses.hpp).
#include "responses.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace taut::viewer {

using io::Json;

std::string dump_safe(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string error_body(const std::string& message) {
  return dump_safe(Json{{"error", message}}) + "\n";
}

Reply json_reply(int status, std::string body) {
  return {status, "application/json", std::move(body), {}};
}

Reply error_reply(int status, const std::string& message) {
  return json_reply(status, error_body(message));
}

// The map's JSON, rows spliced in as text: the rows of a 16384x16384 map are 268 MB, and a Json
// array of them would hold them twice more while it is built.
std::string map_json(const Grid& grid, const TangentGraph& graph, const ServedMap& map,
                     const ServeLimits& lim) {
  Json j;
  j["file"] = map.file;
  j["width"] = grid.width();
  j["height"] = grid.height();
  if (map.frame)
    j["frame"] =
        Json{{"resolution", map.frame->resolution},
             {"origin", Json::array({map.frame->origin_x, map.frame->origin_y, map.frame->yaw})}};
  j["graph"] = Json{{"nodes", graph.node_count()},
                    {"edges", graph.edge_count()},
                    {"ms", std::round(map.graph_ms * 1000.0) / 1000.0}};
  j["limits"] = Json{{"max_k", lim.max_k},
                     {"max_time_limit_ms", lim.max_time_limit_ms},
                     {"max_memory_mb", lim.max_memory_mb},
                     {"max_avoid", lim.max_avoid},
                     {"max_graph_edges", lim.max_graph_edges}};
  j["rows"] = Json::array();
  std::string text = dump_safe(j);
  // "rows" is the last key (the Json keeps insertion order): text ends in "[]}".
  text.resize(text.size() - 2);
  const size_t w = size_t(grid.width()), h = size_t(grid.height());
  text.reserve(text.size() + h * (w + 3) + 3);
  for (size_t y = 0; y < h; ++y) {
    text += y == 0 ? "\"" : ",\"";
    for (size_t x = 0; x < w; ++x) text += grid.blocked(int(x), int(y)) ? '@' : '.';
    text += '"';
  }
  text += "]}\n";
  return text;
}

// Every edge once (u < v) as [x0, y0, x1, y1] in map units (corners: whole numbers); past the
// cap an even sample, so the picture still covers the whole map.
std::string graph_json(const TangentGraph& graph, size_t cap) {
  const size_t total = graph.edge_count();
  const size_t step = total <= cap || cap == 0 ? 1 : (total + cap - 1) / cap;
  Json segments = Json::array();
  size_t index = 0;
  for (NodeId u = 0; u < graph.node_count(); ++u) {
    for (const NodeId v : graph.neighbours(u)) {
      if (v <= u) continue;
      if (index++ % step != 0 || segments.size() >= cap) continue;
      const Node& a = graph.node(u);
      const Node& b = graph.node(v);
      segments.push_back(Json::array({a.vx, a.vy, b.vx, b.vy}));
    }
  }
  Json j;
  j["nodes"] = graph.node_count();
  j["edges"] = total;
  j["listed"] = segments.size();
  j["segments"] = std::move(segments);
  return j.dump() + "\n";
}

std::string utf8_or_replaced(const std::string& s) {
  if (valid_utf8(s)) return s;
  std::string out;
  for (const char c : s) out += static_cast<unsigned char>(c) < 0x80 ? c : '?';
  return out;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

StaticBody make_static(std::string content_type, std::string body) {
  StaticBody s;
  s.content_type = std::move(content_type);
  if (body.size() >= 1024) {
    std::string z = gzip_compress(body, 1);
    if (z.size() < body.size() * 9 / 10) s.gzip = std::make_shared<const std::string>(std::move(z));
  }
  s.plain = std::make_shared<const std::string>(std::move(body));
  return s;
}

bool accepts_gzip(const HttpRequest& req) {
  const std::string* ae = req.header("accept-encoding");
  if (!ae) return false;
  // "gzip" listed and not refused with q=0 (gzip;q=0).
  size_t begin = 0;
  const std::string_view list = *ae;
  while (begin <= list.size()) {
    const size_t comma = std::min(list.find(',', begin), list.size());
    std::string_view item = list.substr(begin, comma - begin);
    begin = comma + 1;
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    const size_t semi = item.find(';');
    std::string_view coding = item.substr(0, semi);
    while (!coding.empty() && coding.back() == ' ') coding.remove_suffix(1);
    if (!iequals(coding, "gzip")) continue;
    if (semi == std::string_view::npos) return true;
    std::string_view q = item.substr(semi + 1);
    while (!q.empty() && q.front() == ' ') q.remove_prefix(1);
    return !(q.size() >= 3 && (q.substr(0, 2) == "q=" || q.substr(0, 2) == "Q=") &&
             q.find_first_not_of("0.", 2) == std::string_view::npos);
  }
  return false;
}

void security_headers(HttpResponse& r) {
  r.headers.emplace_back("X-Content-Type-Options", "nosniff");
  r.headers.emplace_back("Referrer-Policy", "no-referrer");
  r.headers.emplace_back("X-Frame-Options", "DENY");
}

HttpResponse json_response(int status, std::string body) {
  HttpResponse r;
  r.status = status;
  security_headers(r);
  r.headers.emplace_back("Content-Type", "application/json");
  r.headers.emplace_back("Cache-Control", "no-store");
  r.body = std::make_shared<const std::string>(std::move(body));
  return r;
}

HttpResponse error_response(int status, const std::string& message) {
  return json_response(status, error_body(message));
}

Reply reply_of(const HttpResponse& r) {
  Reply out;
  out.status = r.status;
  for (const auto& [k, v] : r.headers) {
    if (k == "Content-Type") out.content_type = v;
    if (k == "Content-Disposition") {
      const size_t q = v.find('"');
      if (q != std::string::npos) out.download_name = v.substr(q + 1, v.size() - q - 2);
    }
  }
  out.body = std::string(r.body_view());
  return out;
}

}  // namespace taut::viewer
