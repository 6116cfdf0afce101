// trajectory_json.cpp: trajectories as JSON, in map units and in a world frame.
#include "taut/io/trajectory_json.hpp"

#include <cmath>
#include <numbers>

namespace taut::io {

namespace {

// v rounded to 1/scale (scale a power of ten): the division gives the double nearest to the
// decimal, which the formatter prints in its shortest form.
double round_to(double v, double unit) {
  const double scale = std::round(1 / unit);
  return std::round(v * scale) / scale;
}

}  // namespace

Json trajectory_to_json(const Trajectory& t, double spacing) {
  Json j;
  j["status"] = t.feasible() ? "ok" : "infeasible";
  j["reason"] = t.feasible() ? Json(nullptr) : Json(to_string(t.issue));
  j["detail"] = t.detail;
  j["length"] = round_to(t.length, 1e-9);
  j["taut_length"] = round_to(t.taut_length, 1e-9);
  j["arcs"] = t.arcs;
  j["spacing"] = spacing;
  Json points = Json::array(), heading = Json::array(), curvature = Json::array(),
       s = Json::array(), time = Json::array(), speed = Json::array();
  for (const TrajectorySample& p : t.samples) {
    points.push_back(Json::array({round_to(p.x, 1e-6), round_to(p.y, 1e-6)}));
    heading.push_back(round_to(p.heading, 1e-9));
    curvature.push_back(round_to(p.curvature, 1e-9));
    s.push_back(round_to(p.s, 1e-9));
    if (t.timed) {
      time.push_back(round_to(p.t, 1e-9));
      speed.push_back(round_to(p.speed, 1e-9));
    }
  }
  j["points"] = std::move(points);
  j["heading"] = std::move(heading);
  j["curvature"] = std::move(curvature);
  j["s"] = std::move(s);
  if (t.timed) {
    j["duration"] = round_to(t.duration, 1e-9);
    j["time"] = std::move(time);
    j["speed"] = std::move(speed);
  }
  return j;
}

Json trajectory_world_to_json(const Trajectory& t, const WorldFrame& f) {
  if (!t.feasible()) return nullptr;
  const double res = f.resolution;
  Json j;
  j["length"] = round_to(t.length * res, 1e-9);
  Json points = Json::array(), heading = Json::array(), curvature = Json::array(),
       s = Json::array(), speed = Json::array();
  for (const TrajectorySample& p : t.samples) {
    const WorldPoint w = f.to_world(p.x, p.y);
    points.push_back(Json::array({round_to(w.x, 1e-9), round_to(w.y, 1e-9)}));
    // Map rows grow down and world y up: a heading and a curvature change sign, then the yaw.
    double h = f.yaw - p.heading;
    h = std::remainder(h, 2 * std::numbers::pi);
    heading.push_back(round_to(h, 1e-9));
    curvature.push_back(round_to(-p.curvature / res, 1e-9));
    s.push_back(round_to(p.s * res, 1e-9));
    if (t.timed) speed.push_back(round_to(p.speed * res, 1e-9));
  }
  j["points"] = std::move(points);
  j["heading"] = std::move(heading);
  j["curvature"] = std::move(curvature);
  j["s"] = std::move(s);
  if (t.timed) {
    Json time = Json::array();
    for (const TrajectorySample& p : t.samples) time.push_back(round_to(p.t, 1e-9));
    j["duration"] = round_to(t.duration, 1e-9);
    j["time"] = std::move(time);
    j["speed"] = std::move(speed);
  }
  return j;
}

void add_trajectories(Json& answer, const std::vector<Trajectory>& trajectories, double spacing,
                      const std::optional<WorldFrame>& frame) {
  Json& paths = answer["paths"];
  for (size_t i = 0; i < paths.size() && i < trajectories.size(); ++i) {
    paths[i]["trajectory"] = trajectory_to_json(trajectories[i], spacing);
    if (frame) paths[i]["trajectory_world"] = trajectory_world_to_json(trajectories[i], *frame);
  }
}

}  // namespace taut::io
