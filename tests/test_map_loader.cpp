// test_map_loader.cpp: load_map with ROS maps, inflation and frames; graph files tied to R;
// world waypoints in the answer JSON.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "reference.hpp"
#include "taut/errors.hpp"
#include "taut/inflate.hpp"
#include "taut/io/graph_file.hpp"
#include "taut/io/json.hpp"
#include "taut/io/map_loader.hpp"
#include "taut/io/movingai.hpp"

namespace taut::io {
namespace {

const std::string kRos = std::string(TAUT_TEST_MAPS) + "/ros/";

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("taut_test_map_loader_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(MapLoader, DetectsRosMapsByExtensionAndContent) {
  const LoadedMap m = load_map(kRos + "office.yaml");
  EXPECT_EQ(m.kind, "ros");
  ASSERT_TRUE(m.frame.has_value());
  EXPECT_DOUBLE_EQ(m.frame->resolution, 0.1);
  EXPECT_DOUBLE_EQ(m.frame->origin_x, -2.0);
  EXPECT_EQ(m.frame->height, 30);
  EXPECT_EQ(m.grid, read_ros_map(kRos + "office.yaml").grid);

  // The same YAML under a name without a known extension is recognised by its content.
  // (Relative image names resolve against the YAML's folder: this one names it absolutely.)
  const std::string copy = temp_path("office.txt");
  {
    std::ofstream out(copy);
    out << "resolution: 0.1\nimage: " << kRos << "office.pgm\norigin: [-2.0, 1.0, 0.0]\n"
        << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  }
  const LoadedMap c = load_map(copy);
  EXPECT_EQ(c.kind, "ros");
  EXPECT_EQ(c.grid, m.grid);
  std::filesystem::remove(copy);

  const LoadedMap mai = load_map(std::string(TAUT_DATA_DIR) + "/maps/Berlin_1_256.map");
  EXPECT_EQ(mai.kind, "movingai");
  EXPECT_FALSE(mai.frame.has_value());
}

TEST(MapLoader, UnknownCellsOption) {
  MapLoadOptions o;
  const LoadedMap blocked = load_map(kRos + "room.yaml", o);
  o.unknown = UnknownCells::free;
  const LoadedMap free = load_map(kRos + "room.yaml", o);
  EXPECT_EQ(blocked.grid.blocked_count(), free.grid.blocked_count() + 2);
}

TEST(MapLoader, InflationInMetresAndCells) {
  MapLoadOptions o;
  o.inflate = 0.15;  // the office has 0.1 m cells: 1.5 cells
  const LoadedMap a = load_map(kRos + "office.yaml", o);
  EXPECT_EQ(a.inflate_max_squared_gap, 2);  // squared gaps below 2.25
  const Grid raw = read_ros_map(kRos + "office.yaml").grid;
  EXPECT_EQ(a.blocked_before_inflation, raw.blocked_count());
  EXPECT_EQ(a.grid_as_read(), raw);
  const RosMap ros = read_ros_map(kRos + "office.yaml");
  ASSERT_EQ(a.unknown.width(), raw.width());
  for (int y = 0; y < raw.height(); ++y)
    for (int x = 0; x < raw.width(); ++x)
      EXPECT_EQ(a.unknown.blocked(x, y), ros.occupancy[size_t(y) * raw.width() + x] < 0);
  EXPECT_EQ(a.grid, inflate(raw, 1.5));

  // 0.3 m at 0.1 m per cell is exactly 3 cells although 0.3 / 0.1 = 2.9999999999999996.
  o.inflate = 0.3;
  EXPECT_LT(0.3 / 0.1, 3.0);
  const LoadedMap b = load_map(kRos + "office.yaml", o);
  EXPECT_EQ(b.inflate_max_squared_gap, 8);  // squared gaps below 9
  EXPECT_EQ(b.grid, inflate(raw, 3));

  // MovingAI maps: the radius is in cells, decided exactly.
  o.inflate = 1.5;
  const std::string path = std::string(TAUT_DATA_DIR) + "/maps/Berlin_1_256.map";
  const LoadedMap c = load_map(path, o);
  EXPECT_EQ(c.inflate_max_squared_gap, 2);
  EXPECT_EQ(c.grid, inflate(read_movingai_map(path), 1.5));

  o.inflate = -1;
  EXPECT_THROW(load_map(kRos + "office.yaml", o), std::invalid_argument);
}

TEST(MapLoader, GraphFileOfAnotherRadiusIsForAnotherMap) {
  MapLoadOptions o;
  o.inflate = 0.1;
  const LoadedMap one = load_map(kRos + "office.yaml", o);
  o.inflate = 0.2;
  const LoadedMap two = load_map(kRos + "office.yaml", o);
  ASSERT_NE(one.grid.hash(), two.grid.hash());
  const std::string file = temp_path("office_r1.tgraph");
  save_graph(TangentGraph::build(one.grid), file);
  EXPECT_NO_THROW(load_graph(file, one.grid));
  try {
    load_graph(file, two.grid);
    ADD_FAILURE() << "a graph built with R = 0.1 m loaded for R = 0.2 m";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("made for a 40x30 map with hash"), std::string::npos)
        << e.what();
  }
  // The unknown-cell policy changes the grid, hence the key, too.
  MapLoadOptions f;
  f.unknown = UnknownCells::free;
  EXPECT_THROW(load_graph(file, load_map(kRos + "office.yaml", f).grid), InputError);
  std::filesystem::remove(file);
}

TEST(MapLoader, BadRosMapsAreInputErrors) {
  EXPECT_THROW(load_map(kRos + "bad_origin.yaml"), InputError);
  EXPECT_THROW(load_map(kRos + "bad_no_image.yaml"), InputError);
  EXPECT_THROW(load_map(kRos + "bad_corrupt.yaml"), InputError);
  MapLoadOptions o;
  o.kind = "ros";
  EXPECT_THROW(load_map(std::string(TAUT_DATA_DIR) + "/maps/Berlin_1_256.map", o), InputError);
}

TEST(AnswerJson, WorldWaypointsBesideMapWaypoints) {
  const LoadedMap m = load_map(kRos + "office.yaml");
  const TangentGraph g = TangentGraph::build(m.grid);
  AnswerInfo a;
  a.map_file = "office.yaml";
  a.width = m.grid.width();
  a.height = m.grid.height();
  a.start = {5, 5};
  a.goal = {35, 25};
  a.k = 3;
  QueryOptions q;
  q.k = 3;
  a.result = find_paths(g, a.start, a.goal, q);
  a.include_timing = false;
  const Json without = answer_to_json(a);
  EXPECT_FALSE(without.contains("frame"));
  EXPECT_FALSE(without["paths"][0].contains("waypoints_world"));
  a.frame = m.frame;
  const Json j = answer_to_json(a);
  ASSERT_EQ(j["paths"].size(), 3u);
  EXPECT_EQ(j["frame"]["resolution"].get<double>(), 0.1);
  for (const auto& p : j["paths"]) {
    ASSERT_EQ(p["waypoints_world"].size(), p["waypoints"].size());
    for (size_t i = 0; i < p["waypoints"].size(); ++i) {
      const double mx = p["waypoints"][i][0].get<double>(), my = p["waypoints"][i][1].get<double>();
      EXPECT_NEAR(p["waypoints_world"][i][0].get<double>(), -2.0 + mx * 0.1, 1e-9);
      EXPECT_NEAR(p["waypoints_world"][i][1].get<double>(), 1.0 + (30 - my) * 0.1, 1e-9);
    }
  }
  // Start and goal centres, exactly as the frame maps them.
  EXPECT_EQ(j["paths"][0]["waypoints_world"][0], Json::parse("[-1.45, 3.45]"));
  // The parser of answers ignores the extra keys.
  const ParsedAnswer back = parse_answer(format_json(j), "answer.json");
  EXPECT_EQ(back.paths.size(), 3u);
}

}  // namespace
}  // namespace taut::io
