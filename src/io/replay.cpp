// replay.cpp: reading replay files (docs/dynamic.md, "Replay files").
#include "taut/io/replay.hpp"

#include <charconv>
#include <cmath>
#include <string_view>

#include "taut/errors.hpp"
#include "taut/io/input_file.hpp"

namespace taut::io {

namespace {

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
  return out;
}

}  // namespace

std::vector<ReplayStep> parse_replay(const std::string& text, const std::string& path, int width,
                                     int height) {
  std::vector<ReplayStep> steps;
  uint64_t cells_total = 0;
  double last_time = -INFINITY;
  int line_no = 0;
  size_t at = 0;
  while (at < text.size()) {
    size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + at, end - at);
    at = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (const size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    const std::vector<std::string_view> w = words(line);
    if (w.empty()) continue;
    const auto fail = [&](const std::string& problem) -> InputError {
      return InputError(path, line_no, problem);
    };
    const auto number = [&](std::string_view s, long long lo, long long hi,
                            const char* what) -> long long {
      long long v = 0;
      const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec != std::errc() || p != s.data() + s.size() || v < lo || v > hi)
        throw fail("expected " + std::string(what) + " from " + std::to_string(lo) + " to " +
                   std::to_string(hi) + ", found '" + std::string(s) + "'");
      return v;
    };
    const auto cell = [&](std::string_view s) -> Cell {
      const size_t comma = s.find(',');
      if (comma == std::string_view::npos)
        throw fail("expected a cell X,Y, found '" + std::string(s) + "'");
      return {int(number(s.substr(0, comma), 0, width - 1, "a column X")),
              int(number(s.substr(comma + 1), 0, height - 1, "a row Y"))};
    };
    ReplayStep step;
    step.line = line_no;
    {
      const std::string t(w[0]);
      char* stop = nullptr;
      step.time = std::strtod(t.c_str(), &stop);
      if (t.empty() || *stop != '\0' || !std::isfinite(step.time) || step.time < 0)
        throw fail("expected a time in seconds (>= 0) first, found '" + t + "'");
      if (step.time < last_time) throw fail("time " + t + " is before the previous line's");
      last_time = step.time;
    }
    if (w.size() < 2)
      throw fail(
          "expected a command after the time: block, free, block-rect, "
          "free-rect or query");
    const std::string_view cmd = w[1];
    if (cmd == "block" || cmd == "free") {
      step.kind = cmd == "block" ? ReplayStep::Kind::block : ReplayStep::Kind::free;
      if (w.size() < 3) throw fail("expected at least one cell X,Y after " + std::string(cmd));
      cells_total += w.size() - 2;
      if (cells_total > kMaxReplayCells)
        throw fail("more than " + std::to_string(kMaxReplayCells) + " cells in the file");
      for (size_t i = 2; i < w.size(); ++i) step.cells.push_back(cell(w[i]));
    } else if (cmd == "block-rect" || cmd == "free-rect") {
      step.kind = cmd == "block-rect" ? ReplayStep::Kind::block : ReplayStep::Kind::free;
      if (w.size() != 4)
        throw fail("expected two corner cells X0,Y0 X1,Y1 after " + std::string(cmd));
      const Cell a = cell(w[2]), b = cell(w[3]);
      if (a.x > b.x || a.y > b.y)
        throw fail("the first corner must be the top-left one (X0 <= X1, Y0 <= Y1)");
      cells_total += uint64_t(b.x - a.x + 1) * uint64_t(b.y - a.y + 1);
      if (cells_total > kMaxReplayCells)
        throw fail("more than " + std::to_string(kMaxReplayCells) + " cells in the file");
      for (int y = a.y; y <= b.y; ++y)
        for (int x = a.x; x <= b.x; ++x) step.cells.push_back({x, y});
    } else if (cmd == "query") {
      if (w.size() != 4 && w.size() != 5)
        throw fail("expected query START GOAL [K]: two cells X,Y and the paths wanted");
      step.start = cell(w[2]);
      step.goal = cell(w[3]);
      if (w.size() == 5) step.k = int(number(w[4], 1, 100000, "K"));
    } else {
      throw fail("unknown command '" + std::string(cmd) +
                 "' (expected block, free, block-rect, free-rect or query)");
    }
    steps.push_back(std::move(step));
  }
  return steps;
}

std::vector<ReplayStep> read_replay(const std::string& path, int width, int height) {
  return parse_replay(read_file_capped(path, kMaxReplayFileBytes, "a replay file"), path, width,
                      height);
}

}  // namespace taut::io
