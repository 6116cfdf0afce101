// taut/io/graph_file.hpp: the binary tangent-graph file (docs/graph-format.md), save and load.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "taut/grid.hpp"
#include "taut/tangent_graph.hpp"

namespace taut::io {

/// The format version this code writes and the only one it reads.
inline constexpr uint32_t kGraphFormatVersion = 2;
/// The file's first 8 bytes.
inline constexpr std::string_view kGraphMagic{"TAUTGRPH", 8};

/// @brief The graph as the bytes of a graph file (little-endian, with its checksum).
std::string encode_graph(const TangentGraph& graph);

/// @brief Rebuilds a graph from the bytes of a graph file made for `grid`. Checks the magic,
/// version, sizes (against the byte count, before allocating anything), checksum, map size and
/// hash, and every index; throws InputError naming `name` and the problem otherwise.
TangentGraph decode_graph(std::string_view bytes, const Grid& grid, const std::string& name);

/// @brief Where save_graph would write `path`, or an InputError when it must not: only a path
/// with nothing there or a regular file that starts with the graph magic (or a prefix of it, such
/// as an empty file) may be written; a device, fifo, directory or socket (or a symbolic link to
/// one, or to nothing) and any other file are refused. A symbolic link to a graph file gives the
/// file it points to (the link is kept).
std::string graph_write_target(const std::string& path);

/// @brief Writes the graph file: checks the destination (graph_write_target), writes a unique
/// temporary file in the same directory and renames it over the target, so a reader never sees
/// half a file and two writers do not collide. Throws InputError when it must not or cannot be
/// written.
void save_graph(const TangentGraph& graph, const std::string& path);

/// @brief Reads a graph file made for `grid`. Throws InputError (see decode_graph).
TangentGraph load_graph(const std::string& path, const Grid& grid);

/// @brief The first difference between two graphs of the same map (nodes, then each node's
/// out-edge count, targets, successor ranges), as text, or "" when they are equal. `taut graph
/// --verify` compares a loaded file with a fresh build this way.
std::string compare_graphs(const TangentGraph& file, const TangentGraph& fresh);

/// The file's checksum: XXH3-64 (seed 0) of a byte string (docs/graph-format.md).
uint64_t graph_checksum(std::string_view bytes);

/// 64-bit FNV-1a of a byte string (format version 1's checksum, and Grid::hash's function); pass
/// a previous result as `h` to continue over more bytes.
uint64_t fnv1a64(std::string_view bytes, uint64_t h = 0xcbf29ce484222325ull);

}  // namespace taut::io
