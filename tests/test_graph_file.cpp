// test_graph_file.cpp: the binary graph file: exact round trips, and every truncation, byte
// corruption, version, map and magic mismatch rejected with an InputError.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "reference.hpp"
#include "taut/errors.hpp"
#include "taut/io/graph_file.hpp"
#include "taut/io/movingai.hpp"
#include "taut/tangent_graph.hpp"

namespace taut {
namespace {

Grid load_map(const std::string& name) {
  return io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/" + name + ".map");
}

// A small map with nodes, edges, several regions and an interior obstacle.
Grid small_map() {
  return test::grid_from_rows({"..........",  //
                               "..@@......",  //
                               "..@@...@..",  //
                               "......@...",  //
                               "@@@@@@@@.@",  //
                               "..........",  //
                               "...@@.....",  //
                               "@........."});
}

void expect_identical(const TangentGraph& a, const TangentGraph& b) {
  ASSERT_EQ(a.grid(), b.grid());
  ASSERT_EQ(a.node_count(), b.node_count());
  for (NodeId u = 0; u < a.node_count(); ++u) ASSERT_EQ(a.node(u), b.node(u));
  ASSERT_TRUE(std::ranges::equal(a.offsets(), b.offsets()));
  ASSERT_TRUE(std::ranges::equal(a.targets(), b.targets()));
  ASSERT_TRUE(std::ranges::equal(a.successor_ranges(), b.successor_ranges()));
  for (EdgeId e = 0; e < a.targets().size(); ++e) ASSERT_EQ(a.length(e), b.length(e));
  const Grid& g = a.grid();
  for (int vy = 0; vy <= g.height(); ++vy)
    for (int vx = 0; vx <= g.width(); ++vx) ASSERT_EQ(a.node_at(vx, vy), b.node_at(vx, vy));
  ASSERT_EQ(a.regions().count(), b.regions().count());
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      ASSERT_EQ(a.regions().label({x, y}), b.regions().label({x, y}));
}

// Decoding must throw an InputError with a one-line message naming the file and containing
// `fragment` (when given).
void expect_rejected(std::string_view bytes, const Grid& grid, const std::string& fragment,
                     const std::string& what) {
  try {
    io::decode_graph(bytes, grid, "g.tgraph");
    FAIL() << what << ": accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("g.tgraph: ", 0), 0u) << what << ": " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << what << ": " << msg;
    if (!fragment.empty()) {
      EXPECT_NE(msg.find(fragment), std::string::npos) << what << ": " << msg;
    }
  }
}

void put32(std::string& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = char((v >> (8 * i)) & 0xff);
}
void put64(std::string& b, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + i] = char((v >> (8 * i)) & 0xff);
}
// Recomputes the checksum, so that only the deeper checks can find a change.
void reseal(std::string& b) {
  put64(b, b.size() - 8, io::graph_checksum({b.data(), b.size() - 8}));
}

TEST(GraphFile, RoundTripIsIdentical) {
  std::vector<Grid> grids = {small_map(),
                             Grid(1, 1),
                             Grid(5, 3),
                             test::grid_from_rows({"@"}),
                             load_map("Sydney_1_256"),
                             load_map("Denver_2_512")};
  for (unsigned seed = 0; seed < 30; ++seed)
    grids.push_back(
        test::random_grid(3 + int(seed % 40), 2 + int(seed * 7 % 50), 0.05 + 0.01 * seed, seed));
  for (const Grid& g : grids) {
    const TangentGraph built = TangentGraph::build(g, {1});
    const std::string bytes = io::encode_graph(built);
    const TangentGraph loaded = io::decode_graph(bytes, g, "x");
    expect_identical(built, loaded);
    EXPECT_EQ(io::encode_graph(loaded), bytes);  // byte-identical when written again
  }
}

TEST(GraphFile, LayoutIsAsDocumented) {
  const Grid g = small_map();
  const TangentGraph graph = TangentGraph::build(g, {1});
  const std::string b = io::encode_graph(graph);
  const size_t n = graph.node_count(), d = graph.targets().size();
  EXPECT_EQ(b.size(), 48 + 12 * n + 4 * (n + 1) + 16 * d + 8);
  EXPECT_EQ(b.substr(0, 8), "TAUTGRPH");
  EXPECT_EQ(uint8_t(b[8]), 2);    // version, little-endian
  EXPECT_EQ(uint8_t(b[12]), 10);  // width
  EXPECT_EQ(uint8_t(b[16]), 8);   // height
  uint64_t hash = 0;
  for (int i = 0; i < 8; ++i) hash |= uint64_t(uint8_t(b[24 + i])) << (8 * i);
  EXPECT_EQ(hash, g.hash());
  uint64_t sum = 0;
  for (int i = 0; i < 8; ++i) sum |= uint64_t(uint8_t(b[b.size() - 8 + i])) << (8 * i);
  EXPECT_EQ(sum, io::graph_checksum({b.data(), b.size() - 8}));
  EXPECT_EQ(io::graph_checksum(""), 0x2d06800538d394c2ull);  // XXH3-64 of nothing, seed 0
  EXPECT_EQ(io::fnv1a64(""), 0xcbf29ce484222325ull);         // the FNV-1a offset basis
  EXPECT_EQ(io::fnv1a64("a"), 0xaf63dc4c8601ec8cull);        // published FNV-1a 64 test vector
  // The arrays in their documented places: the reverse of every directed edge last.
  const size_t reverse_at = 52 + 16 * n + 12 * d;
  for (size_t e = 0; e < d; ++e) {
    uint32_t r = 0;
    for (int i = 0; i < 4; ++i) r |= uint32_t(uint8_t(b[reverse_at + 4 * e + i])) << (8 * i);
    ASSERT_EQ(r, graph.reverse(EdgeId(e)));
  }
}

TEST(GraphFile, EveryTruncationIsRejected) {
  const Grid g = small_map();
  const std::string b = io::encode_graph(TangentGraph::build(g, {1}));
  ASSERT_GT(b.size(), 300u);
  for (size_t len = 0; len < b.size(); ++len)
    expect_rejected(std::string_view(b).substr(0, len), g,
                    "truncated at byte " + std::to_string(len), "length " + std::to_string(len));
}

// The file reader has its own path (it reads the arrays in place): the header lengths, then a
// sample of the rest (every length is covered in memory above).
TEST(GraphFile, TruncatedFilesOnDiskAreRejected) {
  const Grid g = small_map();
  const std::string b = io::encode_graph(TangentGraph::build(g, {1}));
  const std::string path = testing::TempDir() + "taut_truncated.tgraph";
  for (size_t len = 0; len < b.size(); len += len < 64 ? 1 : 13) {
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(b.data(), std::streamsize(len));
    }
    EXPECT_THROW(io::load_graph(path, g), InputError) << "length " << len;
  }
  std::remove(path.c_str());
}

TEST(GraphFile, EverySingleByteCorruptionIsRejected) {
  const Grid g = small_map();
  const std::string b = io::encode_graph(TangentGraph::build(g, {1}));
  for (size_t i = 0; i < b.size(); ++i)
    for (const uint8_t flip : {0x01, 0x10, 0x80, 0xff}) {
      std::string c = b;
      c[i] = char(uint8_t(c[i]) ^ flip);
      expect_rejected(c, g, "", "byte " + std::to_string(i) + " ^ " + std::to_string(flip));
    }
}

TEST(GraphFile, RandomCorruptionsOfABigFileAreRejected) {
  const Grid g = load_map("Berlin_1_256");
  const std::string b = io::encode_graph(TangentGraph::build(g));
  std::mt19937_64 rng(42);
  for (int k = 0; k < 300; ++k) {
    std::string c = b;
    const size_t i = rng() % c.size();
    c[i] = char(uint8_t(c[i]) ^ uint8_t(1 + rng() % 255));
    expect_rejected(c, g, "", "byte " + std::to_string(i));
  }
  // Several bytes at once, and a whole zeroed block.
  for (int k = 0; k < 50; ++k) {
    std::string c = b;
    for (int j = 0; j < 5; ++j) c[rng() % c.size()] ^= char(1 + rng() % 255);
    expect_rejected(c, g, "", "five bytes");
  }
  std::string z = b;
  std::fill(z.begin() + 1000, z.begin() + 1400, '\0');
  expect_rejected(z, g, "checksum mismatch", "zeroed block");
}

TEST(GraphFile, ChecksumMismatchIsNamed) {
  const Grid g = small_map();
  std::string b = io::encode_graph(TangentGraph::build(g, {1}));
  b[b.size() / 2] ^= 4;
  expect_rejected(b, g, "checksum mismatch", "body byte");
}

TEST(GraphFile, OtherVersionIsRejected) {
  const Grid g = small_map();
  std::string b = io::encode_graph(TangentGraph::build(g, {1}));
  put32(b, 8, 7);
  expect_rejected(b, g, "format version 7, expected 2", "version 7");
  reseal(b);
  expect_rejected(b, g, "format version 7, expected 2", "version 7, resealed");
}

TEST(GraphFile, WrongMagicIsRejected) {
  const Grid g = small_map();
  std::string b = io::encode_graph(TangentGraph::build(g, {1}));
  b[0] = 'X';
  expect_rejected(b, g, "not a taut graph file", "magic");
  expect_rejected("type octile\nheight 1\nwidth 1\nmap\n.\n", g, "not a taut graph file", "a map");
  expect_rejected("TAUT", g, "truncated at byte 4", "prefix of the magic");
  expect_rejected("", g, "truncated at byte 0", "empty");
}

TEST(GraphFile, OtherMapIsRejected) {
  const Grid g = small_map();
  const std::string b = io::encode_graph(TangentGraph::build(g, {1}));
  Grid changed = g;
  changed.set_blocked(9, 0, true);
  expect_rejected(b, changed, "made for a 10x8 map with hash 0x", "one cell changed");
  expect_rejected(b, Grid(10, 8), "this map is 10x8 with hash 0x", "same size, other cells");
  expect_rejected(b, Grid(256, 256), "made for a 10x8 map", "other size");
  try {
    io::decode_graph(b, Grid(256, 256), "g.tgraph");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("this map is 256x256"), std::string::npos) << e.what();
  }
}

TEST(GraphFile, HeaderClaimsAreCheckedBeforeAllocating) {
  const Grid g = small_map();
  const std::string good = io::encode_graph(TangentGraph::build(g, {1}));
  std::string b = good;
  put64(b, 32, uint64_t{1} << 40);  // nodes
  expect_rejected(b, g, "corrupt header", "huge node count");
  b = good;
  put64(b, 40, uint64_t{1} << 62);  // edges
  expect_rejected(b, g, "truncated", "huge edge count");
  b = good;
  put64(b, 40, ~uint64_t{0});
  expect_rejected(b, g, "truncated", "edge count 2^64-1");
  b = good;
  put32(b, 12, 0);
  expect_rejected(b, g, "corrupt header: map size 0x8", "zero width");
  b = good;
  put32(b, 20, 5);
  expect_rejected(b, g, "reserved", "reserved field");
  b = good + "xyz";
  expect_rejected(b, g, "3 bytes after the end", "trailing bytes");
}

TEST(GraphFile, ResealedBadArraysAreRejected) {
  // A file whose checksum was recomputed after a change: the index checks must still catch it.
  const Grid g = small_map();
  const TangentGraph graph = TangentGraph::build(g, {1});
  const std::string good = io::encode_graph(graph);
  const size_t n = graph.node_count(), d = graph.targets().size();
  const size_t nodes_at = 48, offsets_at = nodes_at + 12 * n, targets_at = offsets_at + 4 * (n + 1);
  const size_t succ_at = targets_at + 4 * d;
  auto check = [&](size_t at, uint32_t value, const std::string& fragment) {
    std::string b = good;
    put32(b, at, value);
    reseal(b);
    expect_rejected(b, g, fragment, "offset " + std::to_string(at));
  };
  check(targets_at, uint32_t(n + 3), "corrupt graph");             // target out of range
  check(targets_at + 4, 0xffffffffu, "corrupt graph");             // target out of range
  check(offsets_at + 4, uint32_t(d + 100), "corrupt graph");       // offset past the end
  check(offsets_at, 1, "corrupt graph");                           // first offset not 0
  check(succ_at, uint32_t(d + 1), "corrupt graph");                // successor range out of range
  check(succ_at + 4, 0, "corrupt graph");                          // range end before its start
  check(nodes_at, uint32_t(good[nodes_at]) + 1, "corrupt graph");  // node moved
  check(nodes_at + 8, uint32_t(good[nodes_at + 8]) ^ 1u, "corrupt graph");  // other quadrant
  check(nodes_at + 8, 9, "corrupt graph");  // quadrant code out of range
  check(nodes_at, 1000, "corrupt graph");   // node outside the map
  // The saved reverses: each must be an edge of the target's list whose reverse is this edge.
  const size_t reverse_at = succ_at + 8 * d;
  check(reverse_at, 0xffffffffu, "without its reverse");                 // out of range
  check(reverse_at, uint32_t(graph.reverse(1)), "without its reverse");  // another edge's
  check(reverse_at + 4, 0, "without its reverse");                       // not in the target's list
  // Two edges of a list swapped (their reverses swapped to match): not in angular order.
  {
    std::string b = good;
    const EdgeId e0 = graph.first_edge(0);
    ASSERT_GE(graph.end_edge(0) - e0, 2u);
    std::swap_ranges(b.begin() + long(targets_at + 4 * e0),
                     b.begin() + long(targets_at + 4 * e0 + 4),
                     b.begin() + long(targets_at + 4 * e0 + 4));
    for (const EdgeId e : {e0, EdgeId(e0 + 1)}) {
      const EdgeId other = e == e0 ? e0 + 1 : e0;
      put32(b, reverse_at + 4 * e, graph.reverse(other));
      put32(b, reverse_at + 4 * graph.reverse(other), e);
      put64(b, succ_at + 8 * e, 0);
    }
    for (const EdgeId e : {e0, EdgeId(e0 + 1)}) {  // the successor ranges swapped too
      const EdgeId other = e == e0 ? e0 + 1 : e0;
      put32(b, succ_at + 8 * e, graph.succ_begin(other));
      put32(b, succ_at + 8 * e + 4, graph.succ_end(other));
    }
    reseal(b);
    expect_rejected(b, g, "not in angular order", "two edges swapped");
  }
}

TEST(GraphFile, ResealedMissingNodesAreRejected) {
  // A well-formed file with no nodes for a map that has corners.
  const Grid g = small_map();
  std::string b = io::encode_graph(TangentGraph::build(g, {1}));
  std::string empty = b.substr(0, 48) + std::string(4 + 8, '\0');
  put64(empty, 32, 0);
  put64(empty, 40, 0);
  reseal(empty);
  expect_rejected(empty, g, "convex corners", "no nodes");
}

TEST(GraphFile, SaveAndLoadFiles) {
  const Grid g = load_map("Sydney_1_256");
  const TangentGraph built = TangentGraph::build(g);
  const std::string path = testing::TempDir() + "taut_sydney.tgraph";
  io::save_graph(built, path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  expect_identical(built, io::load_graph(path, g));
  std::remove(path.c_str());
  EXPECT_THROW(io::load_graph(path, g), InputError);                // missing
  EXPECT_THROW(io::load_graph(testing::TempDir(), g), InputError);  // a directory
  EXPECT_THROW(io::save_graph(built, testing::TempDir() + "no/such/dir/x.tgraph"), InputError);
}

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Only a missing file or a graph file is ever replaced; the temporary is unique and removed.
TEST(GraphFile, SaveNeverWritesOverWhatIsNotAGraphFile) {
  const Grid g = small_map();
  const TangentGraph built = TangentGraph::build(g, {1});
  const std::string dir = testing::TempDir() + "taut_save_refusals/";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string map = dir + "m.map", cache = dir + "c.tgraph";
  { std::ofstream(map) << io::format_movingai_map(g); }
  const std::string text = contents(map);
  try {
    io::save_graph(built, map);
    FAIL() << "a map was overwritten";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problem(), "not a taut graph file (wrong magic bytes): refusing to overwrite it");
  }
  EXPECT_EQ(contents(map), text);
  EXPECT_THROW(io::save_graph(built, "/dev/null"), InputError);
  EXPECT_THROW(io::save_graph(built, dir), InputError);  // a directory
  { std::ofstream(cache) << ""; }                        // empty: nothing to lose
  io::save_graph(built, cache);
  { std::ofstream(cache, std::ios::binary | std::ios::app) << "x"; }  // a damaged graph file
  io::save_graph(built, cache);
  EXPECT_EQ(contents(cache), io::encode_graph(built));
  std::filesystem::create_symlink("c.tgraph", dir + "link.tgraph");
  io::save_graph(built, dir + "link.tgraph");  // through the link, which stays
  EXPECT_TRUE(std::filesystem::is_symlink(dir + "link.tgraph"));
  size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 3u);  // m.map, c.tgraph, link.tgraph: no temporary left behind
  std::filesystem::remove_all(dir);
}

TEST(GraphFile, LoadRefusesSpecialFiles) {
  EXPECT_THROW(io::load_graph("/dev/zero", small_map()), InputError);
}

TEST(GraphFile, CompareGraphsNamesTheFirstDifference) {
  const TangentGraph a = TangentGraph::build(small_map(), {1});
  EXPECT_EQ(io::compare_graphs(a, a), "");
  std::string bytes = io::encode_graph(a);
  // An emptied successor range, resealed: every check on loading passes, --verify does not.
  const size_t n = a.node_count(), d = a.targets().size();
  const size_t at = 52 + 16 * n + 4 * d;
  std::memcpy(bytes.data() + at + 4, bytes.data() + at, 4);
  const uint64_t sum = io::graph_checksum(std::string_view(bytes).substr(0, bytes.size() - 8));
  for (int i = 0; i < 8; ++i) bytes[bytes.size() - 8 + i] = char(sum >> (8 * i));
  const TangentGraph b = io::decode_graph(bytes, small_map(), "x");
  EXPECT_NE(io::compare_graphs(b, a).find("the taut successors of directed edge 0 are"),
            std::string::npos);
}

}  // namespace
}  // namespace taut
