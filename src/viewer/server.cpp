// server.cpp: the viewer's HTTP server: the API answers, the embedded assets, and the event loop
// that reads requests on one thread and runs searches on a bounded pool (docs/viewer.md).
#include "server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "taut/graph_update.hpp"
#include "taut/io/json.hpp"
#include "taut/io/svg.hpp"
#include "taut/io/trajectory_json.hpp"
#include "taut/query.hpp"
#include "taut/search.hpp"
#include "taut/trajectory.hpp"
#include "taut_web_assets.hpp"  // generated from web/ by cmake/embed.cmake

namespace taut::viewer {

// The answer JSON and SVG writers of io/, as taut paths writes them.
using io::AnswerInfo;
using io::answer_to_json;
using io::answer_to_svg;
using io::format_json;
using io::Json;
using io::SvgOptions;

namespace {

using Clock = std::chrono::steady_clock;

/// A request the API refuses: answered with 400 and {"error": message}.
struct BadRequest : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Never throws on bytes that are not UTF-8 (they become U+FFFD).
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

// Whole number in [lo, hi], nothing else in the text.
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

// A check of the query contract (taut/query.hpp), its message kept for the 400.
template <class F>
auto contract(F&& check) -> decltype(check()) {
  try {
    return check();
  } catch (const std::invalid_argument& e) {
    throw BadRequest(e.what());
  }
}

Cell parse_end(std::string_view text, const std::string& what, const Grid& grid) {
  const Cell c = contract([&] { return query::parse_cell(text, what); });
  const std::string problem = query::end_problem(grid, c);
  if (!problem.empty()) throw BadRequest(what + " " + cell_text(c) + " " + problem);
  return c;
}

// One query's parameters, checked against the map and the limits.
struct PathsRequest {
  Cell start, goal;
  QueryOptions options;
  std::optional<TrajectoryOptions> smooth;  // smooth=1: a trajectory per path (cells)
};

PathsRequest parse_paths_request(const Params& params, const Grid& grid, const ServeLimits& lim) {
  static const std::vector<std::string_view> known = {
      "start",        "goal",  "k",         "search", "max_turn", "max_length_ratio",
      "min_obstacle", "avoid", "time_limit", "smooth", "clearance", "min_turn_radius",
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
  if (const auto* s = get("search")) q.search = contract([&] { return query::parse_search(*s, "search"); });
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
    q.min_obstacle_cells = contract([&] { return query::min_obstacle_cells(v, 1, "min_obstacle"); });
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

// "localhost" or a loopback address, optionally in brackets (IPv6 in a Host header).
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

// The host part of a Host header ("127.0.0.1:8080", "[::1]:8080", "localhost").
std::string_view host_of_header(std::string_view header) {
  if (!header.empty() && header.front() == '[') {
    const size_t close = header.find(']');
    return close == std::string_view::npos ? header : header.substr(0, close + 1);
  }
  const size_t colon = header.find(':');
  return colon == std::string_view::npos ? header : header.substr(0, colon);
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

// Replaces every byte sequence that is not UTF-8 by '?', so every answer can carry the name.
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

using Body = std::shared_ptr<const std::string>;

// A body made once, with its gzip made once too when that is worth it.
struct StaticBody {
  std::string content_type;
  Body plain, gzip;
};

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

// The headers every answer carries.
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

}  // namespace

const std::map<std::string, Asset, std::less<>>& embedded_assets() {
  static const std::map<std::string, Asset, std::less<>> assets = [] {
    const auto view = [](const unsigned char* p, size_t n) {
      return std::string_view(reinterpret_cast<const char*>(p), n);
    };
    std::map<std::string, Asset, std::less<>> m;
    m["/"] = {"text/html; charset=utf-8", view(web::index_html, web::index_html_size)};
    m["/app.js"] = {"text/javascript; charset=utf-8", view(web::app_js, web::app_js_size)};
    m["/style.css"] = {"text/css; charset=utf-8", view(web::style_css, web::style_css_size)};
    return m;
  }();
  return assets;
}

bool is_loopback_host(std::string_view host) {
  return loopback_name(host);
}

namespace {

enum class CancelReason : int { none = 0, client_gone = 1, busy = 2, stopping = 3 };

// One search handed to the workers; the event loop and one worker share it.
struct Job {
  uint64_t conn = 0;
  PathsRequest request;
  bool svg = false, head_only = false, close = false;
  Clock::time_point received;
  std::atomic<bool> cancel{false};
  std::atomic<int> reason{0};
  Clock::time_point started;  // set by the worker under the pool's mutex
  HttpResponse response;      // written by the worker before it hands the job back

  void cancel_for(CancelReason why) {
    int expected = 0;
    reason.compare_exchange_strong(expected, int(why));
    cancel = true;
  }
};

// What a request turned out to be: an answer at once, or a search to run.
struct Routed {
  HttpResponse response;
  bool search = false;
  PathsRequest request;
  bool svg = false;
};

// One connection, owned by the event loop's thread.
struct Conn {
  int fd = -1;
  uint64_t id = 0;
  enum class State { reading, busy, writing, closing } state = State::reading;
  std::string in;                  // bytes of the next request(s), at most HttpLimits::max_buffer
  size_t scanned = 0;              // bytes of `in` looked at for the end of the headers
  size_t line_start = 0, lines = 0;
  bool head_done = false;          // the empty line ending the headers is in `in`
  Clock::time_point since;         // accepted, or the last answer written
  Clock::time_point first_byte;    // of the request being read (valid when !in.empty())
  Clock::time_point write_deadline, close_deadline;
  std::string out_head;
  Body out_body;
  size_t out_pos = 0;  // over out_head then out_body
  bool close_after = false;
  std::shared_ptr<Job> job;
  size_t drained = 0;
};

}  // namespace

struct ViewerServer::Impl {
  // What is served: the graph, the paths' class signatures and the bodies of /api/map and
  // /api/graph. An edit of the map (/api/update) makes a new version and swaps it in; every
  // request works on the version it started with (docs/dynamic.md).
  struct Version {
    std::shared_ptr<const TangentGraph> graph;
    std::unique_ptr<const HomotopyWords> words;
    StaticBody map_body;
    mutable std::once_flag graph_once;  // /api/graph's body, made when first asked for
    mutable StaticBody graph_body;
    uint64_t number = 0;  // edits before it
  };
  mutable std::mutex version_mutex;
  mutable std::shared_ptr<const Version> version;
  mutable std::mutex update_mutex;  // one edit at a time
  std::shared_ptr<const Version> current() const {
    std::lock_guard<std::mutex> lock(version_mutex);
    return version;
  }
  std::shared_ptr<const Version> make_version(std::shared_ptr<const TangentGraph> graph,
                                              uint64_t number) const;
  const StaticBody& graph_body(const Version& v) const;
  Reply update(const Params& params) const;
  ServedMap map;
  ServeLimits limits;
  HttpLimits http;
  std::map<std::string, StaticBody, std::less<>> assets;
  bool loopback_only = true;
  int reserved = 0;

  int listen_fd = -1;
  int wake_fd = -1;
  std::mutex run_mutex;
  bool stopping = false, listening = false;
  std::atomic<bool> stop_requested{false};

  // The workers' pool: the queue, the running searches and the finished ones, under one mutex.
  mutable std::mutex pool_mutex;
  std::condition_variable pool_cv;
  std::deque<std::shared_ptr<Job>> queue;
  std::vector<std::shared_ptr<Job>> running, done;
  bool pool_quit = false;

  struct Counters {
    std::atomic<size_t> connections{0}, accepted{0}, requests{0}, searches{0}, abandoned{0},
        busy{0}, queue_full{0}, evicted{0}, timed_out{0};
  } counters;

  Routed route(const HttpRequest& req) const;
  HttpResponse search(const PathsRequest& req, bool svg, const std::atomic<bool>* cancel,
                      int* cancelled) const;
  Reply paths(const Params& params, bool svg) const;
  void wake() const;
  void worker();
  void serve_loop();
};

namespace {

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

}  // namespace

// Runs one search (in the calling thread); `cancelled` is set when the cancel flag stopped it.
HttpResponse ViewerServer::Impl::search(const PathsRequest& preq, bool svg,
                                        const std::atomic<bool>* cancel, int* cancelled) const {
  const auto t0 = Clock::now();
  const std::shared_ptr<const Version> v = current();
  const TangentGraph* graph = v->graph.get();
  const Grid& grid = graph->grid();
  PathsRequest req = preq;
  req.options.budget.cancel = cancel;
  Workspace workspace;  // this request's own: the graph is shared, nothing else is
  AnswerInfo a;
  try {
    a.result = find_paths(*graph, req.start, req.goal, req.options, workspace);
  } catch (const std::invalid_argument& e) {
    return error_response(400, e.what());
  }
  if (a.result.status == Status::cancelled) {
    if (cancelled) *cancelled = 1;
    return error_response(503, "the server is stopping");
  }
  if (svg) {
    SvgOptions so;
    so.title = map.file;
    const size_t slash = so.title.find_last_of('/');
    if (slash != std::string::npos) so.title.erase(0, slash + 1);
    HttpResponse r;
    security_headers(r);
    r.headers.emplace_back("Content-Type", "image/svg+xml");
    r.headers.emplace_back("Cache-Control", "no-store");
    r.headers.emplace_back("Content-Disposition", "attachment; filename=\"taut-paths.svg\"");
    r.body = std::make_shared<const std::string>(
        answer_to_svg(grid, req.start, req.goal, a.result.paths, so));
    return r;
  }
  a.map_file = map.file;
  a.width = grid.width();
  a.height = grid.height();
  a.start = req.start;
  a.goal = req.goal;
  a.k = req.options.k;
  a.search = req.options.search;
  a.graph_nodes = graph->node_count();
  a.graph_edges = graph->edge_count();
  a.graph_ms = map.graph_ms;
  a.frame = map.frame;
  a.words = v->words.get();
  a.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  // The very text `taut paths --json` writes (with --smooth, its trajectories).
  if (!req.smooth) return json_response(200, format_json(answer_to_json(a)) + "\n");
  // One at a time, within a budget of samples (each becomes about 60 bytes of JSON): a request
  // for finely sampled curves of large radius on many paths is refused, not served.
  constexpr size_t kMaxSamples = 1'000'000;
  const TrajectoryPlanner planner(grid, req.options.min_obstacle_cells);
  std::vector<Trajectory> ts;
  size_t samples = 0;
  try {
    for (const Path& p : a.result.paths) {
      ts.push_back(planner.plan(p, *req.smooth));
      samples += ts.back().samples.size();
      if (samples > kMaxSamples)
        return error_response(400, "the trajectories would take more than " +
                                       std::to_string(kMaxSamples) +
                                       " samples: raise sample_spacing or lower k");
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      if (ms > req.options.budget.time_limit_ms)
        return error_response(400, "the trajectories took longer than the time limit of " +
                                       std::to_string(int(req.options.budget.time_limit_ms)) +
                                       " ms: lower k");
    }
  } catch (const std::invalid_argument& e) {
    return error_response(400, e.what());
  }
  a.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  io::Json answer = answer_to_json(a);
  io::add_trajectories(answer, ts, req.smooth->sample_spacing, map.frame);
  return json_response(200, format_json(answer) + "\n");
}

Reply ViewerServer::Impl::paths(const Params& params, bool svg) const {
  return reply_of(
      search(parse_paths_request(params, current()->graph->grid(), limits), svg, nullptr, nullptr));
}

Routed ViewerServer::Impl::route(const HttpRequest& req) const {
  Routed out;
  HttpResponse& res = out.response;
  const auto refuse = [&](int status, const std::string& message) {
    res = error_response(status, message);
    return out;
  };
  // A page on another site could reach a loopback server through DNS rebinding; refuse requests
  // addressed to any other name than a loopback one unless the user chose a public --host.
  const std::string* host = req.header("host");
  if (loopback_only && !(host && loopback_name(host_of_header(*host))))
    return refuse(403, "this server answers only requests addressed to localhost");
  // Any web page can make the browser send a request here (a blind GET through an <img>, a
  // fetch without CORS): the browser says where it came from, and only this origin is served.
  if (const std::string* origin = req.header("origin")) {
    if (!host || !iequals(*origin, "http://" + *host))
      return refuse(403, "cross-site request refused (Origin is not this server)");
  }
  if (const std::string* site = req.header("sec-fetch-site")) {
    if (!iequals(*site, "same-origin") && !iequals(*site, "none"))
      return refuse(403, "cross-site request refused (Sec-Fetch-Site: " + *site + ")");
  }
  const bool head = req.method == "HEAD";
  if (req.method != "GET" && !head) {
    refuse(405, "only GET requests are served");
    res.headers.emplace_back("Allow", "GET, HEAD");
    return out;
  }
  res.send_body = !head;
  const DecodedTarget t = decode_target(req.target, http.max_params);
  if (!t.ok) {
    refuse(400, t.error);
    res.send_body = !head;
    return out;
  }
  const auto no_page = [&](const std::string& shown) {
    refuse(404, "no such page" + shown +
                    " (the API is /api/paths, /api/paths.svg, /api/map, /api/graph, "
                    "/api/update)");
    res.send_body = !head;
    return out;
  };
  if (!t.path_utf8) return no_page("");
  try {
    if (t.path == "/api/paths" || t.path == "/api/paths.svg") {
      const Params params(t.params.begin(), t.params.end());
      out.request = parse_paths_request(params, current()->graph->grid(), limits);
      out.svg = t.path == "/api/paths.svg";
      if (!head) {
        out.search = true;
        return out;
      }
      // HEAD: the head of the answer, without running the search.
      res = HttpResponse();
      security_headers(res);
      res.headers.emplace_back("Content-Type", out.svg ? "image/svg+xml" : "application/json");
      res.headers.emplace_back("Cache-Control", "no-store");
      res.send_body = false;
      res.send_length = false;
      return out;
    }
    if (t.path == "/api/update") {
      if (head) return refuse(405, "/api/update changes the map: GET only");
      const Params params(t.params.begin(), t.params.end());
      res = json_response(200, update(params).body);  // bad cells: BadRequest, 400
      return out;
    }
    const StaticBody* body = nullptr;
    const std::shared_ptr<const Version> version_now = current();
    if (t.path == "/api/map" || t.path == "/api/graph") {
      if (!t.params.empty()) {
        refuse(400, t.path + " takes no parameters, found '" + t.params.front().first + "'");
        res.send_body = !head;
        return out;
      }
      body = t.path == "/api/map" ? &version_now->map_body : &graph_body(*version_now);
    } else {
      const auto it = assets.find(t.path == "/index.html" ? std::string_view("/") : t.path);
      if (it == assets.end()) return no_page(": " + t.path);
      body = &it->second;
    }
    res = HttpResponse();
    security_headers(res);
    res.headers.emplace_back("Content-Type", body->content_type);
    if (body->content_type.rfind("text/html", 0) == 0)
      res.headers.emplace_back("Content-Security-Policy",
                               "default-src 'self'; img-src 'self' data: blob:; object-src 'none'; "
                               "base-uri 'none'; form-action 'none'; frame-ancestors 'none'");
    res.headers.emplace_back("Cache-Control",
                             t.path.rfind("/api/", 0) == 0 ? "no-store" : "no-cache");
    if (body->gzip) {
      res.headers.emplace_back("Vary", "Accept-Encoding");
      if (accepts_gzip(req)) {
        res.headers.emplace_back("Content-Encoding", "gzip");
        res.body = body->gzip;
      }
    }
    if (!res.body) res.body = body->plain;
    res.send_body = !head;
    return out;
  } catch (const BadRequest& e) {
    refuse(400, e.what());
    res.send_body = !head;
    return out;
  }
}

void ViewerServer::Impl::wake() const {
  const uint64_t one = 1;
  if (wake_fd >= 0) {
    [[maybe_unused]] const ssize_t n = ::write(wake_fd, &one, sizeof one);
  }
}

void ViewerServer::Impl::worker() {
  while (true) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(pool_mutex);
      pool_cv.wait(lock, [&] { return pool_quit || !queue.empty(); });
      if (queue.empty()) return;
      job = std::move(queue.front());
      queue.pop_front();
      job->started = Clock::now();
      running.push_back(job);
    }
    try {
      int cancelled = 0;
      if (job->cancel) {
        cancelled = 1;
      } else {
        counters.searches++;
        job->response = search(job->request, job->svg, &job->cancel, &cancelled);
      }
      if (cancelled) {
        const auto why = CancelReason(job->reason.load());
        if (why == CancelReason::busy) {
          job->response = error_response(
              503, "server busy: the longest searches are cut so that short ones are answered; "
                   "try again, or ask for less (a smaller k, a time_limit)");
          job->response.headers.emplace_back("Retry-After", "1");
        } else {
          job->response = error_response(503, "the server is stopping");
          job->response.close = true;
        }
      }
    } catch (const std::bad_alloc&) {
      job->response = error_response(503, "out of memory for this request");
    } catch (const std::exception&) {
      job->response = error_response(500, "internal error while answering this request");
    }
    if (job->close) job->response.close = true;
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      running.erase(std::find(running.begin(), running.end(), job));
      done.push_back(std::move(job));
    }
    wake();
  }
}

void ViewerServer::Impl::serve_loop() {
  std::vector<std::thread> workers;
  for (int i = 0; i < limits.threads; ++i) workers.emplace_back([this] { worker(); });

  std::unordered_map<uint64_t, Conn> conns;
  uint64_t next_id = 1;
  bool draining = false;  // stop() was called: no new connections, cancelled searches answered
  Clock::time_point drain_deadline;
  Clock::time_point accept_pause_until;
  const auto ms = [](int n) { return std::chrono::milliseconds(n); };

  const auto close_conn = [&](uint64_t id) {
    const auto it = conns.find(id);
    if (it == conns.end()) return;
    if (it->second.job) it->second.job->cancel_for(CancelReason::client_gone);
    ::close(it->second.fd);
    conns.erase(it);
    counters.connections = conns.size();
  };
  // The answer goes out from the event loop, never blocking it.
  const auto start_write = [&](Conn& c, HttpResponse&& r) {
    c.close_after = r.close || draining;
    r.close = c.close_after;
    c.out_head = r.head();
    c.out_body = r.send_body ? r.body : nullptr;
    c.out_pos = 0;
    c.state = Conn::State::writing;
    const size_t bytes = c.out_head.size() + (c.out_body ? c.out_body->size() : 0);
    c.write_deadline = Clock::now() + std::chrono::seconds(limits.io_timeout_s) +
                       std::chrono::milliseconds(bytes / 1024 * 1000 / 1024);
  };
  const auto reset_scan = [](Conn& c) {
    c.scanned = c.line_start = c.lines = 0;
    c.head_done = false;
  };

  // Parses what `c` holds; answers at once or hands a search to the pool.
  const auto try_parse = [&](Conn& c) {
    while (c.state == Conn::State::reading && !c.in.empty()) {
      // Look for the empty line ending the headers in the new bytes only; parse when it is
      // there or a bound is crossed, so a request sent a byte at a time costs linear time.
      bool breach = c.in.size() > http.max_buffer();
      while (!c.head_done && c.scanned < c.in.size()) {
        const size_t nl = c.in.find('\n', c.scanned);
        if (nl == std::string::npos) {
          c.scanned = c.in.size();
          break;
        }
        const size_t len = nl - c.line_start - (nl > c.line_start && c.in[nl - 1] == '\r');
        if (len == 0 && c.lines > 0) c.head_done = true;
        if (len > 0) ++c.lines;
        c.line_start = c.scanned = nl + 1;
      }
      const size_t partial = c.in.size() - c.line_start;
      breach = breach || c.lines > http.max_headers + 1 ||
               partial > std::max(http.max_request_line, http.max_header_line) + 1 ||
               c.line_start > http.max_request_line + http.max_header_bytes + 4;
      if (!c.head_done && !breach) return;
      HttpRequest req;
      const HttpParse p = parse_http_request(c.in, http, req);
      if (p.state == HttpParse::State::incomplete) {
        if (!breach) return;  // the body is still coming
        start_write(c, error_response(431, "request headers too large"));
        c.close_after = true;
        return;
      }
      counters.requests++;
      if (p.state == HttpParse::State::error) {
        HttpResponse r = error_response(p.status, p.message);
        r.close = true;  // the framing is lost: nothing after this request can be trusted
        start_write(c, std::move(r));
        return;
      }
      c.in.erase(0, p.consumed);
      reset_scan(c);
      Routed routed = route(req);
      routed.response.close = routed.response.close || !req.keep_alive;
      if (req.method == "HEAD") routed.response.send_body = false;
      if (!routed.search) {
        start_write(c, std::move(routed.response));
        return;
      }
      auto job = std::make_shared<Job>();
      job->conn = c.id;
      job->request = std::move(routed.request);
      job->svg = routed.svg;
      job->close = !req.keep_alive;
      job->received = Clock::now();
      {
        std::lock_guard<std::mutex> lock(pool_mutex);
        if (queue.size() >= limits.max_queue) {
          job.reset();
        } else {
          queue.push_back(job);
        }
      }
      if (!job) {
        counters.queue_full++;
        HttpResponse r = error_response(
            503, "server busy: " + std::to_string(limits.max_queue) +
                     " searches are waiting already; try again");
        r.headers.emplace_back("Retry-After", "1");
        r.close = !req.keep_alive;
        start_write(c, std::move(r));
        return;
      }
      pool_cv.notify_one();
      c.job = std::move(job);
      c.state = Conn::State::busy;
      return;
    }
  };

  const auto begin_drain = [&] {
    draining = true;
    drain_deadline = Clock::now() + ms(limits.stop_grace_ms);
    if (listen_fd >= 0) {
      ::close(listen_fd);
      listen_fd = -1;
    }
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      for (auto& j : queue) j->cancel_for(CancelReason::stopping);
      for (auto& j : running) j->cancel_for(CancelReason::stopping);
    }
    std::vector<uint64_t> idle;
    for (auto& [id, c] : conns)
      if (c.state == Conn::State::reading || c.state == Conn::State::closing) idle.push_back(id);
    for (const uint64_t id : idle) close_conn(id);
  };

  std::vector<pollfd> fds;
  std::vector<uint64_t> ids;
  char buf[16384];
  while (true) {
    if (stop_requested && !draining) begin_drain();
    if (draining) {
      if (conns.empty() || Clock::now() >= drain_deadline) break;
    }
    const auto now = Clock::now();

    // ---- the wait: every connection's events, and the nearest deadline ----
    fds.clear();
    ids.clear();
    fds.push_back({wake_fd, POLLIN, 0});
    ids.push_back(0);
    const bool accepting = listen_fd >= 0 && now >= accept_pause_until;
    if (accepting) {
      fds.push_back({listen_fd, POLLIN, 0});
      ids.push_back(0);
    }
    Clock::time_point next = now + ms(1000);
    for (auto& [id, c] : conns) {
      short ev = 0;
      Clock::time_point d = next;
      switch (c.state) {
        case Conn::State::reading:
          ev = POLLIN;
          d = c.in.empty() ? c.since + ms(limits.idle_timeout_ms)
                           : c.first_byte + ms(limits.request_timeout_ms);
          break;
        case Conn::State::busy:
          ev = POLLRDHUP;  // only the client's leaving: a pipelined request waits in the kernel
          break;
        case Conn::State::writing:
          ev = POLLOUT;
          d = c.write_deadline;
          break;
        case Conn::State::closing:
          ev = POLLIN;
          d = c.close_deadline;
          break;
      }
      next = std::min(next, d);
      fds.push_back({c.fd, ev, 0});
      ids.push_back(id);
    }
    bool searches_running;
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      searches_running = !running.empty();
    }
    if (searches_running) next = std::min(next, now + ms(std::max(1, limits.long_search_ms / 4)));
    if (draining) next = std::min(next, drain_deadline);
    if (!accepting && listen_fd >= 0) next = std::min(next, accept_pause_until);
    const int timeout = int(std::clamp<long long>(
        std::chrono::duration_cast<std::chrono::milliseconds>(next - now).count() + 1, 0, 1000));
    const int n = ::poll(fds.data(), fds.size(), timeout);
    if (n < 0 && errno != EINTR) break;

    // ---- finished searches: their answers go out ----
    if (fds[0].revents & POLLIN) {
      uint64_t v = 0;
      [[maybe_unused]] const ssize_t r = ::read(wake_fd, &v, sizeof v);
    }
    std::vector<std::shared_ptr<Job>> finished;
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      finished.swap(done);
    }
    for (auto& job : finished) {
      const auto it = conns.find(job->conn);
      if (it == conns.end() || it->second.job != job) continue;  // the client went away
      it->second.job.reset();
      start_write(it->second, std::move(job->response));
    }

    // ---- new connections; at the cap the most idle one makes room ----
    if (accepting && (fds[1].revents & POLLIN)) {
      for (int i = 0; i < 64; ++i) {
        const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) {
          if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM)
            accept_pause_until = Clock::now() + ms(100);  // out of descriptors: wait a little
          break;
        }
        counters.accepted++;
        if (conns.size() >= limits.max_connections) {
          uint64_t victim = 0;
          std::pair<bool, Clock::time_point> best{true, Clock::time_point::max()};
          for (auto& [id, c] : conns) {
            if (c.state != Conn::State::reading && c.state != Conn::State::closing) continue;
            // Idle ones (no byte of a request) first, then the one whose request began first.
            const std::pair<bool, Clock::time_point> key{!c.in.empty(),
                                                         c.in.empty() ? c.since : c.first_byte};
            if (key < best) best = key, victim = id;
          }
          if (victim == 0) {
            HttpResponse r = error_response(503, "server busy: too many connections");
            r.headers.emplace_back("Retry-After", "1");
            r.close = true;
            const std::string bytes = r.head() + *r.body;
            [[maybe_unused]] const ssize_t w = ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
            ::close(fd);
            counters.queue_full++;
            continue;
          }
          close_conn(victim);
          counters.evicted++;
        }
        const int one = 1;
        setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        Conn c;
        c.fd = fd;
        c.id = next_id++;
        c.since = Clock::now();
        conns.emplace(c.id, std::move(c));
        counters.connections = conns.size();
      }
    }

    // ---- each connection's events ----
    for (size_t i = accepting ? 2 : 1; i < fds.size(); ++i) {
      const short re = fds[i].revents;
      if (re == 0) continue;
      const auto it = conns.find(ids[i]);
      if (it == conns.end()) continue;
      Conn& c = it->second;
      if (c.state == Conn::State::busy) {
        // The client closed (or reset) the connection while its search runs: cancel it.
        if (re & (POLLRDHUP | POLLHUP | POLLERR)) {
          counters.abandoned++;
          close_conn(c.id);
        }
        continue;
      }
      if (c.state == Conn::State::reading || c.state == Conn::State::closing) {
        if (!(re & (POLLIN | POLLRDHUP | POLLHUP | POLLERR))) continue;
        bool gone = false;
        for (int reads = 0; reads < 4; ++reads) {
          const size_t room = c.state == Conn::State::closing
                                  ? sizeof buf
                                  : std::min(sizeof buf, http.max_buffer() + 1 - std::min(
                                                             c.in.size(), http.max_buffer()));
          if (room == 0) break;
          const ssize_t r = ::recv(c.fd, buf, room, 0);
          if (r == 0 || (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
            gone = true;
            break;
          }
          if (r < 0) break;
          if (c.state == Conn::State::closing) {
            c.drained += size_t(r);
            if (c.drained > (1u << 20)) gone = true;
            continue;
          }
          if (c.in.empty()) c.first_byte = Clock::now();
          c.in.append(buf, size_t(r));
          if (size_t(r) < room) break;
        }
        if (gone) {
          close_conn(c.id);
          continue;
        }
        if (c.state == Conn::State::reading) try_parse(c);
        if (c.state != Conn::State::writing) continue;
      }
      if (c.state == Conn::State::writing) {
        if (re & (POLLHUP | POLLERR)) {
          close_conn(c.id);
          continue;
        }
        bool failed = false;
        while (true) {
          const std::string_view body = c.out_body ? std::string_view(*c.out_body) : "";
          const size_t total = c.out_head.size() + body.size();
          if (c.out_pos >= total) break;
          iovec iov[2];
          int cnt = 0;
          if (c.out_pos < c.out_head.size()) {
            iov[cnt++] = {const_cast<char*>(c.out_head.data()) + c.out_pos,
                          c.out_head.size() - c.out_pos};
            if (!body.empty()) iov[cnt++] = {const_cast<char*>(body.data()), body.size()};
          } else {
            const size_t off = c.out_pos - c.out_head.size();
            iov[cnt++] = {const_cast<char*>(body.data()) + off, body.size() - off};
          }
          msghdr msg{};
          msg.msg_iov = iov;
          msg.msg_iovlen = size_t(cnt);
          const ssize_t w = ::sendmsg(c.fd, &msg, MSG_NOSIGNAL);
          if (w < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
            failed = true;
            break;
          }
          c.out_pos += size_t(w);
        }
        if (failed) {
          close_conn(c.id);
          continue;
        }
        const size_t total =
            c.out_head.size() + (c.out_body ? c.out_body->size() : 0);
        if (c.out_pos < total) continue;
        c.out_head.clear();
        c.out_body.reset();
        if (c.close_after) {
          // Close gently: stop sending, then drop what the client still sends for a moment, so
          // the kernel does not reset the connection before the client has read the answer.
          ::shutdown(c.fd, SHUT_WR);
          c.state = Conn::State::closing;
          c.close_deadline = Clock::now() + ms(1000);
          c.in.clear();
          continue;
        }
        c.state = Conn::State::reading;
        c.since = Clock::now();
        if (!c.in.empty()) c.first_byte = c.since;  // a pipelined request, read already
        try_parse(c);
      }
    }

    // ---- deadlines ----
    const auto t = Clock::now();
    std::vector<uint64_t> expired;
    std::vector<uint64_t> too_slow;
    for (auto& [id, c] : conns) {
      switch (c.state) {
        case Conn::State::reading:
          if (c.in.empty() ? t >= c.since + ms(limits.idle_timeout_ms)
                           : t >= c.first_byte + ms(limits.request_timeout_ms)) {
            (c.in.empty() ? expired : too_slow).push_back(id);
          }
          break;
        case Conn::State::writing:
          if (t >= c.write_deadline) expired.push_back(id);
          break;
        case Conn::State::closing:
          if (t >= c.close_deadline) expired.push_back(id);
          break;
        case Conn::State::busy:
          break;
      }
    }
    for (const uint64_t id : expired) {
      const auto it = conns.find(id);
      if (it != conns.end() && it->second.state != Conn::State::closing &&
          it->second.state != Conn::State::reading)
        counters.timed_out++;
      close_conn(id);
    }
    for (const uint64_t id : too_slow) {
      counters.timed_out++;
      Conn& c = conns.at(id);
      HttpResponse r = error_response(
          408, "the request did not arrive within " + std::to_string(limits.request_timeout_ms) +
                   " ms");
      r.close = true;
      c.in.clear();
      start_write(c, std::move(r));
    }

    // ---- long searches beyond their share of the workers are cut ----
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      std::vector<Job*> long_ones;
      for (auto& j : running)
        if (!j->cancel && t - j->started > ms(limits.long_search_ms)) long_ones.push_back(j.get());
      // Only while others wait: with nobody queued, every worker may run a long search.
      const size_t allowed = size_t(std::max(1, limits.threads - reserved));
      if (!queue.empty() && long_ones.size() > allowed) {
        std::sort(long_ones.begin(), long_ones.end(),
                  [](const Job* a, const Job* b) { return a->started > b->started; });
        for (size_t k = 0; k < long_ones.size() - allowed; ++k) {
          long_ones[k]->cancel_for(CancelReason::busy);
          counters.busy++;
        }
      }
    }
  }

  // ---- stopped: cancel what is left, close everything, wait for the workers ----
  {
    std::lock_guard<std::mutex> lock(pool_mutex);
    pool_quit = true;
    for (auto& j : queue) j->cancel_for(CancelReason::stopping);
    for (auto& j : running) j->cancel_for(CancelReason::stopping);
  }
  pool_cv.notify_all();
  for (auto& [id, c] : conns) ::close(c.fd);
  conns.clear();
  counters.connections = 0;
  for (auto& w : workers) w.join();
  std::lock_guard<std::mutex> lock(pool_mutex);
  queue.clear();
  done.clear();
  if (listen_fd >= 0) {
    ::close(listen_fd);
    listen_fd = -1;
  }
}

std::shared_ptr<const ViewerServer::Impl::Version> ViewerServer::Impl::make_version(
    std::shared_ptr<const TangentGraph> graph, uint64_t number) const {
  auto v = std::make_shared<Version>();
  v->graph = std::move(graph);
  v->words = std::make_unique<const HomotopyWords>(v->graph->grid());
  v->number = number;
  v->map_body = make_static("application/json", map_json(v->graph->grid(), *v->graph, map, limits));
  return v;
}

const StaticBody& ViewerServer::Impl::graph_body(const Version& v) const {
  std::call_once(v.graph_once, [&] {
    v.graph_body = make_static("application/json", graph_json(*v.graph, limits.max_graph_edges));
  });
  return v.graph_body;
}

// /api/update?block=X,Y;X,Y...&free=X,Y;...: the cells change, the graph is updated
// (update_graph, docs/dynamic.md) and served from then on; searches running keep their version.
Reply ViewerServer::Impl::update(const Params& params) const {
  std::vector<Cell> blocked, freed;
  const std::shared_ptr<const Version> v = current();
  const Grid& grid = v->graph->grid();
  for (const auto& [key, value] : params) {
    if (key != "block" && key != "free")
      throw BadRequest("/api/update takes block=X,Y;X,Y... and free=X,Y;..., found '" + key + "'");
    std::vector<Cell>& out = key == "block" ? blocked : freed;
    size_t at = 0;
    while (at < value.size()) {
      size_t end = value.find(';', at);
      if (end == std::string::npos) end = value.size();
      const std::string_view item(value.data() + at, end - at);
      at = end + 1;
      const size_t comma = item.find(',');
      int x = -1, y = -1;
      const auto parse = [](std::string_view t, int& n) {
        const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), n);
        return ec == std::errc() && p == t.data() + t.size();
      };
      if (comma == std::string_view::npos || !parse(item.substr(0, comma), x) ||
          !parse(item.substr(comma + 1), y))
        throw BadRequest(key + ": expected cells X,Y separated by ';', found '" +
                         utf8_or_replaced(std::string(item)) + "'");
      if (!grid.in_bounds(x, y))
        throw BadRequest(key + ": cell " + std::to_string(x) + "," + std::to_string(y) +
                         " is outside the " + std::to_string(grid.width()) + "x" +
                         std::to_string(grid.height()) + " map");
      if (blocked.size() + freed.size() >= limits.max_edit_cells)
        throw BadRequest("/api/update changes at most " + std::to_string(limits.max_edit_cells) +
                         " cells at once");
      out.push_back({x, y});
    }
  }
  std::lock_guard<std::mutex> one_at_a_time(update_mutex);
  const std::shared_ptr<const Version> base = current();  // the latest, after any other edit
  const auto t0 = Clock::now();
  UpdateStats stats;
  TangentGraph g;
  try {
    g = update_graph(*base->graph, blocked, freed, &stats);
  } catch (const std::invalid_argument& e) {
    throw BadRequest(e.what());
  }
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  std::shared_ptr<const Version> next =
      make_version(std::make_shared<const TangentGraph>(std::move(g)), base->number + 1);
  {
    std::lock_guard<std::mutex> lock(version_mutex);
    version = next;
  }
  Json j;
  j["version"] = next->number;
  j["changed"] = stats.changed_cells;
  j["update_ms"] = std::round(ms * 1000.0) / 1000.0;
  j["nodes"] = next->graph->node_count();
  j["edges"] = next->graph->edge_count();
  return json_reply(200, j.dump() + "\n");
}

ViewerServer::ViewerServer(std::shared_ptr<const TangentGraph> graph, ServedMap map,
                           ServeLimits limits)
    : impl_(std::make_unique<Impl>()) {
  if (!graph) throw std::invalid_argument("ViewerServer needs a graph");
  if (limits.max_k < 1 || !(limits.max_time_limit_ms > 0) || limits.threads < 1 ||
      limits.max_connections < 1 || limits.request_timeout_ms < 1 || limits.idle_timeout_ms < 1 ||
      limits.long_search_ms < 1 || limits.io_timeout_s < 1 || limits.max_memory_mb < 1)
    throw std::invalid_argument(
        "ViewerServer limits: max_k, max_time_limit_ms, max_memory_mb, threads, "
        "max_connections and the timeouts must be at least 1");
  Impl& m = *impl_;
  m.map = std::move(map);
  m.map.file = utf8_or_replaced(m.map.file);
  m.limits = limits;
  m.http.max_body = limits.max_request_bytes;
  m.reserved = limits.reserved_workers >= 0 ? std::min(limits.reserved_workers, limits.threads - 1)
                                            : limits.threads / 4;
  m.version = m.make_version(std::move(graph), 0);
  for (const auto& [path, a] : embedded_assets())
    m.assets[path] = make_static(std::string(a.content_type), std::string(a.content));
  m.wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (m.wake_fd < 0) throw std::runtime_error("ViewerServer: eventfd failed");
}

ViewerServer::~ViewerServer() {
  stop();
  // listen() has returned (its caller joined it) or never ran.
  if (impl_->listen_fd >= 0) ::close(impl_->listen_fd);
  ::close(impl_->wake_fd);
}

const ServeLimits& ViewerServer::limits() const {
  return impl_->limits;
}

ViewerServer::Stats ViewerServer::stats() const {
  const auto& c = impl_->counters;
  Stats s;
  s.connections = c.connections;
  s.accepted = c.accepted;
  s.requests = c.requests;
  s.searches = c.searches;
  s.abandoned = c.abandoned;
  s.busy = c.busy;
  s.queue_full = c.queue_full;
  s.evicted = c.evicted;
  s.timed_out = c.timed_out;
  std::lock_guard<std::mutex> lock(impl_->pool_mutex);
  s.queued = impl_->queue.size();
  s.running = impl_->running.size();
  return s;
}

Reply ViewerServer::handle(std::string_view path, const Params& params) const {
  try {
    if (path == "/api/paths") return impl_->paths(params, false);
    if (path == "/api/paths.svg") return impl_->paths(params, true);
    if (path == "/api/map" || path == "/api/graph") {
      if (!params.empty())
        return error_reply(
            400, std::string(path) + " takes no parameters, found '" + params.front().first + "'");
      const auto v = impl_->current();
      return json_reply(200,
                        *(path == "/api/map" ? v->map_body : impl_->graph_body(*v)).plain);
    }
    if (path == "/api/update") return impl_->update(params);
    const auto& assets = embedded_assets();
    const auto it = assets.find(path == "/index.html" ? std::string_view("/") : path);
    if (it != assets.end())
      return {200, std::string(it->second.content_type), std::string(it->second.content), {}};
    return error_reply(404, "no such page: " + utf8_or_replaced(std::string(path)) +
                                " (the API is /api/paths, /api/paths.svg, /api/map, /api/graph, "
                                "/api/update)");
  } catch (const BadRequest& e) {
    return error_reply(400, e.what());
  } catch (const std::bad_alloc&) {
    return error_reply(503, "out of memory for this request");
  }
}

HttpResponse ViewerServer::respond(const HttpRequest& request) const {
  try {
    Routed r = impl_->route(request);
    if (r.search) r.response = impl_->search(r.request, r.svg, nullptr, nullptr);
    if (!request.keep_alive) r.response.close = true;
    if (request.method == "HEAD") r.response.send_body = false;
    return std::move(r.response);
  } catch (const std::bad_alloc&) {
    return error_response(503, "out of memory for this request");
  } catch (const std::exception&) {
    return error_response(500, "internal error while answering this request");
  }
}

int ViewerServer::bind(const std::string& host, int port) {
  if (port < 0 || port > 65535)
    throw std::runtime_error("port must be in 0..65535, found " + std::to_string(port));
  if (host.empty())
    throw std::runtime_error(
        "the host to listen on is empty (use 127.0.0.1, ::1, or an address of this machine)");
  if (impl_->listen_fd >= 0) throw std::runtime_error("the server is bound already");
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string h = host.size() >= 2 && host.front() == '[' && host.back() == ']'
                            ? host.substr(1, host.size() - 2)
                            : host;
  if (::getaddrinfo(h.c_str(), std::to_string(port).c_str(), &hints, &found) != 0 || !found)
    throw std::runtime_error("cannot listen on " + host + ": not an address of this machine");
  int fd = -1;
  for (addrinfo* a = found; a && fd < 0; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    // SO_REUSEADDR only, so a restart can rebind at once; no SO_REUSEPORT, which would let a
    // second server share a busy port silently (and split the requests).
    const int yes = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0 || ::listen(fd, 128) != 0) {
      ::close(fd);
      fd = -1;
    }
  }
  ::freeaddrinfo(found);
  if (fd < 0)
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) +
                             " (address in use or not available)");
  sockaddr_storage ss{};
  socklen_t len = sizeof ss;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&ss), &len);
  const int bound = ss.ss_family == AF_INET6
                        ? ntohs(reinterpret_cast<sockaddr_in6*>(&ss)->sin6_port)
                        : ntohs(reinterpret_cast<sockaddr_in*>(&ss)->sin_port);
  impl_->listen_fd = fd;
  impl_->loopback_only = loopback_name(host);
  return bound;
}

bool ViewerServer::listen() {
  {
    std::lock_guard<std::mutex> lock(impl_->run_mutex);
    if (impl_->stopping || impl_->listening || impl_->listen_fd < 0) return false;
    impl_->listening = true;
  }
  impl_->serve_loop();
  return true;
}

void ViewerServer::stop() {
  {
    std::lock_guard<std::mutex> lock(impl_->run_mutex);
    impl_->stopping = true;
  }
  impl_->stop_requested = true;
  impl_->wake();
}

}  // namespace taut::viewer
