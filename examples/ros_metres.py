#!/usr/bin/env python3
# %% [markdown]
# # Distinct paths in metres on a ROS map
#
# A notebook-style walk through (cells marked `# %%`, as Jupyter, VS Code and jupytext read
# them; it also runs as a plain script, and ctest runs it as `python_example_ros_metres`):
# load a ROS map_server map, give the robot clearance, add a keep-out zone, ask for the paths
# between two points given in metres, and read the answer in metres.
#
# Run from the repository after `pip install .` (or with PYTHONPATH=build/python):
#     python3 examples/ros_metres.py

# %%
import os

import numpy as np

import taut

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
office = taut.load_map(os.path.join(root, "tests", "maps", "ros", "office.yaml"))
print(office)         # 40 x 30 cells
print(office.frame)   # 0.1 m per cell, the lower-left corner at (-2, 1) m

# %% [markdown]
# ## Clearance
# A robot of radius 0.1 m: every cell closer than that to an obstacle is blocked, so paths on
# the inflated map keep the robot off the walls. `frame="world"` takes the radius in metres
# (`taut.load_map(path, inflate=0.1)` does the same for a ROS map).

# %%
robot = office.inflate(0.1, frame="world")
print("blocked cells: %d as drawn, %d with clearance" % (office.blocked_count,
                                                          robot.blocked_count))
graph = taut.build_graph(robot)
print(graph)

# %% [markdown]
# ## A query in metres, and a keep-out zone
# Start and goal are world points (the cell under each is used); `avoid` takes rectangles
# (x0, y0, x1, y1) in metres, kept out of by every segment of every path.

# %%
start, goal = (-1.65, 3.65), (1.55, 1.45)
keep_out = (-0.1, 2.4, 0.3, 2.8)  # a 0.4 x 0.4 m area in the upper-right room
free = graph.find_paths(start, goal, k=5, frame="world")
result = graph.find_paths(start, goal, k=5, frame="world", avoid=[keep_out])
print(result)
print("keep-out zone in cells:", robot.frame.cells_covering(*keep_out))

# %% [markdown]
# ## The answer in metres
# `length_world` is the length in metres, `waypoints_world` the N x 2 waypoints in metres, ready
# for a `nav_msgs/Path`; `numpy.asarray(path)` gives the waypoints in map units (cells).

# %%
for p in result:
    print("#%d  %.3f m  %d waypoints" % (p.rank, p.length_world, len(p)))
best = result[0]
print(np.round(best.waypoints_world, 3))
print("same path in cells:", np.asarray(best).tolist())

# %% [markdown]
# ## Checks (what the test asserts)

# %%
assert result.status == "k_reached" and len(result) == 5
assert result.start == robot.frame.to_cell(*start) and result.goal == robot.frame.to_cell(*goal)
assert np.allclose(best.waypoints_world[0], robot.frame.cell_centre(*result.start))
assert np.allclose(best.waypoints_world[-1], robot.frame.cell_centre(*result.goal))
assert [p.length_world for p in result] == sorted(p.length_world for p in result)
assert abs(best.length_world - best.length * robot.frame.resolution) < 1e-9
# The zone changes the answer: the shortest path without it crosses the zone.
assert free[0].length_world < best.length_world


def enters(path, box, samples=400):
    """True when some point of the path (in metres) lies strictly inside the box."""
    x0, y0, x1, y1 = box
    w = path.waypoints_world
    t = np.linspace(0, 1, samples)[:, None]
    pts = np.concatenate([a + t * (b - a) for a, b in zip(w[:-1], w[1:])])
    return bool(np.any((pts[:, 0] > x0) & (pts[:, 0] < x1) & (pts[:, 1] > y0) & (pts[:, 1] < y1)))


assert enters(free[0], keep_out)
assert not any(enters(p, keep_out) for p in result)

# %% [markdown]
# ## Small obstacles, and following a class
# `min_obstacle` (m² with `frame="world"`) counts classes that differ only around smaller
# obstacles as one, the shortest kept: on a raw SLAM map it removes the near-duplicates that
# sensor specks make. Every path has a `signature` naming its class; a robot that moved along
# its path finds its class again under the same name in the next answer.

# %%
merged = graph.find_paths(start, goal, k=5, frame="world", min_obstacle=0.05)
print([round(p.length_world, 3) for p in merged])
assert len({p.signature for p in merged}) == len(merged)
follow = result[0]
step = tuple(follow.waypoints_world[0] + 0.25 * (follow.waypoints_world[1] - follow.waypoints_world[0]))
again = graph.find_paths(step, goal, k=5, frame="world", avoid=[keep_out])
print("signature", repr(follow.signature))
assert any(p.signature == follow.signature for p in again)
print("ok")
