// taut/io/trajectory_json.hpp: trajectories in the answer JSON (docs/trajectories.md).
#pragma once

#include <optional>
#include <vector>

#include "taut/io/json.hpp"
#include "taut/trajectory.hpp"
#include "taut/world_frame.hpp"

namespace taut::io {

/// @brief {"status": "ok" | "infeasible", "reason", "detail", "length", "taut_length", "arcs",
/// "spacing", "points", "heading", "curvature", "s", and with time stamps "duration", "time",
/// "speed"}, in map units (cells; per second). Infeasible: "reason" names the TrajectoryIssue,
/// "detail" says where, and no samples. Points are rounded to 1e-6, the rest to 1e-9.
Json trajectory_to_json(const Trajectory& t, double spacing);

/// @brief The same in a map's world frame: {"length", "points", "heading", "curvature", "s"
/// (and "time", "speed")} in metres, radians (counter-clockwise from the world's x axis),
/// 1/m, m/s; null when infeasible.
Json trajectory_world_to_json(const Trajectory& t, const WorldFrame& frame);

/// @brief Adds "trajectory" (and, with a frame, "trajectory_world") to every entry of
/// `answer["paths"]`, one trajectory per path in order.
void add_trajectories(Json& answer, const std::vector<Trajectory>& trajectories, double spacing,
                      const std::optional<WorldFrame>& frame);

}  // namespace taut::io
