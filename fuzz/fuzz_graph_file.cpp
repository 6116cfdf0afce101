// fuzz_graph_file.cpp: the graph file loader on any bytes. The first byte picks one of the fixed
// maps; the rest is the file. Since a random file almost never has the right checksum, it is also
// tried with the map size, map hash and checksum patched in, so that the checks behind the
// checksum (every size and index) are fuzzed too. What loads must encode to the same bytes and
// must answer queries without crashing (its paths may be wrong: the file's geometry is trusted).
#include <cstring>

#include "fuzz_common.hpp"
#include "taut/errors.hpp"
#include "taut/io/graph_file.hpp"
#include "taut/search.hpp"

namespace {

using namespace taut;

void put(std::string& b, size_t at, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) b[at + i] = char((v >> (8 * i)) & 0xff);
}

void try_load(const std::string& bytes, const Grid& grid) {
  TangentGraph g;
  try {
    g = io::decode_graph(bytes, grid, "fuzz.tgraph");
  } catch (const InputError& e) {
    fuzz::require(std::string_view(e.what()).find('\n') == std::string_view::npos,
                  "message spans lines");
    return;
  }
  fuzz::require(io::encode_graph(g) == bytes, "a loaded graph does not encode to its file");
  std::vector<Cell> free;
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x)
      if (!grid.blocked(x, y)) free.push_back({x, y});
  QueryOptions o;
  o.k = 5;
  o.budget.max_partial_paths = 5000;
  o.budget.time_limit_ms = 200;
  Workspace ws;
  for (size_t i = 0; i + 1 < free.size() && i < 6; i += 2)
    for (SearchKind kind : {SearchKind::best, SearchKind::paper}) {
      o.search = kind;
      const QueryResult r = find_paths(g, free[i], free[free.size() - 1 - i], o, ws);
      fuzz::require(r.paths.size() <= 5, "more paths than asked for");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const Grid grid = fuzz::fixed_grid(data[0]);
  std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try_load(bytes, grid);
  if (bytes.size() >= 56) {
    put(bytes, 12, uint32_t(grid.width()), 4);
    put(bytes, 16, uint32_t(grid.height()), 4);
    put(bytes, 24, grid.hash(), 8);
    put(bytes, bytes.size() - 8,
        io::graph_checksum(std::string_view(bytes).substr(0, bytes.size() - 8)), 8);
    try_load(bytes, grid);
  }
  return 0;
}
