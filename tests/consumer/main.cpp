// main.cpp: builds a graph on a tiny map with the installed taut and checks one query.
#include <cstdio>

#include <taut/inflate.hpp>
#include <taut/io/movingai.hpp>
#include <taut/search.hpp>
#include <taut/tangent_graph.hpp>

int main() {
  // A 5 x 5 room with one pillar in the middle: exactly two classes of path around it.
  const taut::Grid grid = taut::io::parse_movingai_map(
      "type octile\nheight 5\nwidth 5\nmap\n.....\n.....\n..@..\n.....\n.....\n", "tiny.map");
  const taut::TangentGraph graph = taut::TangentGraph::build(grid);
  taut::QueryOptions options;
  options.k = 5;
  const taut::QueryResult r = taut::find_paths(graph, {2, 0}, {2, 4}, options);
  std::printf("%zu nodes, %zu paths, status %s\n", graph.node_count(), r.paths.size(),
              std::string(taut::to_string(r.status)).c_str());
  for (const taut::Path& p : r.paths) std::printf("  length %.6f\n", p.length);
  const bool ok = graph.node_count() == 4 && r.paths.size() == 2 &&
                  r.status == taut::Status::exhausted &&
                  taut::inflate(grid, 1).blocked_count() == 9;
  std::puts(ok ? "consumer: ok" : "consumer: UNEXPECTED RESULT");
  return ok ? 0 : 1;
}
