"""taut: many topologically distinct any-angle paths on grid maps (tangent graphs).

Load a map (``load_map``: a MovingAI ``.map`` or a ROS map_server ``.yaml``; or ``Map`` from a
numpy array), build its tangent graph once (``build_graph``, or ``load_graph`` from a cache) and
ask it for up to K locally shortest paths, each in its own homotopy class
(``Graph.find_paths``), and turn them into smooth trajectories with clearance
(``Graph.smooth``). Cells are (x, y) = (column, row), row 0 at the top; waypoints are in map
units (cell corners are integers, cell centres end in .5); maps with a world frame (ROS maps)
also give every path in metres.
"""
from ._taut import (InputError, WorldFrame, Map, Graph, Path, Result, Trajectory, load_map,
                    build_graph, load_graph, __version__)

__all__ = ["InputError", "WorldFrame", "Map", "Graph", "Path", "Result", "Trajectory", "load_map",
           "build_graph", "load_graph", "__version__"]
