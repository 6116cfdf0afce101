"""test_taut.py: the Python module gives the command line's answers; bad arguments raise."""
import json
import pickle
import re
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import taut

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
CLI = os.environ.get("TAUT_CLI", os.path.join(ROOT, "build", "taut"))
MAPS = os.environ.get("TAUT_TEST_MAPS", os.path.join(ROOT, "tests", "maps"))
DATA = os.environ.get("TAUT_DATA_DIR", os.path.join(ROOT, "data"))
OFFICE = os.path.join(MAPS, "ros", "office.yaml")
BERLIN = os.path.join(DATA, "maps", "Berlin_1_256.map")


def cli_answer(map_path, start, goal, k, search="best", extra=()):
    """The answer JSON of `taut paths ... --json -` for one query."""
    cmd = [CLI, "paths", map_path, "--start", "%s,%s" % start, "--goal", "%s,%s" % goal,
           *(("-k", str(k)) if k is not None else ()), "--search", search, "--json", "-",
           "--no-timing", *extra]
    run = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert run.returncode in (0, 1), run.stderr
    return json.loads(run.stdout)


def assert_same(result, answer):
    assert result.paths, "the query should have paths"
    assert result.status == answer["status"]
    assert result.reachable == answer["reachable"]
    assert len(result.paths) == len(answer["paths"])
    for rank, (path, want) in enumerate(zip(result.paths, answer["paths"])):
        assert path.rank == rank == want["rank"]
        assert path.length == want["length"]  # the JSON carries the double exactly
        assert path.waypoints.dtype == np.float64
        assert path.waypoints.shape == (len(want["waypoints"]), 2)
        np.testing.assert_array_equal(path.waypoints, np.array(want["waypoints"], dtype=float))
        assert path.signature == want["class"]  # the class signature, as the CLI writes it
        if "waypoints_world" in want:
            np.testing.assert_allclose(path.waypoints_world, want["waypoints_world"], atol=1e-9)
            resolution = answer["frame"]["resolution"]
            assert path.length_world == pytest.approx(path.length * resolution, rel=1e-12)
        else:
            assert path.waypoints_world is None
            assert path.length_world is None
    # found_ms: when the search found each path; `best` finds them in rank order
    found = [p.found_ms for p in result.paths]
    assert all(t >= 0 for t in found)
    if answer["search"] == "best":
        assert found == sorted(found)


@pytest.fixture(scope="module")
def berlin():
    m = taut.load_map(BERLIN)
    return m, taut.build_graph(m)


@pytest.fixture(scope="module")
def office():
    m = taut.load_map(OFFICE)
    return m, taut.build_graph(m)


@pytest.mark.parametrize("search", ["best", "paper"])
@pytest.mark.parametrize("start,goal,k", [((59, 72), (109, 214), 8), ((4, 74), (24, 131), 5),
                                          ((248, 164), (203, 59), 3)])
def test_movingai_same_answers_as_cli(berlin, start, goal, k, search):
    _, graph = berlin
    assert_same(graph.find_paths(start, goal, k=k, search=search),
                cli_answer(BERLIN, start, goal, k, search))


@pytest.mark.parametrize("start,goal,k", [((5, 5), (35, 25), 6), ((2, 27), (38, 1), 4)])
def test_ros_map_same_answers_as_cli_with_world_waypoints(office, start, goal, k):
    m, graph = office
    result = graph.find_paths(start, goal, k=k)
    assert_same(result, cli_answer(OFFICE, start, goal, k))
    first = result.paths[0].waypoints_world[0]
    assert tuple(first) == pytest.approx(m.frame.to_world(start[0] + 0.5, start[1] + 0.5))
    assert m.frame.to_cell(*first) == start


def test_inflated_map_same_answers_as_cli():
    m = taut.load_map(OFFICE, inflate=0.1)
    assert m.blocked_count > taut.load_map(OFFICE).blocked_count
    graph = taut.build_graph(m)
    assert_same(graph.find_paths((4, 4), (35, 25), k=4),
                cli_answer(OFFICE, (4, 4), (35, 25), 4, extra=("--inflate", "0.1")))


def test_map_from_array_same_answers_as_cli(tmp_path):
    rng = np.random.default_rng(7)
    cells = rng.random((30, 45)) < 0.2
    cells[3, 4] = cells[26, 40] = False
    path = tmp_path / "random.map"
    rows = ["".join("@" if b else "." for b in row) for row in cells]
    path.write_text("type octile\nheight 30\nwidth 45\nmap\n" + "\n".join(rows) + "\n")
    m = taut.Map(cells)
    assert m.shape == (30, 45) and m.width == 45 and m.height == 30
    np.testing.assert_array_equal(m.to_array(), cells)
    assert m.hash == taut.load_map(str(path)).hash
    # uint8 and other integers: nonzero is blocked, 256 included.
    assert taut.Map(cells.astype(np.uint8)).hash == m.hash
    assert taut.Map(cells.astype(np.int32) * 256).hash == m.hash
    graph = taut.build_graph(m, threads=1)
    assert_same(graph.find_paths((4, 3), (40, 26), k=7),
                cli_answer(str(path), (4, 3), (40, 26), 7))


def test_save_and_load_graph(tmp_path, office):
    m, graph = office
    file = str(tmp_path / "office.tgraph")
    graph.save(file)
    loaded = taut.load_graph(file, m)
    assert (loaded.node_count, loaded.edge_count) == (graph.node_count, graph.edge_count)
    a = graph.find_paths((5, 5), (35, 25), k=5)
    b = loaded.find_paths((5, 5), (35, 25), k=5)
    assert [p.length for p in a.paths] == [p.length for p in b.paths]
    # A graph is tied to its map: another inflation radius is another map.
    with pytest.raises(taut.InputError, match="made for"):
        taut.load_graph(file, taut.load_map(OFFICE, inflate=0.2))
    with pytest.raises(ValueError):  # InputError is a ValueError
        taut.load_graph(str(tmp_path / "missing.tgraph"), m)


def test_paths_from_many_threads(berlin):
    _, graph = berlin
    want = [p.length for p in graph.find_paths((59, 72), (109, 214), k=10).paths]
    got = []

    def work():
        got.append([p.length for p in graph.find_paths((59, 72), (109, 214), k=10).paths])

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got == [want] * 4


def test_unreachable_and_trivial_queries():
    cells = np.zeros((5, 7), dtype=bool)
    cells[:, 3] = True  # a wall splits the map
    graph = taut.build_graph(taut.Map(cells))
    r = graph.find_paths((0, 0), (6, 4))
    assert r.paths == [] and not r.reachable and r.status == "exhausted"
    same = graph.find_paths((1, 1), (1, 1), k=3)
    assert len(same.paths) == 1 and same.paths[0].length == 0


def test_world_frame_of_array_maps():
    m = taut.Map(np.zeros((4, 6), dtype=np.uint8), resolution=0.5, origin=(1.0, 2.0, 0.0))
    assert m.frame.to_world(0, 4) == (1.0, 2.0)
    assert m.frame.to_cell(1.1, 2.1) == (0, 3)
    r = taut.build_graph(m).find_paths((0, 3), (5, 0), k=1)
    np.testing.assert_allclose(r.paths[0].waypoints_world, [[1.25, 2.25], [3.75, 3.75]])
    assert taut.Map(np.zeros((2, 2), dtype=bool)).frame is None


@pytest.mark.parametrize("call,error,message", [
    (lambda g: g.find_paths((0, 0), (5, 5)), ValueError, r"start \(0, 0\) is a blocked cell"),
    (lambda g: g.find_paths((5, 5), (40, 5)), ValueError, r"goal \(40, 5\) is outside the 40x30"),
    (lambda g: g.find_paths((5, 5), (-1, 5)), ValueError, "outside"),
    (lambda g: g.find_paths((5.0, 5), (6, 7)), TypeError, "pair of integers"),
    (lambda g: g.find_paths("ab", (6, 7)), TypeError, "pair of integers"),
    (lambda g: g.find_paths((5, 5, 1), (6, 7)), TypeError, "pair of integers"),
    (lambda g: g.find_paths((5, 5), (6, 8), k=0), ValueError, "k must be at least 1"),
    (lambda g: g.find_paths((5, 5), (6, 8), search="fast"), ValueError, "'best' or 'paper'"),
    (lambda g: g.find_paths((5, 5), (6, 8), time_limit_ms=-1), ValueError, "time_limit_ms"),
    (lambda g: g.find_paths((5, 5), (6, 8), max_memory_mb=-1), ValueError, "max_memory_mb"),
    (lambda g: g.find_paths((5, 5), (6, 8), max_memory_mb=1 << 30), ValueError, "max_memory_mb"),
    (lambda g: g.find_paths((5, 5), (6, 8), cancel=3), TypeError, "is_set"),
    (lambda g: g.find_paths((5, 5), (6, 8), max_partial_paths=-1), ValueError,
     r"max_partial_paths must be 0 \(none\) or a positive"),
    (lambda g: g.find_paths((5, 5), (6, 8), max_turn=0), ValueError,
     r"max_turn must be in \(0, 180\] degrees, found 0"),
    (lambda g: g.find_paths((5, 5), (6, 8), max_turn=181), ValueError, "max_turn"),
    (lambda g: g.find_paths((5, 5), (6, 8), max_turn=float("nan")), ValueError, "max_turn"),
    (lambda g: g.find_paths((5, 5), (6, 8), max_length_ratio=0.5), ValueError,
     "max_length_ratio must be at least 1, found 0.5"),
    (lambda g: g.find_paths((5, 5), (6, 8), avoid=[(1, 2, 3)]), TypeError,
     r"avoid\[0\] must be four whole numbers"),
    (lambda g: g.find_paths((5, 5), (6, 8), avoid=[(1, 2, 3, 4.5)]), TypeError, "whole numbers"),
    (lambda g: g.find_paths((5, 5), (6, 8), avoid=[(0, 0, 1, 1), (3, 2, 1, 4)]), ValueError,
     r"avoid\[1\] \(3, 2, 1, 4\): X0 must not exceed X1"),
    (lambda g: g.find_paths((5, 5), (6, 8), avoid=[(0, 0, 1, 2 ** 40)]), TypeError, "whole"),
    (lambda g: g.find_paths((5, 5), (6, 8), avoid=5), TypeError, "sequence of rectangles"),
    (lambda g: g.find_paths((5, 5), (6, 8), frame="sky"), ValueError,
     "frame must be 'grid' \\(cells\\) or 'world'"),
    (lambda g: g.find_paths((-1.42, 3.48), (100.0, 1.0), frame="world"), ValueError,
     r"goal \(100, 1\) m is outside the map: it would be cell \(1020, 29\) of a 40x30 map"),
    (lambda g: g.find_paths((-1.95, 3.95), (1.55, 1.45), frame="world"), ValueError,
     r"start \(-1.95, 3.95\) m lies in cell \(0, 0\), a blocked cell"),
    (lambda g: g.find_paths(("a", 1), (1.55, 1.45), frame="world"), TypeError, "in metres"),
    (lambda g: g.find_paths((float("inf"), 1), (1.55, 1.45), frame="world"), TypeError,
     "finite"),
    (lambda g: g.find_paths((5, 5), (2 ** 70, 5)), ValueError, "outside"),
])
def test_bad_query_arguments_raise(office, call, error, message):
    _, graph = office
    with pytest.raises(error, match=message):
        call(graph)


def test_bad_maps_raise(tmp_path):
    with pytest.raises(taut.InputError, match="cannot open"):
        taut.load_map(str(tmp_path / "nope.map"))
    with pytest.raises(taut.InputError, match=r"bad_origin.yaml:3: key 'origin'"):
        taut.load_map(os.path.join(MAPS, "ros", "bad_origin.yaml"))
    with pytest.raises(ValueError, match="inflate"):
        taut.load_map(OFFICE, inflate=-1)
    with pytest.raises(ValueError, match="unknown must be"):
        taut.load_map(OFFICE, unknown="maybe")
    with pytest.raises(ValueError, match="2-D"):
        taut.Map(np.zeros(5, dtype=bool))
    with pytest.raises(TypeError, match="bool or integer"):
        taut.Map(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="each side"):
        taut.Map(np.zeros((0, 3), dtype=bool))
    with pytest.raises(ValueError, match="resolution"):
        taut.Map(np.zeros((3, 3), dtype=bool), resolution=0)
    with pytest.raises(ValueError, match="threads"):
        taut.build_graph(taut.Map(np.zeros((3, 3), dtype=bool)), threads=-2)
    with pytest.raises(TypeError):
        taut.build_graph("not a map")


# ---- the command line's ROS options (run here because this suite already drives the CLI) ----

def run_cli(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True, check=False)


def test_cli_world_frame_start_and_goal_in_metres(office):
    m, graph = office
    # (-1.42, 3.48) m lies inside cell (5, 5), off its centre; (1.55, 1.45) is cell (35, 25).
    run = run_cli("paths", OFFICE, "--frame", "world", "--start=-1.42,3.48", "--goal", "1.55,1.45",
                  "-k", "3", "--json", "-", "--no-timing")
    assert run.returncode == 0, run.stderr
    answer = json.loads(run.stdout)
    assert answer["start"] == [5, 5] and answer["goal"] == [35, 25]
    assert answer["frame"] == {"resolution": 0.1, "origin": [-2.0, 1.0, 0.0]}
    assert_same(graph.find_paths((5, 5), (35, 25), k=3), answer)
    assert answer["paths"][0]["waypoints_world"][0] == [-1.45, 3.45]  # the cell's centre


@pytest.mark.parametrize("args,code,message", [
    (("--frame", "world", "--start", "100,1", "--goal", "1.55,1.45"), 3, "outside the map"),
    (("--frame", "world", "--start=-1.95,3.95", "--goal", "1.55,1.45"), 3, "blocked cell"),
    (("--frame", "world", "--start", "a,b", "--goal", "1.55,1.45"), 2, "metres"),
    (("--frame", "sky", "--start", "5,5", "--goal", "35,25"), 2, "frame"),
    (("--inflate", "-1", "--start", "5,5", "--goal", "35,25"), 2, "--inflate"),
    (("--unknown", "maybe", "--start", "5,5", "--goal", "35,25"), 2, "unknown"),
])
def test_cli_ros_option_errors(args, code, message):
    run = run_cli("paths", OFFICE, *args)
    assert run.returncode == code, run.stderr
    assert message in run.stderr


def test_cli_world_frame_needs_a_ros_map():
    run = run_cli("paths", BERLIN, "--frame", "world", "--start", "1,1", "--goal", "2,2")
    assert run.returncode == 2 and "needs a map with a world frame" in run.stderr


def test_cli_graph_cache_is_keyed_by_the_inflation_radius(tmp_path):
    cache = str(tmp_path / "office.tgraph")
    first = run_cli("graph", OFFICE, "--inflate", "0.1", "--graph", cache, "--json")
    assert first.returncode == 0 and json.loads(first.stdout)["loaded"] is False
    again = run_cli("graph", OFFICE, "--inflate", "0.1", "--graph", cache, "--json")
    assert again.returncode == 0 and json.loads(again.stdout)["loaded"] is True
    other = run_cli("graph", OFFICE, "--inflate", "0.2", "--graph", cache, "--json")
    assert other.returncode == 0 and json.loads(other.stdout)["loaded"] is False
    assert "made for" in other.stderr and "rebuilding" in other.stderr
    strict = run_cli("graph", OFFICE, "--inflate", "0.1", "--graph", cache, "--strict")
    assert strict.returncode == 3 and "made for" in strict.stderr


def test_cli_check_verifies_answers_on_the_inflated_ros_map(tmp_path):
    answer = str(tmp_path / "answer.json")
    run = run_cli("paths", OFFICE, "--inflate", "0.1", "--start", "4,4", "--goal", "35,25",
                  "-k", "6", "--json", answer)
    assert run.returncode == 0, run.stderr
    ok = run_cli("check", OFFICE, "--inflate", "0.1", answer)
    assert ok.returncode == 0 and "ok, 6 paths" in ok.stdout, ok.stdout + ok.stderr
    # On the map without clearance the corners are other corners: the check fails.
    assert run_cli("check", OFFICE, answer).returncode == 1


# A query on Berlin_1_256 that runs for seconds: a million classes, in under 100 MB a second.
SLOW = dict(start=(59, 72), goal=(109, 214), k=1_000_000)


def test_slow_query_really_is_slow(berlin):
    _, graph = berlin
    # The interrupt tests below need a search that would run for more than a second.
    r = graph.find_paths(**SLOW, time_limit_ms=1000)
    assert r.status == "time_limit"
    assert len(r.paths) > 1000


def test_ctrl_c_interrupts_a_running_search(berlin):
    _, graph = berlin
    sent = []

    def interrupt():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.3, interrupt)
    try:
        t0 = time.perf_counter()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            graph.find_paths(**SLOW, time_limit_ms=20000)
        raised = time.perf_counter()
    finally:
        timer.cancel()
        timer.join()
        signal.signal(signal.SIGINT, previous)
    assert sent, "the search ended before the signal was sent"
    delay_ms = (raised - sent[0]) * 1000
    print("KeyboardInterrupt %.1f ms after SIGINT (search started %.0f ms before it)"
          % (delay_ms, (sent[0] - t0) * 1000))
    assert delay_ms < 1000
    # The module still works afterwards (the helper thread is free again).
    assert graph.find_paths((59, 72), (109, 214), k=3).status == "k_reached"


def test_a_cancel_event_stops_the_search(berlin):
    _, graph = berlin
    cancel = threading.Event()
    timer = threading.Timer(0.2, cancel.set)
    t0 = time.perf_counter()
    timer.start()
    r = graph.find_paths(**SLOW, time_limit_ms=20000, cancel=cancel)
    elapsed = time.perf_counter() - t0
    timer.join()
    assert r.status == "cancelled"
    assert r.paths, "the paths found before the cancel are returned"
    assert elapsed < 1.2
    # From another thread too (where no signal can arrive, only the event).
    out = []
    cancel2 = threading.Event()
    cancel2.set()
    worker = threading.Thread(target=lambda: out.append(
        graph.find_paths(**SLOW, time_limit_ms=20000, cancel=cancel2)))
    worker.start()
    worker.join(10)
    assert out and out[0].status == "cancelled"
    # An event that is never set changes nothing.
    never = threading.Event()
    assert graph.find_paths((59, 72), (109, 214), k=5, cancel=never).status == "k_reached"


def test_memory_budget(berlin):
    _, graph = berlin
    r = graph.find_paths(**SLOW, time_limit_ms=20000, max_memory_mb=8)
    assert r.status == "memory_limit"
    assert 8 << 20 < r.stats["memory_bytes"] < 9 << 20
    assert r.paths
    small = graph.find_paths((59, 72), (109, 214), k=10)
    assert 0 < small.stats["memory_bytes"] < 8 << 20
    assert graph.find_paths((59, 72), (109, 214), k=10, max_memory_mb=0).status == "k_reached"


# ---- the options of `taut paths`: constraints, budgets, world frame ----

@pytest.mark.parametrize("kwargs,extra", [
    (dict(max_turn=60), ("--max-turn", "60")),
    (dict(max_length_ratio=1.3, k=50), ("--max-length-ratio", "1.3")),
    (dict(avoid=[(80, 100, 90, 140)]), ("--avoid", "80,100,90,140")),
    (dict(avoid=[(80, 100, 90, 140), (60, 150, 75, 160)], max_turn=120),
     ("--avoid", "80,100,90,140", "--avoid", "60,150,75,160", "--max-turn", "120")),
])
def test_constraints_same_answers_as_cli(berlin, kwargs, extra):
    _, graph = berlin
    k = kwargs.pop("k", 8)
    result = graph.find_paths((59, 72), (109, 214), k=k, **kwargs)
    assert_same(result, cli_answer(BERLIN, (59, 72), (109, 214), k, extra=extra))


def test_no_k_with_a_length_bound_asks_for_every_class_within_it(berlin):
    _, graph = berlin
    result = graph.find_paths((59, 72), (109, 214), max_length_ratio=1.2)
    answer = cli_answer(BERLIN, (59, 72), (109, 214), None, extra=("--max-length-ratio", "1.2"))
    assert_same(result, answer)
    assert result.status == "exhausted" and len(result) > 10
    assert all(p.length <= 1.2 * result[0].length + 1e-9 for p in result)
    # Without a bound, no k is 10.
    assert len(graph.find_paths((59, 72), (109, 214))) == 10


def test_max_partial_paths_stops_with_memory_limit(berlin):
    _, graph = berlin
    r = graph.find_paths((59, 72), (109, 214), k=100_000, max_partial_paths=20_000)
    assert r.status == "memory_limit" and r.paths
    assert r.stats["peak_partial_paths"] <= 20_000 + 64


def test_world_frame_start_goal_and_avoid_in_metres(office):
    m, graph = office
    # (-1.42, 3.48) m lies inside cell (5, 5), off its centre; (1.55, 1.45) m is cell (35, 25).
    r = graph.find_paths((-1.42, 3.48), (1.55, 1.45), k=3, frame="world")
    assert (r.start, r.goal) == ((5, 5), (35, 25))
    run = run_cli("paths", OFFICE, "--frame", "world", "--start=-1.42,3.48", "--goal", "1.55,1.45",
                  "-k", "3", "--json", "-", "--no-timing")
    assert run.returncode == 0, run.stderr
    assert_same(r, json.loads(run.stdout))
    assert r[0].waypoints_world[0].tolist() == pytest.approx([-1.45, 3.45])
    assert r[0].length_world == pytest.approx(r[0].length * 0.1)
    # numpy scalars are numbers too
    same = graph.find_paths(np.array([-1.42, 3.48]), (np.float32(1.55), 1.45), k=3, frame="world")
    assert [p.length for p in same] == [p.length for p in r]
    # A keep-out zone in metres is the cell rectangle under it: cells (20..24, 10..20) lie in
    # x from -2 + 2.0 = 0.0 to 0.5 m, y from 1 + (30 - 21) * 0.1 = 1.9 to 2.0 + 1 = 3.0 m.
    box = (0.01, 1.91, 0.49, 2.99)
    assert m.frame.to_cell(box[0], box[3]) == (20, 10)
    assert m.frame.to_cell(box[2], box[1]) == (24, 20)
    in_metres = graph.find_paths((-1.45, 3.45), (1.55, 1.45), k=5, avoid=[box], frame="world")
    in_cells = graph.find_paths((5, 5), (35, 25), k=5, avoid=[(20, 10, 24, 20)])
    assert [p.length for p in in_metres] == [p.length for p in in_cells]
    assert [p.length for p in in_cells] != [p.length for p in graph.find_paths((5, 5), (35, 25),
                                                                                 k=5)]
    with pytest.raises(ValueError, match="X0 must not exceed X1"):
        graph.find_paths((-1.45, 3.45), (1.55, 1.45), avoid=[(0.5, 1.9, 0.0, 3.0)],
                         frame="world")
    assert m.frame.cells_covering(*box) == (20, 10, 24, 20)
    # Sides on grid lines take in no cell beyond them.
    assert m.frame.cells_covering(0.0, 1.9, 0.5, 3.0) == (20, 10, 24, 20)
    assert m.frame.cells_covering(0.0, 1.9, 0.0, 3.0) is None


def test_world_frame_needs_a_map_with_a_frame(berlin):
    _, graph = berlin
    with pytest.raises(ValueError, match="frame='world' needs a map with a world frame"):
        graph.find_paths((1.0, 1.0), (2.0, 2.0), frame="world")
    r = graph.find_paths((59, 72), (109, 214), k=2)
    assert r[0].waypoints_world is None and r[0].length_world is None


def test_inflate_in_metres_is_load_maps_rule(office):
    m, _ = office
    assert m.inflate(0.15, frame="world").hash == taut.load_map(OFFICE, inflate=0.15).hash
    assert m.inflate(1.5).hash == taut.load_map(OFFICE, inflate=0.15).hash
    assert m.inflate(0.3, frame="world").hash == m.inflate(3).hash  # 0.3 / 0.1 < 3 in binary
    with pytest.raises(ValueError, match="frame='world' needs a map with a world frame"):
        taut.Map(np.zeros((3, 3), dtype=bool)).inflate(1, frame="world")
    with pytest.raises(ValueError, match="radius must be finite"):
        m.inflate(-1)


# ---- what Python users expect: a sequence, numpy arrays, reprs, pickles ----

def test_result_is_a_sequence_of_paths(berlin):
    _, graph = berlin
    r = graph.find_paths((59, 72), (109, 214), k=5)
    assert len(r) == 5 and list(r) == r.paths
    assert r[0] is r.paths[0] and r[-1] is r.paths[4]
    assert r[1:3] == r.paths[1:3]
    assert [p.rank for p in r] == [0, 1, 2, 3, 4]
    with pytest.raises(IndexError):
        r[5]
    assert r.start == (59, 72) and r.goal == (109, 214)
    assert not taut.build_graph(taut.Map(np.eye(4, dtype=bool)[::-1].copy())).find_paths(
        (0, 0), (3, 3)), "an answer without paths is falsy"


def test_numpy_asarray_of_a_path_is_its_waypoints(berlin):
    _, graph = berlin
    p = graph.find_paths((59, 72), (109, 214), k=1)[0]
    a = np.asarray(p)
    assert a.shape == (len(p), 2) and a.dtype == np.float64
    np.testing.assert_array_equal(a, p.waypoints)
    assert a[0].tolist() == [59.5, 72.5] and a[-1].tolist() == [109.5, 214.5]
    f = np.asarray(p, dtype=np.float32)
    assert f.dtype == np.float32
    np.testing.assert_allclose(f, a, rtol=1e-6)
    c = np.array(p, copy=True)
    c[0, 0] = -1
    assert p.waypoints[0, 0] == 59.5
    assert np.stack([np.asarray(q) for q in graph.find_paths((59, 72), (109, 214), k=3)
                     if len(q) == len(p)]).ndim == 3


def test_reprs(office, berlin):
    m, graph = office
    assert repr(m) == "<taut.Map 40x30, %d blocked, ros, 0.1 m per cell, from %s>" % (
        m.blocked_count, OFFICE)
    assert repr(m.frame) == "<taut.WorldFrame 0.1 m per cell, origin (-2, 1, 0), 30 rows>"
    assert repr(graph) == "<taut.Graph %d nodes, %d edges, of a 40x30 ros map>" % (
        graph.node_count, graph.edge_count)
    r = graph.find_paths((5, 5), (35, 25), k=2)
    assert repr(r) == "<taut.Result k_reached, 2 paths, shortest %.3f (%.3f m)>" % (
        r[0].length, r[0].length_world)
    assert repr(r[1]) == "<taut.Path #1, length %.3f (%.3f m), %d waypoints>" % (
        r[1].length, r[1].length_world, len(r[1]))
    b = berlin[1].find_paths((59, 72), (109, 214), k=1)
    assert repr(b[0]) == "<taut.Path #0, length %.3f, %d waypoints>" % (b[0].length, len(b[0]))
    assert repr(taut.Map(np.zeros((2, 3), dtype=bool))) == "<taut.Map 3x2, 0 blocked, array>"


@pytest.mark.parametrize("protocol", [0, 2, pickle.HIGHEST_PROTOCOL])
def test_maps_graphs_and_frames_pickle(office, berlin, protocol):
    for m, graph, start, goal in [(*office, (5, 5), (35, 25)), (*berlin, (59, 72), (109, 214))]:
        m2 = pickle.loads(pickle.dumps(m, protocol))
        assert (m2.hash, m2.shape, m2.kind, m2.path) == (m.hash, m.shape, m.kind, m.path)
        np.testing.assert_array_equal(m2.to_array(), m.to_array())
        assert repr(m2.frame) == repr(m.frame)
        g2 = pickle.loads(pickle.dumps(graph, protocol))
        assert (g2.node_count, g2.edge_count) == (graph.node_count, graph.edge_count)
        a, b = graph.find_paths(start, goal, k=6), g2.find_paths(start, goal, k=6)
        assert [p.length for p in a] == [p.length for p in b]
        for p, q in zip(a, b):
            np.testing.assert_array_equal(p.waypoints, q.waypoints)
            if p.waypoints_world is not None:
                np.testing.assert_array_equal(p.waypoints_world, q.waypoints_world)
    odd = taut.Map(np.random.default_rng(3).random((7, 13)) < 0.3, resolution=0.25,
                   origin=(1.0, -2.0, 0.5))
    again = pickle.loads(pickle.dumps(odd, protocol))
    np.testing.assert_array_equal(again.to_array(), odd.to_array())
    assert again.frame.origin == (1.0, -2.0, 0.5) and again.frame.resolution == 0.25
    f = pickle.loads(pickle.dumps(odd.frame, protocol))
    assert f.to_world(3, 4) == odd.frame.to_world(3, 4)


def test_a_damaged_pickle_is_an_error_not_a_crash(office):
    m, graph = office
    state = m.__getstate__()
    bad = list(state)
    bad[3] = state[3][:-1]
    with pytest.raises(ValueError, match="cannot unpickle taut.Map: the cells do not match"):
        taut.Map.__new__(taut.Map).__setstate__(tuple(bad))
    bad = list(state)
    bad[3] = bytes([state[3][0] ^ 1]) + state[3][1:]
    with pytest.raises(ValueError, match="do not match their hash"):
        taut.Map.__new__(taut.Map).__setstate__(tuple(bad))
    with pytest.raises(ValueError, match="not a state"):
        taut.Map.__new__(taut.Map).__setstate__((99,))
    gstate = graph.__getstate__()
    with pytest.raises(taut.InputError, match="pickled taut.Graph"):
        taut.Graph.__new__(taut.Graph).__setstate__((gstate[0], gstate[1], gstate[2][:100]))
    flipped = gstate[2][:200] + bytes([gstate[2][200] ^ 0xFF]) + gstate[2][201:]
    with pytest.raises(taut.InputError):
        taut.Graph.__new__(taut.Graph).__setstate__((gstate[0], gstate[1], flipped))
    other = taut.load_map(OFFICE, inflate=0.2)
    with pytest.raises(taut.InputError, match="made for"):
        taut.Graph.__new__(taut.Graph).__setstate__((gstate[0], other, gstate[2]))


def test_a_graph_pickles_across_processes(office):
    m, graph = office
    import multiprocessing
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(1) as pool:
        lengths = pool.apply(_lengths, (graph, (5, 5), (35, 25)))
    assert lengths == [p.length for p in graph.find_paths((5, 5), (35, 25), k=4)]


def _lengths(graph, start, goal):
    return [p.length for p in graph.find_paths(start, goal, k=4)]


def test_world_frame_of_its_own():
    f = taut.WorldFrame(0.5, (1.0, 2.0, 0.0), 4)
    assert f.to_world(0, 4) == (1.0, 2.0) and f.cell_centre(0, 3) == (1.25, 2.25)
    with pytest.raises(ValueError, match="resolution"):
        taut.WorldFrame(0, (0, 0, 0), 4)
    with pytest.raises(ValueError, match="height"):
        taut.WorldFrame(1, (0, 0, 0), 0)


def test_version_matches_the_build_files():
    root = os.environ.get("TAUT_SOURCE_DIR", ROOT)
    with open(os.path.join(root, "CMakeLists.txt"), encoding="utf-8") as f:
        cmake = re.search(r"project\(taut VERSION (\S+)", f.read()).group(1)
    with open(os.path.join(root, "pyproject.toml"), encoding="utf-8") as f:
        pyproject = re.search(r'^version = "([^"]+)"', f.read(), re.M).group(1)
    assert taut.__version__ == cmake == pyproject


def test_signatures_name_distinct_classes_and_follow_a_moving_start(berlin):
    _, graph = berlin
    first = graph.find_paths((59, 72), (109, 214), k=10)
    signatures = [p.signature for p in first]
    assert len(set(signatures)) == 10
    # One cell along the shortest path's first segment: the same class keeps its signature.
    a, b = first[0].waypoints[0], first[0].waypoints[1]
    moved = (int((a[0] + (b[0] - a[0]) / 4)), int((a[1] + (b[1] - a[1]) / 4)))
    again = graph.find_paths(moved, (109, 214), k=10)
    assert again[0].signature == first[0].signature


def test_min_obstacle_merges_classes_around_small_obstacles(berlin):
    _, graph = berlin
    full = graph.find_paths((59, 72), (109, 214), k=10)
    assert len(graph.find_paths((59, 72), (109, 214), k=10, min_obstacle=1)) == 10
    # Nothing is large: one group, whose shortest path is the shortest path.
    one = graph.find_paths((59, 72), (109, 214), k=1, min_obstacle=1e9)
    assert [p.signature for p in one] == [full[0].signature]
    with pytest.raises(ValueError, match="min_obstacle"):
        graph.find_paths((59, 72), (109, 214), min_obstacle=-1)


def test_smooth_same_trajectories_as_cli(berlin):
    g = berlin[1]
    result = g.find_paths((59, 72), (109, 214), k=8)
    ts = g.smooth(result, clearance=0.25, min_turn_radius=1, sample_spacing=0.2, max_speed=2,
                  max_accel=1)
    answer = cli_answer(BERLIN, (59, 72), (109, 214), 8,
                        extra=("--smooth", "--clearance", "0.25", "--min-turn-radius", "1",
                               "--sample-spacing", "0.2", "--max-speed", "2", "--max-accel",
                               "1"))
    assert len(ts) == len(answer["paths"]) == 8
    for t, p in zip(ts, answer["paths"]):
        want = p["trajectory"]
        assert t.status == want["status"]
        assert t.reason == (want["reason"] or "")
        assert abs(t.length - want["length"]) < 1e-8
        assert t.taut_length == pytest.approx(p["length"], abs=1e-9)
        if t.status != "ok":
            assert len(t) == 0
            continue
        assert isinstance(t.points, np.ndarray) and t.points.shape == (len(want["points"]), 2)
        assert np.abs(t.points - np.array(want["points"])).max() <= 1e-6
        assert np.abs(t.curvature).max() <= 1 + 1e-12
        assert np.all(np.diff(t.time) >= 0) and t.duration == pytest.approx(want["duration"])
        assert t.points_world is None
    # The same from a list of paths, on two threads.
    again = g.smooth(list(result), clearance=0.25, min_turn_radius=1, sample_spacing=0.2,
                     threads=2)
    assert [a.length for a in again] == [t.length for t in ts]
    assert again[0].time is None


def test_smooth_in_metres_on_a_ros_map(office):
    g = office[1]
    result = g.find_paths((2, 6), (30, 20), k=4)
    ts = g.smooth(result, clearance=0.1, min_turn_radius=0.1, sample_spacing=0.05, frame="world")
    assert any(t.status == "ok" for t in ts)
    res = g.map.frame.resolution
    for t in ts:
        if t.status == "ok":
            assert t.points_world.shape == t.points.shape
            step = np.hypot(*np.diff(t.points, axis=0).T)
            assert step.max() <= 0.05 / res + 1e-6


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(clearance=-1), ValueError, "clearance must be in [0, 1024]"),
    (dict(sample_spacing=0), ValueError, "sample spacing must be in"),
    (dict(max_accel=1), ValueError, "needs a maximum speed"),
    (dict(frame="world"), ValueError, "needs a map with a world frame"),
    (dict(threads=-1), ValueError, "threads must be >= 0"),
])
def test_smooth_bad_arguments_raise(berlin, kwargs, error, message):
    g = berlin[1]
    result = g.find_paths((59, 72), (109, 214), k=1)
    with pytest.raises(error, match=re.escape(message)):
        g.smooth(result, **kwargs)
    with pytest.raises(TypeError, match="must be a taut.Path"):
        g.smooth([1, 2])
