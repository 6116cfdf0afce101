// taut/visibility.hpp: which convex corners a point sees, by an exact angular scan row by row.
#pragma once

#include <cstdint>
#include <vector>

#include "taut/geometry.hpp"
#include "taut/grid.hpp"

namespace taut {

/// @brief Finds the convex corners visible from a point (legal segment) with an exact sweep.
///
/// The scan works in one canonical quadrant (dx >= 0, dy > 0) over mirrored copies of the bit
/// planes. It keeps the set of still-unblocked ray slopes as disjoint rational intervals and walks
/// away from the source one row band at a time, subtracting the open slope interval of every
/// blocked cell it meets, the single slope of every blocked vertex, and the vertical ray where it
/// would run along an edge between two blocked cells. The corners on each band's far line whose
/// slope is still open are visible. Its cost is proportional to the visible area, not to the number
/// of corners. Horizontal rays are walked separately. Immutable after construction; a scan keeps
/// its state in a caller's ScanBuffer, so many threads can scan one instance. The scans'
/// template definitions are private to the library (src/visibility_impl.hpp).
class VisibilityScanner {
 public:
  VisibilityScanner() = default;
  VisibilityScanner(const Grid& grid, const LineOfSight& los);
  const BitPlane& corners() const { return frames_[0].corners; }

  /// Rational slope dx/dy with den > 0, or +infinity when den == 0.
  struct Slope {
    int64_t num = 0;
    int64_t den = 1;
  };
  struct Interval {
    Slope lo, hi;
    bool lo_closed = true, hi_closed = false;
  };
  /// Per-call scratch memory; reuse one per thread to avoid allocation.
  struct ScanBuffer {
    std::vector<Interval> current, next;
  };

  /// Calls visit(vx, vy) for every convex corner (vx, vy) != src seen from src with a legal
  /// segment whose direction d satisfies sx * d.x >= 0 and sy * d.y > 0 (sx, sy in {-1, +1}).
  /// With include_vertical false the ray d.x == 0 is left out. The corner is not tested for
  /// tangency: the caller does that.
  template <class Visit>
  void scan_quadrant(Point src, int sx, int sy, bool include_vertical, ScanBuffer& buf,
                     Visit&& visit) const;

  /// Calls visit(vx, vy) for every convex corner on the horizontal ray from src in direction sx
  /// that src sees with a legal segment. Only a source on a grid line can see any.
  template <class Visit>
  void scan_horizontal(Point src, int sx, Visit&& visit) const;

  /// scan_quadrant restricted to the rays whose canonical slope dx/dy (mirrored into the
  /// quadrant, as scan_quadrant's frame) lies in the closed interval [lo, hi] (hi may be
  /// +infinity, den == 0, then open): the incremental graph update scans only the cone of a
  /// changed area.
  template <class Visit>
  void scan_cone(Point src, int sx, int sy, Slope lo, Slope hi, ScanBuffer& buf,
                 Visit&& visit) const;

  /// Calls visit for every convex corner src sees in any direction, each once.
  template <class Visit>
  void scan_all(Point src, ScanBuffer& buf, Visit&& visit) const {
    scan_quadrant(src, 1, 1, true, buf, visit);
    scan_quadrant(src, -1, 1, false, buf, visit);
    scan_quadrant(src, 1, -1, false, buf, visit);
    scan_quadrant(src, -1, -1, true, buf, visit);
    scan_horizontal(src, 1, visit);
    scan_horizontal(src, -1, visit);
  }

 private:
  friend class GraphUpdater;  // patches the planes of an updated map (graph_update.hpp)
  struct Frame {
    BitPlane cells, vertices, corners;
  };
  const Frame& frame(int sx, int sy) const { return frames_[(sx < 0) | (sy < 0) << 1]; }
  // The band loop in canonical coordinates; visit gets canonical vertex coordinates.
  template <class Visit>
  void scan_canonical(const Frame& f, Point src, bool include_vertical, ScanBuffer& buf,
                      Visit&& visit) const {
    scan_canonical(f, src, Interval{Slope{0, 1}, Slope{1, 0}, include_vertical, false}, buf, visit);
  }
  // The same from the rays of one slope interval.
  template <class Visit>
  void scan_canonical(const Frame& f, Point src, Interval start, ScanBuffer& buf,
                      Visit&& visit) const;

  int width_ = 0;
  int height_ = 0;
  Frame frames_[4];
};

}  // namespace taut
