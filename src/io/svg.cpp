// svg.cpp: draws a map, its paths and their ends as an SVG document.
#include "taut/io/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string_view>

namespace taut::io {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Appends pieces one by one (cheaper than a chain of temporaries in the per-cell loops).
void append(std::string& out, std::initializer_list<std::string_view> pieces) {
  for (const std::string_view p : pieces) out += p;
}

std::string points_attr(const Path& p) {
  std::string out;
  for (const Point& q : p.points) {
    if (!out.empty()) out += ' ';
    out += num(double(q.x) / 2) + "," + num(double(q.y) / 2);
  }
  return out;
}

}  // namespace

std::string xml_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string path_colour(size_t rank) {
  if (rank == 0) return "#d62728";
  // Golden-angle steps keep consecutive ranks far apart; hues near rank 0's red are skipped.
  double hue = std::fmod(200.0 + double(rank - 1) * 137.508, 360.0);
  if (hue > 340 || hue < 20) hue = std::fmod(hue + 40.0, 360.0);
  char buf[48];
  std::snprintf(buf, sizeof buf, "hsl(%.0f,70%%,%d%%)", hue, rank % 2 ? 38 : 48);
  return buf;
}

CellBox svg_crop_box(const Grid& as_read, const Grid* unknown, Cell start, Cell goal,
                     const std::vector<Path>& paths, const std::vector<AvoidRect>& avoid,
                     int margin) {
  const int w = as_read.width(), h = as_read.height();
  const bool has_unknown = unknown && unknown->width() == w && unknown->height() == h;
  int x0 = w, y0 = h, x1 = -1, y1 = -1;
  auto take = [&](int xa, int ya, int xb, int yb) {
    x0 = std::min(x0, xa);
    y0 = std::min(y0, ya);
    x1 = std::max(x1, xb);
    y1 = std::max(y1, yb);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (!as_read.blocked(x, y) && !(has_unknown && unknown->blocked(x, y))) take(x, y, x, y);
  if (x1 < 0) return {0, 0, w - 1, h - 1};
  take(start.x, start.y, start.x, start.y);
  take(goal.x, goal.y, goal.x, goal.y);
  for (const Path& p : paths)
    for (const Point& q : p.points) {
      // A corner (even doubled coordinate) touches the cells on both sides.
      const int cx = int(q.x / 2), cy = int(q.y / 2);
      take(cx - (q.x % 2 == 0), cy - (q.y % 2 == 0), cx, cy);
    }
  for (const AvoidRect& r : avoid) take(r.x0, r.y0, r.x1, r.y1);
  const int m = std::max(0, margin);
  return {std::clamp(x0 - m, 0, w - 1), std::clamp(y0 - m, 0, h - 1), std::clamp(x1 + m, 0, w - 1),
          std::clamp(y1 + m, 0, h - 1)};
}

namespace {

// A round length for a scale bar: 1, 2 or 5 times a power of ten, at most `at_most`.
double nice_length(double at_most) {
  if (!(at_most > 0)) return 0;
  const double p = std::pow(10.0, std::floor(std::log10(at_most)));
  for (const double f : {5.0, 2.0, 1.0})
    if (f * p <= at_most) return f * p;
  return p;
}

// The kinds of cells the picture tells apart.
enum CellKind { kFree, kObstacle, kUnknownBlocked, kInflated, kUnknownFree, kKinds };

struct KindStyle {
  const char* colour;
  const char* label;
};
constexpr KindStyle kKindStyles[kKinds] = {
    {"#f7f7f2", "free"},
    {"#3a3a3a", "occupied"},
    {"#8a8a9e", "unknown (blocked)"},
    {"#f2b880", "inflated (clearance)"},
    {"#dcdce6", "unknown (free)"},
};

}  // namespace

std::string answer_to_svg(const Grid& grid, Cell start, Cell goal, const std::vector<Path>& paths,
                          const SvgOptions& options) {
  const int w = grid.width(), h = grid.height();
  const CellBox box = options.crop.empty() ? CellBox{0, 0, w - 1, h - 1} : options.crop;
  const int bw = box.x1 - box.x0 + 1, bh = box.y1 - box.y0 + 1;
  const bool world = options.frame.has_value();
  const double res = world ? options.frame->resolution : 1;
  const Grid* as_read =
      options.as_read && options.as_read->width() == w && options.as_read->height() == h
          ? options.as_read
          : nullptr;
  const Grid* unknown =
      options.unknown && options.unknown->width() == w && options.unknown->height() == h
          ? options.unknown
          : nullptr;
  auto kind = [&](int x, int y) {
    const bool blocked = grid.blocked(x, y);
    const bool unk = unknown && unknown->blocked(x, y);
    if (!blocked) return unk ? kUnknownFree : kFree;
    if (as_read && !as_read->blocked(x, y)) return kInflated;
    return unk ? kUnknownBlocked : kObstacle;
  };

  // Pixels per map unit: big maps fit in about 900 px, tiny ones are not drawn microscopically.
  const double s = std::clamp(900.0 / std::max(bw, bh), 1.0, 40.0);
  const double margin = 10, legend_w = 250, line_h = 18;
  const double map_w = bw * s, map_h = bh * s;
  const double scale_h = world ? 34 : 0;  // the scale bar under the map
  const size_t listed = std::min(paths.size(), size_t(std::max(0, options.legend_entries)));

  // Cells by kind, one sub-path per horizontal run of a kind; which kinds occur.
  std::string runs[kKinds];
  bool present[kKinds] = {};
  for (int y = box.y0; y <= box.y1; ++y)
    for (int x = box.x0; x <= box.x1;) {
      const CellKind k = kind(x, y);
      int e = x + 1;
      while (e <= box.x1 && kind(e, y) == k) ++e;
      if (k != kFree) {
        present[k] = true;
        append(runs[k], {"M", std::to_string(x), " ", std::to_string(y), "h", std::to_string(e - x),
                         "v1h-", std::to_string(e - x), "z"});
      }
      x = e;
    }
  const int kinds_shown = present[kObstacle] + present[kUnknownBlocked] + present[kInflated] +
                          present[kUnknownFree] + !options.avoid.empty();
  const size_t legend_lines =
      4 + listed + (paths.size() > listed ? 1 : 0) + 1 + (kinds_shown > 0 ? kinds_shown + 1 : 0);
  const double total_w = 2 * margin + map_w + 16 + legend_w;
  const double total_h = 2 * margin + std::max(map_h + scale_h, legend_lines * line_h + 10);
  const auto px = [s](double pixels) { return num(pixels / s); };  // a pixel size in map units

  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(total_w) + "\" height=\"" +
         num(total_h) + "\" viewBox=\"0 0 " + num(total_w) + " " + num(total_h) +
         "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  out += "<defs><clipPath id=\"map-area\"><rect x=\"" + std::to_string(box.x0) + "\" y=\"" +
         std::to_string(box.y0) + "\" width=\"" + std::to_string(bw) + "\" height=\"" +
         std::to_string(bh) + "\"/></clipPath></defs>\n";
  // Map units inside: x the column, y the row (row 0 on top), as the answer's waypoints.
  out += "<g transform=\"translate(" + num(margin - box.x0 * s) + "," + num(margin - box.y0 * s) +
         ") scale(" + num(s) + ")\">\n";
  out += "<rect x=\"" + std::to_string(box.x0) + "\" y=\"" + std::to_string(box.y0) +
         "\" width=\"" + std::to_string(bw) + "\" height=\"" + std::to_string(bh) + "\" fill=\"" +
         kKindStyles[kFree].colour + "\" stroke=\"#888888\" stroke-width=\"" + px(1) + "\"/>\n";
  out += "<g clip-path=\"url(#map-area)\">\n";
  for (const CellKind k : {kUnknownFree, kInflated, kUnknownBlocked, kObstacle})
    if (present[k])
      out += std::string("<path class=\"cells-") +
             (k == kObstacle         ? "occupied"
              : k == kUnknownBlocked ? "unknown"
              : k == kInflated       ? "inflated"
                                     : "unknown-free") +
             "\" fill=\"" + kKindStyles[k].colour + "\" shape-rendering=\"crispEdges\" d=\"" +
             runs[k] + "\"/>\n";

  if (options.graph) {
    const TangentGraph& g = *options.graph;
    out += "<path fill=\"none\" stroke=\"#b0b0b0\" stroke-width=\"" + px(0.6) + "\" d=\"";
    for (NodeId u = 0; u < g.node_count(); ++u)
      for (const NodeId v : g.neighbours(u))
        if (u < v)
          append(out, {"M", std::to_string(g.node(u).vx), " ", std::to_string(g.node(u).vy), "L",
                       std::to_string(g.node(v).vx), " ", std::to_string(g.node(v).vy)});
    out += "\"/>\n";
  }

  // Keep-out rectangles: the cells' union, red and dashed.
  for (const AvoidRect& r : options.avoid)
    out += "<rect class=\"avoid\" x=\"" + std::to_string(r.x0) + "\" y=\"" + std::to_string(r.y0) +
           "\" width=\"" + std::to_string(int64_t{r.x1} - r.x0 + 1) + "\" height=\"" +
           std::to_string(int64_t{r.y1} - r.y0 + 1) +
           "\" fill=\"#e03030\" fill-opacity=\"0.12\" stroke=\"#c00000\" stroke-width=\"" +
           px(1.5) + "\" stroke-dasharray=\"" + px(5) + " " + px(3) + "\"/>\n";

  auto length_text = [&](double cells) {
    char buf[64];
    if (world)
      std::snprintf(buf, sizeof buf, "%.3f m", cells * res);
    else
      std::snprintf(buf, sizeof buf, "%.3f", cells);
    return std::string(buf);
  };
  auto tooltip = [&](size_t r) {
    std::string t = "rank " + std::to_string(r) + ", length " + length_text(paths[r].length);
    if (world) t += " (" + num(paths[r].length) + " cells)";
    return t;
  };

  // Paths: the longest first so the shortest ends on top; rank 0 over a white halo.
  out += "<g fill=\"none\" stroke-linejoin=\"round\" stroke-linecap=\"round\">\n";
  for (size_t r = paths.size(); r-- > 0;) {
    const std::string pts = points_attr(paths[r]);
    if (r == 0) {
      out +=
          "<polyline stroke=\"#ffffff\" stroke-width=\"" + px(7) + "\" points=\"" + pts + "\"/>\n";
      out += "<polyline stroke=\"" + path_colour(0) + "\" stroke-width=\"" + px(3.5) +
             "\" points=\"" + pts + "\"><title>" + tooltip(0) + "</title></polyline>\n";
    } else {
      out += "<polyline stroke=\"" + path_colour(r) + "\" stroke-opacity=\"0.85\" stroke-width=\"" +
             px(1.8) + "\" points=\"" + pts + "\"><title>" + tooltip(r) + "</title></polyline>\n";
    }
  }
  out += "</g>\n</g>\n";

  // Start: a green disc; goal: a blue diamond; both outlined in black over a white ring so they
  // stand out on the map and on any path colour.
  const double sx = start.x + 0.5, sy = start.y + 0.5, gx = goal.x + 0.5, gy = goal.y + 0.5;
  const double rad = 7 / s, dia = 9 / s;
  const std::string ring = "\" stroke=\"#ffffff\" stroke-width=\"" + px(5) + "\"/>\n";
  const std::string edge = "\" stroke=\"#000000\" stroke-width=\"" + px(1.5) + "\"/>\n";
  const std::string disc =
      "<circle cx=\"" + num(sx) + "\" cy=\"" + num(sy) + "\" r=\"" + num(rad) + "\" fill=\"#2ca02c";
  const std::string diamond = "<path d=\"M" + num(gx) + " " + num(gy - dia) + "L" + num(gx + dia) +
                              " " + num(gy) + "L" + num(gx) + " " + num(gy + dia) + "L" +
                              num(gx - dia) + " " + num(gy) + "Z\" fill=\"#1f4fd6";
  out += disc + ring + disc + edge + diamond + ring + diamond + edge;
  out += "</g>\n";

  // Scale bar in metres, under the map's left edge.
  if (world) {
    const double metres = nice_length(bw * res / 4);
    const double len_px = metres / res * s;
    const double bx = margin, by = margin + map_h + 14;
    out += "<g class=\"scale-bar\">\n<path d=\"M" + num(bx) + " " + num(by - 5) + "v5h" +
           num(len_px) + "v-5\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1.5\"/>\n";
    out += "<text x=\"" + num(bx + len_px + 6) + "\" y=\"" + num(by + 1) + "\">" + num(metres) +
           " m</text>\n</g>\n";
  }

  // Legend.
  const double lx = margin + map_w + 16;
  double ly = margin + 14;
  out += "<g>\n";
  auto text = [&](double x, const std::string& t, const std::string& extra = "") {
    out += "<text x=\"" + num(x) + "\" y=\"" + num(ly) + "\"" + extra + ">" + xml_escape(t) +
           "</text>\n";
  };
  auto end_text = [&](const char* what, Cell c) {
    std::string t =
        std::string(what) + " (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
    if (world) {
      const WorldPoint p = options.frame->cell_centre(c);
      char buf[64];
      std::snprintf(buf, sizeof buf, " = (%.3f, %.3f) m", p.x, p.y);
      t += buf;
    }
    return t;
  };
  if (!options.title.empty()) text(lx, options.title, " font-weight=\"bold\"");
  ly += line_h;
  out += "<circle cx=\"" + num(lx + 9) + "\" cy=\"" + num(ly - 4) +
         "\" r=\"5\" fill=\"#2ca02c\" stroke=\"#000000\"/>\n";
  text(lx + 24, end_text("start", start));
  ly += line_h;
  out += "<path d=\"M" + num(lx + 9) + " " + num(ly - 10) +
         "l6 6l-6 6l-6 -6z\" fill=\"#1f4fd6\" stroke=\"#000000\"/>\n";
  text(lx + 24, end_text("goal", goal));
  ly += line_h;
  text(lx, std::to_string(paths.size()) + (paths.size() == 1 ? " path" : " paths") +
               (paths.empty() ? ""
                : world       ? ", rank: length in metres"
                              : ", rank: length"));
  for (size_t r = 0; r < listed; ++r) {
    ly += line_h;
    out += "<line x1=\"" + num(lx) + "\" y1=\"" + num(ly - 4) + "\" x2=\"" + num(lx + 18) +
           "\" y2=\"" + num(ly - 4) + "\" stroke=\"" + path_colour(r) + "\" stroke-width=\"" +
           (r == 0 ? "4" : "2.5") + "\"/>\n";
    text(lx + 24, std::to_string(r) + ": " + length_text(paths[r].length),
         r == 0 ? " font-weight=\"bold\"" : "");
  }
  if (paths.size() > listed) {
    ly += line_h;
    text(lx + 24, "... " + std::to_string(paths.size() - listed) + " more, up to " +
                      length_text(paths.back().length));
  }
  // The kinds of cells drawn, and the keep-out rectangles.
  if (kinds_shown > 0) {
    ly += line_h;
    for (const CellKind k : {kObstacle, kUnknownBlocked, kInflated, kUnknownFree}) {
      if (!present[k]) continue;
      ly += line_h;
      out += "<rect x=\"" + num(lx + 3) + "\" y=\"" + num(ly - 11) +
             "\" width=\"12\" height=\"12\" fill=\"" + kKindStyles[k].colour +
             "\" stroke=\"#888888\"/>\n";
      text(lx + 24, kKindStyles[k].label);
    }
    if (!options.avoid.empty()) {
      ly += line_h;
      out += "<rect x=\"" + num(lx + 3) + "\" y=\"" + num(ly - 11) +
             "\" width=\"12\" height=\"12\" fill=\"#e03030\" fill-opacity=\"0.12\" "
             "stroke=\"#c00000\" stroke-dasharray=\"3 2\"/>\n";
      text(lx + 24, "keep-out (--avoid)");
    }
  }
  out += "</g>\n</svg>\n";
  return out;
}

}  // namespace taut::io
