// map_loader.cpp: detects a map file's kind and reads it.
#include "taut/io/map_loader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "taut/errors.hpp"
#include "taut/inflate.hpp"
#include "taut/io/input_file.hpp"
#include "taut/io/movingai.hpp"
#include "taut/io/ros_map.hpp"

namespace taut::io {

namespace {

std::string lower_extension(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// The kind from the extension, or else from the first bytes of the file.
std::string detect_kind(const std::string& path, const std::string& text) {
  const std::string ext = lower_extension(path);
  if (ext == "map") return "movingai";
  if (ext == "yaml" || ext == "yml") return "ros";
  size_t i = 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  if (text.compare(i, 5, "type ") == 0) return "movingai";
  // A map_server YAML has an "image:" key at the start of some line.
  for (size_t at = 0; at < text.size() && at < 65536;) {
    if (text.compare(at, 6, "image:") == 0) return "ros";
    at = text.find('\n', at);
    if (at == std::string::npos) break;
    ++at;
  }
  return "";
}

}  // namespace

int64_t squared_cells_from_metres(double metres, double resolution) {
  if (!std::isfinite(metres) || metres < 0)
    throw std::invalid_argument("inflation radius must be finite and >= 0");
  const double cells = metres / resolution;
  const double sq = cells * cells;
  const double n = std::round(sq);
  // Squared gaps are integers: a gap is closer than R when its square is at most R^2 - 1.
  if (sq < double(int64_t{1} << 40) && std::fabs(sq - n) <= 1e-9 * std::max(1.0, sq))
    return static_cast<int64_t>(n) - 1;
  return squared_radius_below(cells);
}

LoadedMap load_map(const std::string& path, const MapLoadOptions& options) {
  // The type and size are checked before anything is read, and a MovingAI map's size against
  // what its header declares before the rest of it is read.
  const InputFile file(path);
  const std::string head = file.read_prefix(kMapHeaderBytes);
  const std::string kind = options.kind.empty() ? detect_kind(path, head) : options.kind;
  LoadedMap out;
  out.path = path;
  out.kind = kind;
  if (kind == "movingai") {
    out.grid = parse_movingai_map(read_movingai_text(file, head), path);
    out.inflate_max_squared_gap = squared_radius_below(options.inflate);
  } else if (kind == "ros") {
    RosMap ros = read_ros_map(path, {options.unknown});
    out.grid = std::move(ros.grid);
    out.unknown = Grid(out.grid.width(), out.grid.height());
    for (int y = 0; y < out.grid.height(); ++y)
      for (int x = 0; x < out.grid.width(); ++x)
        if (ros.occupancy[static_cast<size_t>(y) * out.grid.width() + x] < 0)
          out.unknown.set_blocked(x, y, true);
    out.frame = ros.frame;
    out.inflate_max_squared_gap = squared_cells_from_metres(options.inflate, ros.frame.resolution);
  } else if (kind.empty()) {
    throw InputError(path, 0,
                     "unknown map format (expected a MovingAI .map file or a ROS map_server "
                     ".yaml file)");
  } else {
    throw InputError(path, 0, "unknown map kind '" + kind + "' (expected movingai or ros)");
  }
  out.blocked_before_inflation = out.grid.blocked_count();
  if (out.inflate_max_squared_gap >= 0) {
    out.as_read = out.grid;
    out.grid = inflate_within(out.grid, out.inflate_max_squared_gap);
  }
  return out;
}

}  // namespace taut::io
