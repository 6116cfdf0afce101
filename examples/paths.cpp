// paths.cpp: the C++ library in a few lines: load a map (MovingAI or ROS), build the tangent
// graph once, ask for K distinct paths, print them in map units (and metres for ROS maps).
//   build/example_paths [MAP] [sx sy gx gy] [K]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "taut/io/map_loader.hpp"
#include "taut/search.hpp"
#include "taut/tangent_graph.hpp"

int main(int argc, char** argv) {
  try {
    const std::string path = argc > 1 ? argv[1] : TAUT_EXAMPLE_MAP;
    const taut::Cell start{argc > 5 ? std::atoi(argv[2]) : 4, argc > 5 ? std::atoi(argv[3]) : 4};
    const taut::Cell goal{argc > 5 ? std::atoi(argv[4]) : 35, argc > 5 ? std::atoi(argv[5]) : 25};
    taut::io::MapLoadOptions load;
    load.inflate = 0.1;  // clearance: metres for a ROS map, cells for a MovingAI map
    const taut::io::LoadedMap map = taut::io::load_map(path, load);
    const taut::TangentGraph graph = taut::TangentGraph::build(map.grid);  // reuse per query

    taut::QueryOptions options;
    options.k = argc > 6 ? std::atoi(argv[6]) : 5;
    const taut::QueryResult result = taut::find_paths(graph, start, goal, options);
    std::printf("%s: %dx%d, %zu nodes; %zu paths, status %s\n", path.c_str(), map.grid.width(),
                map.grid.height(), graph.node_count(), result.paths.size(),
                std::string(taut::to_string(result.status)).c_str());
    for (const taut::Path& p : result.paths) {
      std::printf("length %.3f:", p.length);
      for (const taut::MapPoint& q : p.map_points()) {
        std::printf(" (%g, %g)", q.x, q.y);
        if (map.frame) {
          const taut::WorldPoint w = map.frame->to_world(q.x, q.y);
          std::printf("=[%.3f, %.3f m]", w.x, w.y);
        }
      }
      std::printf("\n");
    }
    return result.paths.empty() ? 1 : 0;
  } catch (const std::exception& e) {  // InputError for bad files, invalid_argument for cells
    std::fprintf(stderr, "example_paths: %s\n", e.what());
    return 3;
  }
}
