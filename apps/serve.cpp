// serve.cpp: `taut serve`: listens, prints where, serves until SIGINT or SIGTERM.
#include "serve.hpp"

#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <iostream>
#include <thread>

namespace taut::app {

void add_serve_options(CLI::App& cmd, ServeArgs& args) {
  cmd.add_option("--host", args.host,
                 "Address to listen on; anything but loopback exposes the server (a warning)")
      ->default_str(args.host);
  cmd.add_option("--port", args.port, "Port to listen on (0: any free port, printed)")
      ->check(CLI::Range(0, 65535))
      ->default_str(std::to_string(args.port));
  viewer::ServeLimits& l = args.limits;
  cmd.add_option("--max-k", l.max_k, "Largest k a request may ask for")
      ->check(CLI::Range(1, 1 << 20))
      ->default_str(std::to_string(l.max_k));
  cmd.add_option("--max-time-limit", l.max_time_limit_ms,
                 "Search time budget per request in ms: the default and the cap")
      ->check(CLI::Range(1.0, 600'000.0))
      ->default_str(std::to_string(int(l.max_time_limit_ms)));
  cmd.add_option("--max-memory", l.max_memory_mb,
                 "Memory budget of each search in MiB beyond the graph (at most --workers "
                 "searches run at once)")
      ->type_name("MB")
      ->check(CLI::Range(size_t{1}, size_t{1} << 24))
      ->default_str(std::to_string(l.max_memory_mb));
  cmd.add_option("--workers", l.threads, "Worker threads (searches run at the same time)")
      ->check(CLI::Range(1, 256))
      ->default_str(std::to_string(l.threads));
}

namespace {

std::string url_host(const std::string& host) {
  return host.find(':') != std::string::npos ? "[" + host + "]" : host;
}

}  // namespace

int run_server(const ServeArgs& args, std::shared_ptr<const TangentGraph> graph,
               viewer::ServedMap map) {
  // Block the stop signals in every thread (the server's threads inherit the mask) and take
  // them in one thread with sigwait, where calling stop() is safe.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  const size_t nodes = graph->node_count(), edges = graph->edge_count();
  const std::string map_file = map.file;
  viewer::ViewerServer server(std::move(graph), std::move(map), args.limits);
  int port = 0;
  try {
    port = server.bind(args.host, args.port);
  } catch (const std::exception& e) {
    std::cerr << "taut: " << e.what() << "\n";
    return 2;
  }
  if (!viewer::is_loopback_host(args.host))
    std::cerr << "taut: warning: listening on " << args.host
              << ", not loopback: anyone who can reach this address can use the viewer\n";
  std::cout << "taut serve: " << map_file << " (" << nodes << " nodes, " << edges
            << " edges) at http://" << url_host(args.host) << ":" << port << "/  (Ctrl-C stops)"
            << std::endl;

  std::thread waiter([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    server.stop();
  });
  const bool served = server.listen();
  pthread_kill(waiter.native_handle(), SIGTERM);  // wakes the waiter if listen() ended by itself
  waiter.join();
  std::cout << "taut serve: stopped" << std::endl;
  return served ? 0 : 2;
}

}  // namespace taut::app
