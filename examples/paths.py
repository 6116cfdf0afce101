#!/usr/bin/env python3
"""paths.py: five distinct paths across a ROS office map, kept 0.1 m off the walls.

Run from the repository after building:  PYTHONPATH=build/python python3 examples/paths.py
"""
import os
import sys

import numpy as np

import taut

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "tests", "maps", "ros",
                                                            "office.yaml")

# A ROS map_server map (YAML + PGM/PNG); inflate is in metres for ROS maps, cells otherwise.
office = taut.load_map(path, inflate=0.1)
graph = taut.build_graph(office)
print(office, graph)

result = graph.find_paths((4, 4), (35, 25), k=5)
print("status:", result.status)
for rank, p in enumerate(result.paths):
    print("%d: %.3f cells, %.3f m, %d waypoints" %
          (rank, p.length, p.length * office.frame.resolution, len(p.waypoints)))
print("shortest path in metres (ready for a nav_msgs/Path):")
print(np.round(result.paths[0].waypoints_world, 3))

# Maps can also come straight from numpy: True (or nonzero) is blocked, row 0 on top.
cells = np.zeros((20, 30), dtype=bool)
cells[5:15, 10:12] = True
cells[8:12, 20] = True
small = taut.Map(cells)
paths = taut.build_graph(small).find_paths((2, 10), (28, 10), k=3).paths
print("numpy map:", [round(p.length, 3) for p in paths])
