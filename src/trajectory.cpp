// trajectory.cpp: taut paths turned into smooth curves with clearance (docs/trajectories.md).
//
// Construction (floating point, map units): every bend of the taut path becomes a circle of
// radius rho = max(RHO, R') around the bend's corner (R' = R plus a small margin for the chords
// and the rounding of the samples), pushed towards the obstacle so that it passes the corner at
// exactly R'; consecutive circles (the start and the goal are circles of radius 0) are joined by
// their common tangents. A corner that the taut path passes without touching but that a
// tangent comes within R' of becomes a circle too (kept on the side of the taut path's segment it
// lies on), and a circle whose arc would turn backwards is dropped; the curve is rebuilt until
// neither happens. A failed clearance check rounds the offending cell's nearest convex corner
// and tries again, a few times.
//
// Checks (exact, integers): the samples are rounded to multiples of 2^-20 cells, and the
// polyline through them is checked against every occupied cell square near it and the map's
// outside, and its crossing word against the taut path's (HomotopyWords::word_scaled).
#include "taut/trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "parallel.hpp"
#include "taut/geometry.hpp"

namespace taut {

const char* to_string(TrajectoryIssue issue) {
  switch (issue) {
    case TrajectoryIssue::none:
      return "none";
    case TrajectoryIssue::start_too_close:
      return "start_too_close";
    case TrajectoryIssue::goal_too_close:
      return "goal_too_close";
    case TrajectoryIssue::turn_too_tight:
      return "turn_too_tight";
    case TrajectoryIssue::gap_too_narrow:
      return "gap_too_narrow";
    case TrajectoryIssue::class_changed:
      return "class_changed";
  }
  return "unknown";
}

void validate(const TrajectoryOptions& o) {
  auto bad = [](const char* what, double v, const char* range) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "trajectory %s must be %s, found %g", what, range, v);
    throw std::invalid_argument(buf);
  };
  if (!(o.clearance >= 0 && o.clearance <= TrajectoryOptions::kMaxClearance))
    bad("clearance", o.clearance, "in [0, 1024] cells");
  if (!(o.min_turn_radius >= 0 && o.min_turn_radius <= TrajectoryOptions::kMaxTurnRadius))
    bad("minimum turn radius", o.min_turn_radius, "in [0, 65536] cells");
  if (!(o.sample_spacing >= 1.0 / 1024 && o.sample_spacing <= TrajectoryOptions::kMaxSpacing))
    bad("sample spacing", o.sample_spacing, "in [1/1024, 16] cells");
  if (!(o.max_speed >= 0 && std::isfinite(o.max_speed)))
    bad("maximum speed", o.max_speed, "a finite number >= 0");
  if (!(o.max_accel >= 0 && std::isfinite(o.max_accel)))
    bad("maximum acceleration", o.max_accel, "a finite number >= 0");
  if (o.max_accel > 0 && o.max_speed == 0)
    throw std::invalid_argument("a trajectory maximum acceleration needs a maximum speed");
}

namespace {

constexpr int64_t kFine = int64_t{1} << 20;      // fine units per cell
constexpr int64_t kFinePerDoubled = kFine / 2;   // doubled coordinates to fine units
constexpr size_t kMaxSamples = size_t{1} << 22;  // per trajectory
constexpr double kPi = std::numbers::pi;

using Wide = __int128;

struct Vec {
  double x = 0, y = 0;
};
Vec operator+(Vec a, Vec b) {
  return {a.x + b.x, a.y + b.y};
}
Vec operator-(Vec a, Vec b) {
  return {a.x - b.x, a.y - b.y};
}
Vec operator*(double k, Vec a) {
  return {k * a.x, k * a.y};
}
double dotv(Vec a, Vec b) {
  return a.x * b.x + a.y * b.y;
}
double crossv(Vec a, Vec b) {
  return a.x * b.y - a.y * b.x;
}
double norm(Vec a) {
  return std::sqrt(a.x * a.x + a.y * a.y);
}
Vec unit(Vec a) {
  const double n = norm(a);
  return n > 0 ? (1 / n) * a : Vec{1, 0};
}
// Turned a quarter towards positive cross products.
Vec left(Vec a) {
  return {-a.y, a.x};
}
Vec rotate(Vec a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}
Vec map_units(Point doubled) {
  return {doubled.x / 2.0, doubled.y / 2.0};
}

double segment_distance(Vec w, Vec p, Vec q) {
  const Vec d = q - p;
  const double len2 = dotv(d, d);
  double u = len2 > 0 ? dotv(w - p, d) / len2 : 0;
  u = std::clamp(u, 0.0, 1.0);
  return norm(w - (p + u * d));
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string where(Vec p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", p.x, p.y);
  return buf;
}

// ---- exact clearance of a segment in fine units (cells * 2^20) ----

// The closed segment ab keeps at least sqrt(r2) from the closed square [x0, x1] x [y0, y1].
// The distance between a segment and a convex polygon that it does not meet is attained at a
// vertex of one of them: an end of the segment, or a corner of the square.
bool segment_clear_of_square(Point a, Point b, int64_t x0, int64_t y0, int64_t x1, int64_t y1,
                             Wide r2) {
  const Point corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  const Point d = b - a;
  if (std::max(a.x, b.x) >= x0 && std::min(a.x, b.x) <= x1 && std::max(a.y, b.y) >= y0 &&
      std::min(a.y, b.y) <= y1) {
    // The boxes overlap: the segment meets the square unless all corners are strictly on one
    // side of its line.
    int pos = 0, neg = 0;
    for (const Point& c : corners) {
      const Wide s = Wide(d.x) * (c.y - a.y) - Wide(d.y) * (c.x - a.x);
      pos += s > 0;
      neg += s < 0;
    }
    if (pos != 4 && neg != 4) return false;
  }
  for (const Point& e : {a, b}) {
    const Wide dx = std::max<int64_t>({x0 - e.x, 0, e.x - x1});
    const Wide dy = std::max<int64_t>({y0 - e.y, 0, e.y - y1});
    if (dx * dx + dy * dy < r2) return false;
  }
  const Wide len2 = Wide(d.x) * d.x + Wide(d.y) * d.y;
  if (len2 == 0) return true;
  for (const Point& c : corners) {
    const Point w = c - a;
    const Wide t = Wide(w.x) * d.x + Wide(w.y) * d.y;
    if (t <= 0 || t >= len2) continue;  // nearest to an end: covered above
    const Wide cr = Wide(d.x) * w.y - Wide(d.y) * w.x;
    if (cr * cr < r2 * len2) return false;
  }
  return true;
}

struct Bend {
  Vec v;         // the corner, map units
  int side = 0;  // +1: the curve turns towards positive cross products around it
  bool inserted = false;
  Vec push;  // added to the circle centre's direction from the corner (see assemble)
};

struct Piece {
  Vec p;               // start point
  Vec t;               // unit heading at the start
  double heading = 0;  // its angle
  double len = 0;      // arc length
  double curvature = 0;
  Vec c;         // arc centre
  double r = 0;  // arc radius (0: a straight piece)
  int side = 0;
};

}  // namespace

// The construction of one trajectory (a friend of TrajectoryPlanner: it reads the rings).
struct TrajectoryBuilder {
  TrajectoryBuilder(const TrajectoryPlanner& p, const TrajectoryOptions& options)
      : planner(p), o(options) {}
  const TrajectoryPlanner& planner;
  const TrajectoryOptions& o;
  double R = 0, Rp = 0, rho = 0;
  Vec S, G;
  std::vector<Bend> bends;
  std::vector<Piece> pieces;
  std::vector<Vec> banned;  // corners dropped for turning backwards: not inserted again
  // Straight pieces found clear in an earlier round (start and end, bit for bit): a rebuild
  // that leaves a piece where it was need not scan it again.
  std::vector<std::array<double, 4>> clear_lines;
  std::string detail;
  size_t failed_link = SIZE_MAX;  // the tangent that did not exist, after a turn_too_tight

  // Circles of the current bends and their common tangents into `pieces`; a bend whose arc
  // would turn backwards is reported in `backwards`.
  TrajectoryIssue assemble(size_t& backwards) {
    backwards = SIZE_MAX;
    const size_t m = bends.size();
    std::vector<Vec> centre(m + 2);
    std::vector<double> radius(m + 2, 0);
    std::vector<int> side(m + 2, 0);
    centre[0] = S;
    centre[m + 1] = G;
    auto vertex = [&](size_t j) { return j == 0 ? S : j == m + 1 ? G : bends[j - 1].v; };
    for (size_t j = 1; j <= m; ++j) {
      const Bend& b = bends[j - 1];
      Vec into;  // from the corner towards the obstacle side of the curve
      if (b.inserted) {
        into = double(b.side) * left(unit(vertex(j + 1) - vertex(j - 1)));
      } else {
        const Vec sum = unit(vertex(j - 1) - b.v) + unit(vertex(j + 1) - b.v);
        into = norm(sum) > 1e-12 ? unit(sum)
                                 : double(b.side) * left(unit(vertex(j + 1) - vertex(j - 1)));
      }
      // Any centre within rho - R' of the corner keeps the whole circle R' from it: pushed
      // (away from a neighbour whose circle it would otherwise overlap), it moves off the
      // bisector.
      centre[j] = b.v + (rho - Rp) * unit(into + b.push);
      radius[j] = rho;
      side[j] = b.side;
    }
    // Tangent j joins circle j to circle j + 1.
    std::vector<Vec> dir(m + 1), from(m + 1), to(m + 1);
    std::vector<double> len(m + 1);
    for (size_t j = 0; j <= m; ++j) {
      const Vec D = centre[j + 1] - centre[j];
      const double k = side[j + 1] * radius[j + 1] - side[j] * radius[j];
      const double D2 = dotv(D, D);
      if (!(D2 > k * k * (1 + 1e-12))) {
        failed_link = j;
        // With circles of radius R' around the corners themselves, a missing tangent means
        // two corners on opposite sides of the path closer than 2 R': a gap.
        const bool gap = rho <= Rp;
        if (j == 0)
          detail = "the start lies within the turning circle of the bend at " + where(vertex(1));
        else if (j == m)
          detail = "the goal lies within the turning circle of the bend at " + where(vertex(m));
        else if (gap)
          detail = "the corners " + where(vertex(j)) + " and " + where(vertex(j + 1)) +
                   ", on opposite sides of the path, are closer than twice the clearance";
        else
          detail = "the bends at " + where(vertex(j)) + " and " + where(vertex(j + 1)) +
                   " are too close together for turns of radius " + format_number(rho);
        return gap ? TrajectoryIssue::gap_too_narrow : TrajectoryIssue::turn_too_tight;
      }
      const double lambda = std::sqrt(D2 - k * k);
      const Vec t = (1 / D2) * (lambda * D - k * left(D));
      dir[j] = t;
      len[j] = lambda;
      from[j] = centre[j] - side[j] * radius[j] * left(t);
      to[j] = centre[j + 1] - side[j + 1] * radius[j + 1] * left(t);
    }
    pieces.clear();
    for (size_t j = 0; j <= m; ++j) {
      if (j > 0) {
        double sweep = side[j] * std::atan2(crossv(dir[j - 1], dir[j]), dotv(dir[j - 1], dir[j]));
        if (sweep < 0) sweep += 2 * kPi;
        if (sweep > 1.5 * kPi) {
          if (backwards == SIZE_MAX) backwards = j - 1;
          sweep = 0;
        }
        Piece a;
        a.p = to[j - 1];
        a.t = dir[j - 1];
        a.c = centre[j];
        a.r = radius[j];
        a.side = side[j];
        a.len = radius[j] * sweep;
        a.curvature = side[j] / radius[j];
        pieces.push_back(a);
      }
      Piece l;
      l.p = from[j];
      l.t = dir[j];
      l.len = len[j];
      pieces.push_back(l);
    }
    return TrajectoryIssue::none;
  }

  // The convex corner deepest within the margin of a straight piece, if any, and the side the
  // curve must keep it on: the side of the taut path's segment a -> b (the taut path's bends
  // enclosing the piece) it lies on, so that the curve passes its obstacle as the taut path does.
  bool violator(const Piece& line, Vec a, Vec b, Vec& corner, int& turn) const {
    const Grid& grid = planner.grid_;
    const Vec p = line.p, q = line.p + line.len * line.t;
    const double limit = R + 0.5 * (Rp - R);
    // Every point of the piece is within 0.25 of a step point: a corner within `limit` of the
    // piece is within limit + 0.25 of one.
    const double reach = limit + 0.25;
    const int steps = int(std::ceil(line.len / 0.5));
    double best = limit;
    bool found = false;
    for (int s = 0; s <= steps; ++s) {
      const Vec u = p + (std::min(line.len, 0.5 * s)) * line.t;
      const int cx = int(std::floor(u.x)), cy = int(std::floor(u.y));
      if (grid.in_bounds(cx, cy) &&
          planner.rings_[size_t(cy) * size_t(grid.width()) + size_t(cx)] >= reach + 1)
        continue;
      const int vy0 = std::max(0, int(std::ceil(u.y - reach)));
      const int vy1 = std::min(grid.height(), int(std::floor(u.y + reach)));
      const int vx0 = std::max(0, int(std::ceil(u.x - reach)));
      const int vx1 = std::min(grid.width(), int(std::floor(u.x + reach)));
      for (int vy = vy0; vy <= vy1; ++vy)
        for (int vx = vx0; vx <= vx1; ++vx) {
          if (!planner.corners_.get(vx, vy)) continue;
          const Vec w{double(vx), double(vy)};
          const double d = segment_distance(w, p, q);
          if (d < best) {
            best = d;
            corner = w;
            turn = side_of(a, b, vx, vy);
            found = true;
          }
        }
    }
    return found;
  }

  // The taut path's bends (or ends) around straight piece j, which joins nodes j and j + 1
  // (node 0 is the start, node m + 1 the goal): the nearest that were not added.
  void taut_segment(size_t j, Vec& a, Vec& b) const {
    size_t before = j, after = j + 1;
    while (before > 0 && bends[before - 1].inserted) --before;
    while (after <= bends.size() && bends[after - 1].inserted) ++after;
    a = before == 0 ? S : bends[before - 1].v;
    b = after > bends.size() ? G : bends[after - 1].v;
  }

  // The side of taut segment a -> b that convex corner (vx, vy) lies on (exact, doubled
  // coordinates); on its line, the side of the corner's blocked cell.
  int side_of(Vec a, Vec b, int vx, int vy) const {
    const Point da{std::llround(2 * a.x), std::llround(2 * a.y)};
    const Point db{std::llround(2 * b.x), std::llround(2 * b.y)};
    const int c = orient(da, db, Point{2 * int64_t{vx}, 2 * int64_t{vy}});
    if (c != 0) return c;
    const Quadrant qd = corner_quadrant(planner.grid_, vx, vy);
    return sign(cross(db - da, qd.dir())) > 0 ? 1 : -1;
  }

  bool known(Vec c) const {
    return std::any_of(bends.begin(), bends.end(),
                       [&](const Bend& e) { return e.v.x == c.x && e.v.y == c.y; });
  }

  bool is_banned(Vec c) const {
    for (const Vec& b : banned)
      if (b.x == c.x && b.y == c.y) return true;
    return false;
  }

  TrajectoryIssue construct() {
    const size_t cap = 4 * bends.size() + 64;
    int pushes = 0;
    for (size_t round = 0;; ++round) {
      if (round > cap) {
        detail = "the curve could not be bent clear of the corners near " +
                 where(bends.empty() ? S : bends.back().v);
        return TrajectoryIssue::gap_too_narrow;
      }
      size_t backwards = SIZE_MAX;
      const TrajectoryIssue issue = assemble(backwards);
      if (issue == TrajectoryIssue::turn_too_tight && pushes < 12) {
        // Move the circles of the failing tangent apart: the start or goal out of the circle,
        // two bends that turn opposite ways away from each other.
        ++pushes;
        const size_t j = failed_link, m = bends.size();
        const Vec a = j == 0 ? S : bends[j - 1].v, c = j == m ? G : bends[j].v;
        const double step = pushes <= 4 ? 1.0 : 3.0;
        if (j > 0) bends[j - 1].push = bends[j - 1].push + step * unit(a - c);
        if (j < m) bends[j].push = bends[j].push + step * unit(c - a);
        continue;
      }
      if (issue != TrajectoryIssue::none) return issue;
      if (backwards != SIZE_MAX) {
        banned.push_back(bends[backwards].v);
        bends.erase(bends.begin() + std::ptrdiff_t(backwards));
        continue;
      }
      // Straight pieces are every other piece, from the first: piece 2j joins circles j, j+1.
      // Each gets its deepest violating corner, all in one round (from the back, so that the
      // positions stay valid).
      bool inserted = false;
      for (size_t j = pieces.size() + 1; j >= 2; j -= 2) {
        const Piece& line = pieces[j - 2];
        const std::array<double, 4> key{line.p.x, line.p.y, line.len, line.t.x};
        if (std::find(clear_lines.begin(), clear_lines.end(), key) != clear_lines.end()) continue;
        Vec a, b;
        taut_segment((j - 2) / 2, a, b);
        Vec corner;
        int turn = 0;
        if (!violator(line, a, b, corner, turn)) {
          clear_lines.push_back(key);
          continue;
        }
        // A corner is rounded once: a second circle around it would loop.
        if (is_banned(corner) || known(corner)) continue;
        bends.insert(bends.begin() + std::ptrdiff_t((j - 2) / 2), Bend{corner, turn, true, {}});
        inserted = true;
      }
      if (!inserted) return TrajectoryIssue::none;
    }
  }
};

TrajectoryPlanner::TrajectoryPlanner(const Grid& grid, size_t min_obstacle_cells)
    : grid_(grid), words_(grid, min_obstacle_cells), corners_(grid.convex_corner_plane()) {
  const int w = grid.width(), h = grid.height();
  std::vector<int32_t> d(size_t(w) * size_t(h));
  auto at = [&](int x, int y) -> int32_t& { return d[size_t(y) * size_t(w) + size_t(x)]; };
  // Chessboard distance (in cells) to the nearest occupied cell, the outside counted.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      at(x, y) = grid.blocked(x, y) ? 0 : std::min({x + 1, y + 1, w - x, h - y});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int32_t& v = at(x, y);
      if (x > 0) v = std::min(v, at(x - 1, y) + 1);
      if (y > 0) {
        v = std::min(v, at(x, y - 1) + 1);
        if (x > 0) v = std::min(v, at(x - 1, y - 1) + 1);
        if (x + 1 < w) v = std::min(v, at(x + 1, y - 1) + 1);
      }
    }
  for (int y = h - 1; y >= 0; --y)
    for (int x = w - 1; x >= 0; --x) {
      int32_t& v = at(x, y);
      if (x + 1 < w) v = std::min(v, at(x + 1, y) + 1);
      if (y + 1 < h) {
        v = std::min(v, at(x, y + 1) + 1);
        if (x + 1 < w) v = std::min(v, at(x + 1, y + 1) + 1);
        if (x > 0) v = std::min(v, at(x - 1, y + 1) + 1);
      }
    }
  // An occupied cell c' at chessboard distance D has a gap of at least D - 1 cells to this
  // cell's square along one axis.
  rings_.resize(d.size());
  for (size_t i = 0; i < d.size(); ++i) rings_[i] = d[i] - 1;
}

namespace {

// The exact clearance check of a polyline in fine units: every segment at least rq from every
// occupied square and from the outside. Returns the index of the first failing segment's start,
// or SIZE_MAX.
size_t first_unclear(const Grid& grid, const std::vector<int32_t>& rings,
                     const std::vector<Point>& fine, double R, int64_t rq, Point& cell_out) {
  const Wide r2 = Wide(rq) * rq;
  const int w = grid.width(), h = grid.height();
  // A cell more than ceil(R) columns (or rows) beyond the segment's box is R away from it.
  const int reach = int(std::ceil(R));
  const size_t n = fine.size();
  for (size_t i = 0; i + 1 < std::max<size_t>(n, 2); ++i) {
    const Point a = fine[i], b = fine[n == 1 ? 0 : i + 1];
    const int cx0 = int(floor_div(std::min(a.x, b.x), kFine));
    const int cx1 = int(floor_div(std::max(a.x, b.x), kFine));
    const int cy0 = int(floor_div(std::min(a.y, b.y), kFine));
    const int cy1 = int(floor_div(std::max(a.y, b.y), kFine));
    // Fast: every cell the segment's box covers has rings of free cells of at least R.
    bool fast = cx0 >= 0 && cy0 >= 0 && cx1 < w && cy1 < h;
    for (int y = cy0; fast && y <= cy1; ++y)
      for (int x = cx0; fast && x <= cx1; ++x)
        fast = double(rings[size_t(y) * size_t(w) + size_t(x)]) >= R;
    if (fast) continue;
    const int64_t W = int64_t(w) * kFine, H = int64_t(h) * kFine;
    for (const Point& e : {a, b})
      if (e.x < rq || e.y < rq || e.x > W - rq || e.y > H - rq) {
        cell_out = {-1, -1};
        return i;
      }
    for (int y = std::max(0, cy0 - reach); y <= std::min(h - 1, cy1 + reach); ++y)
      for (int x = std::max(0, cx0 - reach); x <= std::min(w - 1, cx1 + reach); ++x) {
        if (!grid.blocked(x, y)) continue;
        // Box to box first: a square R away from the segment's box is R away from it.
        const Wide gx = std::max<int64_t>(
            {x * kFine - std::max(a.x, b.x), 0, std::min(a.x, b.x) - (x + 1) * kFine});
        const Wide gy = std::max<int64_t>(
            {y * kFine - std::max(a.y, b.y), 0, std::min(a.y, b.y) - (y + 1) * kFine});
        if (gx * gx + gy * gy >= r2) continue;
        if (!segment_clear_of_square(a, b, x * kFine, y * kFine, (x + 1) * kFine, (y + 1) * kFine,
                                     r2)) {
          cell_out = {x, y};
          return i;
        }
      }
  }
  return SIZE_MAX;
}

void time_stamps(Trajectory& t, const TrajectoryOptions& o) {
  if (o.max_speed <= 0) return;
  const double L = t.length, v = o.max_speed, a = o.max_accel;
  t.timed = true;
  if (a <= 0) {
    for (TrajectorySample& s : t.samples) {
      s.t = s.s / v;
      s.speed = v;
    }
    t.duration = L / v;
    return;
  }
  double s_acc = v * v / (2 * a), top = v;
  if (2 * s_acc >= L) {
    s_acc = L / 2;
    top = std::sqrt(a * L);
  }
  const double t_acc = top / a;
  const double T = 2 * t_acc + (L - 2 * s_acc) / top;
  for (TrajectorySample& s : t.samples) {
    const double u = std::clamp(s.s, 0.0, L);
    if (u <= s_acc) {
      s.t = std::sqrt(2 * u / a);
      s.speed = std::sqrt(2 * a * u);
    } else if (u >= L - s_acc) {
      const double r = L - u;
      s.t = T - std::sqrt(2 * r / a);
      s.speed = std::sqrt(2 * a * r);
    } else {
      s.t = t_acc + (u - s_acc) / top;
      s.speed = top;
    }
  }
  t.duration = T;
}

}  // namespace

// One construction with turning radius max(turn_radius, R'), checked; `out` gets the samples
// or the issue.
void TrajectoryPlanner::attempt(const Path& path, const TrajectoryOptions& o, double turn_radius,
                                Trajectory& out) const {
  const double R = o.clearance;
  TrajectoryBuilder b(*this, o);
  b.R = R;
  // Margin: a chord of s on a circle of radius rho lies within s^2 / (8 rho) of it; the samples
  // move by under 2^-20 when rounded, and R is rounded up to 2^-20.
  const double s = o.sample_spacing;
  const double rho0 = std::max(turn_radius, 0.5 * R + std::sqrt(0.25 * R * R + s * s / 8));
  const double margin = s * s / (8 * rho0) + 4.0 / double(kFine);
  b.Rp = R + margin;
  b.rho = std::max(turn_radius, b.Rp);
  b.S = map_units(path.points.front());
  b.G = map_units(path.points.back());
  for (size_t i = 1; i + 1 < path.points.size(); ++i) {
    const Point u = path.points[i - 1], v = path.points[i], w = path.points[i + 1];
    const int turn = sign(cross(v - u, w - v));
    if (turn == 0) continue;
    b.bends.push_back({map_units(v), turn, false, {}});
  }
  for (int retry = 0;; ++retry) {
    out.samples.clear();
    if (!sample_and_check(path, o, b, out, retry < kRetries)) return;
  }
}

// Builds the curve of `b`, samples and checks it into `out`. Returns true when it asks for
// another try: the check found an occupied cell too close, and one of its convex corners was
// added as a bend where the curve passes it (if `may_retry`).
bool TrajectoryPlanner::sample_and_check(const Path& path, const TrajectoryOptions& o,
                                         TrajectoryBuilder& b, Trajectory& out,
                                         bool may_retry) const {
  const double R = o.clearance, s = o.sample_spacing;
  const int64_t rq = std::max<int64_t>(1, int64_t(std::ceil(R * double(kFine))));
  const TrajectoryIssue issue = b.construct();
  if (issue != TrajectoryIssue::none) {
    out.issue = issue;
    out.detail = b.detail;
    return false;
  }
  out.issue = TrajectoryIssue::none;
  out.detail.clear();
  out.arcs = b.bends.size();
  double L = 0;
  for (const Piece& p : b.pieces) L += p.len;
  out.length = L;
  const double count = std::floor(L / s) + 2;
  if (count > double(kMaxSamples))
    throw std::invalid_argument("a trajectory of length " + std::to_string(L) + " would take " +
                                std::to_string(size_t(count)) +
                                " samples at this spacing (at most 4194304): raise the spacing");

  // Samples every s along the curve, and the goal.
  for (Piece& p : b.pieces) p.heading = std::atan2(p.t.y, p.t.x);
  std::vector<Point> fine;
  std::vector<uint32_t> piece_of;  // the piece each sample lies on
  fine.reserve(size_t(count));
  piece_of.reserve(size_t(count));
  out.samples.reserve(size_t(count));
  size_t k = 0;
  double piece_start = 0;
  const Point first{path.points.front().x * kFinePerDoubled,
                    path.points.front().y * kFinePerDoubled};
  const Point last{path.points.back().x * kFinePerDoubled, path.points.back().y * kFinePerDoubled};
  auto emit = [&](double u, bool end) {
    while (k + 1 < b.pieces.size() && u >= piece_start + b.pieces[k].len) {
      piece_start += b.pieces[k].len;
      ++k;
    }
    const Piece& p = b.pieces[k];
    const double local = std::min(u - piece_start, p.len);
    Vec pos;
    double heading = p.heading;
    if (p.r == 0) {
      pos = p.p + local * p.t;
    } else {
      const double angle = p.side * local / p.r;
      pos = p.c + rotate(p.p - p.c, angle);
      heading = std::remainder(heading + angle, 2 * kPi);
    }
    Point f{std::llround(pos.x * double(kFine)), std::llround(pos.y * double(kFine))};
    if (u == 0) f = first;
    if (end) f = last;
    fine.push_back(f);
    piece_of.push_back(uint32_t(k));
    TrajectorySample smp;
    smp.x = double(f.x) / double(kFine);
    smp.y = double(f.y) / double(kFine);
    smp.s = u;
    smp.heading = heading;
    smp.curvature = p.r == 0 ? 0 : p.curvature;
    out.samples.push_back(smp);
  };
  for (size_t i = 0; double(i) * s < L; ++i) emit(double(i) * s, false);
  emit(L, true);

  Point cell;
  const size_t bad = first_unclear(grid_, rings_, fine, R, rq, cell);
  if (bad != SIZE_MAX) {
    out.issue = TrajectoryIssue::gap_too_narrow;
    out.detail =
        "the curve passes closer than the clearance to " +
        (cell.x < 0 ? std::string("the map's edge")
                    : "occupied cell " + std::to_string(cell.x) + "," + std::to_string(cell.y)) +
        " at " + where({out.samples[bad].x, out.samples[bad].y});
    out.samples.clear();
    if (!may_retry || cell.x < 0) return false;
    // Round the cell's convex corner nearest the sample, where the curve meets it: on a
    // straight piece between its circles, on an arc before or after its bend.
    const Vec at{double(fine[bad].x) / double(kFine), double(fine[bad].y) / double(kFine)};
    double best = 1e300;
    int cx = 0, cy = 0;
    for (int dy = 0; dy <= 1; ++dy)
      for (int dx = 0; dx <= 1; ++dx) {
        const int vx = cell.x + dx, vy = cell.y + dy;
        const double d = norm(Vec{double(vx), double(vy)} - at);
        if (corners_.get(vx, vy) && d < best) {
          best = d;
          cx = vx;
          cy = vy;
        }
      }
    const Vec corner{double(cx), double(cy)};
    if (best == 1e300 || b.known(corner) || b.is_banned(corner)) return false;
    const size_t k = piece_of[bad];
    size_t line = k / 2;  // pieces: line 0, arc 1, line 1, arc 2, ...
    if (k % 2 == 1) {
      const Piece& arc = b.pieces[k];
      // The arc at node (k + 1) / 2: before it when the sample is in the arc's first half.
      double into = 0;
      for (size_t i = 0; i < k; ++i) into += b.pieces[i].len;
      const double u = double(bad) * s - into;
      line = u < 0.5 * arc.len ? (k - 1) / 2 : (k + 1) / 2;
    }
    Vec ta, tb;
    b.taut_segment(line, ta, tb);
    b.bends.insert(b.bends.begin() + std::ptrdiff_t(line),
                   Bend{corner, b.side_of(ta, tb, cx, cy), true, {}});
    return true;
  }
  if (words_.word_scaled(fine, kFinePerDoubled) != words_.word(path.points)) {
    out.issue = TrajectoryIssue::class_changed;
    out.detail = "the clear curve found goes around an obstacle on the other side";
    out.samples.clear();
  }
  return false;
}

Trajectory TrajectoryPlanner::plan(const Path& path, const TrajectoryOptions& o) const {
  validate(o);
  if (path.points.size() < 2) throw std::invalid_argument("a path needs at least two points");
  Trajectory out;
  out.taut_length = path.length;
  const double R = o.clearance;
  const int64_t rq = std::max<int64_t>(1, int64_t(std::ceil(R * double(kFine))));

  // The ends first: the curve starts and ends at the cells' centres.
  for (const bool start : {true, false}) {
    const Point e = start ? path.points.front() : path.points.back();
    const std::vector<Point> one{{e.x * kFinePerDoubled, e.y * kFinePerDoubled}};
    Point cell;
    if (first_unclear(grid_, rings_, one, R, rq, cell) != SIZE_MAX) {
      out.issue = start ? TrajectoryIssue::start_too_close : TrajectoryIssue::goal_too_close;
      out.detail =
          std::string(start ? "the start " : "the goal ") + where(map_units(e)) +
          " is closer than the clearance to " +
          (cell.x < 0 ? std::string("the map's edge")
                      : "occupied cell " + std::to_string(cell.x) + "," + std::to_string(cell.y));
      return out;
    }
  }
  if (path.points.front() == path.points.back()) {
    out.samples.push_back(
        {map_units(path.points.front()).x, map_units(path.points.front()).y, 0, 0, 0, 0, 0});
    time_stamps(out, o);
    return out;
  }
  attempt(path, o, o.min_turn_radius, out);
  if (!out.feasible() && o.min_turn_radius > o.clearance) {
    // Which constraint binds: the same construction with turns of radius R only.
    Trajectory sharp;
    attempt(path, o, 0, sharp);
    if (sharp.feasible()) {
      out.issue = TrajectoryIssue::turn_too_tight;
      out.detail = "clear with turns of radius " + format_number(o.clearance) +
                   " but not of radius " + format_number(o.min_turn_radius) + ": " + out.detail;
    } else {
      out.issue = sharp.issue;
      out.detail = sharp.detail;
    }
  }
  if (!out.feasible()) {
    if (out.issue == TrajectoryIssue::gap_too_narrow)
      out.detail +=
          " (the class passes a gap narrower than twice the clearance there, or an "
          "obstacle too close to a rounded bend)";
    out.samples.clear();
    out.length = 0;
    out.arcs = 0;
    return out;
  }
  time_stamps(out, o);
  return out;
}

std::vector<Trajectory> TrajectoryPlanner::plan_all(std::span<const Path> paths,
                                                    const TrajectoryOptions& options,
                                                    unsigned threads) const {
  validate(options);
  std::vector<Trajectory> out(paths.size());
  detail::parallel_for(paths.size(), threads, 1,
                       [&](size_t i, unsigned) { out[i] = plan(paths[i], options); });
  return out;
}

}  // namespace taut
