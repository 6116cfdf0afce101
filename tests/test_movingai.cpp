// test_movingai.cpp: the MovingAI map and scenario readers, good and bad input.
#include <gtest/gtest.h>

#include "taut/errors.hpp"
#include "taut/io/movingai.hpp"

namespace taut {
namespace {

TEST(MovingAi, ReadsLfCrlfAndMissingFinalNewline) {
  const Grid a = io::parse_movingai_map("type octile\nheight 2\nwidth 3\nmap\n.@T\nGSW\n", "a");
  const Grid b =
      io::parse_movingai_map("type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@T\r\nGSW", "b");
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.width(), 3);
  EXPECT_FALSE(a.blocked(0, 0));
  EXPECT_TRUE(a.blocked(1, 0));
  EXPECT_TRUE(a.blocked(2, 0));
  EXPECT_FALSE(a.blocked(0, 1));
  EXPECT_FALSE(a.blocked(1, 1));
  EXPECT_TRUE(a.blocked(2, 1));
  EXPECT_EQ(io::parse_movingai_map(io::format_movingai_map(a), "c"), a);
}

void expect_error(const std::string& text, int line, const std::string& fragment) {
  try {
    io::parse_movingai_map(text, "m.map");
    FAIL() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

TEST(MovingAi, RejectsBadMaps) {
  expect_error("", 0, "empty");
  expect_error("type octile\nheight 1\n", 3, "width");
  expect_error("type tile\nheight 1\nwidth 1\nmap\n.\n", 1, "octile");
  expect_error("type octile\nheigth 1\nwidth 1\nmap\n.\n", 2, "height");
  expect_error("type octile\nheight x\nwidth 1\nmap\n.\n", 2, "whole number");
  expect_error("type octile\nheight 0\nwidth 1\nmap\n.\n", 2, "outside");
  expect_error("type octile\nheight -3\nwidth 1\nmap\n.\n", 2, "outside");
  expect_error("type octile\nheight 99999999999\nwidth 1\nmap\n.\n", 2, "outside");
  expect_error("type octile\nheight 999999999999999999999\nwidth 1\nmap\n.\n", 2, "outside");
  expect_error("type octile\nheight 2x\nwidth 1\nmap\n.\n", 2, "whole number");
  expect_error("type octile\nheight 30000\nwidth 30000\nmap\n.\n", 3, "larger than");
  expect_error("type octile\nheight 2\nwidth 2\nmap\n..\n", 5, "expected height 2");
  expect_error("type octile\nheight 1\nwidth 2\nmap\n..\n..\n", 6, "more rows");
  expect_error("type octile\nheight 1\nwidth 2\nmap\n...\n", 5, "expected width 2");
  expect_error("type octile\nheight 1\nwidth 2\nmap\n.x\n", 5, "unknown map character 'x'");
  expect_error("type octile\nheight 1\nwidth 2\nmap\n.\x01\n", 5, "\\x01");
  expect_error("type octile\nheight 1\nwidth 1\n.\n", 4, "'map'");
}

TEST(MovingAi, ReadsScenarios) {
  const auto p = io::parse_scenario(
      "version 1\n\n0\tmaps/street/B.map\t3\t2\t0\t0\t2\t1\t2.41421356\n\n", "s.scen");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].map, "B.map");
  EXPECT_EQ(p[0].start, (Cell{0, 0}));
  EXPECT_EQ(p[0].goal, (Cell{2, 1}));
  EXPECT_EQ(p[0].line, 3);
  EXPECT_NEAR(p[0].optimal_length, 2.41421356, 1e-12);
}

TEST(MovingAi, ReadsOnlyTheFirstProblemsAskedFor) {
  const std::string text =
      "version 1\n0\tB.map\t3\t2\t0\t0\t2\t1\t1\n0\tB.map\t3\t2\t1\t0\t2\t1\t1\nnot a row\n";
  EXPECT_EQ(io::parse_scenario(text, "s", 2).size(), 2u);
  EXPECT_EQ(io::parse_scenario(text, "s", 1).size(), 1u);
  EXPECT_EQ(io::parse_scenario(text, "s", 0).size(), 0u);
  EXPECT_THROW(io::parse_scenario(text, "s", 3), InputError);
  EXPECT_THROW(io::parse_scenario(text, "s"), InputError);
  EXPECT_THROW(io::parse_scenario("version 2\n", "s", 0), InputError);  // the version still counts
}

TEST(MovingAi, RejectsBadScenarios) {
  EXPECT_THROW(io::parse_scenario("", "s"), InputError);
  EXPECT_THROW(io::parse_scenario("version 2\n", "s"), InputError);
  EXPECT_THROW(io::parse_scenario("version 1\n0\tB.map\t3\t2\t0\t0\t2\n", "s"), InputError);
  EXPECT_THROW(io::parse_scenario("version 1\n0\tB.map\t3\t2\tx\t0\t2\t1\t1\n", "s"), InputError);
  const Grid g = io::parse_movingai_map("type octile\nheight 2\nwidth 3\nmap\n..@\n...\n", "B.map");
  const auto ok = io::parse_scenario("version 1\n0\tB.map\t3\t2\t0\t0\t2\t1\t1\n", "s");
  EXPECT_NO_THROW(io::validate_scenario(ok, g, "s", "dir/B.map"));
  EXPECT_THROW(io::validate_scenario(ok, g, "s", "C.map"), InputError);
  const auto blocked = io::parse_scenario("version 1\n0\tB.map\t3\t2\t2\t0\t2\t1\t1\n", "s");
  EXPECT_THROW(io::validate_scenario(blocked, g, "s", ""), InputError);
  const auto outside = io::parse_scenario("version 1\n0\tB.map\t3\t2\t0\t0\t3\t1\t1\n", "s");
  EXPECT_THROW(io::validate_scenario(outside, g, "s", ""), InputError);
}

}  // namespace
}  // namespace taut
