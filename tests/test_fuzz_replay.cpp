// test_fuzz_replay.cpp: every fuzz target (fuzz/*.cpp, built into this test with its entry point
// renamed) run on its committed seed corpus (fuzz/corpus/NAME/) and on every input a fuzzing run
// found a bug with (tests/fuzz_regressions/NAME/), so that the bugs stay fixed without clang;
// and the bugs themselves, stated plainly.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "taut/errors.hpp"
#include "taut/io/json.hpp"
#include "taut/io/ros_map.hpp"

extern "C" {
int fuzz_map_input(const uint8_t*, size_t);
int fuzz_scenario_input(const uint8_t*, size_t);
int fuzz_graph_file_input(const uint8_t*, size_t);
int fuzz_answer_input(const uint8_t*, size_t);
int fuzz_ros_yaml_input(const uint8_t*, size_t);
int fuzz_image_input(const uint8_t*, size_t);
int fuzz_graph_diff_input(const uint8_t*, size_t);
int fuzz_graph_update_input(const uint8_t*, size_t);
int fuzz_server_input(const uint8_t*, size_t);
int fuzz_trajectory_input(const uint8_t*, size_t);
}

namespace taut {
namespace {

namespace fs = std::filesystem;
using Target = int (*)(const uint8_t*, size_t);

struct Case {
  const char* name;
  Target run;
};
const Case kTargets[] = {
    {"fuzz_map", fuzz_map_input},
    {"fuzz_scenario", fuzz_scenario_input},
    {"fuzz_graph_file", fuzz_graph_file_input},
    {"fuzz_server", fuzz_server_input},
    {"fuzz_answer", fuzz_answer_input},
    {"fuzz_ros_yaml", fuzz_ros_yaml_input},
    {"fuzz_image", fuzz_image_input},
    {"fuzz_graph_diff", fuzz_graph_diff_input},
    {"fuzz_graph_update", fuzz_graph_update_input},
    {"fuzz_trajectory", fuzz_trajectory_input},
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class FuzzReplay : public ::testing::TestWithParam<Case> {};

TEST_P(FuzzReplay, SeedsAndRegressions) {
  const Case c = GetParam();
  size_t inputs = 0;
  for (const fs::path& dir :
       {fs::path(TAUT_FUZZ_DIR) / "corpus" / c.name, fs::path(TAUT_FUZZ_REGRESSIONS) / c.name}) {
    if (!fs::exists(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string bytes = slurp(entry.path());
      EXPECT_NO_THROW(c.run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()))
          << entry.path();
      ++inputs;
    }
  }
  EXPECT_GT(inputs, 0u) << "no seed corpus for " << c.name;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, ::testing::ValuesIn(kTargets),
                         [](const auto& info) { return std::string(info.param.name); });

// The bugs fuzzing found, one test each.

// fuzz_answer: a number beyond double's range made nlohmann::json throw out_of_range, which the
// reader did not turn into an InputError (the CLI printed a message without the file name).
TEST(FuzzFound, AnswerNumberOverflowIsAnInputError) {
  try {
    io::parse_answer(R"({"map": {"width": 7, "height": 5}, "start": [1e999, 0]})", "a.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "a.json: malformed JSON: number overflow parsing '1e999'");
  }
}

// fuzz_ros_yaml: yaml-cpp quotes the offending character, which can be a newline or another
// control character, so the message spanned lines; InputError now escapes control characters.
TEST(FuzzFound, YamlErrorMessageStaysOneLine) {
  try {
    io::parse_ros_map_yaml("image: \"\\\x01\"\n", "m.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "m.yaml:1: YAML syntax error: unknown escape character: \\x01");
  }
  const std::string crash =
      slurp(fs::path(TAUT_FUZZ_REGRESSIONS) / "fuzz_ros_yaml" / "newline_in_message.yaml");
  try {
    io::parse_ros_map_yaml(crash, "m.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
  EXPECT_STREQ(InputError("f", 2, "a\tb\x7f").what(), "f:2: a\\x09b\\x7f");
}

}  // namespace
}  // namespace taut
