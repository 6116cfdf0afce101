// viewer/server.hpp: the viewer's HTTP server (docs/viewer.md): one page and a small JSON API.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server_http.hpp"
#include "taut/tangent_graph.hpp"
#include "taut/world_frame.hpp"

namespace taut::viewer {

/// @brief The caps that keep one client from exhausting the server (docs/viewer.md, "Safety
/// limits").
struct ServeLimits {
  int max_k = 1000;                 ///< largest k a request may ask for
  double max_time_limit_ms = 5000;  ///< per-request search budget: the default and the cap
  /// Per-request memory budget of the search in MiB (Budget::max_memory_mb, as
  /// QueryStats::memory_bytes counts it): with 8 workers at most 2 GiB beyond the graph.
  size_t max_memory_mb = 256;
  size_t max_avoid = 64;             ///< avoid rectangles per request
  size_t max_request_bytes = 4096;   ///< request body cap (the API takes none)
  size_t max_graph_edges = 200'000;  ///< edges listed by /api/graph (evenly sampled beyond)
  int threads = 8;                   ///< worker threads: searches run at the same time
  int io_timeout_s = 5;              ///< writing an answer: this plus 1 s per MiB
  size_t max_queue = 32;             ///< searches waiting for a worker (503 beyond)
  size_t max_connections = 256;      ///< open connections (the most idle one is closed)
  int request_timeout_ms = 5000;     ///< a whole request must arrive within this
  int idle_timeout_ms = 1000;        ///< a connection without a request is closed after this
  /// A search running longer than this is a long one; while requests wait for a worker, at
  /// most threads - reserved_workers long searches run (the youngest beyond gets 503), so short
  /// ones find a worker within this time.
  int long_search_ms = 25;
  int reserved_workers = -1;     ///< -1: threads / 4
  int stop_grace_ms = 500;       ///< stop(): time left to send the cancelled searches' 503s
  size_t max_edit_cells = 4096;  ///< cells one /api/update may change (0: edits refused)
};

/// @brief A reply of the API: HTTP status, content type and body.
struct Reply {
  int status = 200;
  std::string content_type;
  std::string body;
  std::string download_name;  ///< when set, the reply is an attachment with this file name
};

/// @brief What the answers say about the map besides its grid (as `taut paths` reports it).
struct ServedMap {
  std::string file;                 ///< the map's name in every answer ("map": {"file"})
  std::optional<WorldFrame> frame;  ///< ROS maps: answers also carry world coordinates
  double graph_ms = 0;              ///< the time the graph took to build or load
};

/// @brief Query parameters of a request in their order, repeated keys kept.
using Params = std::vector<std::pair<std::string, std::string>>;

/// @brief The viewer server on one shared, immutable tangent graph. Every request runs with its
/// own workspace, so requests are served in parallel by the worker threads without locks; a
/// request is bounded by the limits, so a slow one holds only its own thread.
class ViewerServer {
 public:
  /// Serves `graph`; `map` is what the answers report about the map. Throws
  /// std::invalid_argument for a null graph or a limit below 1 (max_memory_mb included).
  ViewerServer(std::shared_ptr<const TangentGraph> graph, ServedMap map, ServeLimits limits = {});
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  /// Binds to host:port (port 0: a free port) and returns the port. Throws std::runtime_error
  /// when the address cannot be bound.
  int bind(const std::string& host, int port);
  /// Serves on the bound socket until stop() is called; returns false if it could not serve.
  bool listen();
  /// Stops serving (from any thread): searches in progress are cancelled, listen() returns.
  void stop();

  /// Answers one GET request without any socket: `path` is the request path, `params` its
  /// decoded query parameters (no Host or Origin check: that is respond()'s).
  Reply handle(std::string_view path, const Params& params) const;
  /// Answers one parsed HTTP request without any socket, exactly as a connection would be
  /// answered (Host and Origin checks, methods, HEAD, compression), running a search in the
  /// calling thread. The fuzz target feeds requests here.
  HttpResponse respond(const HttpRequest& request) const;

  /// @brief Counters since the start, and the current load.
  struct Stats {
    size_t connections = 0, queued = 0, running = 0;  ///< now
    size_t accepted = 0, requests = 0, searches = 0;
    size_t abandoned = 0;   ///< searches cancelled because their client went away
    size_t busy = 0;        ///< long searches cut with 503 to keep workers for short ones
    size_t queue_full = 0;  ///< requests refused with 503: the queue was full
    size_t evicted = 0;     ///< connections closed to make room for a new one
    size_t timed_out = 0;   ///< connections closed: request, idle or write deadline
  };
  Stats stats() const;

  const ServeLimits& limits() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// True for a host name or address that only this machine can reach (127.0.0.0/8, ::1,
/// localhost).
bool is_loopback_host(std::string_view host);

/// The embedded page assets: request path ("/", "/app.js", "/style.css") to content type and
/// content. Nothing else is ever served as a file.
struct Asset {
  std::string_view content_type;
  std::string_view content;
};
const std::map<std::string, Asset, std::less<>>& embedded_assets();

}  // namespace taut::viewer
