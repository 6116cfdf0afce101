// graph_update.cpp: the tangent graph of a changed map from the graph before the change
// (docs/dynamic.md gives the argument why every edge it does not look at is unchanged).
#include "taut/graph_update.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "angle_order.hpp"
#include "parallel.hpp"
#include "visibility_impl.hpp"

namespace taut {

namespace {

constexpr NodeId kNone = std::numeric_limits<NodeId>::max();

// A rectangle of cells [x0, x1] x [y0, y1] (inclusive) holding changed cells.
struct Area {
  int x0, y0, x1, y1;
  bool freed = false;    // some cell in it became free
  bool blocked = false;  // some cell in it became blocked
  // The closed rectangle in doubled coordinates.
  int64_t X0() const { return 2 * int64_t{x0}; }
  int64_t Y0() const { return 2 * int64_t{y0}; }
  int64_t X1() const { return 2 * int64_t{x1} + 2; }
  int64_t Y1() const { return 2 * int64_t{y1} + 2; }
  // Grid vertex (vx, vy) is a vertex of the closed rectangle (on it or inside).
  bool has_vertex(int vx, int vy) const {
    return vx >= x0 && vx <= x1 + 1 && vy >= y0 && vy <= y1 + 1;
  }
  // The closed segment pq meets the closed rectangle: the boxes overlap and the rectangle's
  // corners are not all strictly on one side of the line (exact, integers).
  bool touches(Point p, Point q) const {
    if (std::max(p.x, q.x) < X0() || std::min(p.x, q.x) > X1() || std::max(p.y, q.y) < Y0() ||
        std::min(p.y, q.y) > Y1())
      return false;
    const int a = orient(p, q, {X0(), Y0()}), b = orient(p, q, {X1(), Y0()}),
              c = orient(p, q, {X0(), Y1()}), d = orient(p, q, {X1(), Y1()});
    return !((a > 0 && b > 0 && c > 0 && d > 0) || (a < 0 && b < 0 && c < 0 && d < 0));
  }
  // The closed segment pq meets the open rectangle (its inside): the boxes overlap with some
  // width, and the rectangle's corners lie strictly on both sides of the line.
  bool crosses_inside(Point p, Point q) const {
    if (std::max(p.x, q.x) <= X0() || std::min(p.x, q.x) >= X1() || std::max(p.y, q.y) <= Y0() ||
        std::min(p.y, q.y) >= Y1())
      return false;
    const int a = orient(p, q, {X0(), Y0()}), b = orient(p, q, {X1(), Y0()}),
              c = orient(p, q, {X0(), Y1()}), d = orient(p, q, {X1(), Y1()});
    return (a > 0 || b > 0 || c > 0 || d > 0) && (a < 0 || b < 0 || c < 0 || d < 0);
  }
};

// Groups changed cells into rectangles: the bounding box of the changes in each 16 x 16 tile,
// then boxes closer than one cell merged until none are. Rectangles that are not merged are at
// least one cell apart, so their vertex sets are disjoint.
std::vector<Area> group_changes(const std::vector<std::pair<Cell, bool>>& changes) {
  constexpr int kTile = 16;
  constexpr size_t kMaxAreas = 64;  // more: one box around all (the scans per area add up)
  std::vector<Area> areas;
  std::map<std::pair<int, int>, size_t> tiles;  // tile -> index in areas
  for (const auto& [c, freed] : changes) {
    const auto [it, fresh] = tiles.try_emplace({c.x / kTile, c.y / kTile}, areas.size());
    if (fresh) {
      areas.push_back({c.x, c.y, c.x, c.y, freed, !freed});
      continue;
    }
    Area& a = areas[it->second];
    a.x0 = std::min(a.x0, c.x);
    a.y0 = std::min(a.y0, c.y);
    a.x1 = std::max(a.x1, c.x);
    a.y1 = std::max(a.y1, c.y);
    a.freed = a.freed || freed;
    a.blocked = a.blocked || !freed;
  }
  if (areas.size() > kMaxAreas) {
    Area all = areas[0];
    for (const Area& a : areas)
      all = {std::min(all.x0, a.x0), std::min(all.y0, a.y0), std::max(all.x1, a.x1),
             std::max(all.y1, a.y1), all.freed || a.freed,   all.blocked || a.blocked};
    return {all};
  }
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < areas.size() && !merged; ++i)
      for (size_t j = i + 1; j < areas.size(); ++j) {
        Area& a = areas[i];
        const Area& b = areas[j];
        if (a.x0 - 1 <= b.x1 + 1 && b.x0 - 1 <= a.x1 + 1 && a.y0 - 1 <= b.y1 + 1 &&
            b.y0 - 1 <= a.y1 + 1) {
          a = {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1),
               std::max(a.y1, b.y1), a.freed || b.freed,   a.blocked || b.blocked};
          areas.erase(areas.begin() + std::ptrdiff_t(j));
          merged = true;
          break;
        }
      }
  }
  return areas;
}

// Whether segment pq (|dx| >= |dy|) is legal in the changed map, given that it was legal before
// and that only the cells of the rectangle [bx0, bx1] x [by0, by1] changed (so only the
// vertices of [bx0, bx1 + 1] x [by0, by1 + 1]): the tests of LineOfSight::legal (geometry.cpp,
// legal_shallow) restricted to those cells and vertices, as every other one has the result it
// had before, legal.
bool still_legal_shallow(const BitPlane& cells, const BitPlane& vertices, Point p, Point q, int bx0,
                         int by0, int bx1, int by1) {
  if (p.y > q.y || (p.y == q.y && p.x > q.x)) std::swap(p, q);
  const auto vertex_blocked = [&](int64_t x, int64_t y) {  // (x, y) even
    const int64_t vx = x / 2, vy = y / 2;
    return vx >= bx0 && vx <= bx1 + 1 && vy >= by0 && vy <= by1 + 1 &&
           vertices.get(int(vx), int(vy));
  };
  // The ends are grid vertices (corners).
  if (vertex_blocked(p.x, p.y) || vertex_blocked(q.x, q.y)) return false;
  const int64_t dx = q.x - p.x, dy = q.y - p.y;
  if (dx == 0 && dy == 0) return true;
  if (dy == 0) {  // horizontal, p.x < q.x
    const int c0 = std::max(int(floor_div(p.x, 2)), bx0);
    const int c1 = std::min(int(ceil_div(q.x, 2)) - 1, bx1);
    if (p.y & 1) {
      const int r = int((p.y - 1) / 2);
      return r < by0 || r > by1 || c0 > c1 || !cells.any_in_row(r, c0, c1);
    }
    const int j = int(p.y / 2);
    if (j < by0 || j > by1 + 1) return true;  // neither row beside line j changed
    if (c0 <= c1)
      for (int c = cells.find_set_in_row(j - 1, c0, c1); c <= c1;
           c = cells.find_set_in_row(j - 1, c + 1, c1))
        if (cells.get(c, j)) return false;
    const int v0 = std::max(int(ceil_div(p.x, 2)), bx0);
    const int v1 = std::min(int(floor_div(q.x, 2)), bx1 + 1);
    return v0 > v1 || !vertices.any_in_row(j, v0, v1);
  }
  // General position: dy > 0, dx != 0. The rows crossed, within the rectangle's.
  const int r0 = std::max(int(floor_div(p.y, 2)), by0);
  const int r1 = std::min(int(ceil_div(q.y, 2)) - 1, by1);
  for (int r = r0; r <= r1; ++r) {
    const int64_t ylo = std::max<int64_t>(p.y, 2 * r), yhi = std::min<int64_t>(q.y, 2 * r + 2);
    int64_t na = p.x * dy + dx * (ylo - p.y), nb = p.x * dy + dx * (yhi - p.y);
    if (na > nb) std::swap(na, nb);
    const int c0 = std::max(int(floor_div(na, 2 * dy)), bx0);
    const int c1 = std::min(int(ceil_div(nb, 2 * dy)) - 1, bx1);
    if (c0 <= c1 && cells.any_in_row(r, c0, c1)) return false;
  }
  // Grid vertices on the segment (the pinch rule), those with y in the rectangle's rows.
  const int64_t g = std::gcd(dx < 0 ? -dx : dx, dy);
  const int64_t sx = dx / g, sy = dy / g;
  const int64_t k0 = std::max<int64_t>(1, ceil_div(2 * int64_t{by0} - p.y, sy));
  const int64_t k1 = std::min<int64_t>(g - 1, floor_div(2 * int64_t{by1} + 2 - p.y, sy));
  for (int64_t k = k0; k <= k1; ++k) {
    const int64_t x = p.x + k * sx, y = p.y + k * sy;
    if ((x & 1) == 0 && (y & 1) == 0 && vertex_blocked(x, y)) return false;
  }
  return true;
}

// Calls visit(i) for every vertex i in [i0, i1] of vertex row j of `cells` (a plane of cells,
// its margin included) with exactly one of its four cells set: the convex corners of that row.
template <class Visit>
void for_corners_in_row(const BitPlane& cells, int j, int i0, int i1, Visit&& visit) {
  if (i0 > i1) return;
  const uint64_t* up = cells.row_words(j - 1);
  const uint64_t* dn = cells.row_words(j);
  const size_t stride = cells.stride();
  // Bit t of word k holds cell 64k + t - 1: of vertex i = 64k + t, cell i - 1 is bit t of the
  // word, cell i bit t + 1.
  for (int k = i0 >> 6, last = i1 >> 6; k <= last; ++k) {
    const uint64_t a = up[k], c = dn[k];
    const bool more = size_t(k) + 1 < stride;
    const uint64_t b = (a >> 1) | (more ? up[k + 1] << 63 : 0);
    const uint64_t d = (c >> 1) | (more ? dn[k + 1] << 63 : 0);
    // One or three set: odd; three fill one of the pairs (a, b), (c, d).
    uint64_t m = (a ^ b ^ c ^ d) & ~(a & b) & ~(c & d);
    if (k == i0 >> 6) m &= ~uint64_t{0} << (i0 & 63);
    if (k == last && (i1 & 63) != 63) m &= (uint64_t{1} << ((i1 & 63) + 1)) - 1;
    for (; m; m &= m - 1) visit(64 * k + std::countr_zero(m));
  }
}

// Groups pairs (a, b) with a < n by a, keeping their order: the b's of a are
// to[at[a]] .. to[at[a + 1] - 1] (a counting sort).
void group_by_first(const std::vector<std::pair<NodeId, NodeId>>& pairs, size_t n,
                    std::vector<uint32_t>& at, std::vector<NodeId>& to) {
  at.assign(n + 1, 0);
  for (const auto& [a, b] : pairs) ++at[a + 1];
  for (size_t i = 0; i < n; ++i) at[i + 1] += at[i];
  to.resize(pairs.size());
  for (const auto& [a, b] : pairs) to[at[a]++] = b;
  for (size_t i = n; i > 0; --i) at[i] = at[i - 1];
  at[0] = 0;
}

// The first i whose items [0, i) weigh at least half of `total` (n at most): where n items are
// split into two parts of about equal work.
template <class Weight>
size_t half_point(size_t n, size_t total, Weight&& weight) {
  size_t i = 0;
  for (size_t below = 0; i < n && 2 * below < total; ++i) below += weight(i);
  return i;
}

// Slots to copy (a scattered one counting 4) from which the edge arrays of the graph an update
// is made in are brought up to date on a second thread, beside the work up to the writing of
// the lists. That starts the update's second thread, which the later parts then use without a
// start of their own: below, the start costs more than it saves (2^14 took 10 to 25% off blocks
// on London_2_512 against 2^18, with the same on London_2_1024; 2^12 gained nothing more).
constexpr size_t kParallelSync = size_t{1} << 14;
// Entries of the changed lists from which the work on them is split over two threads, on graphs
// of at least kParallelListsSlots edge slots or when the second thread already runs: that work
// mostly waits for memory (the slots of the edges into the lists lie all over the arrays),
// which a second thread overlaps when the arrays are much larger than the caches (on
// London_2_1024, 1.3 M slots, it takes 5 to 10% off; on London_2_512, 0.38 M, it cost as much
// as a thread's start).
constexpr size_t kParallelLists = size_t{1} << 15;
constexpr size_t kParallelListsSlots = size_t{1} << 20;
// Cones to search for old edges through the areas from which they are split over two threads.
constexpr size_t kParallelCones = 2048;
// Entries of the old lists of the touched nodes from which they are merged on two threads, on
// graphs of at least kParallelListsSlots edge slots or when the second thread already runs:
// like the work on the changed lists, the merge mostly waits for memory on the large graphs (on
// London_2_1024 it took 4 to 6% off blocks of 16 x 16 and 64 x 64 cells; on London_2_512,
// starting a thread for it cost 10%).
constexpr size_t kParallelMerge = size_t{1} << 15;
// Corners at the areas to scan anew from which they are split over two threads, taken in chunks
// of kRescansPerChunk (each scans every tangent direction, about 10 us on London_2_512).
constexpr size_t kParallelRescans = 16;
constexpr size_t kRescansPerChunk = 4;
// Scans from the pieces of a freed area's sides from which they are split over two threads (a
// 64 x 64 area has 32: 4 to 6% off freeing it on the London maps; 8 for 16 x 16, which gained
// nothing, and a single cell 4, which lost 20%).
constexpr size_t kParallelPieces = 16;
// Corners to scan toward an area with freed cells from which they are split over two threads,
// taken in chunks of kScansPerChunk.
constexpr size_t kParallelScans = 256;
constexpr size_t kScansPerChunk = 16;

// The free ranges of the edge arrays an update keeps: none smaller than a short list with its
// room, at most kMostFreeSlots (the largest), each looked at when a list outgrows its slot.
constexpr EdgeId kLeastFreeSlots = 8;
constexpr size_t kMostFreeSlots = 256;

// The slot a list of len edges gets when it moves: an eighth more room, so that it seldom moves
// again.
constexpr uint64_t room(uint64_t len) {
  return len + len / 8 + 4;
}

using detail::run_in_parts;

// The length, in cells, of the pieces an area's sides are cut into for scan_from_piece: the
// longer, the fewer scans but the more corners each may report (8 did best on the London maps,
// with 2 to 32 tried).
constexpr int kPiece = 8;

// Scratch memory of scan_from_piece.
struct PieceScan {
  using Slope = VisibilityScanner::Slope;
  struct Interval {
    Slope lo, hi;  // closed; hi.den == 0: +infinity, left out
  };
  std::vector<Interval> cur, next;
  std::vector<std::pair<int, int>> runs;  // a band's blocked runs, frame cells [first, second)
};

// The convex corners that may see a point of a piece of a grid line: calls visit(i, j, x0, x1)
// for (at least) every convex corner (i, j) of `cells`' plane (vertex i of vertex row j, strictly
// on the side dir_y of line js: rows js, js + 1, ... when dir_y > 0, js - 1, js - 2, ... else)
// that sees a point p of the piece [a, b] x {2 js} (doubled coordinates) with the segment from
// it to p, p left out, legal, when the segment's x grows away from the line (dir_x > 0) or falls
// (dir_x < 0) (both include the perpendicular), with such a p in [x0, x1] (a part of the piece).
// A corner may be visited more than once, each time with a part of the piece.
//
// The scan is VisibilityScanner's band by band walk from a piece instead of a point: a line
// leaves the piece at x0 in [a, b] with slope s = dx / dy >= 0 (x mirrored when dir_x < 0), and
// the set of slopes s kept is that of the lines some x0 may still have free. A blocked run of
// cells [e0, e1) in the band between distances yn and yf = yn + 2 from the line meets the line
// from x0 in its interior when (2 e0 - x0) / yf < s < (2 e1 - x0) / yn, so it meets those from
// every x0 in [a, b] when (2 e0 - a) / yf < s < (2 e1 - b) / yn: that open interval of slopes is
// removed (the scan remembers slopes, not (x0, s) pairs, so a slope stays while every run seen
// spares some x0 of it: more corners than see the piece, never fewer). Blocked vertices and edges
// between blocked cells are not looked at (they remove no slope of every x0): again more, not
// fewer. The corners reported on a band's far line are those between the lowest line of an
// interval (from a) and its highest (from b). Outside the map counts as one endless run.
template <class Visit>
void scan_from_piece(const BitPlane& cells, int js, int dir_y, int64_t a, int64_t b, int dir_x,
                     PieceScan::Interval start, PieceScan& s, Visit&& visit) {
  using Slope = PieceScan::Slope;
  using detail::slope_less;
  const int w = cells.width(), h = cells.height();
  const int64_t A = dir_x > 0 ? a : 2 * int64_t{w} - b, B = dir_x > 0 ? b : 2 * int64_t{w} - a;
  constexpr int kEndless = std::numeric_limits<int>::max();
  auto& cur = s.cur;
  auto& next = s.next;
  auto& runs = s.runs;
  cur.assign(1, start);
  // Removes the open slope interval (lo, hi) from the last interval in `next`, splitting it.
  const auto remove_open = [&next](Slope lo, Slope hi) {
    if (next.empty()) return;
    const PieceScan::Interval iv = next.back();
    if (!(slope_less(lo, iv.hi) && slope_less(iv.lo, hi))) return;
    next.pop_back();
    if (!slope_less(lo, iv.lo)) next.push_back({iv.lo, lo});
    if (iv.hi.den != 0 ? !slope_less(iv.hi, hi) : hi.den != 0) next.push_back({hi, iv.hi});
  };
  for (int k = 0; !cur.empty(); ++k) {
    const int r = dir_y > 0 ? js + k : js - 1 - k;  // the band's row of cells
    if (r < 0 || r >= h) break;
    const int jf = dir_y > 0 ? r + 1 : r;  // its far line
    const int64_t yn = 2 * int64_t{k}, yf = yn + 2;
    next.clear();
    for (const PieceScan::Interval& iv : cur) {
      // The frame's cells that lines of the interval cross in the band.
      const int64_t c0 = floor_div(A * iv.lo.den + iv.lo.num * yn, 2 * iv.lo.den);
      const int64_t c1 =
          iv.hi.den == 0 ? w : ceil_div(B * iv.hi.den + iv.hi.num * yf, 2 * iv.hi.den) - 1;
      next.push_back(iv);
      runs.clear();
      const int f0 = int(std::max<int64_t>(c0, 0)), f1 = int(std::min<int64_t>(c1, w - 1));
      if (f0 <= f1) {
        const int p0 = dir_x > 0 ? f0 : w - 1 - f1, p1 = dir_x > 0 ? f1 : w - 1 - f0;
        for (int c = cells.find_set_in_row(r, p0, p1); c <= p1;) {
          const int ce = cells.find_clear_in_row(r, c, p1);  // c .. ce - 1 blocked
          if (dir_x > 0)
            runs.push_back({c, ce});
          else
            runs.push_back({w - ce, w - c});
          if (ce > p1) break;
          c = cells.find_set_in_row(r, ce, p1);
        }
        if (dir_x < 0) std::reverse(runs.begin(), runs.end());
      }
      if (c1 >= w) {  // past the map's side: blocked from there on
        if (!runs.empty() && runs.back().second == w)
          runs.back().second = kEndless;
        else
          runs.push_back({w, kEndless});
      }
      for (const auto& [e0, e1] : runs) {
        const Slope lo{2 * int64_t{e0} - A, yf};
        Slope hi{1, 0};
        if (e1 != kEndless) {
          const int64_t num = 2 * int64_t{e1} - B;
          if (yn > 0)
            hi = {num, yn};
          else if (num <= 0)
            continue;  // some x0 lies at or past the run's end
        }
        if (slope_less(lo, hi)) remove_open(lo, hi);
      }
    }
    // The corners on the far line between each interval's lowest and highest lines.
    for (const PieceScan::Interval& iv : next) {
      const int64_t m0 =
          std::max<int64_t>(0, ceil_div(A * iv.lo.den + iv.lo.num * yf, 2 * iv.lo.den));
      const int64_t m1 =
          iv.hi.den == 0
              ? w
              : std::min<int64_t>(w, floor_div(B * iv.hi.den + iv.hi.num * yf, 2 * iv.hi.den));
      if (m0 > m1) continue;
      const int q0 = int(dir_x > 0 ? m0 : w - m1), q1 = int(dir_x > 0 ? m1 : w - m0);
      for_corners_in_row(cells, jf, q0, q1, [&](int i) {
        // The points x0 of the piece whose line to the corner (at frame x = 2m) has a slope in
        // the interval: 2m - hi yf <= x0 <= 2m - lo yf (widened to integers).
        const int64_t x = dir_x > 0 ? 2 * int64_t{i} : 2 * (int64_t{w} - i);
        const int64_t from =
            iv.hi.den == 0 ? A : std::max(A, floor_div(x * iv.hi.den - iv.hi.num * yf, iv.hi.den));
        const int64_t to = std::min(B, ceil_div(x * iv.lo.den - iv.lo.num * yf, iv.lo.den));
        if (dir_x > 0)
          visit(i, jf, from, to, iv);
        else
          visit(i, jf, 2 * int64_t{w} - to, 2 * int64_t{w} - from, iv);
      });
    }
    std::swap(cur, next);
  }
}

}  // namespace

// What an update changed in the edge arrays of the graph it made, against the graph it was
// updated from: the slots in `ranges`, the reverses and successor ranges of the slots in
// `singles`, the targets of those in `retargeted`, and every slot at or beyond the parent's
// edge_slots(). Everything else is equal, slot for slot, unused slots included.
struct UpdateDelta {
  std::shared_ptr<const char> parent;  // the parent's version_
  size_t parent_slots = 0;             // the parent's edge_slots()
  // The parent's own delta (without its `up`, so that a chain of updates keeps two levels):
  // a spare and the graph updated from may be siblings or cousins, not only parent and child.
  std::shared_ptr<const UpdateDelta> up;
  std::vector<std::pair<EdgeId, EdgeId>> ranges;  // [a, b), in any order, may overlap
  std::vector<EdgeId> singles;                    // single slots, in any order
  std::vector<EdgeId> retargeted;                 // single slots, in any order
  std::vector<Cell> cells;                        // the cells that changed (the planes' bits)
};

// The working memory of an update, kept by the graph it made for the next update made in that
// graph's memory (update_graph's spare): fresh memory for these arrays, hundreds of kilobytes
// when a change touches long lists, costs page faults that on the VM of docs/dynamic.md took a
// fifth of such an update. Only sizes are carried over, never contents.
struct UpdateScratch {
  struct Candidate {
    NodeId u;
    int64_t lo[4], hi[4];  // per side (above, -, left, right): the hull of its parts
  };
  struct Into {
    EdgeId e, lo, oe;
    uint32_t f;  // e's entry in `flat`
  };
  // A scan from a piece of an area's side k (on grid line js, beyond it dir_y; [pa, pb]
  // doubled, toward dir_x), and a corner u it reported with the part x0 .. x1 of that side.
  struct PieceJob {
    int k, js, dir_y, dir_x;
    int64_t pa, pb;
  };
  struct Seen {
    NodeId u;
    int k;
    int64_t x0, x1;
  };
  std::vector<PieceJob> piece_jobs;
  std::vector<NodeId> to_new, holes, to_old, added_ids;
  std::vector<uint8_t> is_new, hole, at_area, touched;
  std::vector<std::pair<NodeId, NodeId>> moved, removed, added;
  std::vector<Candidate> candidates;
  std::vector<uint32_t> candidate_of, list_of, pos_base, removed_at, added_at;
  std::vector<NodeId> removed_to, added_to;
  // The changed lists merged by each of two threads (a range of nodes each; the second's are
  // appended to the first's, which then holds them all), on cache lines of their own.
  struct alignas(128) Merged {
    std::vector<std::pair<uint32_t, uint32_t>> lists;
    std::vector<NodeId> flat, listed;  // listed: the node of each list
    std::vector<EdgeId> flat_src, pos;
    std::vector<uint32_t> extra_flat, extra_begin;
    size_t changed = 0;
    // Per list while it is merged.
    std::vector<NodeId> ids, extra;
    std::vector<EdgeId> src_ids, at;
    std::vector<uint32_t> extra_k;
    std::vector<uint8_t> gone;  // per node, cleared again after each list
  };
  Merged merged[2];
  std::vector<NodeId> changed_nodes, rescanned;
  std::vector<std::pair<NodeId, uint32_t>> cones;  // (old node, area)
  // What each of two threads writes, on cache lines of its own (a vector's end, moved at
  // every push, shared with the other thread's would be fetched back and forth).
  struct alignas(128) Part {
    std::vector<Into> into_unchanged;
    std::vector<EdgeId> singles;
    std::vector<std::pair<NodeId, NodeId>> removed, added;
    VisibilityScanner::ScanBuffer buf;
    PieceScan piece_scan;
    std::vector<Seen> seen;
    size_t scans = 0;
  };
  Part parts[2];
  std::vector<std::pair<EdgeId, EdgeId>> range;
  std::vector<std::pair<EdgeId, EdgeId>> released;  // slots given up by this update
  std::vector<EdgeId> shift;                        // per node, how far defragment moved it
};

UpdateScratchHolder::UpdateScratchHolder() noexcept = default;
UpdateScratchHolder::UpdateScratchHolder(const UpdateScratchHolder&) noexcept {}
UpdateScratchHolder::UpdateScratchHolder(UpdateScratchHolder&&) noexcept = default;
UpdateScratchHolder& UpdateScratchHolder::operator=(const UpdateScratchHolder&) noexcept {
  return *this;
}
UpdateScratchHolder& UpdateScratchHolder::operator=(UpdateScratchHolder&&) noexcept = default;
UpdateScratchHolder::~UpdateScratchHolder() = default;

// Assembles the updated graph; a friend of TangentGraph and of the classes of its geometry.
class GraphUpdater {
 public:
  static TangentGraph run(const TangentGraph& old, const Grid& grid,
                          const std::vector<std::pair<Cell, bool>>& changes, UpdateStats& stats,
                          TangentGraph* spare, unsigned threads);
  // The planes of the changed map: the old graph's copied (into g's memory when it has some)
  // and the bits at the changed cells and their vertices set anew.
  // With `synced` (the delta between g and old, whose edge arrays sync_edges made equal), g's
  // planes are made old's by setting only the bits of synced's cells.
  static void patch_geometry(TangentGraph& g, const TangentGraph& old, const Grid& grid,
                             const std::vector<std::pair<Cell, bool>>& changes,
                             const std::vector<const UpdateDelta*>& synced);
  // The bits of the cells in `changes` and of their vertices, in every plane, as in `grid`.
  static void set_bits(TangentGraph& g, const Grid& grid,
                       const std::vector<std::pair<Cell, bool>>& changes);
  static std::string geometry_difference(const TangentGraph& a, const TangentGraph& b);
  // The first inconsistency of a graph's layout (lists in their slots and disjoint, the node
  // lookup, every reverse and successor range inside the right list), or "".
  static std::string layout_difference(const TangentGraph& g);
  // How g's edge arrays are made equal to old's: by the deltas in `used` (empty: copy
  // everything; a null entry: nothing to copy), the slots from `had` on copied whole; `work`
  // counts the slots to copy.
  struct SyncPlan {
    std::vector<const UpdateDelta*> used;
    size_t had = 0, work = 0;
  };
  static SyncPlan plan_sync(const TangentGraph& g, const TangentGraph& old);
  // Carries out a plan; touches only g's edge arrays (it may run beside the update's other
  // work, which reads old and writes elsewhere until the lists are written).
  static void run_sync(TangentGraph& g, const TangentGraph& old, const SyncPlan& plan);
  static void reserve_edges(TangentGraph& g, size_t slots);
  // The lists moved to the front of the edge arrays in the order they lie in, each slot cut to
  // its list's room, the arrays cut after the last (in place: no new memory).
  static void defragment(TangentGraph& g, std::vector<NodeId>& order, std::vector<EdgeId>& shift);
  // The first edge of [lo, hi), a run of h's list around pu in `order`, whose direction from pu
  // is not before d: where an edge of direction d is, or would go (a binary search).
  static EdgeId list_position(const TangentGraph& h, const AngleLess& order, Point pu, Point d,
                              EdgeId lo, EdgeId hi) {
    while (lo < hi) {
      const EdgeId m = lo + (hi - lo) / 2;
      if (order.list_less(h.nodes_[h.targets_[m]].point() - pu, d))
        lo = m + 1;
      else
        hi = m;
    }
    return lo;
  }
};

void GraphUpdater::patch_geometry(TangentGraph& g, const TangentGraph& old, const Grid& grid,
                                  const std::vector<std::pair<Cell, bool>>& changes,
                                  const std::vector<const UpdateDelta*>& synced) {
  g.grid_ = grid;
  if (!synced.empty()) {  // g's planes differ from old's at the deltas' cells only: set as old's
    std::vector<std::pair<Cell, bool>> back;
    for (const UpdateDelta* d : synced) {  // each on its own: its cells lie together
      if (!d) continue;
      back.clear();
      for (const Cell c : d->cells) back.push_back({c, !old.grid_.blocked(c)});
      set_bits(g, old.grid_, back);
    }
  } else {
    g.los_ = old.los_;
    g.scanner_ = old.scanner_;
  }
  set_bits(g, grid, changes);
  // The regions: derived from old's around the changes when that is exact, else anew.
  int x0 = grid.width(), y0 = grid.height(), x1 = -1, y1 = -1;
  bool all_freed = true, all_blocked = true;
  for (const auto& [c, freed] : changes) {
    x0 = std::min(x0, c.x);
    y0 = std::min(y0, c.y);
    x1 = std::max(x1, c.x);
    y1 = std::max(y1, c.y);
    (freed ? all_blocked : all_freed) = false;
  }
  if (!(all_freed || all_blocked) ||
      !g.regions_.assign_local(grid, old.regions_, x0, y0, x1, y1, all_freed))
    g.regions_.assign(grid);
  // The node lookup's prefix counts: old's, counted anew over the words of the vertex rows that
  // changed (y0 .. y1 + 1) and shifted by the difference after them.
  const BitPlane& corners = g.scanner_.corners();
  const size_t stride = corners.stride(), words = stride * (size_t(corners.height()) + 2);
  if (old.word_prefix_.size() != words || y1 < y0) {
    g.index_corners();
  } else {
    g.word_prefix_ = old.word_prefix_;
    const uint64_t* all = corners.row_words(-1);
    const size_t wa = (size_t(y0) + 1) * stride, wb = std::min(words, (size_t(y1) + 3) * stride);
    uint32_t count = old.word_prefix_[wa];
    for (size_t w = wa; w < wb; ++w) {
      g.word_prefix_[w] = count;
      count += uint32_t(std::popcount(all[w]));
    }
    if (wb < words) {
      const uint32_t delta = count - old.word_prefix_[wb];  // modulo 2^32, as the sums are
      for (size_t w = wb; w < words; ++w) g.word_prefix_[w] += delta;
    }
  }
}

void GraphUpdater::set_bits(TangentGraph& g, const Grid& grid,
                            const std::vector<std::pair<Cell, bool>>& changes) {
  const int w = grid.width(), h = grid.height();
  LineOfSight& los = g.los_;
  auto& frames = g.scanner_.frames_;
  for (const auto& [c, freed] : changes) {
    const bool blocked = !freed;
    los.cells_.set(c.x, c.y, blocked);
    los.cells_t_.set(c.y, c.x, blocked);
    for (int k = 0; k < 4; ++k)
      frames[k].cells.set(k & 1 ? w - 1 - c.x : c.x, k & 2 ? h - 1 - c.y : c.y, blocked);
  }
  // The vertices of the changed cells, each once (a block's inner ones belong to four cells):
  // marked over the box around the changes when it is not much larger than they are, else
  // sorted.
  int x0 = std::numeric_limits<int>::max(), y0 = x0, x1 = -1, y1 = -1;
  for (const auto& change : changes) {
    x0 = std::min(x0, change.first.x);
    y0 = std::min(y0, change.first.y);
    x1 = std::max(x1, change.first.x);
    y1 = std::max(y1, change.first.y);
  }
  std::vector<uint64_t> vertices;
  const size_t bw = size_t(x1 - x0) + 2, bh = size_t(y1 - y0) + 2;
  if (!changes.empty() && bw * bh <= 16 * changes.size() + 64) {
    std::vector<uint8_t> mark(bw * bh, 0);
    for (const auto& change : changes) {
      const size_t i = size_t(change.first.y - y0) * bw + size_t(change.first.x - x0);
      mark[i] = mark[i + 1] = mark[i + bw] = mark[i + bw + 1] = 1;
    }
    for (size_t j = 0; j < bh; ++j)
      for (size_t i = 0; i < bw; ++i)
        if (mark[j * bw + i])
          vertices.push_back(uint64_t(uint32_t(y0 + int(j))) << 32 | uint32_t(x0 + int(i)));
  } else {
    vertices.reserve(4 * changes.size());
    for (const auto& change : changes) {
      const Cell c = change.first;
      for (int vy = c.y; vy <= c.y + 1; ++vy)
        for (int vx = c.x; vx <= c.x + 1; ++vx)
          vertices.push_back(uint64_t(uint32_t(vy)) << 32 | uint32_t(vx));
    }
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  }
  for (const uint64_t key : vertices) {
    const int vx = int(uint32_t(key)), vy = int(key >> 32);
    const bool blocked = grid.is_blocked_vertex(vx, vy), corner = grid.is_convex_corner(vx, vy);
    los.vertices_.set(vx, vy, blocked);
    los.vertices_t_.set(vy, vx, blocked);
    for (int k = 0; k < 4; ++k) {
      const int mx = k & 1 ? w - vx : vx, my = k & 2 ? h - vy : vy;
      frames[k].vertices.set(mx, my, blocked);
      frames[k].corners.set(mx, my, corner);
    }
  }
}

std::string GraphUpdater::geometry_difference(const TangentGraph& a, const TangentGraph& b) {
  if (!(a.grid_ == b.grid_)) return "the maps differ";
  if (!(a.los_.cells_ == b.los_.cells_) || !(a.los_.cells_t_ == b.los_.cells_t_) ||
      !(a.los_.vertices_ == b.los_.vertices_) || !(a.los_.vertices_t_ == b.los_.vertices_t_))
    return "the line-of-sight planes differ";
  for (int k = 0; k < 4; ++k) {
    const auto &fa = a.scanner_.frames_[k], &fb = b.scanner_.frames_[k];
    if (!(fa.cells == fb.cells) || !(fa.vertices == fb.vertices) || !(fa.corners == fb.corners))
      return "the scanner's planes differ (frame " + std::to_string(k) + ")";
  }
  if (a.word_prefix_ != b.word_prefix_) return "the node lookups differ";
  if (a.regions_.count() != b.regions_.count()) return "the region counts differ";
  for (int y = 0; y < a.grid_.height(); ++y)
    for (int x = 0; x < a.grid_.width(); ++x)
      if (a.regions_.label({x, y}) != b.regions_.label({x, y}))
        return "the region of cell (" + std::to_string(x) + ", " + std::to_string(y) + ") differs";
  return {};
}

// Room for `slots` edge slots and some more in g's edge arrays, so that lists moving to the end
// seldom need new memory: a new array is a new mapping, and its pages faulted in cost far more
// than an update (docs/dynamic.md). Half as much again, about what the unused slots may reach
// before a defragmentation: the pages beyond the arrays' end are only mapped, never touched.
void GraphUpdater::reserve_edges(TangentGraph& g, size_t slots) {
  if (g.targets_.capacity() >= slots && g.lengths_.capacity() >= slots &&
      g.succ_.capacity() >= 2 * slots && g.reverse_.capacity() >= slots)
    return;
  const size_t room = slots + slots / 2 + 1024;
  g.targets_.reserve(room);
  g.lengths_.reserve(room);
  g.succ_.reserve(2 * room);
  g.reverse_.reserve(room);
}

void GraphUpdater::defragment(TangentGraph& g, std::vector<NodeId>& order,
                              std::vector<EdgeId>& shift) {
  const size_t n = g.nodes_.size();
  order.resize(n);
  for (NodeId u = 0; u < n; ++u) order[u] = u;
  std::sort(order.begin(), order.end(),
            [&](NodeId a, NodeId b) { return g.offsets_[a] < g.offsets_[b]; });
  // Each list moves down (the slots are disjoint: the ones before it fill at most the room
  // below it), so copying front to back never overwrites one not yet moved.
  shift.resize(n);
  EdgeId at = 0;
  for (const NodeId u : order) {
    const EdgeId b = g.offsets_[u], e = g.ends_[u];
    const EdgeId slot = EdgeId(std::min<uint64_t>(g.slot_end_[u] - b, room(e - b)));
    std::copy(g.targets_.begin() + b, g.targets_.begin() + e, g.targets_.begin() + at);
    std::copy(g.lengths_.begin() + b, g.lengths_.begin() + e, g.lengths_.begin() + at);
    std::copy(g.succ_.begin() + 2 * size_t{b}, g.succ_.begin() + 2 * size_t{e},
              g.succ_.begin() + 2 * size_t{at});
    std::copy(g.reverse_.begin() + b, g.reverse_.begin() + e, g.reverse_.begin() + at);
    shift[u] = b - at;
    g.offsets_[u] = at;
    g.ends_[u] = at + (e - b);
    g.slot_end_[u] = at + slot;
    at += slot;
  }
  // Reverses and successor ranges point into the target's list: moved by its shift.
  for (NodeId u = 0; u < n; ++u)
    for (EdgeId e = g.offsets_[u]; e < g.ends_[u]; ++e) {
      const EdgeId d = shift[g.targets_[e]];
      g.reverse_[e] -= d;
      g.succ_[2 * size_t{e}] -= d;
      g.succ_[2 * size_t{e} + 1] -= d;
    }
  g.targets_.resize(at);
  g.lengths_.resize(at);
  g.succ_.resize(2 * size_t{at});
  g.reverse_.resize(at);
  g.offsets_[n] = at;
  g.free_slots_.clear();
}

// What makes g's edge arrays equal to old's. When g is the graph old was updated from, or one
// updated from old (up to two levels each way), only the slots the deltas on the way changed
// are copied, and the slots beyond the common ancestor's.
GraphUpdater::SyncPlan GraphUpdater::plan_sync(const TangentGraph& g, const TangentGraph& old) {
  // The graphs g and old came from, up to two levels each, with the deltas on the way: where the
  // two chains meet, g and old differ only in those deltas' slots and the slots beyond the
  // common ancestor's.
  struct Level {
    const char* version;
    std::vector<const UpdateDelta*> deltas;  // from the graph up to this ancestor
  };
  const auto chain = [](const TangentGraph& x) {
    std::vector<Level> c;
    if (!x.version_) return c;
    c.push_back({x.version_.get(), {}});
    for (const UpdateDelta* d = x.delta_.get(); d && d->parent; d = d->up.get()) {
      std::vector<const UpdateDelta*> deltas = c.back().deltas;
      deltas.push_back(d);
      c.push_back({d->parent.get(), std::move(deltas)});
    }
    return c;
  };
  const std::vector<Level> cg = chain(g), co = chain(old);
  const Level *lg = nullptr, *lo = nullptr;
  for (const Level& a : cg) {
    for (const Level& b : co)
      if (a.version == b.version) {
        lg = &a;
        lo = &b;
        break;
      }
    if (lg) break;
  }
  SyncPlan plan;
  const size_t m = old.targets_.size();
  if (!lg) {
    plan.work = m;
    return plan;
  }
  plan.used = lg->deltas;
  plan.used.insert(plan.used.end(), lo->deltas.begin(), lo->deltas.end());
  size_t ancestor = m;  // the common ancestor's slots: those of the last parent on either path
  if (!lg->deltas.empty()) ancestor = lg->deltas.back()->parent_slots;
  if (!lo->deltas.empty()) ancestor = lo->deltas.back()->parent_slots;
  plan.had = std::min({g.targets_.size(), m, ancestor});
  plan.work = m - plan.had;
  for (const UpdateDelta* d : plan.used) {
    for (const auto& [a, b] : d->ranges) plan.work += b - a;
    plan.work += 4 * d->singles.size() + d->retargeted.size();  // scattered: a miss each
  }
  if (plan.used.empty()) plan.used.push_back(nullptr);  // nothing to copy (g is a copy of old)
  return plan;
}

void GraphUpdater::run_sync(TangentGraph& g, const TangentGraph& old, const SyncPlan& plan) {
  if (plan.used.empty()) {
    reserve_edges(g, old.targets_.size());
    g.targets_.assign(old.targets_.begin(), old.targets_.end());
    g.lengths_.assign(old.lengths_.begin(), old.lengths_.end());
    g.succ_.assign(old.succ_.begin(), old.succ_.end());
    g.reverse_.assign(old.reverse_.begin(), old.reverse_.end());
    return;
  }
  const size_t m = old.targets_.size(), had = plan.had;
  g.targets_.resize(m);
  g.lengths_.resize(m);
  g.succ_.resize(2 * m);
  g.reverse_.resize(m);
  const auto copy = [&](size_t a, size_t b) {
    std::copy(old.targets_.begin() + a, old.targets_.begin() + b, g.targets_.begin() + a);
    std::copy(old.lengths_.begin() + a, old.lengths_.begin() + b, g.lengths_.begin() + a);
    std::copy(old.succ_.begin() + 2 * a, old.succ_.begin() + 2 * b, g.succ_.begin() + 2 * a);
    std::copy(old.reverse_.begin() + a, old.reverse_.begin() + b, g.reverse_.begin() + a);
  };
  for (const UpdateDelta* d : plan.used) {
    if (!d) continue;
    for (const auto& [a, b] : d->ranges)
      if (a < had) copy(a, std::min<size_t>(b, had));
    constexpr size_t kAhead = 16;  // the singles lie all over the arrays: fetched ahead
    for (size_t i = 0; i < d->singles.size(); ++i) {
      if (i + kAhead < d->singles.size() && d->singles[i + kAhead] < had) {
        const EdgeId f = d->singles[i + kAhead];
        __builtin_prefetch(old.succ_.data() + 2 * size_t{f});
        __builtin_prefetch(old.reverse_.data() + f);
        __builtin_prefetch(g.succ_.data() + 2 * size_t{f}, 1);
        __builtin_prefetch(g.reverse_.data() + f, 1);
      }
      const EdgeId e = d->singles[i];
      if (e < had) {
        g.succ_[2 * size_t{e}] = old.succ_[2 * size_t{e}];
        g.succ_[2 * size_t{e} + 1] = old.succ_[2 * size_t{e} + 1];
        g.reverse_[e] = old.reverse_[e];
      }
    }
    for (const EdgeId e : d->retargeted)
      if (e < had) g.targets_[e] = old.targets_[e];
  }
  if (had < m) copy(had, m);  // slots the common ancestor did not have
}

TangentGraph GraphUpdater::run(const TangentGraph& old, const Grid& grid,
                               const std::vector<std::pair<Cell, bool>>& changes,
                               UpdateStats& stats, TangentGraph* spare, unsigned threads) {
  const std::vector<Area> areas = group_changes(changes);
  stats.changed_cells = changes.size();
  stats.areas = areas.size();
  TangentGraph g;
  if (spare) {  // its memory (no fresh pages) and, when it is old's parent or child, its data
    g = std::move(*spare);
    *spare = TangentGraph();
  }
  if (!g.scratch_.memory) g.scratch_.memory = std::make_unique<UpdateScratch>();
  UpdateScratch& s = *g.scratch_.memory;
  // The spare's delta (when it is old's child) is dropped with the spare below: held meanwhile.
  const std::shared_ptr<const UpdateDelta> spare_delta = g.delta_;
  // g's edge arrays made old's: a large copy on a second thread, beside the work up to the
  // writing of the lists (which reads old and writes none of g's edge arrays).
  const SyncPlan plan = plan_sync(g, old);
  // The update's second thread, started at the first part given to it and kept for the next
  // (declared after g, the tasks after it: one still running is waited for before what it
  // works on is destroyed).
  detail::Helper helper;
  // Whether work of `size` goes to two threads: from `least`, or a quarter of that once the
  // second thread runs (no start to pay: on London_2_512 that took 15 to 22% off freeing, on
  // London_2_1024 up to 10%). Asked only for large work, as the hardware's thread count is read
  // from the system.
  int hardware = -1;
  const auto threaded = [&](size_t size, size_t least) {
    if (helper.running()) least /= 4;
    if (size < least || threads == 1) return false;
    if (threads >= 2) return true;
    if (hardware < 0) hardware = int(std::thread::hardware_concurrency());
    return hardware >= 2;
  };
  auto sync = [&] { run_sync(g, old, plan); };
  detail::Helper::Task syncing(sync);
  if (threaded(plan.work, kParallelSync))
    helper.offer(syncing);
  else
    helper.finish(syncing);  // here, now
  patch_geometry(g, old, grid, changes, plan.used);
  g.version_ = std::make_shared<const char>();
  g.nodes_ = old.nodes_;
  g.offsets_ = old.offsets_;
  g.ends_ = old.ends_;
  g.reach_ = old.reach_;
  if (old.slot_end_.empty())
    g.slot_end_ = old.ends_;
  else
    g.slot_end_ = old.slot_end_;
  g.free_slots_ = old.free_slots_;
  std::vector<std::pair<EdgeId, EdgeId>>& released = s.released;
  released.clear();
  const auto in_area = [&](int vx, int vy) {
    for (const Area& a : areas)
      if (a.has_vertex(vx, vy)) return true;
    return false;
  };
  // Slots written (the new delta): the changed lists' and single ones.
  auto delta = std::make_shared<UpdateDelta>();
  delta->parent = old.version_;
  delta->parent_slots = old.targets_.size();
  if (old.delta_) {  // old's own delta, one level only
    auto up = std::make_shared<UpdateDelta>(*old.delta_);
    up->up.reset();
    delta->up = std::move(up);
  }
  std::vector<std::pair<EdgeId, EdgeId>>& written = delta->ranges;
  std::vector<EdgeId>& written_single = delta->singles;
  for (const auto& change : changes) delta->cells.push_back(change.first);

  // ---- nodes: ids are kept. An old corner at an area that is no longer the same corner leaves
  // a hole, a new corner at an area fills one (or is appended), the last nodes move into the
  // holes left over. ----
  const size_t n0 = old.nodes_.size();
  std::vector<NodeId>& to_new = s.to_new;  // per old node
  to_new.assign(n0, kNone);
  std::vector<NodeId>& holes = s.holes;
  holes.clear();
  for (const Area& a : areas) {
    // The old nodes at the area: few, found by the old lookup.
    for (int vy = a.y0; vy <= a.y1 + 1; ++vy)
      for (int vx = a.x0; vx <= a.x1 + 1; ++vx) {
        const int64_t u = old.node_at(vx, vy);
        if (u < 0) continue;
        if (grid.is_convex_corner(vx, vy) &&
            corner_quadrant(grid, vx, vy) == old.nodes_[size_t(u)].quadrant)
          continue;  // kept, with its id
        holes.push_back(NodeId(u));
      }
  }
  std::sort(holes.begin(), holes.end());
  holes.erase(std::unique(holes.begin(), holes.end()), holes.end());
  for (size_t u = 0; u < n0; ++u) to_new[u] = NodeId(u);
  for (const NodeId h : holes) to_new[h] = kNone;
  // The corners at the areas that are new: into the holes (lowest first), then appended.
  size_t next_hole = 0;
  size_t n = n0;
  std::vector<uint8_t>& is_new = s.is_new;  // per id: a corner the old graph did not have
  is_new.assign(n0, 0);
  for (const Area& a : areas)
    for (int vy = a.y0; vy <= a.y1 + 1; ++vy)
      for (int vx = a.x0; vx <= a.x1 + 1; ++vx) {
        if (!grid.is_convex_corner(vx, vy)) continue;
        const int64_t u = old.node_at(vx, vy);
        if (u >= 0 && to_new[size_t(u)] != kNone) continue;  // a kept corner
        const Node node{vx, vy, corner_quadrant(grid, vx, vy)};
        NodeId id;
        if (next_hole < holes.size()) {
          id = holes[next_hole++];
          g.nodes_[id] = node;
          g.ends_[id] = g.offsets_[id];  // the slot of the corner it replaces, empty
        } else {
          id = NodeId(n++);
          g.nodes_.push_back(node);
          g.offsets_.insert(g.offsets_.end() - 1, g.offsets_.back());
          g.ends_.push_back(g.offsets_.back());
          g.slot_end_.push_back(g.offsets_.back());  // no slot
          g.reach_.push_back({});                    // set with its list
          is_new.push_back(0);
        }
        is_new[id] = 1;
      }
  // Holes left over: the last nodes move in (their slots with them), the tail is dropped.
  std::vector<std::pair<NodeId, NodeId>>& moved = s.moved;  // (old id, new id)
  moved.clear();
  {
    std::vector<uint8_t>& hole = s.hole;
    hole.assign(n, 0);
    for (size_t i = next_hole; i < holes.size(); ++i) {
      const NodeId h = holes[i];
      hole[h] = 1;
      // Its slot is given up: the node moving into the id brings its own, or the id is dropped.
      if (g.offsets_[h] < g.slot_end_[h]) released.push_back({g.offsets_[h], g.slot_end_[h]});
    }
    for (size_t i = next_hole; i < holes.size(); ++i) {
      const NodeId h = holes[i];
      while (n > 0 && hole[n - 1]) --n;
      if (h >= n) break;
      const NodeId last = NodeId(n - 1);
      g.nodes_[h] = g.nodes_[last];
      g.offsets_[h] = g.offsets_[last];
      g.ends_[h] = g.ends_[last];
      g.slot_end_[h] = g.slot_end_[last];
      g.reach_[h] = g.reach_[last];
      hole[h] = 0;
      if (is_new[last]) {  // a new corner in an earlier hole: it has no edges yet
        is_new[h] = 1;
        is_new[last] = 0;
      } else {  // `last` < n0: nodes are appended only when no hole is left
        to_new[last] = h;
        moved.push_back({last, h});
      }
      --n;
    }
    const EdgeId slots = g.offsets_.back();
    g.nodes_.resize(n);
    g.offsets_.resize(n);
    g.offsets_.push_back(slots);
    g.ends_.resize(n);
    g.slot_end_.resize(n);
    g.reach_.resize(n);
  }
  std::vector<NodeId>& to_old = s.to_old;  // per new node
  to_old.assign(n, kNone);
  for (size_t u = 0; u < n0; ++u)
    if (to_new[u] != kNone) to_old[to_new[u]] = NodeId(u);
  std::vector<uint8_t>& at_area = s.at_area;  // per new node: a corner at an area (scanned in full)
  at_area.assign(n, 0);
  for (NodeId u = 0; u < n; ++u) at_area[u] = in_area(g.nodes_[u].vx, g.nodes_[u].vy);
  // The node lookup, rank (row-major) to id: the old one without the holes, renamed, with the
  // new corners merged in by position.
  {
    std::vector<NodeId>& added_ids = s.added_ids;
    added_ids.clear();
    for (NodeId u = 0; u < n; ++u)
      if (u < is_new.size() && is_new[u]) added_ids.push_back(u);
    const auto row_major = [&](NodeId a, NodeId b) {
      const Node &na = g.nodes_[a], &nb = g.nodes_[b];
      return na.vy != nb.vy ? na.vy < nb.vy : na.vx < nb.vx;
    };
    std::sort(added_ids.begin(), added_ids.end(), row_major);
    std::vector<NodeId>& ranks = g.rank_node_;
    ranks.resize(n0 + added_ids.size());
    size_t a = 0, k = 0;
    for (size_t r = 0; r < n0; ++r) {
      const NodeId id = to_new[old.rank_node_.empty() ? r : old.rank_node_[r]];
      if (id == kNone) continue;
      while (a < added_ids.size() && row_major(added_ids[a], id)) ranks[k++] = added_ids[a++];
      ranks[k++] = id;
    }
    while (a < added_ids.size()) ranks[k++] = added_ids[a++];
    if (k != n) throw std::logic_error("graph update: the node lookup lost a node");
    ranks.resize(n);
  }
  // ---- edge changes: (a, b) pairs of new ids, both directions ----
  std::vector<std::pair<NodeId, NodeId>>&removed = s.removed, &added = s.added;
  removed.clear();
  added.clear();
  std::vector<uint8_t>& touched = s.touched;  // a list that may have changed
  touched.assign(n, 0);
  // The lists with an edge to an old corner at an area, found in that corner's list: those
  // edges are left to the scans from the area corners.
  for (const Area& a : areas) {
    for (int vy = a.y0; vy <= a.y1 + 1; ++vy)
      for (int vx = a.x0; vx <= a.x1 + 1; ++vx) {
        const int64_t u = old.node_at(vx, vy);
        if (u < 0) continue;
        for (EdgeId e = old.offsets_[size_t(u)]; e < old.ends_[size_t(u)]; ++e)
          if (const NodeId w = to_new[old.targets_[e]]; w != kNone) touched[w] = 1;
      }
  }
  // Old edges through an area between corners away from the areas. Where cells were only freed
  // they are all kept (freeing cells never makes a legal segment illegal, and their ends keep
  // their quadrants; the cone scans below find them again, and the merge keeps the old entry).
  // Through an area with blocked cells: dropped when the area also has freed cells (the cone
  // scans below find them again if they are still edges), else kept when still legal
  // (blocking cells adds no legal segment and leaves the ends' quadrants). They are found from
  // their ends that are not below the area (one end of each is not), each in the cone from u
  // toward the area: a contiguous (circular) part of u's list. In an area whose cells are all
  // blocked now (a block), a segment through the inside is illegal; only one along its sides or
  // through a corner needs the walk.
  std::vector<uint8_t> full(areas.size(), 0);
  for (size_t k = 0; k < areas.size(); ++k) {
    const Area& a = areas[k];
    bool all = !a.freed;
    for (int r = a.y0; all && r <= a.y1; ++r)
      all = grid.cells().find_clear_in_row(r, a.x0, a.x1) > a.x1;
    full[k] = all;
  }
  const auto check = [&](size_t u, EdgeId e, const Area& area,
                         std::vector<std::pair<NodeId, NodeId>>& out, size_t& checked) {
    const NodeId v = old.targets_[e];
    const NodeId nu = to_new[u], nv = to_new[v];
    if (nv == kNone || at_area[nv]) return;
    if (v < u && old.nodes_[v].vy <= area.y1 + 1) return;  // found from v too
    const Point pu = old.nodes_[u].point(), pv = old.nodes_[v].point();
    bool through = false, through_freed = false;
    for (const Area& a : areas)
      if (a.touches(pu, pv)) {
        through = true;
        through_freed = through_freed || a.freed;
      }
    if (!through) return;
    ++checked;
    // Legal before; only the areas' cells changed, so only the tests there can fail now.
    bool legal = !through_freed;
    const int64_t adx = pv.x > pu.x ? pv.x - pu.x : pu.x - pv.x;
    const int64_t ady = pv.y > pu.y ? pv.y - pu.y : pu.y - pv.y;
    for (size_t k = 0; k < areas.size() && legal; ++k) {
      const Area& a = areas[k];
      if (!a.touches(pu, pv)) continue;
      if (full[k] && a.crosses_inside(pu, pv)) {  // through a blocked cell
        legal = false;
        break;
      }
      legal = adx >= ady ? still_legal_shallow(g.los_.cells_, g.los_.vertices_, pu, pv, a.x0, a.y0,
                                               a.x1, a.y1)
                         : still_legal_shallow(g.los_.cells_t_, g.los_.vertices_t_, {pu.y, pu.x},
                                               {pv.y, pv.x}, a.y0, a.x0, a.y1, a.x1);
    }
    if (!legal) {
      out.push_back({nu, nv});
      out.push_back({nv, nu});
    }
  };
  // The cones to search: u away from the areas, not below the area (found from the other end)
  // and its box, which holds every edge at it, meeting the area (most miss it).
  std::vector<std::pair<NodeId, uint32_t>>& cones = s.cones;
  cones.clear();
  for (size_t u = 0; u < n0; ++u) {
    const NodeId nu = to_new[u];
    if (nu == kNone || at_area[nu]) continue;
    const TangentGraph::Reach& reach = old.reach_[u];
    for (uint32_t k = 0; k < areas.size(); ++k) {
      const Area& a = areas[k];
      if (!a.blocked || old.nodes_[u].vy > a.y1 + 1) continue;
      if (reach.x0 > a.x1 + 1 || reach.x1 < a.x0 || reach.y0 > a.y1 + 1 || reach.y1 < a.y0)
        continue;
      cones.push_back({NodeId(u), k});
    }
  }
  size_t checked[2] = {0, 0};
  s.parts[1].removed.clear();
  const auto search_part = [&](int t, size_t i0, size_t i1) {
    std::vector<std::pair<NodeId, NodeId>>& out = s.parts[t].removed;
    out.clear();
    for (size_t i = i0; i < i1; ++i) {
      const size_t u = cones[i].first;
      const Area& a = areas[cones[i].second];
      const Point pu = old.nodes_[u].point();
      const AngleLess order{-old.nodes_[u].quadrant.dir()};
      const EdgeId b0 = old.offsets_[u], b1 = old.ends_[u];
      const auto first_not_before = [&](Point d) {  // first edge whose angle is not below d's
        EdgeId lo = b0, hi = b1;
        while (lo < hi) {
          const EdgeId m = lo + (hi - lo) / 2;
          if (order(old.nodes_[old.targets_[m]].point() - pu, d))
            lo = m + 1;
          else
            hi = m;
        }
        return lo;
      };
      const auto first_after = [&](Point d) {  // first edge whose angle is above d's
        EdgeId lo = b0, hi = b1;
        while (lo < hi) {
          const EdgeId m = lo + (hi - lo) / 2;
          if (!order(d, old.nodes_[old.targets_[m]].point() - pu))
            lo = m + 1;
          else
            hi = m;
        }
        return lo;
      };
      // u lies outside the closed rectangle, so its directions span less than 180 degrees:
      // from the corner with every other one counter-clockwise of it to the opposite extreme.
      const Point c[4] = {Point{a.X0(), a.Y0()} - pu, Point{a.X1(), a.Y0()} - pu,
                          Point{a.X0(), a.Y1()} - pu, Point{a.X1(), a.Y1()} - pu};
      Point lo = c[0], hi = c[0];
      for (const Point& d : c) {
        if (cross(lo, d) < 0) lo = d;
        if (cross(hi, d) > 0) hi = d;
      }
      // Most cones hold no edge: the first edge at or after lo already lies past hi.
      const auto past_hi = [&](EdgeId e) {
        return order(hi, old.nodes_[old.targets_[e]].point() - pu);
      };
      const EdgeId from = first_not_before(lo);
      if (order(hi, lo)) {  // the cone wraps past the list's start
        for (EdgeId e = from; e < b1; ++e) check(u, e, a, out, checked[t]);
        if (b0 < b1 && !past_hi(b0))
          for (EdgeId e = b0, to = first_after(hi); e < to; ++e) check(u, e, a, out, checked[t]);
      } else if (from < b1 && !past_hi(from)) {
        for (EdgeId e = from, to = first_after(hi); e < to; ++e) check(u, e, a, out, checked[t]);
      }
    }
  };
  run_in_parts(helper, threaded(cones.size(), kParallelCones), cones.size() / 2, cones.size(),
               search_part);
  stats.checked_edges += checked[0] + checked[1];
  for (const auto& part : s.parts)
    for (const auto& [a, b] : part.removed) {
      removed.push_back({a, b});
      touched[a] = 1;
    }
  const VisibilityScanner& scanner = g.scanner_;
  // Every direction from the corners at the areas (the tangent ones: the two side quadrants of
  // the blocked cell, their axes included, and both horizontal rays), on two threads when there
  // are many, each with its own output.
  std::vector<NodeId>& rescanned = s.rescanned;
  rescanned.clear();
  for (NodeId u = 0; u < n; ++u)
    if (at_area[u]) rescanned.push_back(u);
  stats.rescanned_nodes += rescanned.size();
  for (auto& part : s.parts) part.added.clear();
  const auto rescan = [&](size_t i, unsigned part) {
    std::vector<std::pair<NodeId, NodeId>>& out = s.parts[part].added;
    const NodeId u = rescanned[i];
    const Point pu = g.nodes_[u].point();
    const int t = g.nodes_[u].quadrant.type();
    const auto visit = [&](int vx, int vy) {
      const int64_t w = g.node_at(vx, vy);
      if (w < 0 || NodeId(w) == u) return;
      const Point d = vertex_point(vx, vy) - pu;
      if (!tangent_direction(g.nodes_[u].quadrant, d) ||
          !tangent_direction(g.nodes_[size_t(w)].quadrant, d))
        return;
      out.push_back({u, NodeId(w)});
      // An area corner's own scan adds the other direction.
      if (!at_area[size_t(w)]) out.push_back({NodeId(w), u});
    };
    VisibilityScanner::ScanBuffer& buf = s.parts[part].buf;
    scanner.scan_quadrant(pu, -t, 1, true, buf, visit);
    scanner.scan_quadrant(pu, t, -1, true, buf, visit);
    scanner.scan_horizontal(pu, 1, visit);
    scanner.scan_horizontal(pu, -1, visit);
  };
  detail::parallel_for(helper, threaded(rescanned.size(), kParallelRescans), rescanned.size(),
                       kRescansPerChunk, rescan);
  for (const NodeId u : rescanned) touched[u] = 1;
  for (const auto& part : s.parts)
    for (const auto& [a, b] : part.added) {
      added.push_back({a, b});
      touched[a] = 1;
    }
  // The other corners toward each area with freed cells: the edges through it now. Only the
  // corners that may see the area are scanned, each only toward the parts of the sides it may
  // see them through and only downward: an edge through the area from u outside first meets the
  // closed rectangle at a point p of a side whose outer open half-plane holds u, and the segment
  // from u to p, p left out, is legal in the changed map (outside the closed rectangle the two
  // maps agree); scan_from_piece, from pieces of each side, visits every such u with a part of
  // the side holding p (and more). The edge's other end is such a corner too, so each edge is
  // scanned from one end: the upper one (the left one when it is horizontal).
  const int64_t W2 = 2 * int64_t{grid.width()};
  using Candidate = UpdateScratch::Candidate;
  std::vector<Candidate>& candidates = s.candidates;
  std::vector<uint32_t>& candidate_of = s.candidate_of;
  candidate_of.assign(n, kNone);
  for (const Area& a : areas) {
    if (!a.freed) continue;
    candidates.clear();
    // Side k on grid line js, of the cells lo .. hi (columns, or rows when transposed), and the
    // half-plane beyond it (dir_y): its pieces, each scanned toward falling x (in the transposed
    // plane: a falling y, the corners above the piece or level with it) and, when both_ways,
    // toward growing x.
    std::vector<UpdateScratch::PieceJob>& jobs = s.piece_jobs;
    jobs.clear();
    const auto side = [&](int k, int js, int dir_y, int lo, int hi, bool both_ways) {
      for (int64_t pa = 2 * int64_t{lo}; pa < 2 * int64_t{hi} + 2; pa += 2 * kPiece) {
        const int64_t pb = std::min<int64_t>(pa + 2 * kPiece, 2 * int64_t{hi} + 2);
        jobs.push_back({k, js, dir_y, -1, pa, pb});
        if (both_ways) jobs.push_back({k, js, dir_y, 1, pa, pb});
      }
    };
    // Each edge is scanned from its upper end (its left one when it is horizontal): that end u
    // sees the area from above it (through the upper side) or beside it (through the left or
    // the right side, in a direction whose y does not fall), never through the lower side.
    side(0, a.y0, -1, a.x0, a.x1, true);
    side(2, a.x0, -1, a.y0, a.y1, false);     // left, transposed: x is the map's y
    side(3, a.x1 + 1, 1, a.y0, a.y1, false);  // right
    // The piece scans, on two threads when there are several (each noting the corners it
    // reports with their parts of the side), then gathered per corner.
    const auto piece = [&](size_t i, unsigned t) {
      const UpdateScratch::PieceJob job = jobs[i];
      const bool transposed = job.k >= 2;
      const BitPlane& cells = transposed ? g.los_.cells_t_ : g.los_.cells_;
      std::vector<UpdateScratch::Seen>& seen = s.parts[t].seen;
      // Corner (ci, cj) of the plane, seen from the part x0 .. x1 of the piece, toward the line
      // on side dir_y: its node when it is one outside the areas that an edge through the part
      // could leave tangentially (sign(dx) * sign(dy) * type <= 0, the same transposed: dy has
      // the sign -dir_y, dx that of x0 - 2i .. x1 - 2i, one sign unless the part lies across
      // the corner's column).
      const int toward = -job.dir_y;
      scan_from_piece(cells, job.js, job.dir_y, job.pa, job.pb, job.dir_x, {{0, 1}, {1, 0}},
                      s.parts[t].piece_scan,
                      [&](int ci, int cj, int64_t x0, int64_t x1, const PieceScan::Interval&) {
                        const int64_t u = transposed ? g.node_at(cj, ci) : g.node_at(ci, cj);
                        if (u < 0 || at_area[size_t(u)]) return;
                        const int64_t dx0 = x0 - 2 * int64_t{ci}, dx1 = x1 - 2 * int64_t{ci};
                        if ((dx0 > 0 || dx1 < 0) &&
                            (dx0 > 0 ? 1 : -1) * toward * g.nodes_[size_t(u)].quadrant.type() > 0)
                          return;
                        seen.push_back({NodeId(u), job.k, x0, x1});
                      });
    };
    for (auto& part : s.parts) part.seen.clear();
    detail::parallel_for(helper, threaded(jobs.size(), kParallelPieces), jobs.size(), 1, piece);
    for (const auto& part : s.parts)
      for (const UpdateScratch::Seen& v : part.seen) {
        uint32_t& c = candidate_of[v.u];
        if (c == kNone) {
          c = uint32_t(candidates.size());
          Candidate fresh{v.u, {}, {}};
          for (int q = 0; q < 4; ++q) {
            fresh.lo[q] = std::numeric_limits<int64_t>::max();
            fresh.hi[q] = std::numeric_limits<int64_t>::min();
          }
          candidates.push_back(fresh);
        }
        Candidate& cand = candidates[c];
        cand.lo[v.k] = std::min(cand.lo[v.k], v.x0);
        cand.hi[v.k] = std::max(cand.hi[v.k], v.x1);
      }
    // The scans, on two threads when there are many (each with its own output), in chunks
    // taken by whichever is free: a scan's cost varies with how far its corner sees.
    for (auto& part : s.parts) {
      part.added.clear();
      part.scans = 0;
    }
    const auto scan_one = [&](unsigned t, size_t c) {
      std::vector<std::pair<NodeId, NodeId>>& out = s.parts[t].added;
      VisibilityScanner::ScanBuffer& sbuf = s.parts[t].buf;
      const Candidate& cand = candidates[c];
      const NodeId u = cand.u;
      const Node& nu = g.nodes_[u];
      const Point pu = nu.point();
      const auto visit = [&](int vx, int vy) {
        const int64_t w = g.node_at(vx, vy);
        if (w < 0 || NodeId(w) == u || at_area[size_t(w)]) return;
        const Point pw = vertex_point(vx, vy), d = pw - pu;
        if (!a.touches(pu, pw) || !tangent_direction(nu.quadrant, d) ||
            !tangent_direction(g.nodes_[size_t(w)].quadrant, d))
          return;
        out.push_back({u, NodeId(w)});
        out.push_back({NodeId(w), u});
      };
      // The box around the parts of the sides (doubled coordinates): the directions
      // from u to it hold every edge through the area that u may have.
      int64_t bx0 = std::numeric_limits<int64_t>::max(), by0 = bx0;
      int64_t bx1 = std::numeric_limits<int64_t>::min(), by1 = bx1;
      for (int k = 0; k < 4; ++k) {
        if (cand.lo[k] > cand.hi[k]) continue;
        const int64_t x0 = k < 2 ? cand.lo[k] : k == 2 ? a.X0() : a.X1();
        const int64_t x1 = k < 2 ? cand.hi[k] : x0;
        const int64_t y0 = k >= 2 ? cand.lo[k] : k == 0 ? a.Y0() : a.Y1();
        const int64_t y1 = k >= 2 ? cand.hi[k] : y0;
        bx0 = std::min(bx0, x0);
        bx1 = std::max(bx1, x1);
        by0 = std::min(by0, y0);
        by1 = std::max(by1, y1);
      }
      ++s.parts[t].scans;
      // Downward only: the side quadrant (-t, +1) (the other downward one is not
      // tangent at u), and the ray to the right.
      const int sx = -nu.quadrant.type();
      // The box and the source in the quadrant's canonical frame (dx >= 0, dy > 0).
      const int64_t x0 = sx > 0 ? pu.x : W2 - pu.x, y0 = pu.y;
      const int64_t ax0 = sx > 0 ? bx0 : W2 - bx1, ax1 = sx > 0 ? bx1 : W2 - bx0;
      if (by1 > y0 && ax1 >= x0) {  // some point of the box in this quadrant
        // Slopes dx/dy over the box's part in the quadrant: smallest at the least dx
        // and the largest dy, largest at the largest dx and the least dy (infinite
        // at dy = 0).
        const VisibilityScanner::Slope lo{std::max<int64_t>(ax0 - x0, 0), by1 - y0};
        const VisibilityScanner::Slope hi = by0 - y0 <= 0
                                                ? VisibilityScanner::Slope{1, 0}
                                                : VisibilityScanner::Slope{ax1 - x0, by0 - y0};
        scanner.scan_cone(pu, sx, 1, lo, hi, sbuf, visit);
      }
      if (pu.y >= by0 && pu.y <= by1 && bx1 > pu.x) scanner.scan_horizontal(pu, 1, visit);
    };
    detail::parallel_for(helper, threaded(candidates.size(), kParallelScans), candidates.size(),
                         kScansPerChunk, [&](size_t c, unsigned t) { scan_one(t, c); });
    stats.cone_scans += s.parts[0].scans + s.parts[1].scans;
    for (const auto& part : s.parts)
      for (const auto& [u, w] : part.added) {
        added.push_back({u, w});
        touched[u] = 1;
      }
    for (const Candidate& cand : candidates) candidate_of[cand.u] = kNone;
  }

  // ---- the new lists of the touched nodes; unchanged ones are not "changed" ----
  std::vector<uint32_t>&removed_at = s.removed_at, &added_at = s.added_at;
  std::vector<NodeId>&removed_to = s.removed_to, &added_to = s.added_to;
  group_by_first(removed, n, removed_at, removed_to);
  group_by_first(added, n, added_at, added_to);
  // Changed lists: list_of[u] indexes `lists` (kNone: unchanged), whose (begin, end) index `flat`.
  std::vector<uint32_t>& list_of = s.list_of;
  list_of.assign(n, kNone);
  const auto changed = [&](NodeId u) { return list_of[u] != kNone; };
  // Per entry of `flat`, the old edge it is (kNone: an added one); per changed list merged from
  // its old one, where each old edge went: pos[pos_base[u] + i] is the index in u's new list of
  // the i-th edge of its old list (kNone: dropped). They give the reverses without searching.
  // Per changed list (by its index in `lists`), the entries of `flat` that are added edges of a
  // merged list: extra_flat[extra_begin[i]] .. extra_flat[extra_begin[i + 1] - 1].
  std::vector<uint32_t>& pos_base = s.pos_base;
  pos_base.assign(n, kNone);
  // The touched lists of nodes [u0, u1) merged into m (list_of and pos_base relative to m's
  // own lists and pos).
  const auto merge_lists = [&](UpdateScratch::Merged& m, NodeId u0, NodeId u1) {
    std::vector<std::pair<uint32_t, uint32_t>>& lists = m.lists;
    std::vector<NodeId>&flat = m.flat, &ids = m.ids, &extra = m.extra;
    std::vector<EdgeId>&flat_src = m.flat_src, &pos = m.pos, &src_ids = m.src_ids, &at = m.at;
    std::vector<uint32_t>&extra_k = m.extra_k, &extra_flat = m.extra_flat,
    &extra_begin = m.extra_begin;
    std::vector<uint8_t>& gone = m.gone;  // the targets of u's removed edges, while u is merged
    lists.clear();
    flat.clear();
    m.listed.clear();
    flat_src.clear();
    pos.clear();
    extra_flat.clear();
    extra_begin.assign(1, 0);
    gone.assign(n, 0);
    m.changed = 0;
    for (NodeId u = u0; u < u1; ++u) {
      if (!touched[u]) continue;
      // The old list (in angular order) without the edges removed or to area corners, merged with
      // the edges added (in that order too: an added edge is never in the rest of the old list).
      const NodeId ou = to_old[u];
      const Point pu = g.nodes_[u].point();
      const AngleLess order{-g.nodes_[u].quadrant.dir()};
      const auto before = [&](NodeId a, NodeId b) {
        return order.list_less(g.nodes_[a].point() - pu, g.nodes_[b].point() - pu);
      };
      const auto rb = removed_to.begin() + removed_at[u],
                 re = removed_to.begin() + removed_at[u + 1];
      // The added edges in angular order, each once (a node is equal only to itself in the
      // order, so its copies end up side by side).
      extra.assign(added_to.begin() + added_at[u], added_to.begin() + added_at[u + 1]);
      std::sort(extra.begin(), extra.end(), before);
      extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
      // Written into buffers sized for the longest outcome (the old list and every added edge).
      const bool merged = ou != kNone && !at_area[u];
      const EdgeId b0 = merged ? old.offsets_[ou] : 0, b1 = merged ? old.ends_[ou] : 0;
      ids.resize(size_t{b1 - b0} + extra.size());
      src_ids.resize(ids.size());
      size_t k = 0, x = 0;
      extra_k.clear();
      const size_t pos_at = pos.size();
      pos.resize(pos_at + (b1 - b0));
      for (auto it = rb; it != re; ++it) gone[*it] = 1;
      if (merged) {
        // Where each added edge goes in the old list (binary searches: usually one or two edges
        // are added to a long list), then the old list with them merged in.
        at.clear();
        size_t kept = 0;
        for (const NodeId w : extra) {
          const EdgeId p = list_position(old, order, pu, g.nodes_[w].point() - pu,
                                         at.empty() ? b0 : at.back(), b1);
          // An old edge found again (through an area where cells were only freed): the old
          // entry stays.
          if (p < b1 && to_new[old.targets_[p]] == w && !at_area[w] && !gone[w]) continue;
          at.push_back(p);
          extra[kept++] = w;
        }
        extra.resize(kept);
        for (EdgeId e = b0; e < b1; ++e) {
          while (x < extra.size() && at[x] == e) {
            extra_k.push_back(uint32_t(k));
            ids[k] = extra[x++];
            src_ids[k++] = kNone;
          }
          const NodeId v = to_new[old.targets_[e]];
          if (v == kNone || at_area[v] || gone[v]) {
            pos[pos_at + (e - b0)] = kNone;
            continue;
          }
          pos[pos_at + (e - b0)] = EdgeId(k);
          ids[k] = v;
          src_ids[k++] = e;
        }
      }
      for (auto it = rb; it != re; ++it) gone[*it] = 0;
      while (x < extra.size()) {
        if (merged) extra_k.push_back(uint32_t(k));
        ids[k] = extra[x++];
        src_ids[k++] = kNone;
      }
      ids.resize(k);
      src_ids.resize(k);
      bool same = ou != kNone && old.nodes_[ou].quadrant == g.nodes_[u].quadrant &&
                  old.ends_[ou] - old.offsets_[ou] == ids.size();
      for (size_t i = 0; same && i < ids.size(); ++i)
        same = to_new[old.targets_[old.offsets_[ou] + i]] == ids[i];
      if (same) {
        pos.resize(pos_at);
        continue;
      }
      if (merged) pos_base[u] = uint32_t(pos_at);
      for (const uint32_t i : extra_k) extra_flat.push_back(uint32_t(flat.size()) + i);
      extra_begin.push_back(uint32_t(extra_flat.size()));
      list_of[u] = uint32_t(lists.size());
      lists.push_back({uint32_t(flat.size()), uint32_t(flat.size() + ids.size())});
      flat.insert(flat.end(), ids.begin(), ids.end());
      flat_src.insert(flat_src.end(), src_ids.begin(), src_ids.end());
      m.listed.push_back(u);
      ++m.changed;
    }
  };
  // On two threads when the lists are long, split where half the old entries lie before.
  const auto old_entries = [&](size_t u) -> size_t {
    return touched[u] && to_old[u] != kNone ? old.ends_[to_old[u]] - old.offsets_[to_old[u]] : 0;
  };
  size_t entries = 0;
  const auto large = [&] { return old.targets_.size() >= kParallelListsSlots || helper.running(); };
  if (threads != 1 && large())
    for (NodeId u = 0; u < n; ++u) entries += old_entries(u);
  const NodeId half =
      threaded(entries, kParallelMerge) ? NodeId(half_point(n, entries, old_entries)) : NodeId(n);
  run_in_parts(helper, half < n, half, n, [&](int part, size_t u0, size_t u1) {
    merge_lists(s.merged[part], NodeId(u0), NodeId(u1));
  });
  UpdateScratch::Merged& merged = s.merged[0];
  if (half < n) {  // the second part's lists appended to the first's
    const UpdateScratch::Merged& m = s.merged[1];
    const uint32_t lists0 = uint32_t(merged.lists.size()), flat0 = uint32_t(merged.flat.size()),
                   pos0 = uint32_t(merged.pos.size()), extra0 = uint32_t(merged.extra_flat.size());
    for (const NodeId u : m.listed) {
      list_of[u] += lists0;
      if (pos_base[u] != kNone) pos_base[u] += pos0;
    }
    for (const auto& [b, e] : m.lists) merged.lists.push_back({b + flat0, e + flat0});
    merged.flat.insert(merged.flat.end(), m.flat.begin(), m.flat.end());
    merged.flat_src.insert(merged.flat_src.end(), m.flat_src.begin(), m.flat_src.end());
    merged.pos.insert(merged.pos.end(), m.pos.begin(), m.pos.end());
    for (const uint32_t f : m.extra_flat) merged.extra_flat.push_back(f + flat0);
    for (size_t i = 1; i < m.extra_begin.size(); ++i)
      merged.extra_begin.push_back(m.extra_begin[i] + extra0);
    merged.changed += m.changed;
  }
  stats.changed_lists += merged.changed;
  const std::vector<std::pair<uint32_t, uint32_t>>& lists = merged.lists;
  const std::vector<NodeId>& flat = merged.flat;
  const std::vector<EdgeId>&flat_src = merged.flat_src, &pos = merged.pos;
  const std::vector<uint32_t>&extra_flat = merged.extra_flat, &extra_begin = merged.extra_begin;

  helper.finish(syncing);  // when the helper has not started it, here
  // ---- the arrays: the changed lists written in their slots (or, when they outgrow them, in
  // a free range or at the end of the arrays), the edges into them given their reverses and
  // successor ranges; everything else stays where it is ----
  // The changed lists' slots: the old one or, when a list outgrows it, a new one with room (the
  // arrays grown once for all of those that go to the end).
  std::vector<NodeId>& changed_nodes = s.changed_nodes;
  changed_nodes.clear();
  const auto outgrows = [&](NodeId u, uint32_t len) {
    return g.offsets_[u] + uint64_t{len} > g.slot_end_[u];
  };
  {
    // A list that outgrows its slot moves into the smallest free range that holds it with room,
    // or to the end of the arrays. The slot it leaves is free from the next update on (this
    // one's reads of the old graph's slots are not all done yet).
    const uint64_t at = g.targets_.size();
    uint64_t next = at;
    std::vector<std::pair<EdgeId, EdgeId>>& free_slots = g.free_slots_;
    for (NodeId u = 0; u < n; ++u) {
      if (!changed(u)) continue;
      changed_nodes.push_back(u);
      const uint32_t len = lists[list_of[u]].second - lists[list_of[u]].first;
      if (outgrows(u, len)) {
        if (g.offsets_[u] < g.slot_end_[u]) released.push_back({g.offsets_[u], g.slot_end_[u]});
        const uint64_t want = room(len);
        size_t best = free_slots.size();
        for (size_t i = 0; i < free_slots.size(); ++i) {
          const uint64_t size = free_slots[i].second - free_slots[i].first;
          if (size >= want && (best == free_slots.size() ||
                               size < free_slots[best].second - free_slots[best].first))
            best = i;
        }
        ++stats.moved_lists;
        if (best < free_slots.size()) {
          ++stats.refilled_slots;
          auto& [fb, fe] = free_slots[best];
          g.offsets_[u] = fb;
          g.slot_end_[u] = EdgeId(fb + want);
          fb = g.slot_end_[u];
          if (fe - fb < kLeastFreeSlots) {  // the rest is too small to hold a list: dropped
            free_slots[best] = free_slots.back();
            free_slots.pop_back();
          }
        } else {
          if (next + want > std::numeric_limits<EdgeId>::max())
            throw GraphTooLarge(n, next + want, 0, true);
          g.offsets_[u] = EdgeId(next);
          next += want;
          g.slot_end_[u] = EdgeId(next);
        }
      }
      g.ends_[u] = g.offsets_[u] + len;
      written.push_back({g.offsets_[u], g.ends_[u]});
    }
    reserve_edges(g, size_t(next));
    g.targets_.resize(size_t(next));
    g.lengths_.resize(size_t(next));
    g.succ_.resize(2 * size_t(next));
    g.reverse_.resize(size_t(next));
  }
  g.offsets_[n] = EdgeId(g.targets_.size());
  // The successor ranges of the edges into each changed list v: every edge into v is the
  // reverse of one of v's out-edges, and arrives from that edge's direction. taut_range's two
  // binary searches, done as one sweep: with q v's blocked cell, an out-edge in the first half
  // of v's angular order (angle t in [0, 180) from the direction away from q) has as successors
  // the second-half edges at angles below t + 180, a prefix of the second half growing with t;
  // one in the second half those of the first half above t - 180, a suffix starting later as t
  // grows. So each boundary only moves forward along the list (the same taut_turn tests).
  // range[f + i] is the range of the reverse of the i-th edge of v's list, whose entries start
  // at `flat` entry f; it is written with the reverses below (they lie all over the arrays:
  // each of their slots is visited once).
  std::vector<std::pair<EdgeId, EdgeId>>& range = s.range;
  range.resize(flat.size());
  const auto sweep = [&](NodeId v, uint32_t f) {
    const Node& nv = g.nodes_[v];
    const Point pv = nv.point();
    const AngleLess order{-nv.quadrant.dir()};
    const EdgeId b0 = g.offsets_[v], b1 = g.ends_[v];
    EdgeId mid = b0;
    while (mid < b1 && order.half(g.nodes_[g.targets_[mid]].point() - pv) == 0) ++mid;
    const auto taut = [&](Point from, EdgeId w) {
      return taut_turn(from, pv, g.nodes_[g.targets_[w]].point(), nv.quadrant);
    };
    EdgeId p = mid;
    for (EdgeId e = b0; e < mid; ++e) {  // successors [mid, p)
      const Point from = g.nodes_[g.targets_[e]].point();
      while (p < b1 && taut(from, p)) ++p;
      range[f + (e - b0)] = {mid, p};
    }
    p = b0;
    for (EdgeId e = mid; e < b1; ++e) {  // successors [p, mid)
      const Point from = g.nodes_[g.targets_[e]].point();
      while (p < mid && !taut(from, p)) ++p;
      range[f + (e - b0)] = {p, mid};
    }
  };
  // The work on the changed lists, over the lists [i0, i1) of changed_nodes: all of them on
  // this thread, or (many entries) split in two by entries, the second part on another thread.
  // Each part writes only its own lists' slots and the slots of edges into them (the reverse of
  // an edge between two changed lists is written from its end with the lower id).
  const bool two = large() && threaded(flat.size(), kParallelLists);
  const size_t split =
      !two ? changed_nodes.size() : half_point(changed_nodes.size(), flat.size(), [&](size_t c) {
        const auto [f0, f1] = lists[list_of[changed_nodes[c]]];
        return size_t{f1 - f0};
      });
  const auto in_parts = [&](auto&& part) {
    run_in_parts(helper, two, split, changed_nodes.size(), part);
  };
  in_parts([&](int, size_t i0, size_t i1) {
    for (size_t c = i0; c < i1; ++c) {
      const NodeId u = changed_nodes[c];
      const uint32_t b = lists[list_of[u]].first;
      const Node& nu = g.nodes_[u];
      const Point pu = nu.point();
      TangentGraph::Reach reach{nu.vx, nu.vy, nu.vx, nu.vy};
      uint32_t i = b;
      for (EdgeId e = g.offsets_[u]; e < g.ends_[u]; ++i, ++e) {
        const NodeId v = flat[i];
        g.targets_[e] = v;
        const Node& nv = g.nodes_[v];
        if (const EdgeId from = flat_src[i]; from != kNone) {
          g.lengths_[e] = old.lengths_[from];  // the same ends, the same formula
        } else {
          const Point d = nv.point() - pu;
          g.lengths_[e] = 0.5 * std::sqrt(double(dot(d, d)));
        }
        reach = {std::min(reach.x0, nv.vx), std::min(reach.y0, nv.vy), std::max(reach.x1, nv.vx),
                 std::max(reach.y1, nv.vy)};
      }
      g.reach_[u] = reach;
      sweep(u, b);
    }
  });
  // Edges of unchanged lists to a node that moved to another id: their targets.
  for (const auto& [from, to] : moved)
    for (EdgeId oe = old.offsets_[from]; oe < old.ends_[from]; ++oe) {
      const NodeId w = to_new[old.targets_[oe]];
      if (w == kNone || changed(w)) continue;
      const EdgeId r = old.reverse_[oe];  // w's list did not change or move
      g.targets_[r] = to;
      delta->retargeted.push_back(r);
    }
  const auto set_range = [&](EdgeId e, std::pair<EdgeId, EdgeId> r) {
    g.succ_[2 * size_t{e}] = r.first;
    g.succ_[2 * size_t{e} + 1] = r.second;
  };
  // Every edge at a changed list, both directions: its reverse found in the other end's list
  // (an unchanged one: through the old edge, found by id in v's old list; else by the lists'
  // angular order), and the range of one into an unchanged list taken from the old graph.
  // An edge into an unchanged list u was an edge of the old graph, and u's list is in its old
  // slot: v's old and new lists are both in angular order, so one walk along the old list finds
  // each such edge's old counterpart; its reverse is read from there. Those reverses lie all
  // over the arrays, so they are all found first and their slots fetched ahead.
  s.parts[1].singles.clear();  // left empty when everything runs on this thread
  in_parts([&](int t, size_t i0, size_t i1) {
    std::vector<UpdateScratch::Into>& into_unchanged = s.parts[t].into_unchanged;
    std::vector<EdgeId>& singles = s.parts[t].singles;
    into_unchanged.clear();
    singles.clear();
    for (size_t c = i0; c < i1; ++c) {
      const NodeId v = changed_nodes[c];
      const NodeId ov = to_old[v];
      EdgeId oe = ov != kNone ? old.offsets_[ov] : 0;
      const EdgeId oend = ov != kNone ? old.ends_[ov] : 0;
      const Point pv = g.nodes_[v].point();
      const uint32_t fv = lists[list_of[v]].first;
      for (EdgeId e = g.offsets_[v]; e < g.ends_[v]; ++e) {
        const NodeId u = g.targets_[e];
        const uint32_t f = fv + (e - g.offsets_[v]);
        const EdgeId from = flat_src[f];
        if (!changed(u)) {
          EdgeId src = from;
          if (src == kNone) {  // v's list was rescanned: the old edge by a walk along the old one
            while (oe < oend && to_new[old.targets_[oe]] != u) ++oe;
            if (oe == oend)
              throw std::logic_error("graph update: an unchanged list gained an edge");
            src = oe++;
          }
          into_unchanged.push_back({e, old.reverse_[src], src, f});
          continue;
        }
        if (u < v) continue;  // done from u's list
        // Edges between two changed lists: the reverse where the old one went, or among the
        // edges the other list gained, or by its angular order.
        const uint32_t lu = list_of[u];
        EdgeId lo;
        if (from != kNone && pos_base[u] != kNone) {  // both merged and the edge an old one
          const EdgeId r = old.reverse_[from];
          const EdgeId rel = pos[pos_base[u] + (r - old.offsets_[to_old[u]])];
          if (rel == kNone) throw std::logic_error("graph update: an edge without its reverse");
          lo = g.offsets_[u] + rel;
        } else if (pos_base[u] != kNone) {
          // An edge v's list gained: u's merged list gained it too, among a few added entries.
          lo = g.ends_[u];
          for (uint32_t i = extra_begin[lu]; i < extra_begin[lu + 1]; ++i)
            if (flat[extra_flat[i]] == v) {
              lo = g.offsets_[u] + (extra_flat[i] - lists[lu].first);
              break;
            }
        } else {
          const Point pu = g.nodes_[u].point(), d = pv - pu;
          const AngleLess order{-g.nodes_[u].quadrant.dir()};
          lo = list_position(g, order, pu, d, g.offsets_[u], g.ends_[u]);
        }
        if (lo >= g.ends_[u] || g.targets_[lo] != v)
          throw std::logic_error("graph update: an edge without its reverse");
        g.reverse_[e] = lo;
        g.reverse_[lo] = e;
        set_range(e, range[lists[lu].first + (lo - g.offsets_[u])]);
        set_range(lo, range[f]);
      }
    }
    constexpr size_t kAhead = 16;
    const size_t k = into_unchanged.size();
    singles.reserve(k);
    for (size_t i = 0; i < k; ++i) {
      if (i + kAhead < k) {
        const EdgeId f = into_unchanged[i + kAhead].lo;
        __builtin_prefetch(g.reverse_.data() + f, 1);
        __builtin_prefetch(g.succ_.data() + 2 * size_t{f}, 1);
      }
      // lo is the reverse of the old edge, in u's list (unchanged, in its old slot): its target
      // is v (the old one, renumbered when v moved).
      const auto [e, lo, oe, f] = into_unchanged[i];
      g.reverse_[e] = lo;
      g.reverse_[lo] = e;
      // The old edge's range, in the same slots.
      g.succ_[2 * size_t{e}] = old.succ_[2 * size_t{oe}];
      g.succ_[2 * size_t{e} + 1] = old.succ_[2 * size_t{oe} + 1];
      set_range(lo, range[f]);
      singles.push_back(lo);
    }
  });
  for (const auto& part : s.parts)
    written_single.insert(written_single.end(), part.singles.begin(), part.singles.end());
  // ---- what the graph now is ----
  size_t live = 0;
  uint64_t fit = 0;  // the slots of a defragmented layout at most
  for (NodeId u = 0; u < n; ++u) {
    live += g.ends_[u] - g.offsets_[u];
    fit += room(g.ends_[u] - g.offsets_[u]);
  }
  g.live_edges_ = live;
  g.compact_ = false;
  stats.slots = g.targets_.size();
  // The slots given up, free from now on; the largest ones kept when there are too many (the
  // others stay unused until a defragmentation).
  for (const auto& r : released)
    if (r.second - r.first >= kLeastFreeSlots) g.free_slots_.push_back(r);
  if (g.free_slots_.size() > kMostFreeSlots) {
    const auto larger = [](const auto& a, const auto& b) {
      return a.second - a.first > b.second - b.first;
    };
    std::nth_element(g.free_slots_.begin(), g.free_slots_.begin() + kMostFreeSlots,
                     g.free_slots_.end(), larger);
    g.free_slots_.resize(kMostFreeSlots);
  }
  // Unused slots beyond the lists' room and a quarter of the edges: the lists moved together
  // again, in place (a full pass, so rare). Every slot changed: the next update made in this
  // graph's memory copies all of it.
  if (g.targets_.size() > fit + live / 4) {
    ++stats.compactions;
    defragment(g, s.to_old, s.shift);
    g.delta_.reset();
    return g;
  }
  g.delta_ = std::move(delta);
  return g;
}

std::shared_ptr<const TangentGraph> SparePool::share(TangentGraph&& g,
                                                     std::shared_ptr<SparePool> pool) {
  auto own = std::make_unique<TangentGraph>(std::move(g));
  if (!pool) return std::shared_ptr<const TangentGraph>(std::move(own));
  return std::shared_ptr<const TangentGraph>(
      own.release(), [pool = std::move(pool)](const TangentGraph* gone) {
        // Nobody holds `gone` any more: it is the pool's (and the pool's last one is freed
        // outside the lock).
        std::unique_ptr<TangentGraph> back(const_cast<TangentGraph*>(gone)), before;
        const std::lock_guard<std::mutex> lock(pool->mutex_);
        before = std::move(pool->spare_);
        pool->spare_ = std::move(back);
      });
}

std::unique_ptr<TangentGraph> SparePool::take() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return std::move(spare_);
}

void diff_maps(const Grid& from, const Grid& to, std::vector<Cell>& blocked,
               std::vector<Cell>& freed) {
  if (from.width() != to.width() || from.height() != to.height())
    throw std::invalid_argument("the maps differ in size: " + std::to_string(from.width()) + "x" +
                                std::to_string(from.height()) + " and " +
                                std::to_string(to.width()) + "x" + std::to_string(to.height()));
  blocked.clear();
  freed.clear();
  const BitPlane& a = from.cells();
  const BitPlane& b = to.cells();
  for (int y = 0; y < from.height(); ++y) {
    const uint64_t* ra = a.row_words(y);
    const uint64_t* rb = b.row_words(y);
    for (size_t w = 0; w < a.stride(); ++w) {
      for (uint64_t x = ra[w] ^ rb[w]; x; x &= x - 1) {
        const int c = int(w * 64) + std::countr_zero(x) - 1;
        if (c < 0 || c >= from.width()) continue;  // the margin
        (b.get(c, y) ? blocked : freed).push_back({c, y});
      }
    }
  }
}

TangentGraph update_graph(const TangentGraph& graph, std::span<const Cell> blocked,
                          std::span<const Cell> freed, UpdateStats* stats, TangentGraph* spare,
                          unsigned threads) {
  const Grid& old = graph.grid();
  Grid grid = old;
  std::vector<std::pair<Cell, bool>> changes;  // (cell, freed)
  const auto check = [&](Cell c) {
    if (!old.in_bounds(c))
      throw std::invalid_argument("cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                                  ") is outside the " + std::to_string(old.width()) + "x" +
                                  std::to_string(old.height()) + " map");
  };
  const auto row_major = [](Cell a, Cell b) { return a.y != b.y ? a.y < b.y : a.x < b.x; };
  std::vector<Cell> listed(blocked.begin(), blocked.end());
  std::sort(listed.begin(), listed.end(), row_major);
  for (const Cell c : blocked) {
    check(c);
    if (!grid.blocked(c)) {
      grid.set_blocked(c.x, c.y, true);
      changes.push_back({c, false});
    }
  }
  for (const Cell c : freed) {
    check(c);
    if (std::binary_search(listed.begin(), listed.end(), c, row_major))
      throw std::invalid_argument("cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                                  ") is listed as blocked and as freed");
    if (grid.blocked(c)) {
      grid.set_blocked(c.x, c.y, false);
      changes.push_back({c, true});
    }
  }
  UpdateStats local;
  UpdateStats& s = stats ? *stats : local;
  s = {};
  if (changes.empty()) return graph;
  return GraphUpdater::run(graph, grid, changes, s, spare, threads);
}

std::string GraphUpdater::layout_difference(const TangentGraph& g) {
  const size_t n = g.nodes_.size(), slots = g.targets_.size();
  if (g.offsets_.size() != n + 1 || g.ends_.size() != n || g.lengths_.size() != slots ||
      g.succ_.size() != 2 * slots || g.reverse_.size() != slots ||
      (!g.slot_end_.empty() && g.slot_end_.size() != n) ||
      (!g.rank_node_.empty() && g.rank_node_.size() != n))
    return "the layout's arrays have inconsistent sizes";
  if (g.compact_ && (!g.rank_node_.empty() || g.live_edges_ != slots || g.offsets_[n] != slots))
    return "a compact graph with unused slots or renumbered nodes";
  std::vector<uint8_t> used(slots, 0);
  size_t live = 0;
  for (NodeId u = 0; u < n; ++u) {
    const std::string at = "node " + std::to_string(u);
    const EdgeId b = g.offsets_[u], e = g.ends_[u];
    const EdgeId cap = g.slot_end_.empty() ? e : g.slot_end_[u];
    if (b > e || e > cap || cap > slots) return at + ": its list lies outside its slot";
    if (g.compact_ && e != g.offsets_[u + 1]) return at + ": a gap in a compact layout";
    if (g.node_at(g.nodes_[u].vx, g.nodes_[u].vy) != int64_t{u})
      return at + ": the node lookup does not find it";
    live += e - b;
    for (EdgeId x = b; x < cap; ++x) {
      if (used[x]) return at + ": its slot overlaps another";
      used[x] = 1;
    }
  }
  if (g.compact_ && !g.free_slots_.empty()) return "a compact graph with free slots";
  for (const auto& [b, e] : g.free_slots_) {
    if (b >= e || e > slots) return "a free range outside the edge arrays";
    for (EdgeId x = b; x < e; ++x) {
      if (used[x]) return "a free range overlaps a slot or another free range";
      used[x] = 1;
    }
  }
  if (live != g.live_edges_) return "the live edge count is wrong";
  for (NodeId u = 0; u < n; ++u)
    for (EdgeId x = g.offsets_[u]; x < g.ends_[u]; ++x) {
      const NodeId v = g.targets_[x];
      const std::string at = "node " + std::to_string(u) + ", edge " + std::to_string(x);
      if (v >= n || v == u) return at + ": a bad target";
      const EdgeId r = g.reverse_[x], sb = g.succ_[2 * size_t{x}], se = g.succ_[2 * size_t{x} + 1];
      if (r < g.offsets_[v] || r >= g.ends_[v] || g.reverse_[r] != x || g.targets_[r] != u)
        return at + ": its reverse is wrong";
      if (sb > se || sb < g.offsets_[v] || se > g.ends_[v])
        return at + ": its successor range lies outside the target's list";
    }
  return {};
}

std::string graph_difference(const TangentGraph& a_in, const TangentGraph& b_in) {
  // Canonically: each graph's layout checked, then both in the compact layout compared.
  for (const TangentGraph* g : {&a_in, &b_in})
    if (std::string layout = GraphUpdater::layout_difference(*g); !layout.empty()) return layout;
  TangentGraph ca, cb;
  if (!a_in.compact()) ca = a_in.compacted();
  if (!b_in.compact()) cb = b_in.compacted();
  const TangentGraph& a = a_in.compact() ? a_in : ca;
  const TangentGraph& b = b_in.compact() ? b_in : cb;
  if (std::string geometry = GraphUpdater::geometry_difference(a, b); !geometry.empty())
    return geometry;
  if (a.node_count() != b.node_count())
    return std::to_string(a.node_count()) + " nodes against " + std::to_string(b.node_count());
  const auto at = [&](NodeId u) {
    const Node& nu = a.node(u);
    return "node " + std::to_string(u) + " (" + std::to_string(nu.vx) + "," +
           std::to_string(nu.vy) + ")";
  };
  for (NodeId u = 0; u < a.node_count(); ++u) {
    if (!(a.node(u) == b.node(u))) return at(u) + " differs";
    if (a.first_edge(u) != b.first_edge(u) || a.end_edge(u) != b.end_edge(u))
      return at(u) + ": edges " + std::to_string(a.first_edge(u)) + ".." +
             std::to_string(a.end_edge(u)) + " against " + std::to_string(b.first_edge(u)) + ".." +
             std::to_string(b.end_edge(u));
    for (EdgeId e = a.first_edge(u); e < a.end_edge(u); ++e) {
      const std::string edge = at(u) + ", edge " + std::to_string(e);
      if (a.target(e) != b.target(e))
        return edge + ": target " + std::to_string(a.target(e)) + " against " +
               std::to_string(b.target(e));
      if (a.succ_begin(e) != b.succ_begin(e) || a.succ_end(e) != b.succ_end(e))
        return edge + ": successors " + std::to_string(a.succ_begin(e)) + ".." +
               std::to_string(a.succ_end(e)) + " against " + std::to_string(b.succ_begin(e)) +
               ".." + std::to_string(b.succ_end(e));
      if (a.reverse(e) != b.reverse(e)) return edge + ": reverse differs";
      if (a.length(e) != b.length(e)) return edge + ": length differs";
    }
  }
  return {};
}

TangentGraph update_graph(const TangentGraph& graph, const Grid& new_grid, UpdateStats* stats,
                          TangentGraph* spare, unsigned threads) {
  std::vector<Cell> blocked, freed;
  diff_maps(graph.grid(), new_grid, blocked, freed);
  return update_graph(graph, blocked, freed, stats, spare, threads);
}

}  // namespace taut
