// verify.cpp: the answer checker, written from MODEL.md with the geometry predicates only.
#include "taut/verify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "taut/geometry.hpp"
#include "taut/homotopy.hpp"
#include "taut/query.hpp"

namespace taut {

namespace {

// A doubled coordinate in map units: 12 -> "6", 13 -> "6.5".
std::string unit(int64_t v) {
  if ((v & 1) == 0) return std::to_string(v / 2);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", double(v) / 2);
  return buf;
}
// "(" + x + "," + y + ")" built by appending: GCC 12 warns (-Wrestrict, a false positive) on
// const char* + std::string&& once inlined.
std::string pair_text(const std::string& x, const std::string& y) {
  std::string s = "(";
  s += x;
  s += ',';
  s += y;
  s += ')';
  return s;
}
std::string pt(Point p) {
  return pair_text(unit(p.x), unit(p.y));
}
std::string cell(Cell c) {
  return pair_text(std::to_string(c.x), std::to_string(c.y));
}
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

double sum_of_segments(const std::vector<Point>& p) {
  double length = 0;
  for (size_t i = 0; i + 1 < p.size(); ++i) length += map_length(p[i], p[i + 1]);
  return length;
}

bool close(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max({1.0, a, b});
}

// Each segment is filed under every bucket (a square of
// `side` doubled units, half-open) that holds one of its points, so two segments that share a
// point share that point's bucket; only segments of one bucket are compared.
}  // namespace

std::vector<std::pair<size_t, size_t>> touching_segment_pairs(const std::vector<Point>& p,
                                                              size_t limit) {
  if (p.size() < 2 || limit == 0) return {};
  const size_t m = p.size() - 1;
  std::vector<std::pair<size_t, size_t>> found;
  auto keep = [&](size_t i, size_t j) {  // the `limit` smallest, sorted
    const std::pair<size_t, size_t> pair{i, j};
    if (found.size() == limit && !(pair < found.back())) return;
    const auto at = std::lower_bound(found.begin(), found.end(), pair);
    if (at != found.end() && *at == pair) return;  // met in another bucket already
    found.insert(at, pair);
    if (found.size() > limit) found.pop_back();
  };
  if (m < 64) {
    for (size_t i = 0; i + 1 < p.size(); ++i)
      for (size_t j = i + 2; j + 1 < p.size(); ++j)
        if (segments_touch(p[i], p[i + 1], p[j], p[j + 1])) keep(i, j);
    return found;
  }
  int64_t x_lo = p[0].x, x_hi = p[0].x, y_lo = p[0].y, y_hi = p[0].y;
  for (const Point& q : p) {
    x_lo = std::min(x_lo, q.x), x_hi = std::max(x_hi, q.x);
    y_lo = std::min(y_lo, q.y), y_hi = std::max(y_hi, q.y);
  }
  // About one bucket per segment.
  const double area = double(x_hi - x_lo + 1) * double(y_hi - y_lo + 1);
  const int64_t side = std::max<int64_t>(1, int64_t(std::ceil(std::sqrt(area / double(m)))));
  const int64_t cols = (x_hi - x_lo) / side + 1, rows = (y_hi - y_lo) / side + 1;
  // Calls f(bucket) for every bucket holding a point of segment k (some more, never fewer).
  auto for_buckets = [&](size_t k, auto&& f) {
    Point a = p[k] - Point{x_lo, y_lo}, b = p[k + 1] - Point{x_lo, y_lo};
    if (b.x < a.x) std::swap(a, b);
    const int64_t dx = b.x - a.x, dy = b.y - a.y;
    for (int64_t c = a.x / side; c <= b.x / side; ++c) {
      int64_t r0, r1;
      if (dx == 0) {
        r0 = std::min(a.y, b.y) / side, r1 = std::max(a.y, b.y) / side;
      } else {
        // y over the part of the segment in this column (x in [x0, x1]), exactly: y(x) =
        // (a.y dx + dy (x - a.x)) / dx; the closed upper end only adds buckets.
        const int64_t x0 = std::max(a.x, c * side), x1 = std::min(b.x, (c + 1) * side);
        const int64_t n0 = a.y * dx + dy * (x0 - a.x), n1 = a.y * dx + dy * (x1 - a.x);
        r0 = floor_div(std::min(n0, n1), dx * side), r1 = floor_div(std::max(n0, n1), dx * side);
      }
      r0 = std::max<int64_t>(r0, 0), r1 = std::min(r1, rows - 1);
      for (int64_t r = r0; r <= r1; ++r) f(size_t(r * cols + c));
    }
  };
  std::vector<uint32_t> start(size_t(cols * rows) + 1, 0);
  for (size_t k = 0; k < m; ++k) for_buckets(k, [&](size_t b) { ++start[b + 1]; });
  for (size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  std::vector<uint32_t> filed(start.back()), fill(start.begin(), start.end() - 1);
  for (size_t k = 0; k < m; ++k) for_buckets(k, [&](size_t b) { filed[fill[b]++] = uint32_t(k); });
  for (size_t b = 0; b + 1 < start.size(); ++b)
    for (uint32_t x = start[b]; x < start[b + 1]; ++x)
      for (uint32_t y = x + 1; y < start[b + 1]; ++y) {
        const size_t i = filed[x], j = filed[y];  // i < j: filed in order of k
        if (j >= i + 2 && segments_touch(p[i], p[i + 1], p[j], p[j + 1])) keep(i, j);
      }
  return found;
}

namespace {

// Thrown by Checker::fail when a path has had its share of problems; ends that path's check.
struct PathGivesUp {};

struct Checker {
  const Grid& grid;
  const LineOfSight& los;
  VerifyReport& report;
  std::string prefix;
  size_t found = 0;

  // A broken answer of a few kilobytes (a zigzag over two corners, say) has millions of
  // defects; listing them all would take gigabytes, so each path lists its first few.
  void fail(const std::string& what) {
    report.problems.push_back(prefix + what);
    if (++found == kMaxProblemsPerPath) {
      report.problems.push_back(prefix + "further problems of this path are not listed");
      throw PathGivesUp{};
    }
  }

  bool in_map(Point p) const {
    return p.x >= 0 && p.y >= 0 && p.x <= 2 * int64_t{grid.width()} &&
           p.y <= 2 * int64_t{grid.height()};
  }

  // Checks one path; returns true when its ends and points make its homotopy word meaningful.
  bool check(const Path& path, Point s, Point g) {
    const std::vector<Point>& p = path.points;
    if (p.size() < 2) {
      fail("has " + std::to_string(p.size()) + " point(s), at least 2 are needed");
      return false;
    }
    bool ends_ok = true;
    if (p.front() != s) {
      fail("starts at " + pt(p.front()) + ", not at the start centre " + pt(s));
      ends_ok = false;
    }
    if (p.back() != g) {
      fail("ends at " + pt(p.back()) + ", not at the goal centre " + pt(g));
      ends_ok = false;
    }
    bool points_ok = true;
    for (size_t i = 0; i < p.size(); ++i)
      if (!in_map(p[i])) {
        fail("point " + std::to_string(i) + " " + pt(p[i]) + " is outside the map");
        points_ok = false;
      }
    if (!points_ok) return false;

    const double length = sum_of_segments(p);
    if (!close(length, path.length))
      fail("stored length " + num(path.length) + " differs from the sum of its segments " +
           num(length));

    if (s == g) {
      if (p.size() != 2 || p[1] != s)
        fail("start equals goal: the only legal path is the two points [" + pt(s) + ", " + pt(s) +
             "]");
      return ends_ok;
    }

    for (size_t i = 0; i + 1 < p.size(); ++i)
      if (p[i] != p[i + 1] && !los.legal(p[i], p[i + 1]))
        fail("segment " + std::to_string(i) + " " + pt(p[i]) + "-" + pt(p[i + 1]) +
             " crosses a blocked cell or a pinch vertex");

    for (size_t i = 1; i + 1 < p.size(); ++i) {
      const Point v = p[i];
      const std::string at = "point " + std::to_string(i) + " " + pt(v);
      if ((v.x & 1) || (v.y & 1) || !grid.is_convex_corner(int(v.x / 2), int(v.y / 2))) {
        fail(at + " is not a convex corner");
        continue;
      }
      const Quadrant q = corner_quadrant(grid, int(v.x / 2), int(v.y / 2));
      if (p[i - 1] == v || p[i + 1] == v) continue;  // reported as a repeated point below
      if (!tangent_direction(q, p[i - 1] - v))
        fail(at + ": segment " + std::to_string(i - 1) + " is not tangent to the corner");
      if (!tangent_direction(q, p[i + 1] - v))
        fail(at + ": segment " + std::to_string(i) + " is not tangent to the corner");
      if (!taut_turn(p[i - 1], v, p[i + 1], q))
        fail(at + ": the turn is not taut (the corner's blocked cell is not inside it)");
    }

    std::vector<std::pair<Point, size_t>> sorted;
    for (size_t i = 0; i < p.size(); ++i) sorted.push_back({p[i], i});
    std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
      return a.first.x != b.first.x   ? a.first.x < b.first.x
             : a.first.y != b.first.y ? a.first.y < b.first.y
                                      : a.second < b.second;
    });
    for (size_t k = 1; k < sorted.size(); ++k)
      if (sorted[k].first == sorted[k - 1].first)
        fail("point " + std::to_string(sorted[k].second) + " " + pt(sorted[k].first) +
             " repeats point " + std::to_string(sorted[k - 1].second));

    for (const auto& [i, j] : touching_segment_pairs(p, kMaxProblemsPerPath))
      fail("segments " + std::to_string(i) + " " + pt(p[i]) + "-" + pt(p[i + 1]) + " and " +
           std::to_string(j) + " " + pt(p[j]) + "-" + pt(p[j + 1]) + " touch");
    return ends_ok;
  }
};

}  // namespace

VerifyReport verify_answer(const Grid& grid, Cell start, Cell goal,
                           const std::vector<Path>& paths) {
  VerifyReport report;
  for (const auto& [name, c] : {std::pair{"start", start}, std::pair{"goal", goal}}) {
    const std::string problem = query::end_problem(grid, c);
    if (!problem.empty())
      report.problems.push_back(std::string(name) + " " + cell(c) + " " + problem);
  }
  if (!report.ok()) return report;

  const LineOfSight los(grid);
  const Point s = centre_point(start), g = centre_point(goal);
  std::vector<bool> comparable(paths.size());
  for (size_t k = 0; k < paths.size(); ++k) {
    if (report.problems.size() >= kMaxProblems) {
      report.problems.push_back("further paths (" + std::to_string(k) + " to " +
                                std::to_string(paths.size() - 1) + ") are not checked");
      return report;
    }
    Checker checker{grid, los, report, "path " + std::to_string(k) + ": "};
    try {
      comparable[k] = checker.check(paths[k], s, g);
    } catch (const PathGivesUp&) {
      comparable[k] = false;
    }
  }

  for (size_t k = 1; k < paths.size(); ++k) {
    const double a = sum_of_segments(paths[k - 1].points), b = sum_of_segments(paths[k].points);
    if (b < a && !close(a, b))
      report.problems.push_back("path " + std::to_string(k) + " (length " + num(b) +
                                ") is shorter than path " + std::to_string(k - 1) + " (length " +
                                num(a) + "): paths must come in non-decreasing length");
  }

  if (paths.size() > 1) {
    const HomotopyWords words(grid);
    std::map<HomotopyWords::Word, size_t> seen;
    for (size_t k = 0; k < paths.size(); ++k) {
      if (!comparable[k]) continue;
      const auto [it, fresh] = seen.emplace(words.word(paths[k].points), k);
      if (!fresh)
        report.problems.push_back("path " + std::to_string(k) +
                                  " is in the same homotopy class as path " +
                                  std::to_string(it->second));
    }
  }
  if (report.problems.size() > kMaxProblems + 1) {
    const size_t more = report.problems.size() - kMaxProblems;
    report.problems.resize(kMaxProblems);
    report.problems.push_back(std::to_string(more) + " further problems are not listed");
  }
  return report;
}

}  // namespace taut
