// taut_module.cpp: the extension `taut._taut` of the Python package `taut` (pybind11): maps,
// graphs, queries, numpy paths. A thin layer: every rule lives in the library; what is here
// turns Python values into the library's and checks them with messages naming the keyword.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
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
#include "taut/graph_update.hpp"
#include "taut/homotopy.hpp"
#include "taut/inflate.hpp"
#include "taut/io/graph_file.hpp"
#include "taut/io/map_loader.hpp"
#include "taut/query.hpp"
#include "taut/search.hpp"
#include "taut/tangent_graph.hpp"
#include "taut/trajectory.hpp"
#include "taut/world_frame.hpp"

namespace py = pybind11;

// Arguments that are checked here, with messages of their own, rather than converted by
// pybind11: each is the Python object as given, under the type name that help() and the
// signatures show (instead of `handle`).
namespace tautpy {
struct PointArg {  // a cell (x, y), or a point in metres with frame="world"
  py::object obj;
};
struct RectsArg {  // avoid rectangles
  py::object obj;
};
struct EventArg {  // cancel: anything with is_set()
  py::object obj;
};
struct CellsArg {  // cells (x, y): a sequence of pairs or an N x 2 integer array
  py::object obj;
};
}  // namespace tautpy

#define TAUT_PY_NAMED_OBJECT(Type, Name)                                                       \
  template <>                                                                                  \
  struct type_caster<Type> {                                                                   \
    PYBIND11_TYPE_CASTER(Type, const_name(Name));                                              \
    bool load(handle src, bool) {                                                              \
      value.obj = reinterpret_borrow<object>(src);                                             \
      return true;                                                                             \
    }                                                                                          \
    static handle cast(const Type& v, return_value_policy, handle) { return v.obj.inc_ref(); } \
  };
namespace pybind11::detail {
TAUT_PY_NAMED_OBJECT(tautpy::PointArg, "tuple[float, float]")
TAUT_PY_NAMED_OBJECT(tautpy::RectsArg, "Sequence[tuple[float, float, float, float]]")
TAUT_PY_NAMED_OBJECT(tautpy::EventArg, "threading.Event | None")
TAUT_PY_NAMED_OBJECT(tautpy::CellsArg, "Sequence[tuple[int, int]] | numpy.ndarray")
}  // namespace pybind11::detail
#undef TAUT_PY_NAMED_OBJECT

using namespace taut;
using tautpy::CellsArg;
using tautpy::EventArg;
using tautpy::PointArg;
using tautpy::RectsArg;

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
  // The paths' class signatures, made at the first query (under the GIL).
  mutable std::shared_ptr<const HomotopyWords> words;
  std::shared_ptr<SparePool> spares;
};

// A Python graph of g. The graphs of one lineage (a build or load and every graph updated from
// it) share a SparePool: each update is made in the memory of a graph of the lineage no one
// holds any more (the one before, for g = g.update(...) in a loop), not in fresh memory.
PyGraph make_graph(TangentGraph&& g, std::shared_ptr<const PyMap> map,
                   std::shared_ptr<SparePool> spares = nullptr) {
  if (!spares) spares = std::make_shared<SparePool>();
  std::shared_ptr<const TangentGraph> graph = SparePool::share(std::move(g), spares);
  return PyGraph{std::move(graph), std::move(map), nullptr, std::move(spares)};
}

// One path of an answer. New per-path facts of the library go here and in make_path.
struct PyPath {
  int rank = 0;
  py::array_t<double> waypoints;
  py::object waypoints_world;  // None without a frame
  double length = 0;
  py::object length_world;  // metres, None without a frame
  std::string signature;    // HomotopyWords::signature
  double found_ms = 0;
};

struct PyResult {
  std::string status;
  bool reachable = true;
  py::tuple start, goal;  // the cells searched between
  py::list paths;         // of PyPath, made once
  py::dict stats;
};

std::string size_text(const Grid& g) {
  return std::to_string(g.width()) + "x" + std::to_string(g.height());
}

std::string cell_text(Cell c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

// %g of a double, as the CLI prints numbers in its messages.
std::string num_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string repr_text(const py::handle& v) {
  return py::repr(v).cast<std::string>();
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
    if (!(res > 0) || !std::isfinite(res))
      throw py::value_error("taut.Map: resolution must be finite and > 0 (metres per cell)");
    const auto [ox, oy, yaw] = origin.value_or(std::tuple<double, double, double>{0, 0, 0});
    if (!std::isfinite(ox) || !std::isfinite(oy) || !std::isfinite(yaw))
      throw py::value_error("taut.Map: origin must be three finite numbers (x, y, yaw)");
    m->frame = WorldFrame{res, ox, oy, yaw, int(h)};
  }
  return m;
}

// ---- pickling: a version number first, so that a later layout can still read this one ----

constexpr int kPickleVersion = 1;

py::object frame_state(const std::optional<WorldFrame>& f) {
  if (!f) return py::none();
  return py::make_tuple(f->resolution, f->origin_x, f->origin_y, f->yaw, f->height);
}

py::tuple map_state(const PyMap& p) {
  const Grid& g = p.grid;
  // One bit a cell, row-major, bit i of byte i / 8 (least significant first).
  std::string bits((size_t(g.width()) * g.height() + 7) / 8, '\0');
  size_t i = 0;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x, ++i)
      if (g.blocked(x, y)) bits[i >> 3] = char(uint8_t(bits[i >> 3]) | (1u << (i & 7)));
  return py::make_tuple(kPickleVersion, g.width(), g.height(), py::bytes(bits),
                        frame_state(p.frame), p.path, p.kind, g.hash());
}

[[noreturn]] void bad_state(const char* what, const std::string& problem) {
  throw py::value_error(std::string("cannot unpickle taut.") + what + ": " + problem);
}

std::shared_ptr<PyMap> map_from_state(const py::tuple& t) {
  if (t.size() != 8 || t[0].cast<int>() != kPickleVersion)
    bad_state("Map", "not a state this version of taut wrote");
  const long long w = t[1].cast<long long>(), h = t[2].cast<long long>();
  if (w < 1 || h < 1 || w > Grid::kMaxSide || h > Grid::kMaxSide)
    bad_state("Map", "size " + std::to_string(w) + "x" + std::to_string(h) + " out of range");
  const std::string bits = t[3].cast<std::string>();
  const size_t n = size_t(w) * size_t(h);
  if (bits.size() != (n + 7) / 8) bad_state("Map", "the cells do not match the size");
  std::vector<uint8_t> cells(n);
  for (size_t i = 0; i < n; ++i) cells[i] = (uint8_t(bits[i >> 3]) >> (i & 7)) & 1u;
  auto m = std::make_shared<PyMap>();
  m->grid = Grid::from_cells(int(w), int(h), cells);
  if (m->grid.hash() != t[7].cast<uint64_t>())
    bad_state("Map", "the cells do not match their hash");
  if (!t[4].is_none()) {
    const auto [res, ox, oy, yaw, fh] =
        t[4].cast<std::tuple<double, double, double, double, int>>();
    if (!(res > 0) || !std::isfinite(res) || fh != h) bad_state("Map", "bad world frame");
    m->frame = WorldFrame{res, ox, oy, yaw, fh};
  }
  m->path = t[5].cast<std::string>();
  m->kind = t[6].cast<std::string>();
  return m;
}

// ---- query arguments ----

bool is_integer(const py::handle& e) {
  static const py::object np_integer = py::module_::import("numpy").attr("integer");
  return !py::isinstance<py::bool_>(e) &&
         (py::isinstance<py::int_>(e) || py::isinstance(e, np_integer));
}

// The n items of a sequence (not a string), or nothing.
std::optional<std::vector<py::object>> items_of(const py::handle& v, size_t n) {
  if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v) ||
      py::isinstance<py::bytes>(v) || py::len(v) != n)
    return std::nullopt;
  std::vector<py::object> out;
  for (size_t i = 0; i < n; ++i) out.push_back(v[py::int_(i)]);
  return out;
}

// Whole numbers (x, y), clamped far outside any map so that the check below names them.
std::optional<std::pair<long long, long long>> int_pair(const py::handle& v) {
  const auto items = items_of(v, 2);
  if (!items || !is_integer((*items)[0]) || !is_integer((*items)[1])) return std::nullopt;
  const auto get = [](const py::object& e) {
    // Beyond a long long (a huge Python int) is as far outside as the clamp.
    try {
      return e.cast<long long>();
    } catch (const py::cast_error&) {
      return py::int_(e) < py::int_(0) ? LLONG_MIN : LLONG_MAX;
    }
  };
  return std::pair{get((*items)[0]), get((*items)[1])};
}

std::optional<std::pair<double, double>> finite_pair(const py::handle& v) {
  const auto items = items_of(v, 2);
  if (!items) return std::nullopt;
  double xy[2];
  for (int i = 0; i < 2; ++i) {
    const py::object& e = (*items)[size_t(i)];
    if (py::isinstance<py::bool_>(e) ||
        !(is_integer(e) || py::isinstance<py::float_>(e) || py::hasattr(e, "__float__")))
      return std::nullopt;
    xy[i] = py::float_(e).cast<double>();
    if (!std::isfinite(xy[i])) return std::nullopt;
  }
  return std::pair{xy[0], xy[1]};
}

void check_free(const Grid& grid, Cell c, const std::string& text) {
  query::check_end(grid, c, text);  // std::invalid_argument: a ValueError
}

// A query end: a cell (x, y), or with a world frame a point in metres (the cell under it, as
// `taut paths --frame world` takes it).
Cell end_arg(const py::handle& v, const char* what, const Grid& grid, const WorldFrame* world) {
  if (world) {
    const auto p = finite_pair(v);
    if (!p)
      throw py::type_error(std::string(what) +
                           " must be a pair of finite numbers (x, y) in metres with "
                           "frame='world', got " +
                           repr_text(v));
    const Cell c = world->to_cell(p->first, p->second);
    const std::string where =
        std::string(what) + " (" + num_text(p->first) + ", " + num_text(p->second) + ") m";
    if (!grid.in_bounds(c))
      throw py::value_error(where + " is outside the map: it would be cell " + cell_text(c) +
                            " of a " + size_text(grid) + " map");
    if (grid.blocked(c))
      throw py::value_error(where + " lies in cell " + cell_text(c) + ", a blocked cell");
    return c;
  }
  const auto xy = int_pair(v);
  if (!xy)
    throw py::type_error(std::string(what) +
                         " must be a pair of integers (x, y) = (column, row), got " + repr_text(v));
  const auto clamp = [](long long a) {
    return int(a < -1 ? -1 : (a > Grid::kMaxSide ? Grid::kMaxSide : a));
  };
  const Cell c{clamp(xy->first), clamp(xy->second)};
  check_free(grid, c,
             std::string(what) + " (" + std::to_string(xy->first) + ", " +
                 std::to_string(xy->second) + ")");
  return c;
}

// Avoid rectangles: (x0, y0, x1, y1) cells, inclusive (--avoid X0,Y0,X1,Y1), or with a world
// frame in metres: the cells that cover it (WorldFrame::cells_covering).
std::vector<AvoidRect> avoid_arg(const py::handle& v, const WorldFrame* world) {
  std::vector<AvoidRect> out;
  if (v.is_none()) return out;
  if (!py::isinstance<py::sequence>(v) && !py::isinstance<py::array>(v))
    throw py::type_error("avoid must be a sequence of rectangles (x0, y0, x1, y1), got " +
                         repr_text(v));
  if (py::isinstance<py::str>(v)) throw py::type_error("avoid must be a sequence of rectangles");
  const size_t n = py::len(v);
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const py::object r = v[py::int_(i)];
    const auto items = items_of(r, 4);
    const std::string at = "avoid[" + std::to_string(i) + "] ";
    if (world) {
      double q[4];
      bool ok = bool(items);
      for (int j = 0; ok && j < 4; ++j) {
        const py::object& e = (*items)[size_t(j)];
        ok = !py::isinstance<py::bool_>(e) &&
             (is_integer(e) || py::isinstance<py::float_>(e) || py::hasattr(e, "__float__"));
        if (ok) q[j] = py::float_(e).cast<double>();
        ok = ok && std::isfinite(q[j]);
      }
      if (!ok)
        throw py::type_error(at + "must be four finite numbers (x0, y0, x1, y1) in metres, got " +
                             repr_text(r));
      query::check_rect(q[0], q[1], q[2], q[3], at + repr_text(r));
      const CellBox b = world->cells_covering(q[0], q[1], q[2], q[3]);
      if (b.empty()) continue;  // a rectangle without area covers no cell's interior
      const AvoidRect a{b.x0, b.y0, b.x1, b.y1};
      out.push_back(a);
      continue;
    }
    long long q[4];
    bool ok = bool(items);
    for (int j = 0; ok && j < 4; ++j) {
      ok = is_integer((*items)[size_t(j)]);
      if (ok) {
        try {
          q[j] = (*items)[size_t(j)].cast<long long>();
        } catch (const py::cast_error&) {
          ok = false;
        }
        ok = ok && q[j] >= INT_MIN && q[j] <= INT_MAX;
      }
    }
    if (!ok)
      throw py::type_error(at + "must be four whole numbers (x0, y0, x1, y1) in cells, got " +
                           repr_text(r));
    const AvoidRect a{int(q[0]), int(q[1]), int(q[2]), int(q[3])};
    query::check_rect(a, at + repr_text(r));
    out.push_back(a);
  }
  return out;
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

py::object make_path(const Path& p, int rank, const WorldFrame* frame, const HomotopyWords& words) {
  PyPath pp;
  pp.signature = words.signature(p.points);
  pp.rank = rank;
  pp.waypoints = points_array(p.points, nullptr);
  pp.waypoints_world = frame ? py::object(points_array(p.points, frame)) : py::none();
  pp.length = p.length;
  pp.length_world = frame ? py::object(py::float_(p.length * frame->resolution)) : py::none();
  pp.found_ms = p.found_ms;
  return py::cast(std::move(pp));
}

// How often a search running for the main thread looks for a signal (Ctrl-C) and the cancel
// object: the answer comes within this plus the search's own reaction (about a millisecond).
constexpr auto kPollInterval = std::chrono::milliseconds(20);

bool on_main_thread() {
  static const unsigned long main_ident = [] {
    return py::module_::import("threading")
        .attr("main_thread")()
        .attr("ident")
        .cast<unsigned long>();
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

// The answer of Graph.find_paths. Every option is checked by the query contract
// (taut/query.hpp), as `taut paths` checks it, named as the keyword is; its
// std::invalid_argument reaches Python as a ValueError.
PyResult find(const PyGraph& g, const PointArg& start, const PointArg& goal, std::optional<int> k,
              const std::string& search, double time_limit_ms, long long max_memory_mb,
              long long max_partial_paths, const EventArg& cancel, std::optional<double> max_turn,
              std::optional<double> max_length_ratio, const RectsArg& avoid,
              const std::string& frame, double min_obstacle) {
  QueryOptions q;
  // Without k: 10, or every class within the bound when there is one (as `taut paths` without
  // -k).
  q.k = k ? query::check_k(*k, "k") : query::kDefaultK;
  q.search = query::parse_search(search, "search");
  q.budget.time_limit_ms = query::check_time_limit(time_limit_ms, "time_limit_ms");
  q.budget.max_memory_mb = query::check_max_memory(max_memory_mb, "max_memory_mb");
  q.budget.max_partial_paths = query::check_max_partial(max_partial_paths, "max_partial_paths");
  if (max_turn) q.constraints.max_turn_deg = query::check_max_turn(*max_turn, "max_turn");
  if (max_length_ratio)
    q.constraints.max_length_ratio =
        query::check_max_length_ratio(*max_length_ratio, "max_length_ratio");
  q.unlimited_k = query::all_classes(k.has_value(), q.constraints.max_length_ratio);
  if (frame != "grid" && frame != "world")
    throw py::value_error("frame must be 'grid' (cells) or 'world' (metres), got '" + frame + "'");
  query::min_obstacle_cells(min_obstacle, 1, "min_obstacle");
  const WorldFrame* world_frame = g.map && g.map->frame ? &*g.map->frame : nullptr;
  if (frame == "world" && !world_frame)
    throw py::value_error(
        "frame='world' needs a map with a world frame (a ROS map_server .yaml, or "
        "taut.Map(array, resolution=...)); this is a" +
        std::string(g.map && g.map->kind == "array" ? "n " : " ") +
        (g.map ? g.map->kind : std::string("movingai")) + " map without one");
  const WorldFrame* in_metres = frame == "world" ? world_frame : nullptr;
  const Grid& grid = g.graph->grid();
  const Cell s = end_arg(start.obj, "start", grid, in_metres);
  const Cell t = end_arg(goal.obj, "goal", grid, in_metres);
  q.constraints.avoid = avoid_arg(avoid.obj, in_metres);
  // An area in m^2 with frame='world', else cells.
  q.min_obstacle_cells = query::min_obstacle_cells(
      min_obstacle, in_metres ? in_metres->resolution * in_metres->resolution : 1.0,
      "min_obstacle");
  if (!cancel.obj.is_none() && !py::hasattr(cancel.obj, "is_set"))
    throw py::type_error("cancel must have an is_set() method (a threading.Event), got " +
                         repr_text(cancel.obj));
  const QueryResult r = run_search(*g.graph, s, t, q, cancel.obj);
  PyResult out;
  out.status = std::string(to_string(r.status));
  out.reachable = r.reachable;
  out.start = py::make_tuple(s.x, s.y);
  out.goal = py::make_tuple(t.x, t.y);
  if (!g.words) g.words = std::make_shared<const HomotopyWords>(grid);
  for (size_t i = 0; i < r.paths.size(); ++i)
    out.paths.append(make_path(r.paths[i], int(i), world_frame, *g.words));
  out.stats["connect_ms"] = r.stats.connect_ms;
  out.stats["search_ms"] = r.stats.search_ms;
  out.stats["expansions"] = r.stats.expansions;
  out.stats["peak_partial_paths"] = r.stats.peak_partial_paths;
  out.stats["memory_bytes"] = r.stats.memory_bytes;
  out.stats["simple_bounds"] = r.stats.simple_bounds;
  return out;
}

// ---- trajectories (Graph.smooth; docs/trajectories.md) ----

struct PyTrajectory {
  std::string status, reason, detail;
  double length = 0, taut_length = 0;
  size_t arcs = 0;
  py::array_t<double> points, heading, curvature, s;
  py::object time, speed, points_world;  // None without time stamps or a world frame
  double duration = 0;
};

py::array_t<double> column(const std::vector<TrajectorySample>& v,
                           double TrajectorySample::*field) {
  py::array_t<double> a(py::ssize_t(v.size()));
  auto r = a.mutable_unchecked<1>();
  for (size_t i = 0; i < v.size(); ++i) r(py::ssize_t(i)) = v[i].*field;
  return a;
}

py::object make_trajectory(const Trajectory& t, const WorldFrame* frame) {
  PyTrajectory p;
  p.status = t.feasible() ? "ok" : "infeasible";
  p.reason = t.feasible() ? "" : to_string(t.issue);
  p.detail = t.detail;
  p.length = t.length;
  p.taut_length = t.taut_length;
  p.arcs = t.arcs;
  p.points = py::array_t<double>({py::ssize_t(t.samples.size()), py::ssize_t(2)});
  auto r = p.points.mutable_unchecked<2>();
  for (size_t i = 0; i < t.samples.size(); ++i) {
    r(py::ssize_t(i), 0) = t.samples[i].x;
    r(py::ssize_t(i), 1) = t.samples[i].y;
  }
  p.heading = column(t.samples, &TrajectorySample::heading);
  p.curvature = column(t.samples, &TrajectorySample::curvature);
  p.s = column(t.samples, &TrajectorySample::s);
  p.time = t.timed ? py::object(column(t.samples, &TrajectorySample::t)) : py::none();
  p.speed = t.timed ? py::object(column(t.samples, &TrajectorySample::speed)) : py::none();
  p.duration = t.duration;
  if (frame) {
    py::array_t<double> w({py::ssize_t(t.samples.size()), py::ssize_t(2)});
    auto q = w.mutable_unchecked<2>();
    for (size_t i = 0; i < t.samples.size(); ++i) {
      const WorldPoint m = frame->to_world(t.samples[i].x, t.samples[i].y);
      q(py::ssize_t(i), 0) = m.x;
      q(py::ssize_t(i), 1) = m.y;
    }
    p.points_world = w;
  } else {
    p.points_world = py::none();
  }
  return py::cast(std::move(p));
}

// A taut.Path back in doubled coordinates (its waypoints are corners and centres: exact).
Path path_arg(const py::handle& obj, size_t index) {
  if (!py::isinstance<PyPath>(obj))
    throw py::type_error("paths[" + std::to_string(index) + "] must be a taut.Path, got " +
                         repr_text(py::reinterpret_borrow<py::object>(obj)));
  const PyPath& pp = obj.cast<const PyPath&>();
  const auto w = pp.waypoints.unchecked<2>();
  Path p;
  p.length = pp.length;
  for (py::ssize_t i = 0; i < w.shape(0); ++i)
    p.points.push_back({std::llround(w(i, 0) * 2), std::llround(w(i, 1) * 2)});
  return p;
}

// A threads argument (0: all cores); ValueError when negative.
unsigned threads_arg(int threads) {
  if (threads < 0)
    throw py::value_error("threads must be >= 0 (0: all cores), got " + std::to_string(threads));
  return unsigned(threads);
}

py::list smooth(const PyGraph& g, const py::object& paths, double clearance, double min_turn_radius,
                std::optional<double> sample_spacing, double max_speed, double max_accel,
                const std::string& frame, double min_obstacle, int threads) {
  if (frame != "grid" && frame != "world")
    throw py::value_error("frame must be 'grid' or 'world', got '" + frame + "'");
  const WorldFrame* world = g.map && g.map->frame ? &*g.map->frame : nullptr;
  if (frame == "world" && !world)
    throw py::value_error("frame='world' needs a map with a world frame (a ROS map)");
  const unsigned workers = threads_arg(threads);
  const double unit = frame == "world" ? 1 / world->resolution : 1;
  TrajectoryOptions o;
  o.clearance = clearance * unit;
  o.min_turn_radius = min_turn_radius * unit;
  o.sample_spacing = sample_spacing ? *sample_spacing * unit : 0.25;
  o.max_speed = max_speed * unit;
  o.max_accel = max_accel * unit;
  try {
    validate(o);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string(e.what()) + (frame == "world" ? " (from metres)" : ""));
  }
  std::vector<Path> list;
  for (const py::handle item : paths) list.push_back(path_arg(item, list.size()));
  const size_t min_cells = query::min_obstacle_cells(
      min_obstacle, frame == "world" ? world->resolution * world->resolution : 1.0, "min_obstacle");
  std::vector<Trajectory> ts;
  {
    py::gil_scoped_release release;
    const TrajectoryPlanner planner(g.graph->grid(), min_cells);
    ts = planner.plan_all(list, o, workers);
  }
  py::list out;
  for (const Trajectory& t : ts) out.append(make_trajectory(t, world));
  return out;
}

io::UnknownCells unknown_arg(const std::string& s) {
  if (s == "blocked") return io::UnknownCells::blocked;
  if (s == "free") return io::UnknownCells::free;
  throw py::value_error("unknown must be 'blocked' or 'free', got '" + s + "'");
}

std::string frame_repr(const WorldFrame& f) {
  return "<taut.WorldFrame " + num_text(f.resolution) + " m per cell, origin (" +
         num_text(f.origin_x) + ", " + num_text(f.origin_y) + ", " + num_text(f.yaw) + "), " +
         std::to_string(f.height) + " rows>";
}

std::string map_repr(const PyMap& p) {
  std::string s = "<taut.Map " + size_text(p.grid) + ", " + std::to_string(p.grid.blocked_count()) +
                  " blocked, " + p.kind;
  if (p.frame) s += ", " + num_text(p.frame->resolution) + " m per cell";
  if (!p.path.empty()) s += ", from " + p.path;
  return s + ">";
}

std::string fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string path_repr(const PyPath& p) {
  std::string s = "<taut.Path #" + std::to_string(p.rank) + ", length " + fixed(p.length, 3);
  if (!p.length_world.is_none()) s += " (" + fixed(p.length_world.cast<double>(), 3) + " m)";
  const py::ssize_t n = p.waypoints.shape(0);
  return s + ", " + std::to_string(n) + " waypoints>";
}

std::string result_repr(const PyResult& r) {
  std::string s = "<taut.Result " + r.status + ", " + std::to_string(py::len(r.paths)) +
                  (py::len(r.paths) == 1 ? " path" : " paths");
  if (!r.reachable) s += ", unreachable";
  if (py::len(r.paths) > 0) {
    const PyPath& first = r.paths[0].cast<const PyPath&>();
    s += ", shortest " + fixed(first.length, 3);
    if (!first.length_world.is_none())
      s += " (" + fixed(first.length_world.cast<double>(), 3) + " m)";
  }
  return s + ">";
}

// Pickling for every protocol: py::pickle's __getstate__ / __setstate__ serve protocol 2 and
// later only (object.__reduce_ex__ of protocols 0 and 1 cannot make a pybind11 object); this
// reduces to copyreg.__newobj__(cls) and the state for all of them.
template <class Class>
void pickle_by_state(Class& cls) {
  cls.def(
      "__reduce_ex__",
      [](const py::object& self, int) {
        static const py::object newobj = py::module_::import("copyreg").attr("__newobj__");
        return py::make_tuple(newobj, py::make_tuple(py::type::of(self)),
                              self.attr("__getstate__")());
      },
      py::arg("protocol"), "pickle support: the class, and the state of __getstate__");
}

// Graph.update's cells: a sequence of (x, y) pairs or an N x 2 integer array, each in the map.
std::vector<Cell> cells_arg(const CellsArg& arg, const char* what, const Grid& grid) {
  std::vector<Cell> out;
  const py::object& obj = arg.obj;
  const auto bad = [&](const std::string& why) {
    return py::value_error(std::string("update: ") + what + ": " + why);
  };
  const auto add = [&](long long x, long long y) {
    if (x < 0 || y < 0 || x >= grid.width() || y >= grid.height())
      throw bad("cell (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                size_text(grid) + " map");
    out.push_back({int(x), int(y)});
  };
  if (py::isinstance<py::array>(obj)) {
    const py::array a = obj.cast<py::array>();
    if (a.size() == 0) return out;
    if (a.ndim() != 2 || a.shape(1) != 2)
      throw bad("expected an N x 2 array of (x, y), got shape " + repr_text(obj.attr("shape")));
    if (a.dtype().kind() != 'i' && a.dtype().kind() != 'u')
      throw bad("expected an integer array, got dtype " + repr_text(a.dtype()));
    const auto cells = py::array_t<long long, py::array::forcecast>(a).unchecked<2>();
    out.reserve(size_t(cells.shape(0)));
    for (py::ssize_t i = 0; i < cells.shape(0); ++i) add(cells(i, 0), cells(i, 1));
    return out;
  }
  if (py::isinstance<py::str>(obj) || !py::isinstance<py::iterable>(obj))
    throw py::type_error(std::string("update: ") + what +
                         " must be a sequence of (x, y) cells or an N x 2 array, got " +
                         repr_text(obj));
  for (const py::handle item : obj) {
    if (py::isinstance<py::str>(item) || !py::isinstance<py::sequence>(item) || py::len(item) != 2)
      throw bad("expected cells (x, y), got " + repr_text(item));
    const py::sequence xy = item.cast<py::sequence>();
    try {
      add(xy[0].cast<long long>(), xy[1].cast<long long>());
    } catch (const py::cast_error&) {
      throw bad("expected integer cells (x, y), got " + repr_text(item));
    }
  }
  return out;
}

// A new graph for `map` from `g` (the GIL released while updating).
PyGraph updated_graph(const PyGraph& g, const std::vector<Cell>& blocked,
                      const std::vector<Cell>& freed, std::shared_ptr<PyMap> map, int threads) {
  const unsigned t = threads_arg(threads);
  TangentGraph out;
  {
    py::gil_scoped_release release;
    const std::unique_ptr<TangentGraph> spare = g.spares->take();
    out = map ? update_graph(*g.graph, map->grid, nullptr, spare.get(), t)
              : update_graph(*g.graph, blocked, freed, nullptr, spare.get(), t);
  }
  if (!map) {
    map = std::make_shared<PyMap>(*g.map);
    map->grid = out.grid();
    map->path.clear();  // no longer the file's map
  }
  return make_graph(std::move(out), std::move(map), g.spares);
}
}  // namespace

PYBIND11_MODULE(_taut, m) {
  m.doc() =
      "The extension of the package taut (import taut, not this): maps, graphs, queries.\n"
      "Cells are (x, y) = (column, row), row 0 at the top; waypoints are in map units.";
  // Classes and functions name their module after this: `taut.Map`, as users import them
  // (signatures, reprs and pickles), not `taut._taut.Map`.
  m.attr("__module__") = "taut";
  m.attr("__version__") = TAUT_VERSION;
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.attr("__module__") = "taut";
  input_error.doc() =
      "A map, graph or other input file that cannot be read or is malformed. A ValueError;\n"
      "the message is one line, FILE:LINE: problem (as the taut program prints it).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    }
  });

  py::class_<WorldFrame> world_frame(
      m, "WorldFrame",
      "Where a map lies in the world, as ROS map_server defines it: origin is\n"
      "the pose (x, y, yaw) of the lower-left corner of the map, resolution\n"
      "the metres per cell; world y grows up, map y down:\n"
      "world = origin + R(yaw) * resolution * (map_x, height - map_y).");
  world_frame
      .def(py::init([](double resolution, std::tuple<double, double, double> origin, int height) {
             const auto [ox, oy, yaw] = origin;
             if (!(resolution > 0) || !std::isfinite(resolution))
               throw py::value_error("WorldFrame: resolution must be finite and > 0");
             if (!std::isfinite(ox) || !std::isfinite(oy) || !std::isfinite(yaw))
               throw py::value_error("WorldFrame: origin must be three finite numbers");
             if (height < 1 || height > Grid::kMaxSide)
               throw py::value_error("WorldFrame: height must be 1.." +
                                     std::to_string(Grid::kMaxSide) + " rows");
             return WorldFrame{resolution, ox, oy, yaw, height};
           }),
           py::arg("resolution"), py::arg("origin"), py::arg("height"),
           "A frame of resolution metres per cell, origin (x, y, yaw) of the lower-left corner,\n"
           "for a map of height rows.")
      .def_readonly("resolution", &WorldFrame::resolution, "metres per cell side")
      .def_property_readonly(
          "origin",
          [](const WorldFrame& f) { return py::make_tuple(f.origin_x, f.origin_y, f.yaw); },
          "(x, y, yaw) of the lower-left corner of the map: metres, metres, radians")
      .def_readonly("height", &WorldFrame::height, "rows of the map (to flip y)")
      .def(
          "to_world",
          [](const WorldFrame& f, double x, double y) {
            const WorldPoint w = f.to_world(x, y);
            return py::make_tuple(w.x, w.y);
          },
          py::arg("x"), py::arg("y"), "map units (x right, y down) -> world metres (y up)")
      .def(
          "to_map",
          [](const WorldFrame& f, double x, double y) {
            const WorldPoint p = f.to_map(x, y);
            return py::make_tuple(p.x, p.y);
          },
          py::arg("x"), py::arg("y"), "world metres -> map units (the inverse of to_world)")
      .def(
          "to_cell",
          [](const WorldFrame& f, double x, double y) {
            const Cell c = f.to_cell(x, y);
            return py::make_tuple(c.x, c.y);
          },
          py::arg("x"), py::arg("y"),
          "the cell (x, y) under a world point (it may lie outside the map); a point on an\n"
          "edge shared by two cells belongs to the one east or north of it, as in nav2")
      .def(
          "cells_covering",
          [](const WorldFrame& f, double x0, double y0, double x1, double y1) -> py::object {
            const CellBox b = f.cells_covering(x0, y0, x1, y1);
            if (b.empty()) return py::none();
            return py::make_tuple(b.x0, b.y0, b.x1, b.y1);
          },
          py::arg("x0"), py::arg("y0"), py::arg("x1"), py::arg("y1"),
          "the cell rectangle (x0, y0, x1, y1), inclusive, that covers the world rectangle\n"
          "[x0, x1] x [y0, y1] in metres (a side on a grid line does not take in the cells\n"
          "beyond it; with a yaw, its bounding box in map units), or None when it covers no\n"
          "cell; what find_paths(avoid=..., frame='world') keeps out of")
      .def(
          "cell_centre",
          [](const WorldFrame& f, int x, int y) {
            const WorldPoint w = f.cell_centre({x, y});
            return py::make_tuple(w.x, w.y);
          },
          py::arg("x"), py::arg("y"), "the world position (metres) of cell (x, y)'s centre")
      .def("__repr__", &frame_repr)
      .def(py::pickle([](const WorldFrame& f) { return py::tuple(frame_state(f)); },
                      [](const py::tuple& t) {
                        if (t.size() != 5) bad_state("WorldFrame", "not a frame");
                        const auto [res, ox, oy, yaw, h] =
                            t.cast<std::tuple<double, double, double, double, int>>();
                        if (!(res > 0) || h < 1) bad_state("WorldFrame", "bad values");
                        return WorldFrame{res, ox, oy, yaw, h};
                      }));
  pickle_by_state(world_frame);

  py::class_<PyMap, std::shared_ptr<PyMap>> map_class(
      m, "Map",
      "A grid map: free and blocked cells, and for ROS maps (or arrays given a resolution)\n"
      "the world frame. Made by taut.load_map or from a numpy array; immutable (inflate\n"
      "returns a new map). Pickles (cells, frame, file name and kind).");
  map_class
      .def(py::init(&map_from_array), py::arg("array"), py::kw_only(),
           py::arg("resolution") = py::none(), py::arg("origin") = py::none(),
           "Map(array, *, resolution=None, origin=None): a 2-D numpy bool or integer array of\n"
           "shape (height, width), True / nonzero = blocked; row 0 is the top. With resolution\n"
           "(metres per cell) or origin (x, y, yaw of the lower-left corner) the map also gets\n"
           "a world frame, as a ROS map has.")
      .def_property_readonly(
          "width", [](const PyMap& p) { return p.grid.width(); }, "columns")
      .def_property_readonly(
          "height", [](const PyMap& p) { return p.grid.height(); }, "rows")
      .def_property_readonly(
          "shape", [](const PyMap& p) { return py::make_tuple(p.grid.height(), p.grid.width()); },
          "(height, width), as numpy orders it")
      .def_property_readonly(
          "kind", [](const PyMap& p) { return p.kind; }, "'movingai', 'ros' or 'array'")
      .def_property_readonly(
          "path", [](const PyMap& p) { return p.path; },
          "the file it was read from ('' for arrays)")
      .def_property_readonly(
          "frame", [](const PyMap& p) { return p.frame ? py::cast(*p.frame) : py::none(); },
          "the taut.WorldFrame (ROS maps, arrays given a resolution), or None")
      .def_property_readonly(
          "blocked_count", [](const PyMap& p) { return p.grid.blocked_count(); },
          "number of blocked cells")
      .def_property_readonly(
          "hash", [](const PyMap& p) { return p.grid.hash(); },
          "64-bit hash of the size and the cells (what a graph file is tied to)")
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
          [](const PyMap& p, double radius, const std::string& frame) {
            if (!(radius >= 0) || !std::isfinite(radius))
              throw py::value_error("inflate: radius must be finite and >= 0, got " +
                                    num_text(radius));
            if (frame != "grid" && frame != "world")
              throw py::value_error(
                  "inflate: frame must be 'grid' (cells) or 'world' (metres), "
                  "got '" +
                  frame + "'");
            if (frame == "world" && !p.frame)
              throw py::value_error("inflate: frame='world' needs a map with a world frame");
            auto out = std::make_shared<PyMap>(p);
            {
              py::gil_scoped_release release;
              out->grid = frame == "world"
                              ? inflate_within(p.grid, io::squared_cells_from_metres(
                                                           radius, p.frame->resolution))
                              : inflate(p.grid, radius);
            }
            return out;
          },
          py::arg("radius"), py::kw_only(), py::arg("frame") = "grid",
          "A copy with every cell blocked whose centre lies within radius (centre to centre,\n"
          "inclusive: a disc) of a blocked cell's centre, by an exact Euclidean distance\n"
          "transform. radius is in cells, or in metres with frame='world' (the rule of\n"
          "load_map(inflate=...) for ROS maps). The outside of the map does not count as an\n"
          "obstacle here.")
      .def("__repr__", &map_repr)
      .def(py::pickle([](const PyMap& p) { return map_state(p); }, &map_from_state));
  pickle_by_state(map_class);

  m.def(
      "load_map",
      [](const std::string& path, double inflate_r, const std::string& unknown) {
        if (!(inflate_r >= 0) || !std::isfinite(inflate_r))
          throw py::value_error("inflate must be finite and >= 0, got " + num_text(inflate_r));
        io::MapLoadOptions o;
        o.inflate = inflate_r;
        o.unknown = unknown_arg(unknown);
        io::LoadedMap l;
        {
          py::gil_scoped_release release;
          l = io::load_map(path, o);
        }
        auto p = std::make_shared<PyMap>();
        p->grid = std::move(l.grid);
        p->frame = l.frame;
        p->path = l.path;
        p->kind = l.kind;
        return p;
      },
      py::arg("path"), py::kw_only(), py::arg("inflate") = 0.0, py::arg("unknown") = "blocked",
      "Reads a MovingAI .map or a ROS map_server .yaml (by the extension, else the content).\n"
      "inflate: clearance radius, in cells for a MovingAI map and in METRES for a ROS map (as\n"
      "taut paths --inflate); unknown: 'blocked' or 'free' for a ROS map's unknown cells.\n"
      "Raises taut.InputError (a ValueError) for unreadable or malformed files.");

  py::class_<PyPath>(m, "Path",
                     "One path of an answer, from the start cell's centre to the goal cell's.\n"
                     "numpy.asarray(path) is its N x 2 waypoints (float64, map units); len(path)\n"
                     "their number.")
      .def_readonly("rank", &PyPath::rank, "its index in the answer (0: the shortest)")
      .def_readonly("waypoints", &PyPath::waypoints,
                    "N x 2 float64 array (x, y) in map units: the ends are cell centres (.5),\n"
                    "the bends obstacle corners (integers)")
      .def_readonly("waypoints_world", &PyPath::waypoints_world,
                    "N x 2 float64 array in metres when the map has a world frame, else None")
      .def_readonly("length", &PyPath::length, "length in map units (cells)")
      .def_readonly("length_world", &PyPath::length_world,
                    "length in metres when the map has a world frame, else None")
      .def_readonly("signature", &PyPath::signature,
                    "the class signature: equal for paths of one class, and kept while start\n"
                    "and goal move a little (docs/integration.md, Replanning); '' for the class\n"
                    "of the straight segment from start to goal")
      .def_readonly("found_ms", &PyPath::found_ms,
                    "milliseconds from the start of the query until the search found it")
      .def(
          "__len__", [](const PyPath& p) { return p.waypoints.shape(0); },
          "the number of waypoints")
      .def(
          "__array__",
          [](const PyPath& p, const py::object& dtype, const py::object& copy) {
            py::object a = p.waypoints;
            if (!dtype.is_none()) a = a.attr("astype")(dtype, py::arg("copy") = false);
            if (!copy.is_none() && copy.cast<bool>() && a.is(p.waypoints)) a = a.attr("copy")();
            return a;
          },
          py::arg("dtype") = py::none(), py::arg("copy") = py::none(),
          "the waypoints as an N x 2 array (numpy.asarray(path))")
      .def("__repr__", &path_repr);

  py::class_<PyResult>(m, "Result",
                       "The answer to a query: a sequence of taut.Path in non-decreasing length\n"
                       "(len(result), result[i], for path in result), with the status.")
      .def_readonly("status", &PyResult::status,
                    "why the search stopped: 'k_reached', 'exhausted' (every class there is was\n"
                    "found), 'time_limit', 'memory_limit' or 'cancelled'")
      .def_readonly("reachable", &PyResult::reachable,
                    "False when the goal lies in another free region than the start")
      .def_readonly("start", &PyResult::start, "the start cell (x, y) searched from")
      .def_readonly("goal", &PyResult::goal, "the goal cell (x, y)")
      .def_readonly("paths", &PyResult::paths, "list of taut.Path, in non-decreasing length")
      .def_readonly("stats", &PyResult::stats,
                    "dict: connect_ms, search_ms, expansions, peak_partial_paths, memory_bytes,\n"
                    "simple_bounds")
      .def(
          "__len__", [](const PyResult& r) { return py::len(r.paths); }, "the number of paths")
      .def(
          "__getitem__",
          [](const PyResult& r, const py::object& i) { return r.paths.attr("__getitem__")(i); },
          py::arg("index"), "result[i]: the path of rank i (negative and slices as for a list)")
      .def(
          "__iter__", [](const PyResult& r) { return r.paths.attr("__iter__")(); },
          "iterates over the paths, shortest first")
      .def("__repr__", &result_repr);

  py::class_<PyTrajectory>(
      m, "Trajectory",
      "A smooth curve for one path (Graph.smooth), or why its class has none.\n"
      "Arrays are float64 numpy arrays, one row per sample, in map units.")
      .def_readonly("status", &PyTrajectory::status, "'ok' or 'infeasible'")
      .def_readonly("reason", &PyTrajectory::reason,
                    "'' when ok, else 'start_too_close', 'goal_too_close', 'turn_too_tight',\n"
                    "'gap_too_narrow' or 'class_changed'")
      .def_readonly("detail", &PyTrajectory::detail, "where and why, when infeasible")
      .def_readonly("length", &PyTrajectory::length, "length of the curve (map units)")
      .def_readonly("taut_length", &PyTrajectory::taut_length, "length of its taut path")
      .def_readonly("arcs", &PyTrajectory::arcs, "arcs in the curve")
      .def_readonly("points", &PyTrajectory::points, "N x 2 samples (x, y), map units")
      .def_readonly("points_world", &PyTrajectory::points_world,
                    "N x 2 samples in metres with a world frame, else None")
      .def_readonly("heading", &PyTrajectory::heading, "N headings, atan2(dy, dx) in map units")
      .def_readonly("curvature", &PyTrajectory::curvature,
                    "N signed curvatures (1/map unit; positive where the heading increases)")
      .def_readonly("s", &PyTrajectory::s, "N arc lengths from the start (map units)")
      .def_readonly("time", &PyTrajectory::time, "N seconds, with max_speed; else None")
      .def_readonly("speed", &PyTrajectory::speed, "N speeds (map units/s), with max_speed")
      .def_readonly("duration", &PyTrajectory::duration, "seconds, with max_speed")
      .def(
          "__len__", [](const PyTrajectory& t) { return t.points.shape(0); }, "samples")
      .def("__repr__", [](const PyTrajectory& t) {
        return t.status == "ok" ? "<taut.Trajectory ok, length " + std::to_string(t.length) + ", " +
                                      std::to_string(t.points.shape(0)) + " samples>"
                                : "<taut.Trajectory infeasible: " + t.reason + ">";
      });

  py::class_<PyGraph> graph_class(
      m, "Graph",
      "The tangent graph of a map (taut.build_graph, taut.load_graph): immutable,\n"
      "shareable between threads; answers queries with find_paths. Pickles\n"
      "with its map, in the graph file format.");
  graph_class
      .def_property_readonly(
          "node_count", [](const PyGraph& g) { return g.graph->node_count(); },
          "nodes: the convex obstacle corners")
      .def_property_readonly(
          "edge_count", [](const PyGraph& g) { return g.graph->edge_count(); },
          "directed edges between corners")
      .def_property_readonly(
          "map", [](const PyGraph& g) { return g.map; }, "the taut.Map it was made for")
      .def(
          "save",
          [](const PyGraph& g, const std::string& path) {
            py::gil_scoped_release release;
            io::save_graph(*g.graph, path);
          },
          py::arg("path"),
          "Writes the graph file (load it with taut.load_graph); replaces only a missing file\n"
          "or a graph file, atomically; raises taut.InputError otherwise")
      .def("find_paths", &find, py::arg("start"), py::arg("goal"), py::arg("k") = py::none(),
           py::arg("search") = "best", py::arg("time_limit_ms") = Budget::kDefaultTimeLimitMs,
           py::kw_only(), py::arg("max_memory_mb") = (long long)Budget::kDefaultMemoryMb,
           py::arg("max_partial_paths") = 0, py::arg("cancel") = py::none(),
           py::arg("max_turn") = py::none(), py::arg("max_length_ratio") = py::none(),
           py::arg("avoid") = py::tuple(), py::arg("frame") = "grid", py::arg("min_obstacle") = 0.0,
           "Up to k paths from the centre of the start cell to that of the goal, each in its\n"
           "own homotopy class (the options of `taut paths`).\n"
           "\n"
           "start, goal: cells (x, y) = (column, row); with frame='world', points (x, y) in\n"
           "  metres in the map's world frame (the cell under each point is used).\n"
           "k: paths wanted (>= 1); None: 10, or with max_length_ratio every class within it.\n"
           "search: 'best' (the k shortest classes, in order) or 'paper' (the paper's search).\n"
           "time_limit_ms: the query's time budget (default 10000; 0: none).\n"
           "max_memory_mb: its memory budget in MiB (default 1024; 0: none; at most 2**24).\n"
           "max_partial_paths: a cap on stored partial paths (0: none).\n"
           "cancel: an object with is_set() (a threading.Event), looked at every 20 ms; once\n"
           "  set, the search stops with status 'cancelled'.\n"
           "max_turn: every bend turns by at most this many degrees, in (0, 180].\n"
           "max_length_ratio: every path at most this times the shortest (>= 1).\n"
           "avoid: rectangles (x0, y0, x1, y1) no segment may touch: cells, inclusive; with\n"
           "  frame='world' metres, taken as the cells that cover it (cells_covering).\n"
           "frame: 'grid' (cells) or 'world' (metres; needs a map with a world frame).\n"
           "min_obstacle: paths that differ only around obstacles smaller than this area\n"
           "  count as one class, the shortest kept (cells; m^2 with frame='world').\n"
           "\n"
           "A budget that runs out returns the paths found by then, with status 'time_limit'\n"
           "or 'memory_limit'. Ctrl-C interrupts a search run from the main thread within\n"
           "about 20 ms (KeyboardInterrupt). The GIL is released while searching. Bad\n"
           "arguments raise ValueError (out of range, a blocked or outside cell) or TypeError.")
      .def("smooth", &smooth, py::arg("paths"), py::kw_only(), py::arg("clearance") = 0.0,
           py::arg("min_turn_radius") = 0.0, py::arg("sample_spacing") = py::none(),
           py::arg("max_speed") = 0.0, py::arg("max_accel") = 0.0, py::arg("frame") = "grid",
           py::arg("min_obstacle") = 0.0, py::arg("threads") = 1,
           "A taut.Trajectory per path (a Result, or a sequence of taut.Path), in order, as\n"
           "taut paths --smooth (docs/trajectories.md): clear of every occupied cell by\n"
           "clearance, turning radius at least min_turn_radius, in the path's class, samples\n"
           "every sample_spacing along the curve (None: 0.25 cells), time stamps from a\n"
           "trapezoidal profile with max_speed (and max_accel). In cells; with frame='world'\n"
           "in metres (m/s, m/s^2). min_obstacle: as given to find_paths, for the class check.\n"
           "threads: 1 by default, 0 for all cores; the GIL is released meanwhile.")
      .def("__repr__",
           [](const PyGraph& g) {
             return "<taut.Graph " + std::to_string(g.graph->node_count()) + " nodes, " +
                    std::to_string(g.graph->edge_count()) + " edges, of a " +
                    (g.map ? size_text(g.map->grid) + " " + g.map->kind : std::string()) + " map>";
           })
      .def(py::pickle(
          [](const PyGraph& g) {
            std::string bytes;
            {
              py::gil_scoped_release release;
              bytes = io::encode_graph(*g.graph);
            }
            return py::make_tuple(kPickleVersion, g.map, py::bytes(bytes));
          },
          [](const py::tuple& t) {
            if (t.size() != 3 || t[0].cast<int>() != kPickleVersion)
              bad_state("Graph", "not a state this version of taut wrote");
            auto map = t[1].cast<std::shared_ptr<PyMap>>();
            const py::bytes bytes = t[2].cast<py::bytes>();
            const std::string_view view = bytes;
            TangentGraph g;
            {
              py::gil_scoped_release release;
              g = io::decode_graph(view, map->grid, "pickled taut.Graph");
            }
            return make_graph(std::move(g), map);
          }));
  pickle_by_state(graph_class);
  graph_class
      .def(
          "update",
          [](const PyGraph& g, const CellsArg& blocked, const CellsArg& freed, int threads) {
            const std::vector<Cell> b = cells_arg(blocked, "blocked", g.map->grid);
            const std::vector<Cell> f = cells_arg(freed, "freed", g.map->grid);
            try {
              return updated_graph(g, b, f, nullptr, threads);
            } catch (const std::invalid_argument& e) {
              throw py::value_error(std::string("update: ") + e.what());
            }
          },
          py::kw_only(), py::arg("blocked") = py::tuple(), py::arg("freed") = py::tuple(),
          py::arg("threads") = 0,
          "The graph of this map with the cells in blocked blocked and those in freed free\n"
          "(each a sequence of (x, y) cells or an N x 2 integer array); .map of the result\n"
          "is the changed map. Recomputes only what the change can affect, and equals a fresh\n"
          "build_graph of the changed map; this graph stays as it was (queries on it may run\n"
          "meanwhile: the GIL is released). threads: 1 keeps the update on this thread, 0 (all\n"
          "cores) lets a large one use a second. The result is made in the memory of a graph\n"
          "of the same lineage that nothing holds any more, when there is one (g = g.update()\n"
          "in a loop: the graph before). ValueError for a cell outside the map or in both, or\n"
          "threads < 0.")
      .def(
          "update_from",
          [](const PyGraph& g, std::shared_ptr<PyMap> map, int threads) {
            if (map->grid.width() != g.map->grid.width() ||
                map->grid.height() != g.map->grid.height())
              throw py::value_error("update_from: the map is " + size_text(map->grid) +
                                    ", this graph's map " + size_text(g.map->grid));
            return updated_graph(g, {}, {}, std::move(map), threads);
          },
          py::arg("map"), py::kw_only(), py::arg("threads") = 0,
          "The graph of another map of the same size, updated from this one by the cells in\n"
          "which the maps differ (as update); its .map is that map. ValueError for another size.");

  m.def(
      "build_graph",
      [](std::shared_ptr<PyMap> map, int threads) {
        const unsigned workers = threads_arg(threads);
        TangentGraph g;
        {
          py::gil_scoped_release release;
          g = TangentGraph::build(map->grid, {workers});
        }
        return make_graph(std::move(g), map);
      },
      py::arg("map"), py::arg("threads") = 0,
      "Builds the tangent graph of a map (threads=0: all cores); the GIL is released meanwhile");
  m.def(
      "load_graph",
      [](const std::string& path, std::shared_ptr<PyMap> map) {
        TangentGraph g;
        {
          py::gil_scoped_release release;
          g = io::load_graph(path, map->grid);
        }
        return make_graph(std::move(g), map);
      },
      py::arg("path"), py::arg("map"),
      "Reads a graph file (Graph.save, taut graph -o) made for this map; raises\n"
      "taut.InputError when it is not (another map, another inflation) or is corrupt");

  py::delattr(m, "__module__");
}
