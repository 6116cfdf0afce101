// taut_module.cpp: the Python module `taut` (pybind11): maps, graphs, queries, numpy paths.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>

#include "taut/errors.hpp"
#include "taut/inflate.hpp"
#include "taut/io/graph_file.hpp"
#include "taut/io/map_loader.hpp"
#include "taut/search.hpp"
#include "taut/tangent_graph.hpp"
#include "taut/world_frame.hpp"

namespace py = pybind11;
using namespace taut;

namespace {

/// A map as Python sees it: the grid plus, for ROS maps, its world frame.
struct PyMap {
  Grid grid;
  std::optional<WorldFrame> frame;
  std::string path;  // empty for maps made from arrays
  std::string kind;  // "movingai", "ros" or "array"
};

struct PyGraph {
  std::shared_ptr<const TangentGraph> graph;
  std::shared_ptr<const PyMap> map;
};

struct PyPath {
  py::array_t<double> waypoints;
  py::object waypoints_world;  // None without a frame
  double length = 0;
  double found_ms = 0;
};

struct PyResult {
  std::string status;
  bool reachable = true;
  std::vector<PyPath> paths;
  py::dict stats;
};

std::string size_text(const Grid& g) {
  return std::to_string(g.width()) + "x" + std::to_string(g.height());
}

std::shared_ptr<PyMap> map_from_array(const py::array& array, std::optional<double> resolution,
                                      std::optional<std::tuple<double, double, double>> origin) {
  if (array.ndim() != 2)
    throw py::value_error("taut.Map: expected a 2-D array (rows, columns), got " +
                          std::to_string(array.ndim()) + " dimensions");
  const char kind = array.dtype().kind();
  if (kind != 'b' && kind != 'u' && kind != 'i')
    throw py::type_error("taut.Map: expected a bool or integer (uint8) array, got dtype " +
                         py::str(array.dtype()).cast<std::string>() +
                         "; True / nonzero means blocked");
  const py::ssize_t h = array.shape(0), w = array.shape(1);
  if (w < 1 || h < 1 || w > Grid::kMaxSide || h > Grid::kMaxSide)
    throw py::value_error("taut.Map: each side must be 1.." + std::to_string(Grid::kMaxSide) +
                          ", got shape (" + std::to_string(h) + ", " + std::to_string(w) + ")");
  // Nonzero means blocked, whatever the integer width: compare in numpy, read the bools.
  const py::module_ np = py::module_::import("numpy");
  const auto blocked =
      py::array_t<bool, py::array::c_style | py::array::forcecast>(np.attr("not_equal")(array, 0));
  const bool* b = blocked.data();
  std::vector<uint8_t> cells(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < cells.size(); ++i) cells[i] = b[i];
  auto m = std::make_shared<PyMap>();
  m->grid = Grid::from_cells(int(w), int(h), cells);
  m->kind = "array";
  if (resolution || origin) {
    const double res = resolution.value_or(1.0);
    if (!(res > 0)) throw py::value_error("taut.Map: resolution must be > 0 (metres per cell)");
    const auto [ox, oy, yaw] = origin.value_or(std::tuple<double, double, double>{0, 0, 0});
    m->frame = WorldFrame{res, ox, oy, yaw, int(h)};
  }
  return m;
}

// A cell given as a pair of integers, checked against the map, with messages naming it.
Cell cell_arg(const py::handle& v, const char* what, const Grid& grid) {
  const py::module_ np = py::module_::import("numpy");
  bool ok = py::isinstance<py::sequence>(v) && !py::isinstance<py::str>(v) && py::len(v) == 2;
  long long xy[2] = {0, 0};
  for (int i = 0; ok && i < 2; ++i) {
    const py::object e = v[py::int_(i)];
    ok = !py::isinstance<py::bool_>(e) &&
         (py::isinstance<py::int_>(e) || py::isinstance(e, np.attr("integer")));
    if (ok) xy[i] = e.cast<long long>();
  }
  if (!ok)
    throw py::type_error(std::string(what) +
                         " must be a pair of integers (x, y) = (column, row), got " +
                         py::repr(v).cast<std::string>());
  const Cell c{xy[0] < -1 ? -1 : (xy[0] > Grid::kMaxSide ? Grid::kMaxSide : int(xy[0])),
               xy[1] < -1 ? -1 : (xy[1] > Grid::kMaxSide ? Grid::kMaxSide : int(xy[1]))};
  const std::string text =
      std::string(what) + " (" + std::to_string(xy[0]) + ", " + std::to_string(xy[1]) + ")";
  if (!grid.in_bounds(c))
    throw py::value_error(text + " is outside the " + size_text(grid) + " map");
  if (grid.blocked(c)) throw py::value_error(text + " is a blocked cell");
  return c;
}

py::array_t<double> points_array(const std::vector<Point>& points, const WorldFrame* frame) {
  py::array_t<double> a({py::ssize_t(points.size()), py::ssize_t(2)});
  auto r = a.mutable_unchecked<2>();
  for (size_t i = 0; i < points.size(); ++i) {
    double x = points[i].x / 2.0, y = points[i].y / 2.0;
    if (frame) {
      const WorldPoint w = frame->to_world(x, y);
      x = w.x;
      y = w.y;
    }
    r(py::ssize_t(i), 0) = x;
    r(py::ssize_t(i), 1) = y;
  }
  return a;
}

PyResult find(const PyGraph& g, const py::handle& start, const py::handle& goal, int k,
              const std::string& search, double time_limit_ms) {
  if (k < 1) throw py::value_error("k must be at least 1, got " + std::to_string(k));
  if (search != "best" && search != "paper")
    throw py::value_error("search must be 'best' or 'paper', got '" + search + "'");
  if (!(time_limit_ms >= 0)) throw py::value_error("time_limit_ms must be 0 (none) or positive");
  const Grid& grid = g.graph->grid();
  const Cell s = cell_arg(start, "start", grid);
  const Cell t = cell_arg(goal, "goal", grid);
  QueryOptions q;
  q.k = k;
  q.search = parse_search_kind(search);
  q.budget.time_limit_ms = time_limit_ms;
  QueryResult r;
  {
    py::gil_scoped_release release;
    r = find_paths(*g.graph, s, t, q);
  }
  PyResult out;
  out.status = std::string(to_string(r.status));
  out.reachable = r.reachable;
  const WorldFrame* frame = g.map && g.map->frame ? &*g.map->frame : nullptr;
  for (const Path& p : r.paths) {
    PyPath pp;
    pp.waypoints = points_array(p.points, nullptr);
    pp.waypoints_world = frame ? py::object(points_array(p.points, frame)) : py::none();
    pp.length = p.length;
    pp.found_ms = p.found_ms;
    out.paths.push_back(std::move(pp));
  }
  out.stats["connect_ms"] = r.stats.connect_ms;
  out.stats["search_ms"] = r.stats.search_ms;
  out.stats["expansions"] = r.stats.expansions;
  out.stats["peak_partial_paths"] = r.stats.peak_partial_paths;
  return out;
}

io::UnknownCells unknown_arg(const std::string& s) {
  if (s == "blocked") return io::UnknownCells::blocked;
  if (s == "free") return io::UnknownCells::free;
  throw py::value_error("unknown must be 'blocked' or 'free', got '" + s + "'");
}

}  // namespace

PYBIND11_MODULE(taut, m) {
  m.doc() =
      "taut: many topologically distinct any-angle paths on grid maps (tangent graphs).\n"
      "Cells are (x, y) = (column, row), row 0 at the top; waypoints are in map units.";
  m.attr("__version__") = TAUT_VERSION;
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    }
  });

  py::class_<WorldFrame>(m, "WorldFrame", "Where a map lies in the world (ROS conventions)")
      .def_readonly("resolution", &WorldFrame::resolution, "metres per cell")
      .def_property_readonly(
          "origin",
          [](const WorldFrame& f) { return py::make_tuple(f.origin_x, f.origin_y, f.yaw); },
          "(x, y, yaw) of the lower-left corner of the map")
      .def(
          "to_world",
          [](const WorldFrame& f, double x, double y) {
            const WorldPoint w = f.to_world(x, y);
            return py::make_tuple(w.x, w.y);
          },
          py::arg("x"), py::arg("y"), "map units (y down) -> world metres (y up)")
      .def(
          "to_map",
          [](const WorldFrame& f, double x, double y) {
            const WorldPoint p = f.to_map(x, y);
            return py::make_tuple(p.x, p.y);
          },
          py::arg("x"), py::arg("y"), "world metres -> map units")
      .def(
          "to_cell",
          [](const WorldFrame& f, double x, double y) {
            const Cell c = f.to_cell(x, y);
            return py::make_tuple(c.x, c.y);
          },
          py::arg("x"), py::arg("y"), "the cell (x, y) under a world point (may be outside)");

  py::class_<PyMap, std::shared_ptr<PyMap>>(m, "Map", "A grid map: free and blocked cells")
      .def(py::init(&map_from_array), py::arg("array"), py::kw_only(),
           py::arg("resolution") = py::none(), py::arg("origin") = py::none(),
           "Map(array, *, resolution=None, origin=None): a 2-D numpy bool or uint8 array of\n"
           "shape (height, width), True / nonzero = blocked; row 0 is the top. With resolution\n"
           "(m per cell) or origin (x, y, yaw) the map also gets a world frame.")
      .def_property_readonly("width", [](const PyMap& p) { return p.grid.width(); })
      .def_property_readonly("height", [](const PyMap& p) { return p.grid.height(); })
      .def_property_readonly(
          "shape", [](const PyMap& p) { return py::make_tuple(p.grid.height(), p.grid.width()); })
      .def_property_readonly("kind", [](const PyMap& p) { return p.kind; })
      .def_property_readonly("path", [](const PyMap& p) { return p.path; })
      .def_property_readonly(
          "frame", [](const PyMap& p) { return p.frame ? py::cast(*p.frame) : py::none(); },
          "the world frame (ROS maps), or None")
      .def_property_readonly("blocked_count", [](const PyMap& p) { return p.grid.blocked_count(); })
      .def_property_readonly("hash", [](const PyMap& p) { return p.grid.hash(); })
      .def(
          "blocked", [](const PyMap& p, int x, int y) { return p.grid.blocked(x, y); },
          py::arg("x"), py::arg("y"), "True for a blocked cell; cells outside the map are blocked")
      .def(
          "to_array",
          [](const PyMap& p) {
            py::array_t<bool> a({py::ssize_t(p.grid.height()), py::ssize_t(p.grid.width())});
            auto r = a.mutable_unchecked<2>();
            for (int y = 0; y < p.grid.height(); ++y)
              for (int x = 0; x < p.grid.width(); ++x) r(y, x) = p.grid.blocked(x, y);
            return a;
          },
          "the cells as a (height, width) bool array, True = blocked")
      .def(
          "inflate",
          [](const PyMap& p, double radius) {
            if (!(radius >= 0) || !std::isfinite(radius))
              throw py::value_error("inflate: radius must be finite and >= 0");
            auto out = std::make_shared<PyMap>(p);
            out->grid = inflate(p.grid, radius);
            return out;
          },
          py::arg("radius_cells"),
          "a copy with every cell within radius_cells (centre to centre) of a blocked cell blocked")
      .def("__repr__", [](const PyMap& p) {
        return "<taut.Map " + size_text(p.grid) + ", " + std::to_string(p.grid.blocked_count()) +
               " blocked" + (p.path.empty() ? std::string() : ", from " + p.path) + ">";
      });

  m.def(
      "load_map",
      [](const std::string& path, double inflate_r, const std::string& unknown) {
        if (!(inflate_r >= 0) || !std::isfinite(inflate_r))
          throw py::value_error("inflate must be finite and >= 0");
        io::MapLoadOptions o;
        o.inflate = inflate_r;
        o.unknown = unknown_arg(unknown);
        io::LoadedMap l = io::load_map(path, o);
        auto p = std::make_shared<PyMap>();
        p->grid = std::move(l.grid);
        p->frame = l.frame;
        p->path = l.path;
        p->kind = l.kind;
        return p;
      },
      py::arg("path"), py::kw_only(), py::arg("inflate") = 0.0, py::arg("unknown") = "blocked",
      "Reads a MovingAI .map or a ROS map_server .yaml. inflate: clearance radius (cells, or\n"
      "metres with a ROS map); unknown: 'blocked' or 'free' for ROS maps' unknown cells.\n"
      "Raises taut.InputError (a ValueError) for unreadable or malformed files.");

  py::class_<PyPath>(m, "Path", "One path: its waypoints and length")
      .def_readonly("waypoints", &PyPath::waypoints, "N x 2 float64 array, map units (x, y)")
      .def_readonly("waypoints_world", &PyPath::waypoints_world,
                    "N x 2 float64 array in metres when the map has a world frame, else None")
      .def_readonly("length", &PyPath::length, "length in map units (cells)")
      .def_readonly("found_ms", &PyPath::found_ms,
                    "milliseconds from the start of the query until the search found it")
      .def("__len__", [](const PyPath& p) { return p.waypoints.shape(0); })
      .def("__repr__", [](const PyPath& p) {
        return "<taut.Path length " + std::to_string(p.length) + ", " +
               std::to_string(p.waypoints.shape(0)) + " waypoints>";
      });

  py::class_<PyResult>(m, "Result", "The answer to a query")
      .def_readonly("status", &PyResult::status,
                    "k_reached, exhausted, time_limit, memory_limit or cancelled")
      .def_readonly("reachable", &PyResult::reachable)
      .def_readonly("paths", &PyResult::paths, "paths in non-decreasing length")
      .def_readonly("stats", &PyResult::stats)
      .def("__len__", [](const PyResult& r) { return r.paths.size(); })
      .def("__repr__", [](const PyResult& r) {
        return "<taut.Result " + r.status + ", " + std::to_string(r.paths.size()) + " paths>";
      });

  py::class_<PyGraph>(m, "Graph", "The tangent graph of a map; immutable, shareable")
      .def_property_readonly("node_count", [](const PyGraph& g) { return g.graph->node_count(); })
      .def_property_readonly("edge_count", [](const PyGraph& g) { return g.graph->edge_count(); })
      .def_property_readonly("map", [](const PyGraph& g) { return g.map; })
      .def(
          "save", [](const PyGraph& g, const std::string& path) { io::save_graph(*g.graph, path); },
          py::arg("path"), "Writes the graph file (load it with taut.load_graph)")
      .def("find_paths", &find, py::arg("start"), py::arg("goal"), py::arg("k") = 10,
           py::arg("search") = "best", py::arg("time_limit_ms") = taut::Budget::kDefaultTimeLimitMs,
           "Up to k paths from the centre of cell start=(x, y) to that of goal, each in its own\n"
           "homotopy class. search='best': the k shortest classes in order; 'paper': the\n"
           "paper's search. The GIL is released while searching.")
      .def("__repr__", [](const PyGraph& g) {
        return "<taut.Graph " + std::to_string(g.graph->node_count()) + " nodes, " +
               std::to_string(g.graph->edge_count()) + " edges>";
      });

  m.def(
      "build_graph",
      [](std::shared_ptr<PyMap> map, int threads) {
        if (threads < 0) throw py::value_error("threads must be >= 0 (0: all cores)");
        TangentGraph g;
        {
          py::gil_scoped_release release;
          g = TangentGraph::build(map->grid, {unsigned(threads)});
        }
        return PyGraph{std::make_shared<const TangentGraph>(std::move(g)), map};
      },
      py::arg("map"), py::arg("threads") = 0, "Builds the tangent graph of a map");
  m.def(
      "load_graph",
      [](const std::string& path, std::shared_ptr<PyMap> map) {
        TangentGraph g;
        {
          py::gil_scoped_release release;
          g = io::load_graph(path, map->grid);
        }
        return PyGraph{std::make_shared<const TangentGraph>(std::move(g)), map};
      },
      py::arg("path"), py::arg("map"),
      "Reads a graph file made for this map; raises taut.InputError when it is not");
}
