// test_answer_io.cpp: the map loader, the answer and graph JSON (exact text, round trip, every
// malformed field named) and the SVG picture.
#include <gtest/gtest.h>

#include <fstream>

#include "reference.hpp"
#include "taut/errors.hpp"
#include "taut/io/json.hpp"
#include "taut/io/map_loader.hpp"
#include "taut/io/svg.hpp"

namespace taut {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

void expect_input_error(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    FAIL() << "no error, expected: " << fragment;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

TEST(MapLoader, DetectsMovingAiByExtensionOrContent) {
  const std::string text = "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n";
  const io::LoadedMap a = io::load_map(write_temp("taut_a.map", text));
  EXPECT_EQ(a.kind, "movingai");
  EXPECT_EQ(a.grid.width(), 3);
  EXPECT_TRUE(a.grid.blocked(1, 0));
  EXPECT_EQ(a.path, testing::TempDir() + "taut_a.map");
  const io::LoadedMap b = io::load_map(write_temp("taut_b.txt", text));
  EXPECT_EQ(b.kind, "movingai");
  EXPECT_EQ(b.grid, a.grid);
  expect_input_error([] { io::load_map(write_temp("taut_c.txt", "P1\n3 2\n")); },
                     "unknown map format");
  expect_input_error([] { io::load_map(testing::TempDir() + "taut_missing.map"); },
                     "cannot open file");
  expect_input_error([] { io::load_map(write_temp("taut_d.map", "type octile\nheight 1\n")); },
                     "taut_d.map:3");
  io::MapLoadOptions forced;
  forced.kind = "movingai";
  EXPECT_EQ(io::load_map(write_temp("taut_e.dat", text), forced).grid, a.grid);
  forced.kind = "pgm";
  expect_input_error([&] { io::load_map(write_temp("taut_f.map", text), forced); },
                     "unknown map kind 'pgm'");
}

io::AnswerInfo sample_answer() {
  io::AnswerInfo a;
  a.map_file = "maps/x.map";
  a.width = 7;
  a.height = 5;
  a.start = {0, 2};
  a.goal = {6, 2};
  a.k = 3;
  a.result.status = Status::exhausted;
  Path p0;
  p0.points = {{1, 5}, {4, 4}, {8, 4}, {13, 5}};
  p0.length = polyline_length(p0.points);
  Path p1;
  p1.points = {{1, 5}, {4, 6}, {8, 6}, {13, 5}};
  p1.length = polyline_length(p1.points);
  a.result.paths = {p0, p1};
  a.result.stats.connect_ms = 0.1234567;
  a.result.stats.search_ms = 2;
  a.graph_nodes = 4;
  a.graph_edges = 4;
  a.graph_ms = 1.5;
  a.total_ms = 4.0006;
  return a;
}

// A path's points in map units: halves of the doubled coordinates, exactly.
TEST(PathPoints, MapUnitsAreHalfTheDoubledCoordinates) {
  const Path p{{{1, 3}, {4, 6}, {9, 3}}, 0, 0};
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p.point(0), (MapPoint{0.5, 1.5}));  // the centre of cell (0, 1)
  EXPECT_EQ(p.point(1), (MapPoint{2.0, 3.0}));  // a corner
  const std::vector<MapPoint> all = p.map_points();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[2], (MapPoint{4.5, 1.5}));
}

TEST(AnswerJson, ExactText) {
  io::AnswerInfo a = sample_answer();
  const std::string want =
      "{\n"
      "  \"map\": {\"file\": \"maps/x.map\", \"width\": 7, \"height\": 5},\n"
      "  \"start\": [0, 2],\n"
      "  \"goal\": [6, 2],\n"
      "  \"k\": 3,\n"
      "  \"search\": \"best\",\n"
      "  \"status\": \"exhausted\",\n"
      "  \"reachable\": true,\n"
      "  \"paths\": [\n"
      "    {\"rank\": 0, \"length\": 6.130648586880582, \"waypoints\": [[0.5, 2.5], [2, 2], [4, "
      "2], [6.5, 2.5]]},\n"
      "    {\"rank\": 1, \"length\": 6.130648586880582, \"waypoints\": [[0.5, 2.5], [2, 3], [4, "
      "3], [6.5, 2.5]]}\n"
      "  ],\n"
      "  \"graph\": {\"nodes\": 4, \"edges\": 4},\n"
      "  \"timing_ms\": {\"graph\": 1.5, \"connect\": 0.123, \"search\": 2.0, \"total\": 4.001},\n"
      "  \"stats\": {\"expansions\": 0, \"peak_partial_paths\": 0, \"memory_bytes\": 0}\n"
      "}";
  EXPECT_EQ(io::format_json(io::answer_to_json(a)), want);
  a.include_timing = false;
  const std::string no_timing = io::format_json(io::answer_to_json(a));
  EXPECT_EQ(no_timing.find("timing_ms"), std::string::npos);
  EXPECT_EQ(no_timing.find("stats"), std::string::npos);
  EXPECT_EQ(no_timing, io::format_json(io::answer_to_json(a)));  // deterministic
  a.result.paths.clear();
  a.result.reachable = false;
  EXPECT_NE(io::format_json(io::answer_to_json(a)).find("\"reachable\": false,\n  \"paths\": [],"),
            std::string::npos);
}

TEST(AnswerJson, RoundTripsThroughTheParser) {
  const io::AnswerInfo a = sample_answer();
  const io::ParsedAnswer p = io::parse_answer(io::format_json(io::answer_to_json(a)), "a.json");
  EXPECT_EQ(p.map_file, "maps/x.map");
  EXPECT_EQ((std::pair{p.width, p.height}), (std::pair{7, 5}));
  EXPECT_EQ(p.start, a.start);
  EXPECT_EQ(p.goal, a.goal);
  EXPECT_EQ(p.k, 3);
  EXPECT_EQ(p.search, "best");
  EXPECT_EQ(p.status, "exhausted");
  ASSERT_EQ(p.paths.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(p.paths[i].points, a.result.paths[i].points);
    EXPECT_EQ(p.paths[i].length, a.result.paths[i].length);  // shortest round-trip digits
  }
  // Compact JSON from elsewhere reads the same; optional fields may be left out.
  const io::ParsedAnswer q =
      io::parse_answer(R"({"map":{"width":7,"height":5},"start":[0,2],"goal":[6,2],)"
                       R"("paths":[{"length":6.13,"waypoints":[[0.5,2.5],[2.0,2],[6.5,2.5]]}]})",
                       "q.json");
  EXPECT_EQ(q.k, 0);
  ASSERT_EQ(q.paths.size(), 1u);
  EXPECT_EQ(q.paths[0].points, (std::vector<Point>{{1, 5}, {4, 4}, {13, 5}}));
}

TEST(AnswerJson, MalformedAnswersNameTheField) {
  const std::string good = io::format_json(io::answer_to_json(sample_answer()));
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  auto bad = [](const std::string& text, const std::string& fragment) {
    expect_input_error([&] { io::parse_answer(text, "answer.json"); }, fragment);
  };
  bad("", "answer.json:1: malformed JSON");
  bad("{\n\"map\": {\n", "answer.json:3: malformed JSON");
  bad("[1, 2]", "answer.json: the answer must be a JSON object");
  bad("{}", "answer.json: map is missing");
  bad(with("\"map\": {", "\"mop\": {"), "map is missing");
  bad(with("\"width\": 7", "\"width\": \"7\""), "map.width must be a whole number");
  bad(with("\"width\": 7", "\"width\": 0"), "map.width must be in 1..32768");
  bad(with("\"height\": 5", "\"height\": 5.5"), "map.height must be a whole number");
  bad(with("\"start\": [0, 2]", "\"start\": [0]"), "start must be [x, y]");
  bad(with("\"goal\": [6, 2]", "\"goal\": [6, -2]"), "goal[1] must be in 0..32768");
  bad(with("\"k\": 3", "\"k\": 0"), "k must be in 1..");
  bad(with("\"search\": \"best\"", "\"search\": 1"), "search must be a string");
  bad(with("\"paths\": [", "\"paths\": {\"a\": ["), "malformed JSON");
  bad(with("\"rank\": 1", "\"rank\": 0"), "paths[1].rank must be 1");
  bad(with("\"length\": 6.130648586880582, \"waypoints\": [[0.5, 2.5], [2, 3]",
           "\"length\": null, \"waypoints\": [[0.5, 2.5], [2, 3]"),
      "paths[1].length must be a number");
  bad(with("[2, 3], [4, 3]", "[2, 3], [4]"), "paths[1].waypoints[2] must be [x, y]");
  bad(with("[2, 3], [4, 3]", "[2, 3], \"4,3\""), "paths[1].waypoints[2] must be [x, y]");
  bad(with("[2, 2], [4, 2]", "[2.25, 2], [4, 2]"),
      "paths[0].waypoints[1][0] must be a whole number or end in .5");
  bad(with("[2, 2], [4, 2]", "[2, 1e300], [4, 2]"), "paths[0].waypoints[1][1] is far outside");
  bad(with("\"waypoints\": [[0.5, 2.5], [2, 2], [4, 2], [6.5, 2.5]]",
           "\"waypoints\": [[0.5, 2.5]]"),
      "paths[0].waypoints must hold at least the start and the goal");
  bad(with("{\"rank\": 0", "[{\"rank\": 0"), "malformed JSON");
}

TEST(GraphJson, ExactText) {
  io::GraphInfo g;
  g.map_file = "m.map";
  g.width = 256;
  g.height = 256;
  g.nodes = 1631;
  g.edges = 13501;
  g.build_ms = 8.12345;
  EXPECT_EQ(io::format_json(io::graph_to_json(g)),
            "{\"map\": \"m.map\", \"width\": 256, \"height\": 256, \"nodes\": 1631, \"edges\": "
            "13501, \"build_ms\": 8.123, \"loaded\": false, \"file\": null, \"file_bytes\": 0}");
  g.file = "g.tgraph";
  g.file_bytes = 350180;
  g.loaded = true;
  EXPECT_NE(io::format_json(io::graph_to_json(g)).find("\"loaded\": true, \"file\": \"g.tgraph\""),
            std::string::npos);
}

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(Svg, MergedRunsPathsMarkersAndLegend) {
  const Grid g = test::grid_from_rows({"..@@@..@",  //
                                       "........",  //
                                       "@@@@@@@@",  //
                                       ".@.@.@.@"});
  std::vector<Path> paths(15);
  for (size_t i = 0; i < paths.size(); ++i) {
    paths[i].points = {{1, 3}, {4, 2}, {9, 3}};
    paths[i].length = 3.0 + double(i);
  }
  io::SvgOptions o;
  o.title = "a <map> & more";
  const std::string svg = io::answer_to_svg(g, {0, 1}, {5, 1}, paths, o);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>\n"), std::string::npos);
  // Blocked runs: 2 in row 0, 1 in row 2, 4 in row 3.
  EXPECT_EQ(count(svg, "v1h-"), 7u);
  EXPECT_NE(svg.find("M2 0h3v1h-3z"), std::string::npos);
  EXPECT_NE(svg.find("M0 2h8v1h-8z"), std::string::npos);
  EXPECT_EQ(count(svg, "<polyline"), paths.size() + 1);  // rank 0 has a halo
  EXPECT_NE(svg.find("points=\"0.5,1.5 2,1 4.5,1.5\""), std::string::npos);
  // Rank 0 is drawn last (on top).
  EXPECT_GT(svg.find("<polyline stroke=\"" + io::path_colour(0)),
            svg.find("<polyline stroke=\"" + io::path_colour(1)));
  EXPECT_NE(svg.find("a &lt;map&gt; &amp; more"), std::string::npos);
  EXPECT_NE(svg.find("start (0, 1)"), std::string::npos);
  EXPECT_NE(svg.find("goal (5, 1)"), std::string::npos);
  EXPECT_NE(svg.find("0: 3.000"), std::string::npos);
  EXPECT_NE(svg.find("... 3 more, up to 17.000"), std::string::npos);
  EXPECT_EQ(count(svg, "stroke=\"#b0b0b0\""), 0u);  // no graph edges unless asked
  const TangentGraph graph = TangentGraph::build(g, {1});
  o.graph = &graph;
  const std::string with_graph = io::answer_to_svg(g, {0, 1}, {5, 1}, paths, o);
  EXPECT_EQ(count(with_graph, "stroke=\"#b0b0b0\""), 1u);
  EXPECT_EQ(count(with_graph, "L"), count(svg, "L") + graph.edge_count());
  // Distinct colours for the first ranks.
  for (size_t a = 0; a < 12; ++a)
    for (size_t b = a + 1; b < 12; ++b) EXPECT_NE(io::path_colour(a), io::path_colour(b));
}

TEST(AnswerIo, NestingDepthIsLimitedBeforeParsing) {
  const auto nested = [](int depth) {
    return std::string(size_t(depth), '[') + std::string(size_t(depth), ']');
  };
  EXPECT_NO_THROW(io::check_json_depth(nested(io::kMaxJsonDepth), "a.json"));
  EXPECT_THROW(io::check_json_depth(nested(io::kMaxJsonDepth + 1), "a.json"), InputError);
  // Brackets in strings (escaped quotes included) do not count.
  EXPECT_NO_THROW(io::check_json_depth("[\"" + nested(100) + "\\\"[[[\"]", "a.json"));
  try {
    io::parse_answer("{\"map\": {},\n \"x\": " + nested(100000) + ", \"k\": 1}", "a.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "a.json:2: malformed JSON: nested deeper than 64 levels");
  }
}

}  // namespace
}  // namespace taut
