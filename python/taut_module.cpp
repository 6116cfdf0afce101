// taut_module.cpp: the Python module `taut` (pybind11): maps, graphs, queries, numpy paths.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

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

// How often a search running for the main thread looks for a signal (Ctrl-C) and the cancel
// object: the answer comes within this plus the search's own reaction (about a millisecond).
constexpr auto kPollInterval = std::chrono::milliseconds(20);

bool on_main_thread() {
  static const unsigned long main_ident = [] {
    return py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
  }();
  return PyThread_get_thread_ident() == main_ident;
}

// The end of a job run on another thread: the job raises `done` last.
struct Completion {
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  void finish() {
    std::lock_guard<std::mutex> lock(mutex);
    done = true;
    cv.notify_all();
  }
  bool wait_for(std::chrono::milliseconds t) {
    std::unique_lock<std::mutex> lock(mutex);
    return cv.wait_for(lock, t, [&] { return done; });
  }
  void wait() {
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return done; });
  }
};

// One long-lived thread that runs the main thread's searches: starting a thread per query costs
// 60-170 us on a small VM, as much as a whole K = 10 query. Only the main thread uses it (with
// the GIL held to claim it); it is made again in a forked child, and never destroyed (it waits,
// detached, until the process ends).
class Helper {
 public:
  static Helper* for_this_process() {
    static Helper* helper = nullptr;
    if (!helper || helper->pid_ != getpid()) helper = new Helper();  // the old one is gone
    return helper;
  }
  bool busy = false;  // claimed by a search (the GIL guards it)
  void run(std::function<void()> job) {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = std::move(job);
    cv_.notify_one();
  }

 private:
  Helper() : pid_(getpid()) {
    std::thread([this] { loop(); }).detach();
  }
  void loop() {
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return bool(job_); });
        job = std::move(job_);
        job_ = nullptr;
      }
      job();
    }
  }
  pid_t pid_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::function<void()> job_;
};

// Runs the search with the GIL released. Python runs signal handlers in the main thread only,
// and only when that thread holds the GIL, so a search for the main thread (or one with a
// cancel object) runs on a helper thread while the calling thread waits for it, taking the GIL
// every kPollInterval to run PyErr_CheckSignals() and look at cancel.is_set(). A signal whose
// handler raises (KeyboardInterrupt for Ctrl-C) cancels the search and is raised here; a set
// cancel object cancels it and the result has status "cancelled". Elsewhere (another Python
// thread, no cancel object) no signal can arrive and the search runs in the calling thread.
QueryResult run_search(const TangentGraph& graph, Cell s, Cell t, QueryOptions q,
                       const py::object& cancel) {
  const bool main = on_main_thread();
  if (cancel.is_none() && !main) {
    py::gil_scoped_release release;
    return find_paths(graph, s, t, q);
  }
  py::object is_set;
  if (!cancel.is_none()) is_set = cancel.attr("is_set");  // AttributeError before any search
  std::atomic<bool> stop{false};
  q.budget.cancel = &stop;
  QueryResult result;
  std::exception_ptr failure;
  Completion completion;
  const auto job = [&] {
    try {
      result = find_paths(graph, s, t, q);
    } catch (...) {
      failure = std::current_exception();
    }
    completion.finish();
  };
  // A signal handler that searches again while the helper is busy gets a thread of its own.
  Helper* helper = main ? Helper::for_this_process() : nullptr;
  std::thread own;
  if (helper && !helper->busy) {
    helper->busy = true;
    helper->run(job);
  } else {
    helper = nullptr;
    own = std::thread(job);
  }
  // The search never takes the GIL, so waiting for it with the GIL held cannot deadlock; once
  // `stop` is raised it returns within about a millisecond.
  const auto finish = [&] {
    stop = true;
    completion.wait();
    if (own.joinable()) own.join();
    if (helper) helper->busy = false;
  };
  for (;;) {
    bool done = false;
    {
      py::gil_scoped_release release;
      done = completion.wait_for(kPollInterval);
    }
    if (done) break;
    if (PyErr_CheckSignals() != 0) {
      finish();
      throw py::error_already_set();
    }
    if (is_set) {
      bool set = false;
      try {
        set = py::bool_(is_set());
      } catch (...) {
        finish();
        throw;
      }
      if (set) stop = true;  // the search returns with Status::cancelled
    }
  }
  finish();
  if (failure) std::rethrow_exception(failure);
  return result;
}

PyResult find(const PyGraph& g, const py::handle& start, const py::handle& goal, int k,
              const std::string& search, double time_limit_ms, long long max_memory_mb,
              const py::object& cancel) {
  if (k < 1) throw py::value_error("k must be at least 1, got " + std::to_string(k));
  if (search != "best" && search != "paper")
    throw py::value_error("search must be 'best' or 'paper', got '" + search + "'");
  if (!(time_limit_ms >= 0)) throw py::value_error("time_limit_ms must be 0 (none) or positive");
  if (max_memory_mb < 0)
    throw py::value_error("max_memory_mb must be 0 (none) or positive, got " +
                          std::to_string(max_memory_mb));
  if (max_memory_mb > (1LL << 24))
    throw py::value_error("max_memory_mb must be at most 16777216 (16 TiB), got " +
                          std::to_string(max_memory_mb));
  const Grid& grid = g.graph->grid();
  const Cell s = cell_arg(start, "start", grid);
  const Cell t = cell_arg(goal, "goal", grid);
  QueryOptions q;
  q.k = k;
  q.search = parse_search_kind(search);
  q.budget.time_limit_ms = time_limit_ms;
  q.budget.max_memory_mb = size_t(max_memory_mb);
  const QueryResult r = run_search(*g.graph, s, t, q, cancel);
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
  out.stats["memory_bytes"] = r.stats.memory_bytes;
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
           py::kw_only(), py::arg("max_memory_mb") = (long long)taut::Budget::kDefaultMemoryMb,
           py::arg("cancel") = py::none(),
           "Up to k paths from the centre of cell start=(x, y) to that of goal, each in its own\n"
           "homotopy class. search='best': the k shortest classes in order; 'paper': the\n"
           "paper's search. time_limit_ms (default 10000) and max_memory_mb (default 1024;\n"
           "0: none) bound the query (taut::Budget); the paths found by then are returned with\n"
           "status 'time_limit' or 'memory_limit'. cancel: an object with is_set() (a\n"
           "threading.Event), looked at every 20 ms; once set, the search stops with status\n"
           "'cancelled'. Ctrl-C (any signal whose handler raises) interrupts a search run\n"
           "from the main thread within about 20 ms. The GIL is released while searching.")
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
