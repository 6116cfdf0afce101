// serve.hpp: the options of `taut serve` and its run loop (docs/viewer.md); taut.cpp adds the map
// and graph options and obtains the graph, as for every other command.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "taut/tangent_graph.hpp"
#include "viewer/server.hpp"

namespace taut::app {

/// @brief The server's own options: where to listen and the per-request limits.
struct ServeArgs {
  std::string host = "127.0.0.1";
  int port = 8080;
  viewer::ServeLimits limits;
};

/// Adds --host, --port and the limit options to the `serve` subcommand.
void add_serve_options(CLI::App& cmd, ServeArgs& args);

/// Serves the viewer on the graph until SIGINT or SIGTERM. Returns the exit code: 0 after a
/// clean stop, 2 when the address cannot be used.
int run_server(const ServeArgs& args, std::shared_ptr<const TangentGraph> graph,
               viewer::ServedMap map);

}  // namespace taut::app
