// taut/trajectory.hpp: a drivable curve per taut path (docs/trajectories.md): clear of every
// occupied cell by a clearance R, turning with radius at least RHO, in the homotopy class of its
// taut path, or the reason why the construction found none for that class.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "taut/grid.hpp"
#include "taut/homotopy.hpp"
#include "taut/path.hpp"

namespace taut {

/// @brief What a trajectory must keep to, in map units (cells; the program converts metres).
struct TrajectoryOptions {
  /// R: every point of the sampled curve is at least this far from every occupied cell (its
  /// closed square) and from the outside of the map. 0 <= R <= kMaxClearance; with 0 the curve
  /// still keeps 2^-20 cells (it never touches an obstacle).
  double clearance = 0;
  /// RHO: the curvature is at most 1 / RHO everywhere (0: only R bounds the turns).
  /// 0 <= RHO <= kMaxTurnRadius.
  double min_turn_radius = 0;
  /// Distance along the curve between consecutive samples (the last step may be shorter),
  /// 0 < spacing <= kMaxSpacing.
  double sample_spacing = 0.25;
  /// Time stamps: a trapezoidal speed profile along the curve, from rest to rest, with this
  /// top speed (map units per second; 0: no time stamps) and acceleration (map units per s^2;
  /// 0 with a speed: the speed is held from the first sample to the last).
  double max_speed = 0;
  double max_accel = 0;

  static constexpr double kMaxClearance = 1024;
  static constexpr double kMaxTurnRadius = 1 << 16;
  static constexpr double kMaxSpacing = 16;
};

/// Why a class has no trajectory (none: it has one).
enum class TrajectoryIssue : uint8_t {
  none,
  /// The start (or goal) cell's centre is closer than R to an occupied cell.
  start_too_close,
  goal_too_close,
  /// A turn tighter than RHO allows: the start or goal lies inside the turning circle of the
  /// bend next to it, or two bends that turn opposite ways are closer than their circles need.
  turn_too_tight,
  /// The curve comes within R of an occupied cell that the construction could not bend around:
  /// the class passes a gap narrower than 2R (or an obstacle too close to a rounded bend).
  gap_too_narrow,
  /// The clear, smooth curve the construction found is in another homotopy class.
  class_changed,
};
const char* to_string(TrajectoryIssue issue);

/// @brief One sample of a trajectory.
struct TrajectorySample {
  double x = 0, y = 0;  ///< map units, multiples of 2^-20 (what the checks read, exactly)
  double s = 0;         ///< arc length from the start along the curve, map units
  double heading = 0;   ///< radians, atan2(dy, dx) of the direction of travel (y is the row)
  /// Signed curvature of the curve at s: 0 on a straight piece, +-1/radius on an arc,
  /// positive where the heading increases. Piecewise constant: a sample on a joint takes the
  /// piece it starts.
  double curvature = 0;
  double t = 0;      ///< seconds from the start (0 without time stamps)
  double speed = 0;  ///< map units per second at this sample (0 without time stamps)
};

/// @brief A trajectory for one taut path, or why there is none.
struct Trajectory {
  TrajectoryIssue issue = TrajectoryIssue::none;
  bool feasible() const { return issue == TrajectoryIssue::none; }
  /// A sentence saying where and why, for an infeasible class ("" when feasible).
  std::string detail;
  /// Length of the curve (straight pieces and arcs), map units; and of its taut path.
  double length = 0;
  double taut_length = 0;
  /// Arcs in the curve: one per bend of the taut path, plus corners the curve had to round
  /// that the taut path passes without touching.
  size_t arcs = 0;
  /// The smallest distance from the sampled polyline to an occupied cell or the outside, as
  /// checked (map units, rounded down to 2^-20); infinity on a map without any within reach
  /// of the check.
  double min_clearance = 0;
  /// Samples along the curve from the start centre to the goal centre; empty when infeasible.
  std::vector<TrajectorySample> samples;
  bool timed = false;   ///< samples carry t and speed
  double duration = 0;  ///< seconds, when timed
};

struct TrajectoryBuilder;  // trajectory.cpp: the construction of one curve

/// @brief Turns taut paths of one map into trajectories. Immutable after construction and
/// shareable between threads; each call works on its own data.
class TrajectoryPlanner {
 public:
  /// `min_obstacle_cells` as in QueryOptions: the class check ignores smaller obstacles, as the
  /// search that produced the paths did.
  explicit TrajectoryPlanner(const Grid& grid, size_t min_obstacle_cells = 0);

  /// The trajectory of one taut path (start centre to goal centre, doubled coordinates). Throws
  /// std::invalid_argument for options outside their documented ranges.
  Trajectory plan(const Path& path, const TrajectoryOptions& options) const;
  /// One trajectory per path, in order, on up to `threads` threads (0: one per core; each
  /// trajectory is independent).
  std::vector<Trajectory> plan_all(std::span<const Path> paths, const TrajectoryOptions& options,
                                   unsigned threads = 1) const;

  const Grid& grid() const { return grid_; }
  const HomotopyWords& words() const { return words_; }

 private:
  void attempt(const Path& path, const TrajectoryOptions& options, double turn_radius,
               Trajectory& out) const;
  bool sample_and_check(const Path& path, const TrajectoryOptions& options,
                        TrajectoryBuilder& builder, Trajectory& out, bool may_retry) const;
  static constexpr int kRetries = 8;  // corners added after a failed clearance check

  Grid grid_;
  HomotopyWords words_;
  /// Per cell: k such that every occupied cell square (the outside included) is at least k
  /// away from this cell's square (chessboard rings of free cells minus one); -1 when occupied.
  std::vector<int32_t> rings_;
  BitPlane corners_;  // the convex corners (Grid::convex_corner_plane)
  friend struct TrajectoryBuilder;
};

/// Throws std::invalid_argument naming the first option outside its range.
void validate(const TrajectoryOptions& options);

}  // namespace taut
