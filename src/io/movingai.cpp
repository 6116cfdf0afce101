// movingai.cpp: reading and writing MovingAI maps and scenario files.
#include "taut/io/movingai.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "taut/errors.hpp"
#include "taut/query.hpp"

namespace taut::io {

namespace {

// Splits text into lines without their end (LF or CRLF); a final line without newline counts.
class LineReader {
 public:
  explicit LineReader(std::string_view text, size_t pos = 0, int number = 0)
      : text_(text), pos_(pos), number_(number) {}
  size_t position() const { return std::min(pos_, text_.size()); }
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  int number() const { return number_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int number_ = 0;
};

std::string printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 32 && u < 127) {
      out += c;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    }
  }
  if (s.size() > 40) out += "...";
  return out;
}

bool parse_int(std::string_view s, long long& value) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), value);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// "key value" header line; returns the value.
std::string_view header_value(LineReader& lines, std::string_view key, const std::string& name) {
  std::string_view line;
  if (!lines.next(line))
    throw InputError(name, lines.number() + 1,
                     "unexpected end of file: expected '" + std::string(key) + " ...'");
  line = trim(line);
  if (line.substr(0, key.size()) != key ||
      (line.size() > key.size() && line[key.size()] != ' ' && line[key.size()] != '\t'))
    throw InputError(name, lines.number(),
                     "expected '" + std::string(key) + " ...', found '" + printable(line) + "'");
  return trim(line.substr(key.size()));
}

int dimension(LineReader& lines, std::string_view key, const std::string& name) {
  const std::string_view v = header_value(lines, key, name);
  long long value = 0;
  const bool digits = !v.empty() && v.find_first_not_of("0123456789", v[0] == '-') == v.npos &&
                      v.size() > size_t(v[0] == '-');
  if (!parse_int(v, value) && digits)  // too many digits for any integer type
    throw InputError(
        name, lines.number(),
        std::string(key) + " " + printable(v) + " is outside 1.." + std::to_string(Grid::kMaxSide));
  if (!parse_int(v, value))
    throw InputError(name, lines.number(),
                     std::string(key) + " must be a whole number, found '" + printable(v) + "'");
  if (value < 1 || value > Grid::kMaxSide)
    throw InputError(name, lines.number(),
                     std::string(key) + " " + std::to_string(value) + " is outside 1.." +
                         std::to_string(Grid::kMaxSide));
  return int(value);
}

}  // namespace

std::string read_file(const std::string& path) {
  return read_file_capped(path, kMaxInputFileBytes, "an input file");
}

MapHeader parse_movingai_header(std::string_view text, const std::string& name) {
  if (text.empty()) throw InputError(name, 0, "empty file: expected a MovingAI map");
  LineReader lines(text);
  const std::string_view type = header_value(lines, "type", name);
  if (type != "octile")
    throw InputError(name, lines.number(),
                     "map type must be 'octile', found '" + printable(type) + "'");
  MapHeader h;
  h.height = dimension(lines, "height", name);
  h.width = dimension(lines, "width", name);
  if (static_cast<long long>(h.width) * h.height > kMaxMapCells)
    throw InputError(name, lines.number(),
                     "map of " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                         " cells is larger than the limit of " + std::to_string(kMaxMapCells));
  std::string_view line;
  if (!lines.next(line))
    throw InputError(name, lines.number() + 1, "unexpected end of file: expected 'map'");
  if (trim(line) != "map")
    throw InputError(name, lines.number(),
                     "expected 'map' after the header, found '" + printable(line) + "'");
  h.rows_at = lines.position();
  h.lines = lines.number();
  return h;
}

uint64_t movingai_file_cap(const MapHeader& h) {
  // Every row with a CRLF end, and room for trailing blank lines.
  return h.rows_at + uint64_t(h.height) * (uint64_t(h.width) + 2) + kMapFileSlackBytes;
}

std::string read_movingai_text(const InputFile& file, std::string_view head) {
  const MapHeader h = parse_movingai_header(head, file.path());
  const uint64_t cap = movingai_file_cap(h);
  if (file.size() > cap)
    throw InputError(file.path(), 0,
                     "file is " + std::to_string(file.size()) + " bytes, more than a " +
                         std::to_string(h.width) + "x" + std::to_string(h.height) +
                         " map can hold (at most " + std::to_string(cap) + " bytes)");
  return file.size() == head.size() ? std::string(head) : file.read_all();
}

Grid parse_movingai_map(std::string_view text, const std::string& name) {
  const MapHeader h = parse_movingai_header(text, name);
  const int height = h.height, width = h.width;
  LineReader lines(text, h.rows_at, h.lines);
  std::string_view line;
  // Every row is checked before the grid is allocated, so a false header costs nothing.
  std::vector<std::string_view> rows;
  rows.reserve(std::min(height, 1 << 16));
  while (lines.next(line)) {
    if (int(rows.size()) == height) {
      if (trim(line).empty()) continue;  // trailing blank lines are harmless
      throw InputError(name, lines.number(),
                       "more rows than the declared height " + std::to_string(height));
    }
    if (int(line.size()) != width)
      throw InputError(name, lines.number(),
                       "row " + std::to_string(rows.size()) + " has " +
                           std::to_string(line.size()) + " characters, expected width " +
                           std::to_string(width));
    for (size_t x = 0; x < line.size(); ++x) {
      const char c = line[x];
      if (c != '.' && c != 'G' && c != 'S' && c != '@' && c != 'O' && c != 'T' && c != 'W')
        throw InputError(name, lines.number(),
                         "unknown map character '" + printable(std::string_view(&c, 1)) +
                             "' in column " + std::to_string(x) + " (expected one of .GS@OTW)");
    }
    rows.push_back(line);
  }
  if (int(rows.size()) != height)
    throw InputError(name, lines.number(),
                     "found " + std::to_string(rows.size()) + " rows, expected height " +
                         std::to_string(height));
  Grid grid(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const char c = rows[y][x];
      if (c == '@' || c == 'O' || c == 'T' || c == 'W') grid.set_blocked(x, y, true);
    }
  return grid;
}

Grid read_movingai_map(const std::string& path) {
  const InputFile file(path);
  return parse_movingai_map(read_movingai_text(file, file.read_prefix(kMapHeaderBytes)), path);
}

std::string format_movingai_map(const Grid& grid) {
  std::string out = "type octile\nheight " + std::to_string(grid.height()) + "\nwidth " +
                    std::to_string(grid.width()) + "\nmap\n";
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) out += grid.blocked(x, y) ? '@' : '.';
    out += '\n';
  }
  return out;
}

std::vector<ScenarioProblem> parse_scenario(std::string_view text, const std::string& name,
                                            size_t max_problems) {
  LineReader lines(text);
  std::string_view line;
  bool have_version = false;
  while (lines.next(line)) {
    if (trim(line).empty()) continue;
    const std::string_view t = trim(line);
    if (t.substr(0, 7) != "version")
      throw InputError(name, lines.number(), "expected 'version 1', found '" + printable(t) + "'");
    const std::string_view v = trim(t.substr(7));
    if (v != "1" && v != "1.0")
      throw InputError(name, lines.number(),
                       "unsupported scenario version '" + printable(v) + "', expected 1");
    have_version = true;
    break;
  }
  if (!have_version) throw InputError(name, 0, "empty file: expected 'version 1'");
  std::vector<ScenarioProblem> out;
  while (out.size() < max_problems && lines.next(line)) {
    if (trim(line).empty()) continue;
    std::vector<std::string_view> f;
    size_t pos = 0;
    while (true) {
      const size_t tab = line.find('\t', pos);
      f.push_back(trim(line.substr(pos, tab == std::string_view::npos ? line.npos : tab - pos)));
      if (tab == std::string_view::npos) break;
      pos = tab + 1;
    }
    if (f.size() == 1) {  // some files separate by spaces
      f.clear();
      std::string_view rest = trim(line);
      while (!rest.empty()) {
        const size_t sp = rest.find_first_of(" \t");
        f.push_back(rest.substr(0, sp));
        if (sp == std::string_view::npos) break;
        rest = trim(rest.substr(sp));
      }
    }
    if (f.size() != 9)
      throw InputError(name, lines.number(),
                       "expected 9 tab-separated fields (bucket map width height sx sy gx gy "
                       "length), found " +
                           std::to_string(f.size()));
    ScenarioProblem p;
    p.line = lines.number();
    long long v[7];
    const int idx[7] = {0, 2, 3, 4, 5, 6, 7};
    const char* names[7] = {"bucket",  "map width", "map height", "start x",
                            "start y", "goal x",    "goal y"};
    for (int k = 0; k < 7; ++k)
      if (!parse_int(f[idx[k]], v[k]) || v[k] < 0 || v[k] > Grid::kMaxSide)
        throw InputError(name, lines.number(),
                         std::string(names[k]) + " must be a whole number in 0.." +
                             std::to_string(Grid::kMaxSide) + ", found '" + printable(f[idx[k]]) +
                             "'");
    p.bucket = int(v[0]);
    std::string_view map = f[1];
    const size_t slash = map.find_last_of("/\\");
    if (slash != std::string_view::npos) map.remove_prefix(slash + 1);
    p.map = std::string(map);
    p.map_width = int(v[1]);
    p.map_height = int(v[2]);
    p.start = {int(v[3]), int(v[4])};
    p.goal = {int(v[5]), int(v[6])};
    const std::string len(f[8]);
    char* end = nullptr;
    p.optimal_length = std::strtod(len.c_str(), &end);
    if (len.empty() || *end != '\0' || !(p.optimal_length >= 0))
      throw InputError(
          name, lines.number(),
          "optimal length must be a non-negative number, found '" + printable(len) + "'");
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<ScenarioProblem> read_scenario(const std::string& path, size_t max_problems) {
  return parse_scenario(read_file_capped(path, kMaxScenarioFileBytes, "a scenario file"), path,
                        max_problems);
}

void validate_scenario(const std::vector<ScenarioProblem>& problems, const Grid& grid,
                       const std::string& scen_name, const std::string& map_name) {
  std::string bare = map_name;
  const size_t slash = bare.find_last_of("/\\");
  if (slash != std::string::npos) bare = bare.substr(slash + 1);
  for (const auto& p : problems) {
    if (!bare.empty() && p.map != bare)
      throw InputError(scen_name, p.line, "problem is for map '" + p.map + "', not '" + bare + "'");
    if (p.map_width != grid.width() || p.map_height != grid.height())
      throw InputError(scen_name, p.line,
                       "problem declares a " + std::to_string(p.map_width) + "x" +
                           std::to_string(p.map_height) + " map, the map is " +
                           std::to_string(grid.width()) + "x" + std::to_string(grid.height()));
    for (const bool is_start : {true, false}) {
      const Cell c = is_start ? p.start : p.goal;
      const std::string where = std::string(is_start ? "start" : "goal") + " (" +
                                std::to_string(c.x) + "," + std::to_string(c.y) + ")";
      const std::string problem = query::end_problem(grid, c);
      if (!problem.empty()) throw InputError(scen_name, p.line, where + " " + problem);
    }
  }
}

}  // namespace taut::io
