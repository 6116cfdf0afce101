// taut/io/movingai.hpp: MovingAI octile maps (.map) and scenario files (.scen).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "taut/grid.hpp"
#include "taut/io/input_file.hpp"

namespace taut::io {

/// Largest number of cells a map file may declare (refused before allocating).
inline constexpr long long kMaxMapCells = 1LL << 28;

/// A map's header (type, height, width, `map`) must lie within its first this many bytes.
inline constexpr size_t kMapHeaderBytes = 64 << 10;
/// Bytes a map file may hold beyond its rows with CRLF ends (trailing blank lines).
inline constexpr uint64_t kMapFileSlackBytes = 64 << 10;

/// @brief What a MovingAI header says.
struct MapHeader {
  int width = 0, height = 0;
  size_t rows_at = 0;  ///< byte offset of the first row (after the `map` line)
  int lines = 0;       ///< lines up to and including the `map` line
};
/// Parses and checks the header (sizes within the limits). Throws InputError.
MapHeader parse_movingai_header(std::string_view text, const std::string& name);
/// Largest file a map with this header can be: the header, every row with a CRLF end, and
/// kMapFileSlackBytes.
uint64_t movingai_file_cap(const MapHeader& header);
/// The whole text of a map file whose first bytes are `head` (at least kMapHeaderBytes of them,
/// or the whole file): its header is checked and its size against movingai_file_cap before the
/// rest is read. Throws InputError.
std::string read_movingai_text(const InputFile& file, std::string_view head);

/// @brief Parses a MovingAI map held in memory; `name` is used in error messages.
/// Accepts LF or CRLF line ends and a missing final newline; `.`, `G`, `S` are free and
/// `@`, `O`, `T`, `W` blocked. Throws InputError naming the line and the problem.
Grid parse_movingai_map(std::string_view text, const std::string& name);
/// Reads a MovingAI map file. Throws InputError.
Grid read_movingai_map(const std::string& path);
/// The map in MovingAI format (`.` and `@`), LF line ends.
std::string format_movingai_map(const Grid& grid);

/// @brief One problem of a scenario file.
struct ScenarioProblem {
  int bucket = 0;
  std::string map;  ///< bare file name (last part of the path given in the file)
  int map_width = 0;
  int map_height = 0;
  Cell start, goal;
  double optimal_length = 0;  ///< 8-connected optimum, as printed in the file
  int line = 0;               ///< line number in the file
};

/// Parses a scenario file held in memory: the version line and then at most `max_problems`
/// problems (lines after them are not looked at). Throws InputError.
std::vector<ScenarioProblem> parse_scenario(std::string_view text, const std::string& name,
                                            size_t max_problems = SIZE_MAX);
/// Reads a scenario file (at most `max_problems` problems, as parse_scenario). Throws InputError.
std::vector<ScenarioProblem> read_scenario(const std::string& path, size_t max_problems = SIZE_MAX);
/// Checks that every problem fits `grid` (declared size, cells in range and free), and, when
/// `map_name` is not empty, that the map field names it. Throws InputError.
void validate_scenario(const std::vector<ScenarioProblem>& problems, const Grid& grid,
                       const std::string& scen_name, const std::string& map_name);

/// Reads a whole regular file of at most kMaxInputFileBytes into a string. Throws InputError
/// when it cannot be read.
std::string read_file(const std::string& path);

}  // namespace taut::io
