// taut/io/replay.hpp: the file of timed map changes and queries `taut replay` runs
// (docs/dynamic.md, "Replay files").
#pragma once

#include <string>
#include <vector>

#include "taut/grid.hpp"

namespace taut::io {

/// Largest replay file read (docs/errors.md, "Limits").
inline constexpr uint64_t kMaxReplayFileBytes = uint64_t{64} << 20;  ///< 64 MiB

/// @brief One line of a replay file: a change of cells or a query.
struct ReplayStep {
  enum class Kind { block, free, query };
  int line = 0;     ///< its line in the file
  double time = 0;  ///< seconds, as written (non-decreasing)
  Kind kind = Kind::query;
  std::vector<Cell> cells;  ///< block / free: the cells (rectangles expanded)
  Cell start, goal;         ///< query
  int k = 10;               ///< query: paths wanted
};

/// Reads a replay file for a map of the given size. Throws InputError "FILE:LINE: problem" for
/// anything malformed: an unknown command, a bad number, a cell outside the map, time going
/// back, a rectangle larger than the map, more than kMaxReplayCells cells in all.
std::vector<ReplayStep> read_replay(const std::string& path, int width, int height);
/// The same from text (`path` names it in messages).
std::vector<ReplayStep> parse_replay(const std::string& text, const std::string& path, int width,
                                     int height);

/// Most cells all the changes of one file may name (rectangles counted by their area).
inline constexpr uint64_t kMaxReplayCells = uint64_t{1} << 26;

}  // namespace taut::io
