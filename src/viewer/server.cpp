// server.cpp: the viewer's API (docs/viewer.md): routing, the searches, the map's versions and
// edits, the embedded assets. Parameters are read in request.cpp, bodies made in responses.cpp,
// and the event loop and its workers are transport.cpp.
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <optional>
#include <stdexcept>

#include "server_impl.hpp"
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
using io::answer_to_json;
using io::answer_to_svg;
using io::AnswerInfo;
using io::format_json;
using io::Json;
using io::SvgOptions;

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
    const std::unique_ptr<TangentGraph> spare = spares->take();
    g = update_graph(*base->graph, blocked, freed, &stats, spare.get());
  } catch (const std::invalid_argument& e) {
    throw BadRequest(e.what());
  }
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  std::shared_ptr<const Version> next =
      make_version(SparePool::share(std::move(g), spares), base->number + 1);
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
      return json_reply(200, *(path == "/api/map" ? v->map_body : impl_->graph_body(*v)).plain);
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

}  // namespace taut::viewer
