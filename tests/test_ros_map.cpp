// test_ros_map.cpp: ROS map_server maps: images, modes, negate, thresholds, frames, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "reference.hpp"
#include "taut/errors.hpp"
#include "taut/io/image.hpp"
#include "taut/io/ros_map.hpp"

namespace taut::io {
namespace {

const std::string kDir = std::string(TAUT_TEST_MAPS) + "/ros/";

// The room of make_maps.py: # occupied, . free, ? unknown.
const std::vector<std::string> kRoom = {
    "########", "#......#", "#..#...?", "#......?", "########",
};

std::vector<int8_t> room_occupancy() {
  std::vector<int8_t> v;
  for (const auto& row : kRoom)
    for (char c : row) v.push_back(c == '#' ? 100 : (c == '.' ? 0 : -1));
  return v;
}

Grid room_grid(bool unknown_blocked) {
  std::vector<std::string> rows = kRoom;
  for (auto& r : rows)
    for (char& c : r) c = (c == '#' || (c == '?' && unknown_blocked)) ? '@' : '.';
  return test::grid_from_rows(rows);
}

RosMapMetadata meta(RosMapMode mode, bool negate, double occ, double free) {
  RosMapMetadata m;
  m.mode = mode;
  m.negate = negate;
  m.occupied_thresh = occ;
  m.free_thresh = free;
  m.resolution = 1;
  return m;
}

std::vector<int8_t> occupancy_of(const std::string& pnm, const RosMapMetadata& m) {
  return occupancy_from_image(parse_pnm(pnm, "test.pgm"), m);
}

// The error message of loading a map, or "" when it loads.
std::string load_error(const std::string& file) {
  try {
    read_ros_map(kDir + file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RosMap, EveryEncodingOfTheRoomGivesTheSameGrid) {
  for (const char* yaml :
       {"room.yaml", "room_plain.yaml", "room16.yaml", "room_png.yaml", "room16_png.yaml",
        "room_rgb.yaml", "room_negated.yaml", "room_interlaced.yaml"}) {
    SCOPED_TRACE(yaml);
    const RosMap m = read_ros_map(kDir + yaml);
    EXPECT_EQ(m.occupancy, room_occupancy());
    EXPECT_EQ(m.grid, room_grid(true));
    EXPECT_EQ(m.grid.width(), 8);
    EXPECT_EQ(m.grid.height(), 5);
  }
  const RosMap free = read_ros_map(kDir + "room_png.yaml", {UnknownCells::free});
  EXPECT_EQ(free.grid, room_grid(false));
  // An RGBA image, even fully opaque, has its alpha averaged in under trinary (nav2): grey 205
  // becomes (3 * 205 + 255) / 4, occ 0.147 < free_thresh, so the unknown cells read as free.
  const RosMap rgba = read_ros_map(kDir + "room_rgba.yaml");
  EXPECT_EQ(rgba.grid, room_grid(false));
  std::vector<int8_t> want = room_occupancy();
  for (int8_t& v : want) v = v < 0 ? 0 : v;
  EXPECT_EQ(rgba.occupancy, want);
}

TEST(RosMap, MetadataAndImagePath) {
  const RosMap m = read_ros_map(kDir + "room.yaml");
  EXPECT_EQ(m.meta.image, "room.pgm");
  EXPECT_EQ(m.meta.image_path, kDir + "room.pgm");
  EXPECT_EQ(m.meta.mode, RosMapMode::trinary);  // default when the key is absent
  EXPECT_FALSE(m.meta.negate);
  EXPECT_DOUBLE_EQ(m.meta.resolution, 0.05);
  EXPECT_DOUBLE_EQ(m.meta.occupied_thresh, 0.65);
  EXPECT_DOUBLE_EQ(m.meta.free_thresh, 0.196);
  EXPECT_DOUBLE_EQ(m.frame.origin_x, -1.0);
  EXPECT_DOUBLE_EQ(m.frame.origin_y, -0.5);
  EXPECT_EQ(m.frame.height, 5);
  EXPECT_TRUE(read_ros_map(kDir + "room_negated.yaml").meta.negate);
}

TEST(RosMap, TrinaryThresholdsAreStrict) {
  // maxval 4: shade 0, .25, .5, .75, 1 -> occ 1, .75, .5, .25, 0, all exact in binary.
  const std::string img = "P2 5 1 4\n0 1 2 3 4\n";
  EXPECT_EQ(occupancy_of(img, meta(RosMapMode::trinary, false, 0.75, 0.25)),
            (std::vector<int8_t>{100, -1, -1, -1, 0}));
  EXPECT_EQ(occupancy_of(img, meta(RosMapMode::trinary, false, 0.7, 0.3)),
            (std::vector<int8_t>{100, 100, -1, 0, 0}));
  // negate: bright is occupied.
  EXPECT_EQ(occupancy_of(img, meta(RosMapMode::trinary, true, 0.75, 0.25)),
            (std::vector<int8_t>{0, -1, -1, -1, 100}));
  EXPECT_EQ(occupancy_of(img, meta(RosMapMode::trinary, true, 0.7, 0.3)),
            (std::vector<int8_t>{0, 0, -1, 100, 100}));
}

TEST(RosMap, ScaleModeInterpolatesBetweenThresholds) {
  const std::string img = "P2 5 1 4\n0 1 2 3 4\n";
  EXPECT_EQ(occupancy_of(img, meta(RosMapMode::scale, false, 0.75, 0.25)),
            (std::vector<int8_t>{100, 100, 50, 0, 0}));
  EXPECT_EQ(occupancy_of(img, meta(RosMapMode::scale, true, 0.75, 0.25)),
            (std::vector<int8_t>{0, 0, 50, 100, 100}));
  // 0.9 -> rint(0.8 * 100 / 1.0)... occ = 1 - 1/10 with maxval 10 and thresholds 0 / 1.
  EXPECT_EQ(occupancy_of("P2 3 1 10\n1 5 9\n", meta(RosMapMode::scale, false, 1.0, 0.0)),
            (std::vector<int8_t>{90, 50, 10}));
  // Only 100 is blocked; the graded cells are free for the planner.
  const std::vector<int8_t> occ = {100, 99, 50, 0, -1};
  EXPECT_EQ(grid_from_occupancy(5, 1, occ, UnknownCells::blocked), test::grid_from_rows({"@...@"}));
  EXPECT_EQ(grid_from_occupancy(5, 1, occ, UnknownCells::free), test::grid_from_rows({"@...."}));
}

TEST(RosMap, ScaleModeTransparencyIsUnknown) {
  const RosMap m = read_ros_map(kDir + "room_scale.yaml");
  std::vector<int8_t> want = room_occupancy();
  for (size_t y = 0; y < kRoom.size(); ++y) want[y * 8 + 7] = -1;  // transparent column
  EXPECT_EQ(m.occupancy, want);
}

TEST(RosMap, TrinaryAveragesAlphaIn) {
  // nav2 averages alpha with R, G, B in trinary mode: (3 v + a) / 4.
  const RosMap m = read_ros_map(kDir + "room_alpha_trinary.yaml");
  for (size_t y = 0; y < kRoom.size(); ++y)
    for (size_t x = 0; x < 8; ++x) {
      const char c = kRoom[y][x];
      const bool transparent = x == 7;
      int8_t want;
      if (c == '#')
        want = 100;  // shade .25 (opaque) or 0: occ >= .75
      else if (c == '.')
        want = transparent ? -1 : 0;  // occ .253 or .003
      else
        want = transparent ? -1 : 0;  // grey 205: occ .397 or .147
      EXPECT_EQ(m.occupancy[y * 8 + x], want) << x << "," << y;
    }
}

TEST(RosMap, ColourIsTheMeanOfRgb) {
  // P3: (255, 0, 0) has shade 1/3, occ 2/3 > 0.65; (255, 255, 0) occ 1/3: unknown.
  const std::string img = "P3 3 1 255\n255 0 0  255 255 0  255 255 255\n";
  EXPECT_EQ(occupancy_of(img, meta(RosMapMode::trinary, false, 0.65, 0.196)),
            (std::vector<int8_t>{100, -1, 0}));
}

TEST(RosMap, RawModeKeepsTheValueAndIgnoresNegate) {
  const RosMap m = read_ros_map(kDir + "raw.yaml");
  EXPECT_EQ(m.meta.mode, RosMapMode::raw);
  EXPECT_EQ(m.occupancy, (std::vector<int8_t>{0, 1, 50, 99, 100, -1, -1, -1}));
  EXPECT_EQ(m.grid, test::grid_from_rows({"....@@@@"}));
  EXPECT_EQ(occupancy_of("P2 3 1 255\n0 100 255\n", meta(RosMapMode::raw, true, 0.65, 0.196)),
            (std::vector<int8_t>{0, 100, -1}));
  // A 16-bit raw image is scaled to 0..255 first.
  EXPECT_EQ(occupancy_of("P2 2 1 65535\n12850 65535\n", meta(RosMapMode::raw, false, 0.65, 0.2)),
            (std::vector<int8_t>{50, -1}));
}

TEST(RosMap, DeepPgmUsesItsMaxValue) {
  // maxval 1000: 350 -> shade .35, occ .65 (not above .65: unknown); 349 -> occupied.
  EXPECT_EQ(
      occupancy_of("P2 4 1 1000\n349 350 803 805\n", meta(RosMapMode::trinary, false, 0.65, 0.196)),
      (std::vector<int8_t>{100, -1, -1, 0}));
}

TEST(WorldFrame, CornersOfTheRoom) {
  const RosMap m = read_ros_map(kDir + "room.yaml");
  // The origin is the lower-left corner of the lower-left cell (image row 4, column 0).
  const WorldPoint o = m.frame.to_world(0, 5);
  EXPECT_DOUBLE_EQ(o.x, -1.0);
  EXPECT_DOUBLE_EQ(o.y, -0.5);
  const WorldPoint tr = m.frame.cell_centre({7, 0});  // top-right cell: image row 0
  EXPECT_NEAR(tr.x, -1.0 + 7.5 * 0.05, 1e-12);
  EXPECT_NEAR(tr.y, -0.5 + 4.5 * 0.05, 1e-12);
  EXPECT_EQ(m.frame.to_cell(tr.x, tr.y), (Cell{7, 0}));
  EXPECT_EQ(m.frame.to_cell(-1.0 + 0.001, -0.5 + 0.001), (Cell{0, 4}));
  const Cell below = m.frame.to_cell(-0.9, -0.6);
  EXPECT_FALSE(m.grid.in_bounds(below));
}

TEST(WorldFrame, RoundTripsIncludingRotation) {
  for (const char* yaml : {"room.yaml", "room_rotated.yaml"}) {
    const RosMap m = read_ros_map(kDir + yaml);
    for (int y = 0; y < m.grid.height(); ++y)
      for (int x = 0; x < m.grid.width(); ++x) {
        const WorldPoint c = m.frame.cell_centre({x, y});
        EXPECT_EQ(m.frame.to_cell(c.x, c.y), (Cell{x, y}));
        const WorldPoint back = m.frame.to_map(c.x, c.y);
        EXPECT_NEAR(back.x, x + 0.5, 1e-9);
        EXPECT_NEAR(back.y, y + 0.5, 1e-9);
        const WorldPoint corner = m.frame.to_world(x, y);
        const WorldPoint cb = m.frame.to_map(corner.x, corner.y);
        EXPECT_NEAR(cb.x, x, 1e-9);
        EXPECT_NEAR(cb.y, y, 1e-9);
      }
  }
  // Rotation by yaw about the origin: the map's x axis points along (cos, sin).
  const RosMap r = read_ros_map(kDir + "room_rotated.yaml");
  const WorldPoint p = r.frame.to_world(1, 5);  // one cell right of the origin
  EXPECT_NEAR(p.x, 2.5 + 0.1 * std::cos(0.5), 1e-12);
  EXPECT_NEAR(p.y, -3.0 + 0.1 * std::sin(0.5), 1e-12);
}

TEST(WorldFrame, EdgesBelongToTheCellAboveAndRight) {
  const WorldFrame f{0.5, 0, 0, 0, 4};
  EXPECT_EQ(f.to_cell(0.5, 0.5), (Cell{1, 2}));  // world y 0.5 is the bottom edge of row 2
  EXPECT_EQ(f.to_cell(0.0, 0.0), (Cell{0, 3}));
  EXPECT_EQ(f.to_cell(0.49, 1.99), (Cell{0, 0}));
  EXPECT_EQ(f.to_cell(0.0, 2.0), (Cell{0, -1}));  // the top edge of the map is outside
  EXPECT_EQ(f.to_cell(-0.01, 0.0), (Cell{-1, 3}));
  EXPECT_FALSE(Grid(4, 4).in_bounds(f.to_cell(1e300, -1e300)));
  EXPECT_FALSE(Grid(4, 4).in_bounds(f.to_cell(std::nan(""), 0)));
}

// --avoid in metres: the smallest cell rectangle covering the world rectangle.
TEST(WorldFrame, CellsCoveringAWorldRectangle) {
  const WorldFrame f{0.05, 0, 0, 0, 307};  // the depot's frame
  // 13 m / 0.05 = 260 and 17 m / 0.05 = 340 (neither exact in binary): cells 260..339; world y
  // 5..9 m is rows 307 - 180 = 127 .. 307 - 100 - 1 = 206.
  CellBox b = f.cells_covering(13, 5, 17, 9);
  EXPECT_EQ((std::vector<int>{b.x0, b.y0, b.x1, b.y1}), (std::vector<int>{260, 127, 339, 206}));
  // Inside one cell: that cell; across a grid line: both sides.
  b = f.cells_covering(0.01, 0.01, 0.02, 0.02);
  EXPECT_EQ((std::vector<int>{b.x0, b.y0, b.x1, b.y1}), (std::vector<int>{0, 306, 0, 306}));
  b = f.cells_covering(0.04, 0.01, 0.06, 0.02);
  EXPECT_EQ((std::vector<int>{b.x0, b.x1}), (std::vector<int>{0, 1}));
  // Far outside: clamped, still a box.
  b = f.cells_covering(-1e300, -1e300, 1e300, 1e300);
  EXPECT_FALSE(b.empty());
  EXPECT_LE(b.x0, 0);
  EXPECT_GE(b.x1, 604);
  // Turned by 90 degrees about the origin: the map's columns run along world y, its rows up
  // along world -x. World x -3..-2, y 4..5 is map x 4..5, 2..3 cells up: row 10 - 3 = 7.
  const WorldFrame t{1, 0, 0, std::acos(-1.0) / 2, 10};
  b = t.cells_covering(-3, 4, -2, 5);
  EXPECT_EQ((std::vector<int>{b.x0, b.y0, b.x1, b.y1}), (std::vector<int>{4, 7, 4, 7}));
}

TEST(RosMapErrors, YamlErrorsNameKeyAndLine) {
  EXPECT_NE(load_error("bad_syntax.yaml").find("YAML syntax error"), std::string::npos);
  EXPECT_NE(load_error("bad_syntax.yaml").find("bad_syntax.yaml:"), std::string::npos);
  EXPECT_NE(load_error("bad_missing_key.yaml").find("missing key 'resolution'"), std::string::npos);
  EXPECT_NE(load_error("bad_origin.yaml").find("bad_origin.yaml:3: key 'origin'"),
            std::string::npos)
      << load_error("bad_origin.yaml");
  EXPECT_NE(
      load_error("bad_resolution.yaml")
          .find("bad_resolution.yaml:2: key 'resolution' must be a finite number, got 'fast'"),
      std::string::npos)
      << load_error("bad_resolution.yaml");
  EXPECT_NE(load_error("bad_mode.yaml").find("bad_mode.yaml:7: key 'mode' must be trinary"),
            std::string::npos)
      << load_error("bad_mode.yaml");
  EXPECT_NE(load_error("bad_no_image.yaml").find("bad_no_image.yaml:1: cannot read the image"),
            std::string::npos)
      << load_error("bad_no_image.yaml");
  EXPECT_NE(load_error("does_not_exist.yaml").find("cannot open"), std::string::npos);

  auto parse_error = [](const std::string& text) {
    try {
      parse_ros_map_yaml(text, "m.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string ok_tail = "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  EXPECT_EQ(parse_error("image: a.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n" + ok_tail), "");
  EXPECT_NE(parse_error("- 1\n- 2\n").find("expected a map_server YAML mapping"),
            std::string::npos);
  EXPECT_NE(parse_error("").find("expected a map_server YAML mapping"), std::string::npos);
  EXPECT_NE(parse_error("image: a.pgm\nresolution: -1\norigin: [0, 0, 0]\n" + ok_tail)
                .find("m.yaml:2: key 'resolution' must be > 0"),
            std::string::npos);
  EXPECT_NE(parse_error("image: a.pgm\nresolution: 0.1\norigin: [0, x, 0]\n" + ok_tail)
                .find("m.yaml:3: key 'origin' must be a finite number"),
            std::string::npos);
  EXPECT_NE(parse_error("image:\nresolution: 0.1\norigin: [0, 0, 0]\n" + ok_tail)
                .find("key 'image' has no value"),
            std::string::npos);
  EXPECT_NE(parse_error("image: a.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: maybe\n"
                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
                .find("m.yaml:4: key 'negate'"),
            std::string::npos);
  EXPECT_NE(parse_error("image: a.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                        "occupied_thresh: 0.2\nfree_thresh: 0.5\n")
                .find("m.yaml:6: key 'free_thresh' must be below occupied_thresh"),
            std::string::npos);
  EXPECT_TRUE(parse_ros_map_yaml("image: a.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"
                                 "negate: true\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
                                 "m.yaml")
                  .negate);
}

TEST(RosMapErrors, BadImagesAreInputErrors) {
  EXPECT_NE(load_error("bad_truncated.yaml").find("bad_truncated.pgm: truncated pixel data"),
            std::string::npos)
      << load_error("bad_truncated.yaml");
  EXPECT_NE(load_error("bad_corrupt.yaml").find("bad_corrupt.png: bad PNG image"),
            std::string::npos)
      << load_error("bad_corrupt.yaml");
  auto pnm_error = [](const std::string& data) {
    try {
      decode_image(data, "x.pgm");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(pnm_error("").find("empty"), std::string::npos);
  EXPECT_NE(pnm_error("P4 1 1\n\x01").find("unsupported Netpbm variant P4"), std::string::npos);
  EXPECT_NE(pnm_error("GIF89a").find("unsupported image format"), std::string::npos);
  EXPECT_NE(pnm_error("P2 2 1 255\n0 256\n").find("x.pgm:2: pixel value 256 exceeds"),
            std::string::npos);
  EXPECT_NE(pnm_error("P2\n2 1\n0\n0 0\n").find("x.pgm:3: maximum value must be 1..65535"),
            std::string::npos);
  EXPECT_NE(pnm_error("P5 2 1 70000\n").find("maximum value must be 1..65535"), std::string::npos);
  EXPECT_NE(pnm_error("P2 0 1 255\n").find("no pixels"), std::string::npos);
  EXPECT_NE(pnm_error("P2 2 1 255\n0").find("truncated pixel data"), std::string::npos);
  EXPECT_NE(pnm_error("P2 2 1 255\n0   ").find("file ends where a pixel value was expected"),
            std::string::npos);
  // A plain header claiming more pixels than the file can hold is refused before allocating.
  EXPECT_NE(pnm_error("P3 16000 16000 255\n0 0 0").find("x.pgm:1: truncated pixel data"),
            std::string::npos);
  EXPECT_NE(pnm_error("P2 2 x 255\n").find("expected the height"), std::string::npos);
  EXPECT_NE(pnm_error("P5 40000 2 255\n").find("larger than supported"), std::string::npos);
  EXPECT_NE(pnm_error("P5 2 1 255").find("whitespace"), std::string::npos);
  EXPECT_NE(pnm_error("\x89PNG\r\n\x1a\n").find("bad PNG image"), std::string::npos);
}

TEST(Image, PnmVariants) {
  const Image a = parse_pnm("P5\n# comment\n2 1\n# another\n65535\n\x01\x02\xff\xff", "a.pgm");
  EXPECT_EQ(a.max_value, 65535);
  EXPECT_EQ(a.sample(0, 0, 0), 0x0102);
  EXPECT_EQ(a.sample(1, 0, 0), 0xffff);
  const Image b = parse_pnm("P6 1 1 255\n\x0a\x14\x1e", "b.ppm");
  EXPECT_EQ(b.channels, 3);
  EXPECT_EQ(b.sample(0, 0, 2), 30);
  const Image png = read_image(kDir + "room16.png");
  EXPECT_EQ(png.max_value, 65535);
  EXPECT_EQ(png.channels, 1);
  EXPECT_FALSE(png.has_alpha);
  EXPECT_EQ(png.sample(1, 1, 0), 254 * 257);
  const Image ga = read_image(kDir + "room_alpha.png");
  EXPECT_TRUE(ga.has_alpha);
  EXPECT_EQ(ga.channels, 2);
  EXPECT_EQ(ga.sample(7, 1, 1), 0);  // the transparent column
  EXPECT_EQ(ga.sample(6, 1, 1), 255);
  EXPECT_EQ(read_image(kDir + "room_rgb.png").channels, 3);
  EXPECT_EQ(read_image(kDir + "room_rgba.png").channels, 4);
  // Adam7-interlaced images take the whole-image path; same pixels.
  const Image il = read_image(kDir + "room_interlaced.png");
  EXPECT_EQ(il.samples, read_image(kDir + "room.png").samples);
}

}  // namespace
}  // namespace taut::io
