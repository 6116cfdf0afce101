// taut/io/svg.hpp: a picture of a map with the paths of an answer, for a person to read.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "taut/grid.hpp"
#include "taut/path.hpp"
#include "taut/search.hpp"
#include "taut/tangent_graph.hpp"
#include "taut/world_frame.hpp"

namespace taut::io {

/// @brief What to draw besides the map, the paths and their ends.
struct SvgOptions {
  /// Title line of the legend (for example the map's file name); empty: none.
  std::string title;
  /// When set, its edges are drawn as thin grey lines under the paths.
  const TangentGraph* graph = nullptr;
  /// Paths listed one by one in the legend; the rest are summarised in one line.
  int legend_entries = 12;
  /// The map before inflation: cells blocked in the grid drawn but free here are drawn as
  /// inflated (their own colour). Null: every blocked cell is an obstacle.
  const Grid* as_read = nullptr;
  /// Unknown cells of a ROS map (blocked bits; same size as the grid): drawn in their own
  /// colour, darker when they are blocked for paths. Null or 0 x 0: none.
  const Grid* unknown = nullptr;
  /// Keep-out rectangles (--avoid) in cells, drawn as red dashed outlines.
  std::vector<AvoidRect> avoid;
  /// A map in a world frame: lengths in the legend and tooltips in metres, ends in metres too,
  /// and a scale bar in metres under the map.
  std::optional<WorldFrame> frame;
  /// The cells to draw (a crop, see svg_crop_box); empty: the whole map.
  CellBox crop;
};

/// @brief Text made safe for XML content and attribute values (& < > " escaped); every SVG
/// this project writes escapes its text with it.
std::string xml_escape(std::string_view text);

/// @brief The colour of the path of a rank (CSS colour): rank 0 a strong red, the others spread
/// around the colour wheel so that neighbours in rank differ.
std::string path_colour(size_t rank);

/// @brief The crop for SvgOptions::crop: the bounding box of the free area of the map as read
/// (cells free in `as_read` that are not unknown), of the paths and their ends and of the avoid
/// rectangles, grown by `margin` cells on every side and clipped to the map. A map without free
/// cells gives the whole map.
CellBox svg_crop_box(const Grid& as_read, const Grid* unknown, Cell start, Cell goal,
                     const std::vector<Path>& paths, const std::vector<AvoidRect>& avoid,
                     int margin);

/// @brief An SVG document: blocked cells as merged horizontal runs (obstacles, unknown and
/// inflated cells in their own colours, with a legend of the kinds present), every path in its
/// own colour by rank (rank 0 thicker and on top), start and goal marked, the avoid rectangles, a
/// legend with the lengths, and with a world frame a scale bar in metres.
std::string answer_to_svg(const Grid& grid, Cell start, Cell goal, const std::vector<Path>& paths,
                          const SvgOptions& options = {});

}  // namespace taut::io
