// The query contract (taut/query.hpp): the text forms, the ends, every range and its message,
// as the program, the server and the Python module report them.
#include "taut/query.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

using namespace taut;

namespace {

// The message a check throws, or "" when it accepts.
template <class F>
std::string message_of(F&& check) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Query, CellsParseAsColumnRow) {
  const Cell c = query::parse_cell("3,17", "--start");
  EXPECT_EQ(c.x, 3);
  EXPECT_EQ(c.y, 17);
  EXPECT_EQ(query::parse_cell("32768,0", "--start").x, Grid::kMaxSide);
  for (const char* bad : {"", "3", "3,", ",3", "3;4", "-1,2", "3,4,5", "0x1,2", " 3,4", "3,4 ",
                          "+3,4", "32769,0", "1.5,2"})
    EXPECT_EQ(message_of([&] { query::parse_cell(bad, "--start"); }),
              std::string("--start: expected X,Y with whole numbers 0..32768 (column,row), "
                          "found '") +
                  bad + "'")
        << bad;
}

TEST(Query, RectanglesParseAndAreChecked) {
  const AvoidRect r = query::parse_rect("1,2,3,4", "--avoid");
  EXPECT_EQ(r.x0, 1);
  EXPECT_EQ(r.y0, 2);
  EXPECT_EQ(r.x1, 3);
  EXPECT_EQ(r.y1, 4);
  EXPECT_EQ(query::parse_rect("-5,-5,-1,0", "avoid").x0, -5);  // beyond the map: allowed
  EXPECT_EQ(message_of([] { query::parse_rect("1,2,3", "--avoid"); }),
            "--avoid: expected X0,Y0,X1,Y1 (four whole numbers), found '1,2,3'");
  EXPECT_EQ(message_of([] { query::parse_rect("1,2,3,4,5", "avoid"); }),
            "avoid: expected X0,Y0,X1,Y1 (four whole numbers), found '1,2,3,4,5'");
  EXPECT_EQ(message_of([] { query::parse_rect("5,5,4,6", "--avoid"); }),
            "--avoid 5,5,4,6: X0 must not exceed X1, nor Y0 exceed Y1");
  EXPECT_EQ(message_of([] { query::parse_rect("1,6,4,5", "--avoid"); }),
            "--avoid 1,6,4,5: X0 must not exceed X1, nor Y0 exceed Y1");
  EXPECT_EQ(message_of([] { query::check_rect(0.5, 1.0, 0.5, 1.0, "avoid[0]"); }), "");
}

TEST(Query, SearchKinds) {
  EXPECT_EQ(query::parse_search("best", "search"), SearchKind::best);
  EXPECT_EQ(query::parse_search("paper", "search"), SearchKind::paper);
  EXPECT_EQ(message_of([] { query::parse_search("Best", "search"); }),
            "search must be 'best' or 'paper', found 'Best'");
}

TEST(Query, EndsAreFreeCellsOfTheMap) {
  Grid g(7, 5);
  g.set_blocked(2, 2, true);
  EXPECT_EQ(query::end_problem(g, {0, 0}), "");
  EXPECT_EQ(query::end_problem(g, {6, 4}), "");
  EXPECT_EQ(query::end_problem(g, {7, 2}), "is outside the 7x5 map");
  EXPECT_EQ(query::end_problem(g, {-1, 0}), "is outside the 7x5 map");
  EXPECT_EQ(query::end_problem(g, {2, 2}), "is a blocked cell");
  EXPECT_EQ(message_of([&] {
              query::check_end(g, {2, 2}, "--start 2,2");
            }),
            "--start 2,2 is a blocked cell");
}

TEST(Query, RangesAndTheirMessages) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(query::check_k(1, "-k"), 1);
  EXPECT_EQ(message_of([] { query::check_k(0, "-k"); }), "-k must be at least 1, found 0");
  EXPECT_EQ(message_of([] { query::check_k(-4, "k"); }), "k must be at least 1, found -4");
  EXPECT_EQ(message_of([] { query::check_k(1LL << 40, "k"); }),
            "k must be at most 2147483647, found 1099511627776");

  EXPECT_EQ(query::check_time_limit(0, "--time-limit"), 0);
  EXPECT_EQ(query::check_time_limit(5.5, "--time-limit"), 5.5);
  EXPECT_EQ(message_of([] { query::check_time_limit(-5, "--time-limit"); }),
            "--time-limit must be 0 (none) or a positive number of ms, found -5");
  EXPECT_NE(message_of([&] { query::check_time_limit(nan, "time_limit_ms"); }), "");

  EXPECT_EQ(query::check_max_memory(0, "--max-memory"), 0u);
  EXPECT_EQ(query::check_max_memory(1LL << 24, "--max-memory"), size_t{1} << 24);
  EXPECT_EQ(message_of([] { query::check_max_memory(-1, "max_memory_mb"); }),
            "max_memory_mb must be 0 (none) to 16777216 MiB (16 TiB), found -1");
  EXPECT_NE(message_of([] { query::check_max_memory((1LL << 24) + 1, "max_memory_mb"); }), "");

  EXPECT_EQ(query::check_max_partial(0, "--max-partial"), 0u);
  EXPECT_EQ(message_of([] { query::check_max_partial(-3, "--max-partial"); }),
            "--max-partial must be 0 (none) or a positive number of partial paths, found -3");

  // A constraint given is on: 0 is refused (it would forbid every bend), 180 allows every taut
  // turn.
  EXPECT_EQ(query::check_max_turn(180, "--max-turn"), 180);
  EXPECT_EQ(query::check_max_turn(0.5, "--max-turn"), 0.5);
  for (const double bad : {0.0, -1.0, 180.5, nan})
    EXPECT_NE(message_of([&] { query::check_max_turn(bad, "--max-turn"); }), "") << bad;
  EXPECT_EQ(message_of([] { query::check_max_turn(0, "max_turn"); }),
            "max_turn must be in (0, 180] degrees, found 0");

  EXPECT_EQ(query::check_max_length_ratio(1, "--max-length-ratio"), 1);
  for (const double bad : {0.0, 0.9, -2.0, nan})
    EXPECT_NE(message_of([&] { query::check_max_length_ratio(bad, "r"); }), "") << bad;
  EXPECT_EQ(message_of([] { query::check_max_length_ratio(0.5, "max_length_ratio"); }),
            "max_length_ratio must be at least 1, found 0.5");
}

TEST(Query, AllClassesNeedABoundAndNoK) {
  EXPECT_TRUE(query::all_classes(false, 1.2));
  EXPECT_FALSE(query::all_classes(true, 1.2));
  EXPECT_FALSE(query::all_classes(false, 0));
}

TEST(Query, MinObstacleIsAnAreaRoundedUpToCells) {
  EXPECT_EQ(query::min_obstacle_cells(0, 1, "--min-obstacle"), 0u);
  EXPECT_EQ(query::min_obstacle_cells(2, 1, "--min-obstacle"), 2u);
  EXPECT_EQ(query::min_obstacle_cells(2.5, 1, "--min-obstacle"), 3u);
  // 0.01 m^2 at 0.05 m per cell: 4 cells, so obstacles of 1..3 cells are small.
  EXPECT_EQ(query::min_obstacle_cells(0.01, 0.05 * 0.05, "--min-obstacle"), 4u);
  EXPECT_EQ(query::min_obstacle_cells(1e300, 1, "--min-obstacle"), size_t{1} << 50);
  EXPECT_EQ(message_of([] { query::min_obstacle_cells(-1, 1, "--min-obstacle"); }),
            "--min-obstacle must be an area >= 0, found -1");
  EXPECT_NE(message_of(
                [] { query::min_obstacle_cells(std::numeric_limits<double>::infinity(), 1, "m"); }),
            "");
}

TEST(Query, ValidateMakesTheLibrarysChecks) {
  Grid g(7, 5);
  g.set_blocked(2, 2, true);
  QueryOptions o;
  EXPECT_EQ(message_of([&] { query::validate(g, {0, 0}, {6, 4}, o); }), "");
  EXPECT_EQ(message_of([&] {
              query::validate(g, {7, 2}, {6, 4}, o);
            }),
            "start (7,2) is outside the 7x5 map");
  EXPECT_EQ(message_of([&] {
              query::validate(g, {0, 0}, {2, 2}, o);
            }),
            "goal (2,2) is a blocked cell");
  o.k = 0;
  EXPECT_EQ(message_of([&] {
              query::validate(g, {0, 0}, {6, 4}, o);
            }),
            "k must be at least 1, found 0");
  o.unlimited_k = true;
  EXPECT_NE(message_of([&] {
              query::validate(g, {0, 0}, {6, 4}, o);
            }).find("length bound"),
            std::string::npos);
  o.constraints.max_length_ratio = 1.5;
  EXPECT_EQ(message_of([&] { query::validate(g, {0, 0}, {6, 4}, o); }), "");
  o.constraints.max_length_ratio = 0.5;
  EXPECT_NE(message_of([&] { query::validate(g, {0, 0}, {6, 4}, o); }), "");
  o.constraints.max_length_ratio = 0;
  o.unlimited_k = false;
  o.k = 1;
  o.constraints.avoid = {{3, 3, 2, 4}};
  EXPECT_NE(message_of([&] { query::validate(g, {0, 0}, {6, 4}, o); }), "");
}

TEST(Query, AsKeepsTheMessageInTheFrontEndsError) {
  struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  EXPECT_EQ(query::as<UsageError>([] { return query::check_k(3, "-k"); }), 3);
  try {
    query::as<UsageError>([] { return query::check_k(0, "-k"); });
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "-k must be at least 1, found 0");
  }
}
