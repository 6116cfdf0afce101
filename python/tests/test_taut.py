"""test_taut.py: the Python module gives the command line's answers; bad arguments raise."""
import json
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
           "-k", str(k), "--search", search, "--json", "-", "--no-timing", *extra]
    run = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert run.returncode in (0, 1), run.stderr
    return json.loads(run.stdout)


def assert_same(result, answer):
    assert result.paths, "the query should have paths"
    assert result.status == answer["status"]
    assert result.reachable == answer["reachable"]
    assert len(result.paths) == len(answer["paths"])
    for path, want in zip(result.paths, answer["paths"]):
        assert path.length == want["length"]  # the JSON carries the double exactly
        assert path.waypoints.dtype == np.float64
        assert path.waypoints.shape == (len(want["waypoints"]), 2)
        np.testing.assert_array_equal(path.waypoints, np.array(want["waypoints"], dtype=float))
        if "waypoints_world" in want:
            np.testing.assert_allclose(path.waypoints_world, want["waypoints_world"], atol=1e-9)
        else:
            assert path.waypoints_world is None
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
    m = taut.load_map(OFFICE, inflate=0.15)
    assert m.blocked_count > taut.load_map(OFFICE).blocked_count
    graph = taut.build_graph(m)
    assert_same(graph.find_paths((4, 4), (35, 25), k=4),
                cli_answer(OFFICE, (4, 4), (35, 25), 4, extra=("--inflate", "0.15")))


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
    (lambda g: g.find_paths((5, 5), (6, 8), cancel=3), AttributeError, "is_set"),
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
    run = run_cli("paths", OFFICE, "--inflate", "0.15", "--start", "4,4", "--goal", "35,25",
                  "-k", "6", "--json", answer)
    assert run.returncode == 0, run.stderr
    ok = run_cli("check", OFFICE, "--inflate", "0.15", answer)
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
