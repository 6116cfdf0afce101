// taut/budget.hpp: the limits of one query, with the defaults every front end uses (the
// library, the CLI, the server and the Python module).
#pragma once

#include <atomic>
#include <cstddef>

namespace taut {

/// @brief When a query gives up and returns what it has found: QueryResult::status says which
/// limit stopped it (Status::time_limit, memory_limit or cancelled).
struct Budget {
  static constexpr double kDefaultTimeLimitMs = 10'000;
  static constexpr size_t kDefaultMemoryMb = 1024;

  /// Wall-clock limit of the query (connecting start and goal and the search), in milliseconds;
  /// <= 0: none.
  double time_limit_ms = kDefaultTimeLimitMs;
  /// Memory the query may hold beyond the graph, in MiB (partial paths, queues, the heuristic's
  /// and the bounds' per-edge arrays, as QueryStats::memory_bytes counts it); 0: none.
  size_t max_memory_mb = kDefaultMemoryMb;
  /// Cap on stored partial paths, for a limit that does not depend on the machine (tests);
  /// 0: none.
  size_t max_partial_paths = 0;
  /// Raised by another thread (or a signal handler) to stop the query within about a
  /// millisecond; Status::cancelled.
  const std::atomic<bool>* cancel = nullptr;
};

}  // namespace taut
