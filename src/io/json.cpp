// json.cpp: the answer and graph-summary JSON objects, a stable formatter, and the answer parser.
#include "taut/io/json.hpp"

#include <cmath>

#include "taut/errors.hpp"
#include "taut/io/input_file.hpp"
#include "taut/io/movingai.hpp"

namespace taut::io {

namespace {

// A doubled coordinate in map units: an integer for a corner, a number ending in .5 for a centre.
Json map_unit(int64_t doubled) {
  if (doubled % 2 == 0) return Json(doubled / 2);
  return Json(double(doubled) / 2.0);
}

double round_ms(double ms) {
  return std::round(ms * 1000.0) / 1000.0;
}

// Metres to the nanometre, so that printed coordinates stay short (0.975, not 0.97500000000001).
double round_m(double m) {
  return std::round(m * 1e9) / 1e9;
}

int depth(const Json& v) {
  if (!v.is_structured()) return 0;
  int d = 0;
  for (const auto& child : v) d = std::max(d, depth(child));
  return d + 1;
}

void format_into(const Json& v, int indent, std::string& out) {
  if (!v.is_structured() || v.empty()) {
    out += v.dump();
    return;
  }
  const bool object = v.is_object();
  // Short enough to read on one line: a path, a point, a flat summary (a whole answer is never
  // one line, even without paths).
  const int d = depth(v);
  if (d <= 3 && (indent > 0 || d <= 1)) {
    out += object ? '{' : '[';
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (!first) out += ", ";
      first = false;
      if (object) out += Json(it.key()).dump() + ": ";
      format_into(*it, indent, out);
    }
    out += object ? '}' : ']';
    return;
  }
  const std::string pad(size_t(indent) + 2, ' ');
  out += object ? "{\n" : "[\n";
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (!first) out += ",\n";
    first = false;
    out += pad;
    if (object) out += Json(it.key()).dump() + ": ";
    format_into(*it, indent + 2, out);
  }
  out += '\n';
  out += std::string(size_t(indent), ' ');
  out += object ? '}' : ']';
}

// ---- parsing ----

class Reader {
 public:
  explicit Reader(const std::string& name) : name_(name) {}

  [[noreturn]] void fail(const std::string& where, const std::string& problem) const {
    throw InputError(name_, 0, where + " " + problem);
  }

  const Json& field(const Json& obj, const std::string& where, const std::string& key) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(join(where, key), "is missing");
    return *it;
  }
  const Json* optional(const Json& obj, const std::string& key) const {
    const auto it = obj.find(key);
    return it == obj.end() || it->is_null() ? nullptr : &*it;
  }

  long long integer(const Json& v, const std::string& where, long long lo, long long hi) const {
    double d = 0;
    if (v.is_number_integer()) {
      d = double(v.get<long long>());
    } else if (v.is_number_unsigned()) {
      d = double(v.get<unsigned long long>());
    } else if (v.is_number_float()) {
      d = v.get<double>();
    } else {
      fail(where, "must be a whole number");
    }
    if (d != std::floor(d)) fail(where, "must be a whole number");
    if (d < double(lo) || d > double(hi))
      fail(where, "must be in " + std::to_string(lo) + ".." + std::to_string(hi));
    return (long long)d;
  }

  double number(const Json& v, const std::string& where) const {
    if (!v.is_number()) fail(where, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(where, "must be a finite number");
    return d;
  }

  std::string string(const Json& v, const std::string& where) const {
    if (!v.is_string()) fail(where, "must be a string");
    return v.get<std::string>();
  }

  Cell cell(const Json& v, const std::string& where) const {
    if (!v.is_array() || v.size() != 2) fail(where, "must be [x, y]");
    return {int(integer(v[0], where + "[0]", 0, Grid::kMaxSide)),
            int(integer(v[1], where + "[1]", 0, Grid::kMaxSide))};
  }

  // A waypoint in map units, to doubled coordinates: it must be a multiple of 0.5.
  Point waypoint(const Json& v, const std::string& where) const {
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
      fail(where, "must be [x, y]");
    int64_t c[2];
    for (int i = 0; i < 2; ++i) {
      const std::string w = where + "[" + std::to_string(i) + "]";
      const double d = number(v[i], w) * 2.0;
      if (d != std::floor(d)) fail(w, "must be a whole number or end in .5");
      if (std::fabs(d) > double(int64_t{1} << 20)) fail(w, "is far outside any map");
      c[i] = int64_t(d);
    }
    return {c[0], c[1]};
  }

  static std::string join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }

 private:
  const std::string& name_;
};

}  // namespace

Json answer_to_json(const AnswerInfo& info) {
  Json j;
  j["map"] = Json{{"file", info.map_file}, {"width", info.width}, {"height", info.height}};
  if (info.frame)
    j["frame"] = Json{
        {"resolution", info.frame->resolution},
        {"origin", Json::array({info.frame->origin_x, info.frame->origin_y, info.frame->yaw})}};
  j["start"] = Json::array({info.start.x, info.start.y});
  j["goal"] = Json::array({info.goal.x, info.goal.y});
  if (info.k > 0) {
    j["k"] = info.k;
  } else {
    j["k"] = nullptr;  // every class within a length bound
  }
  j["search"] = std::string(to_string(info.search));
  j["status"] = std::string(to_string(info.result.status));
  j["reachable"] = info.result.reachable;
  Json paths = Json::array();
  for (size_t r = 0; r < info.result.paths.size(); ++r) {
    const Path& p = info.result.paths[r];
    Json waypoints = Json::array();
    for (const Point& q : p.points)
      waypoints.push_back(Json::array({map_unit(q.x), map_unit(q.y)}));
    Json entry{{"rank", r}, {"length", p.length}};
    if (info.frame) entry["length_world"] = round_m(p.length * info.frame->resolution);
    if (info.words) entry["class"] = info.words->signature(p.points);
    entry["waypoints"] = std::move(waypoints);
    if (info.frame) {
      Json world = Json::array();
      for (const Point& q : p.points) {
        const WorldPoint w = info.frame->to_world(q.x / 2.0, q.y / 2.0);
        world.push_back(Json::array({round_m(w.x), round_m(w.y)}));
      }
      entry["waypoints_world"] = std::move(world);
    }
    paths.push_back(std::move(entry));
  }
  j["paths"] = std::move(paths);
  j["graph"] = Json{{"nodes", info.graph_nodes}, {"edges", info.graph_edges}};
  if (info.include_timing) {
    Json t;
    if (info.map_ms) t["map"] = round_ms(*info.map_ms);
    t["graph"] = round_ms(info.graph_ms);
    t["connect"] = round_ms(info.result.stats.connect_ms);
    t["search"] = round_ms(info.result.stats.search_ms);
    t["total"] = round_ms(info.total_ms);
    j["timing_ms"] = std::move(t);
  }
  // What the search held, which depends on the workspace's history (a server reuses them):
  // left out with the timings, so that the rest is byte-identical for the same query.
  if (info.include_timing)
    j["stats"] = Json{{"expansions", info.result.stats.expansions},
                      {"peak_partial_paths", info.result.stats.peak_partial_paths},
                      {"memory_bytes", info.result.stats.memory_bytes}};
  return j;
}

Json graph_to_json(const GraphInfo& info) {
  Json j;
  j["map"] = info.map_file;
  j["width"] = info.width;
  j["height"] = info.height;
  j["nodes"] = info.nodes;
  j["edges"] = info.edges;
  j["build_ms"] = round_ms(info.build_ms);
  j["loaded"] = info.loaded;
  j["file"] = info.file.empty() ? Json(nullptr) : Json(info.file);
  j["file_bytes"] = info.file_bytes;
  return j;
}

std::string format_json(const Json& value) {
  std::string out;
  format_into(value, 0, out);
  return out;
}

void check_json_depth(std::string_view text, const std::string& name, int max_depth) {
  int depth = 0, line = 1;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (in_string) {
      if (c == '\\')
        ++i;  // the escaped character cannot end the string
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth)
        throw InputError(
            name, line,
            "malformed JSON: nested deeper than " + std::to_string(max_depth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;  // unbalanced brackets are the parser's to report
    }
  }
}

ParsedAnswer parse_answer(std::string_view text, const std::string& name) {
  // nlohmann::json recurses on nested values (a deep value overflows the stack), so the depth is
  // checked first, in one pass without allocating.
  check_json_depth(text, name, kMaxJsonDepth);
  Json j;
  try {
    j = Json::parse(text.begin(), text.end());
  } catch (const std::bad_alloc&) {
    throw InputError(name, 0,
                     "out of memory parsing the JSON (" + std::to_string(text.size()) + " bytes)");
  } catch (const Json::parse_error& e) {
    // nlohmann's message starts with "[json.exception...] parse error at line L, column C: ".
    const std::string msg = e.what();
    int line = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) line += text[i] == '\n';
    size_t at = msg.find("column ");
    at = at == std::string::npos ? std::string::npos : msg.find(": ", at);
    throw InputError(name, line,
                     "malformed JSON: " + (at == std::string::npos ? msg : msg.substr(at + 2)));
  } catch (const Json::exception& e) {
    // Not a syntax error but a value the parser cannot hold, such as a number beyond double's
    // range ("[json.exception.out_of_range.406] number overflow parsing '1e999'").
    const std::string msg = e.what();
    const size_t at = msg.find("] ");
    throw InputError(name, 0,
                     "malformed JSON: " + (at == std::string::npos ? msg : msg.substr(at + 2)));
  }
  const Reader r(name);
  if (!j.is_object()) r.fail("the answer", "must be a JSON object");
  ParsedAnswer a;
  const Json& map = r.field(j, "", "map");
  if (!map.is_object()) r.fail("map", "must be an object {\"file\", \"width\", \"height\"}");
  if (const Json* f = r.optional(map, "file")) a.map_file = r.string(*f, "map.file");
  a.width = int(r.integer(r.field(map, "map", "width"), "map.width", 1, Grid::kMaxSide));
  a.height = int(r.integer(r.field(map, "map", "height"), "map.height", 1, Grid::kMaxSide));
  a.start = r.cell(r.field(j, "", "start"), "start");
  a.goal = r.cell(r.field(j, "", "goal"), "goal");
  if (const Json* k = r.optional(j, "k"); k && !k->is_null())
    a.k = int(r.integer(*k, "k", 1, 1 << 30));
  if (const Json* s = r.optional(j, "search")) a.search = r.string(*s, "search");
  if (const Json* s = r.optional(j, "status")) a.status = r.string(*s, "status");
  const Json& paths = r.field(j, "", "paths");
  if (!paths.is_array()) r.fail("paths", "must be an array");
  for (size_t i = 0; i < paths.size(); ++i) {
    const std::string where = "paths[" + std::to_string(i) + "]";
    const Json& p = paths[i];
    if (!p.is_object()) r.fail(where, "must be an object {\"rank\", \"length\", \"waypoints\"}");
    if (const Json* rank = r.optional(p, "rank")) {
      if (r.integer(*rank, where + ".rank", 0, 1LL << 40) != (long long)i)
        r.fail(where + ".rank", "must be " + std::to_string(i) + " (paths are listed by rank)");
    }
    Path path;
    path.length = r.number(r.field(p, where, "length"), where + ".length");
    const Json& w = r.field(p, where, "waypoints");
    if (!w.is_array()) r.fail(where + ".waypoints", "must be an array of [x, y]");
    if (w.size() < 2) r.fail(where + ".waypoints", "must hold at least the start and the goal");
    path.points.reserve(w.size());
    for (size_t q = 0; q < w.size(); ++q)
      path.points.push_back(r.waypoint(w[q], where + ".waypoints[" + std::to_string(q) + "]"));
    a.paths.push_back(std::move(path));
  }
  return a;
}

ParsedAnswer read_answer(const std::string& path) {
  return parse_answer(read_file_capped(path, kMaxAnswerFileBytes, "an answer JSON"), path);
}

}  // namespace taut::io
