// viewer/server_impl.hpp (private): ViewerServer::Impl, what the API's answers (server.cpp) and
// the event loop and its workers (transport.cpp) share: the served version, the limits, the
// pool of searches, the connections.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "request.hpp"
#include "responses.hpp"
#include "server.hpp"
#include "server_http.hpp"
#include "taut/graph_update.hpp"
#include "taut/homotopy.hpp"
#include "taut/tangent_graph.hpp"

namespace taut::viewer {

using Clock = std::chrono::steady_clock;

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
  std::string in;      // bytes of the next request(s), at most HttpLimits::max_buffer
  size_t scanned = 0;  // bytes of `in` looked at for the end of the headers
  size_t line_start = 0, lines = 0;
  bool head_done = false;        // the empty line ending the headers is in `in`
  Clock::time_point since;       // accepted, or the last answer written
  Clock::time_point first_byte;  // of the request being read (valid when !in.empty())
  Clock::time_point write_deadline, close_deadline;
  std::string out_head;
  Body out_body;
  size_t out_pos = 0;  // over out_head then out_body
  bool close_after = false;
  std::shared_ptr<Job> job;
  size_t drained = 0;
};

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
  // The graphs the edits made: each edit is made in the memory of one no request holds any more.
  std::shared_ptr<SparePool> spares = std::make_shared<SparePool>();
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

}  // namespace taut::viewer
