// graph_file.cpp: writing and validating the binary tangent-graph file (docs/graph-format.md).
#include "taut/io/graph_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "fnv1a.hpp"
#include "taut/errors.hpp"
#include "taut/io/input_file.hpp"

// xxHash (Debian's libxxhash-dev), inlined here: the checksum needs no library at link time.
#define XXH_INLINE_ALL
#include <xxhash.h>

namespace taut::io {

namespace {

constexpr size_t kHeaderBytes = 48;
constexpr size_t kNodeBytes = 12;
constexpr size_t kEdgeBytes = 16;  // target (4), successor range (8), reverse (4) per directed edge
constexpr size_t kChecksumBytes = 8;

void put32(std::string& out, uint32_t v) {
  for (int s = 0; s < 32; s += 8) out.push_back(char((v >> s) & 0xff));
}
void put64(std::string& out, uint64_t v) {
  for (int s = 0; s < 64; s += 8) out.push_back(char((v >> s) & 0xff));
}
uint32_t get32(std::string_view b, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(uint8_t(b[at + i])) << (8 * i);
  return v;
}
uint64_t get64(std::string_view b, size_t at) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= uint64_t(uint8_t(b[at + i])) << (8 * i);
  return v;
}

template <class Span>
void put_array(std::string& out, Span a) {
  if constexpr (std::endian::native == std::endian::little) {
    const size_t at = out.size();
    out.resize(at + 4 * a.size());
    if (!a.empty()) std::memcpy(out.data() + at, a.data(), 4 * a.size());
  } else {
    for (uint32_t v : a) put32(out, v);
  }
}

std::string hex64(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string map_desc(uint32_t w, uint32_t h, uint64_t hash) {
  return std::to_string(w) + "x" + std::to_string(h) + " map with hash " + hex64(hash);
}

}  // namespace

uint64_t graph_checksum(std::string_view bytes) {
  return XXH3_64bits(bytes.data(), bytes.size());
}

uint64_t fnv1a64(std::string_view bytes, uint64_t h) {
  return detail::fnv1a(bytes, h);
}

std::string encode_graph(const TangentGraph& graph) {
  // The file has the compact layout (node ids are ranks); an updated graph is renumbered.
  if (!graph.compact()) return encode_graph(graph.compacted());
  const Grid& grid = graph.grid();
  const size_t n = graph.node_count();
  const size_t d = graph.targets().size();
  std::string out;
  out.reserve(kHeaderBytes + kNodeBytes * n + 4 * (n + 1) + kEdgeBytes * d + kChecksumBytes);
  out.append(kGraphMagic);
  put32(out, kGraphFormatVersion);
  put32(out, uint32_t(grid.width()));
  put32(out, uint32_t(grid.height()));
  put32(out, 0);  // reserved; keeps the 64-bit fields 8-byte aligned
  put64(out, grid.hash());
  put64(out, n);
  put64(out, d);
  for (const Node& node : graph.nodes()) {
    put32(out, uint32_t(node.vx));
    put32(out, uint32_t(node.vy));
    put32(out, uint32_t(node.quadrant.qx < 0) | uint32_t(node.quadrant.qy < 0) << 1);
  }
  put_array(out, graph.offsets());
  put_array(out, graph.targets());
  put_array(out, graph.successor_ranges());
  put_array(out, graph.reverses());
  put64(out, graph_checksum(out));
  return out;
}

namespace {

// What a valid header says; every count is already checked against the byte count.
struct Layout {
  uint32_t width = 0, height = 0;
  uint64_t hash = 0, n = 0, d = 0;
  size_t size = 0;  // the whole file
};

// Checks the header (`head` holds the first min(size, 48) bytes of a file of `size` bytes).
Layout check_header(std::string_view head, size_t size, const std::string& name) {
  auto fail = [&name](const std::string& problem) { throw InputError(name, 0, problem); };
  auto truncated = [&](const std::string& need) {
    fail("truncated at byte " + std::to_string(size) + " (" + need + ")");
  };
  const size_t magic_part = std::min(head.size(), kGraphMagic.size());
  if (head.substr(0, magic_part) != kGraphMagic.substr(0, magic_part))
    fail("not a taut graph file (wrong magic bytes)");
  if (size < 12) truncated("the header is " + std::to_string(kHeaderBytes) + " bytes");
  const uint32_t version = get32(head, 8);
  if (version != kGraphFormatVersion)
    fail("format version " + std::to_string(version) + ", expected " +
         std::to_string(kGraphFormatVersion));
  if (size < kHeaderBytes) truncated("the header is " + std::to_string(kHeaderBytes) + " bytes");
  Layout l;
  l.width = get32(head, 12);
  l.height = get32(head, 16);
  const uint32_t reserved = get32(head, 20);
  l.hash = get64(head, 24);
  l.n = get64(head, 32);
  l.d = get64(head, 40);
  l.size = size;
  if (reserved != 0) fail("corrupt header: reserved field is " + std::to_string(reserved));
  if (l.width < 1 || l.height < 1 || l.width > uint32_t(Grid::kMaxSide) ||
      l.height > uint32_t(Grid::kMaxSide))
    fail("corrupt header: map size " + std::to_string(l.width) + "x" + std::to_string(l.height) +
         " is outside 1.." + std::to_string(Grid::kMaxSide));
  // Counts are bounded by what the map and the byte count allow before any size is computed
  // from them, so neither an overflow nor a huge allocation can follow from a false header.
  const uint64_t max_nodes = uint64_t(l.width + 1) * (l.height + 1);
  if (l.n > max_nodes)
    fail("corrupt header: " + std::to_string(l.n) + " nodes, a " + std::to_string(l.width) + "x" +
         std::to_string(l.height) + " map has at most " + std::to_string(max_nodes));
  if (l.d > size / kEdgeBytes)
    truncated(std::to_string(l.d) + " directed edges need more bytes than the file has");
  const uint64_t expected =
      kHeaderBytes + kNodeBytes * l.n + 4 * (l.n + 1) + kEdgeBytes * l.d + kChecksumBytes;
  const std::string counts =
      std::to_string(l.n) + " nodes and " + std::to_string(l.d) + " directed edges";
  if (size < expected) truncated(counts + " need " + std::to_string(expected) + " bytes");
  if (size > expected)
    fail(std::to_string(size - expected) + " bytes after the end (" + counts + " need " +
         std::to_string(expected) + ")");
  return l;
}

// Reads the body through read(offset, destination, bytes) (which throws when the bytes are not
// there), straight into the final arrays (huge-page backed: no page fault per 4 KiB); checks the
// checksum, the map, then every index.
template <class Read>
TangentGraph decode_body(std::string_view head, const Layout& l, const Grid& grid,
                         const std::string& name, Read&& read) {
  auto fail = [&name](const std::string& problem) { throw InputError(name, 0, problem); };
  XXH3_state_t* const state = XXH3_createState();
  if (state == nullptr) throw std::bad_alloc();
  struct Free {
    XXH3_state_t* s;
    ~Free() { XXH3_freeState(s); }
  } free_state{state};
  XXH3_64bits_reset(state);
  XXH3_64bits_update(state, head.data(), kHeaderBytes);
  size_t at = kHeaderBytes;
  std::string node_bytes(kNodeBytes * l.n, '\0');
  read(at, node_bytes.data(), node_bytes.size());
  XXH3_64bits_update(state, node_bytes.data(), node_bytes.size());
  at += node_bytes.size();
  auto read_array = [&](size_t count) {
    LargeVector<uint32_t> a(count);
    read(at, a.data(), 4 * count);
    XXH3_64bits_update(state, a.data(), 4 * count);
    if constexpr (std::endian::native != std::endian::little) {
      for (uint32_t& v : a)
        v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
    }
    at += 4 * count;
    return a;
  };
  LargeVector<EdgeId> offsets = read_array(l.n + 1);
  LargeVector<NodeId> targets = read_array(l.d);
  LargeVector<EdgeId> succ = read_array(2 * l.d);
  LargeVector<EdgeId> reverse = read_array(l.d);
  char sum[kChecksumBytes];
  read(at, sum, kChecksumBytes);
  if (get64({sum, kChecksumBytes}, 0) != XXH3_64bits_digest(state))
    fail("checksum mismatch (the file is corrupt)");
  if (l.width != uint32_t(grid.width()) || l.height != uint32_t(grid.height()) ||
      l.hash != grid.hash())
    fail("made for a " + map_desc(l.width, l.height, l.hash) + ", this map is " +
         std::to_string(grid.width()) + "x" + std::to_string(grid.height()) + " with hash " +
         hex64(grid.hash()));

  std::vector<Node> nodes(l.n);
  for (size_t i = 0; i < l.n; ++i) {
    const std::string_view b(node_bytes.data() + kNodeBytes * i, kNodeBytes);
    const uint32_t vx = get32(b, 0), vy = get32(b, 4), q = get32(b, 8);
    if (vx > l.width || vy > l.height || q > 3)
      fail("corrupt graph: node " + std::to_string(i) + " is outside the map");
    nodes[i].vx = int32_t(vx);
    nodes[i].vy = int32_t(vy);
    nodes[i].quadrant = Quadrant{int8_t(q & 1 ? -1 : 1), int8_t(q & 2 ? -1 : 1)};
  }
  // from_saved checks every index and range, the angular order and the reverses, and that the
  // nodes are exactly the map's convex corners in row-major order (node_at ranks a corner among
  // all of them).
  TangentGraph graph;
  try {
    graph = TangentGraph::from_saved(grid, std::move(nodes), std::move(offsets), std::move(targets),
                                     std::move(succ), std::move(reverse));
  } catch (const std::invalid_argument& e) {
    fail(std::string("corrupt graph: ") + e.what());
  }
  return graph;
}

}  // namespace

TangentGraph decode_graph(std::string_view b, const Grid& grid, const std::string& name) {
  const std::string_view head = b.substr(0, kHeaderBytes);
  const Layout l = check_header(head, b.size(), name);
  return decode_body(head, l, grid, name, [&b](size_t at, void* dst, size_t n) {
    if (n) std::memcpy(dst, b.data() + at, n);
  });
}

std::string compare_graphs(const TangentGraph& a_in, const TangentGraph& b_in) {
  if (!a_in.compact() || !b_in.compact())  // compared in the compact layout, as saved
    return compare_graphs(a_in.compacted(), b_in.compacted());
  const TangentGraph &a = a_in, &b = b_in;
  if (a.node_count() != b.node_count())
    return std::to_string(a.node_count()) + " nodes, the fresh build has " +
           std::to_string(b.node_count());
  for (size_t u = 0; u < a.node_count(); ++u)
    if (!(a.node(NodeId(u)) == b.node(NodeId(u)))) return "node " + std::to_string(u) + " differs";
  if (a.targets().size() != b.targets().size())
    return std::to_string(a.targets().size()) + " directed edges, the fresh build has " +
           std::to_string(b.targets().size());
  for (size_t u = 0; u < a.node_count(); ++u)
    if (a.first_edge(NodeId(u)) != b.first_edge(NodeId(u)) ||
        a.end_edge(NodeId(u)) != b.end_edge(NodeId(u)))
      return "the out-edges of node " + std::to_string(u) + " differ in number";
  for (size_t e = 0; e < a.targets().size(); ++e)
    if (a.target(EdgeId(e)) != b.target(EdgeId(e)))
      return "directed edge " + std::to_string(e) + " leads to node " +
             std::to_string(a.target(EdgeId(e))) + ", in the fresh build to node " +
             std::to_string(b.target(EdgeId(e)));
  for (size_t e = 0; e < a.targets().size(); ++e)
    if (a.succ_begin(EdgeId(e)) != b.succ_begin(EdgeId(e)) ||
        a.succ_end(EdgeId(e)) != b.succ_end(EdgeId(e)))
      return "the taut successors of directed edge " + std::to_string(e) + " are " +
             std::to_string(a.succ_begin(EdgeId(e))) + ".." +
             std::to_string(a.succ_end(EdgeId(e))) + ", in the fresh build " +
             std::to_string(b.succ_begin(EdgeId(e))) + ".." + std::to_string(b.succ_end(EdgeId(e)));
  return "";
}

std::string graph_write_target(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status link = fs::symlink_status(path, ec);
  if (ec || link.type() == fs::file_type::not_found) return path;  // nothing there: a new file
  const std::string special = special_file_kind(path);
  if (!special.empty())
    throw InputError(path, 0, "is " + special + ", not a graph file: refusing to write over it");
  const fs::file_status target = fs::status(path, ec);
  if (ec || target.type() == fs::file_type::not_found)
    throw InputError(path, 0,
                     "is a symbolic link to a missing file: refusing to write a graph there");
  // A regular file: only a graph file (or a prefix of its magic, such as an empty file, which
  // holds nothing to lose) may be replaced.
  {
    const InputFile file(path);
    const std::string head = file.read_prefix(kGraphMagic.size());
    if (head != kGraphMagic.substr(0, head.size()))
      throw InputError(path, 0,
                       "not a taut graph file (wrong magic bytes): refusing to overwrite it");
  }
  if (link.type() == fs::file_type::symlink) {
    const fs::path real = fs::canonical(path, ec);  // replace the file, keep the link
    if (ec) throw InputError(path, 0, "cannot resolve the symbolic link: " + ec.message());
    return real.string();
  }
  return path;
}

void save_graph(const TangentGraph& graph, const std::string& path) {
  const std::string target = graph_write_target(path);
  const std::string bytes = encode_graph(graph);
  // A unique temporary name in the target's directory (two processes caching the same graph do
  // not share it), renamed over the target: a reader never sees half a file.
  const std::filesystem::path t(target);
  const std::string dir = t.parent_path().empty() ? std::string(".") : t.parent_path().string();
  std::string tmp = dir + "/." + t.filename().string() + ".tmp.XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw InputError(path, 0, std::string("cannot write file: ") + std::strerror(errno));
  // mkstemp makes the file 0600; a cache file gets what a plain create would give it.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  auto fail = [&](const std::string& problem) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw InputError(path, 0, problem);
  };
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) fail(std::string("error while writing file: ") + std::strerror(errno));
    done += size_t(w);
  }
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw InputError(path, 0, std::string("error while writing file: ") + std::strerror(errno));
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InputError(path, 0, std::string("cannot write file: ") + std::strerror(err));
  }
}

TangentGraph load_graph(const std::string& path, const Grid& grid) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, 0, "is a directory, not a graph file");
  const InputFile in(path);  // a regular file, or an InputError
  const size_t size = size_t(in.size());
  // The arrays are read straight into place: a big file is touched once, not copied.
  char head_bytes[kHeaderBytes] = {};
  const size_t head_size = std::min(size, kHeaderBytes);
  in.read(0, head_bytes, head_size);
  const std::string_view head(head_bytes, head_size);
  const Layout l = check_header(head, size, path);
  return decode_body(head, l, grid, path,
                     [&](size_t at, void* dst, size_t n) { in.read(at, dst, n); });
}

}  // namespace taut::io
