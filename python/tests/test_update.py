"""test_update.py: Graph.update and Graph.update_from: the updated graph equals a fresh build of
the changed map (its graph file, byte for byte), the graph updated from stays as it was, saved
graphs are valid caches of the changed map, and bad cells are refused."""
import os
import threading

import numpy as np
import pytest

import taut

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
DATA = os.environ.get("TAUT_DATA_DIR", os.path.join(ROOT, "data"))
BERLIN = os.path.join(DATA, "maps", "Berlin_1_256.map")


def graph_bytes(graph, tmp_path, name):
    path = str(tmp_path / name)
    graph.save(path)
    with open(path, "rb") as f:
        return f.read()


@pytest.fixture(scope="module")
def berlin():
    m = taut.load_map(BERLIN)
    return m, taut.build_graph(m)


def block_cells(m, x0, y0, side):
    return [(x, y) for y in range(y0, y0 + side) for x in range(x0, x0 + side)
            if not m.blocked(x, y)]


def test_update_equals_a_fresh_build_and_leaves_the_graph(berlin, tmp_path):
    m, g = berlin
    before = graph_bytes(g, tmp_path, "before.tgraph")
    answer = g.find_paths((59, 72), (109, 214), 5)
    cells = block_cells(m, 120, 120, 8)
    assert cells
    g2 = g.update(blocked=cells)
    assert g2.map.blocked_count == m.blocked_count + len(cells)
    assert all(g2.map.blocked(x, y) for x, y in cells)
    assert g2.map.shape == m.shape and g2.map.kind == m.kind
    fresh = taut.build_graph(g2.map)
    assert graph_bytes(g2, tmp_path, "g2.tgraph") == graph_bytes(fresh, tmp_path, "fresh.tgraph")
    # The graph it came from: the same bytes, the same answers.
    assert graph_bytes(g, tmp_path, "after.tgraph") == before
    again = g.find_paths((59, 72), (109, 214), 5)
    assert [p.length for p in again] == [p.length for p in answer]
    # Freed again: the original graph.
    g3 = g2.update(freed=cells)
    assert graph_bytes(g3, tmp_path, "g3.tgraph") == before


def test_threads_give_the_same_graph(berlin, tmp_path):
    m, g = berlin
    cells = block_cells(m, 100, 60, 40)
    one = graph_bytes(g.update(blocked=cells, threads=1), tmp_path, "one.tgraph")
    assert graph_bytes(g.update(blocked=cells, threads=2), tmp_path, "two.tgraph") == one
    assert graph_bytes(g.update(blocked=cells), tmp_path, "all.tgraph") == one
    changed = g.update(blocked=cells, threads=1).map
    assert graph_bytes(g.update_from(changed, threads=2), tmp_path, "from.tgraph") == one
    with pytest.raises(ValueError, match="threads"):
        g.update(blocked=cells, threads=-1)


def test_numpy_arrays_and_update_from(berlin, tmp_path):
    m, g = berlin
    blocked = np.array(block_cells(m, 30, 200, 5), dtype=np.int32)
    freed = np.argwhere(m.to_array())[:40][:, ::-1]  # (row, col) -> (x, y): blocked cells
    g2 = g.update(blocked=blocked, freed=freed)
    cells = m.to_array()
    cells[blocked[:, 1], blocked[:, 0]] = True
    cells[freed[:, 1], freed[:, 0]] = False
    np.testing.assert_array_equal(g2.map.to_array(), cells)
    changed = taut.Map(cells)
    g3 = g.update_from(changed)
    assert g3.map is changed
    fresh = graph_bytes(taut.build_graph(changed), tmp_path, "fresh.tgraph")
    assert graph_bytes(g2, tmp_path, "g2.tgraph") == fresh
    assert graph_bytes(g3, tmp_path, "g3.tgraph") == fresh
    # The same paths on the updated graph as on a fresh one.
    a = g3.find_paths((59, 72), (109, 214), 4)
    b = taut.build_graph(changed).find_paths((59, 72), (109, 214), 4)
    assert [p.length for p in a] == [p.length for p in b]


def test_a_saved_update_is_a_cache_of_the_changed_map(berlin, tmp_path):
    m, g = berlin
    g2 = g.update(blocked=block_cells(m, 60, 60, 16))
    path = str(tmp_path / "g2.tgraph")
    g2.save(path)
    loaded = taut.load_graph(path, g2.map)
    assert (loaded.node_count, loaded.edge_count) == (g2.node_count, g2.edge_count)
    with pytest.raises(taut.InputError, match="made for a 256x256 map with hash"):
        taut.load_graph(path, m)


def test_queries_on_the_old_graph_while_updating(berlin):
    m, g = berlin
    want = [p.length for p in g.find_paths((59, 72), (109, 214), 6)]
    got, errors = [], []

    def query():
        try:
            for _ in range(5):
                got.append([p.length for p in g.find_paths((59, 72), (109, 214), 6)])
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    t = threading.Thread(target=query)
    t.start()
    for i in range(5):
        g.update(blocked=block_cells(m, 10 + 20 * i, 150, 8))
    t.join()
    assert not errors
    assert got and all(lengths == want for lengths in got)


def test_a_rolling_loop_never_reuses_a_graph_in_use(berlin, tmp_path):
    # g = g.update(...) in a loop: each graph dropped gives its memory to the next update. The
    # graphs still held (in a list, or queried on another thread) must stay as they were.
    m, g = berlin
    kept, errors = [], []
    stop = threading.Event()
    want = [p.length for p in g.find_paths((59, 72), (109, 214), 6)]

    def query(graph):
        try:
            while not stop.is_set():
                assert [p.length for p in graph.find_paths((59, 72), (109, 214), 6)] == want
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    t = threading.Thread(target=query, args=(g,))
    t.start()
    before = None
    current = g
    for i in range(24):
        cells = block_cells(m, 12 + 9 * i, 30 + 7 * (i % 5), 6)
        current = current.update(blocked=cells, freed=before or [])
        before = cells
        if i % 6 == 5:
            kept.append((current, graph_bytes(current, tmp_path, "kept%d.tgraph" % i)))
    stop.set()
    t.join()
    assert not errors
    for i, (graph, data) in enumerate(kept):
        assert graph_bytes(graph, tmp_path, "again%d.tgraph" % i) == data
    fresh = taut.build_graph(current.map)
    assert graph_bytes(current, tmp_path, "last.tgraph") == graph_bytes(fresh, tmp_path,
                                                                        "fresh.tgraph")


@pytest.mark.parametrize("kwargs,error,message", [
    ({"blocked": [(256, 0)]}, ValueError, r"update: blocked: cell \(256, 0\) is outside the "
                                          r"256x256 map"),
    ({"freed": [(-1, 3)]}, ValueError, r"update: freed: cell \(-1, 3\) is outside"),
    ({"blocked": [(5, 5)], "freed": [(5, 5)]}, ValueError, "listed as blocked and as freed"),
    ({"blocked": np.zeros((3, 3), dtype=int)}, ValueError, r"expected an N x 2 array"),
    ({"blocked": np.zeros((3, 2))}, ValueError, "expected an integer array"),
    ({"blocked": [(1, 2, 3)]}, ValueError, r"expected cells \(x, y\)"),
    ({"blocked": [(1.5, 2)]}, ValueError, "expected integer cells"),
    ({"blocked": "1,2"}, TypeError, "must be a sequence of"),
    ({"blocked": 7}, TypeError, "must be a sequence of"),
])
def test_bad_cells_raise(berlin, kwargs, error, message):
    _, g = berlin
    with pytest.raises(error, match=message):
        g.update(**kwargs)


def test_update_from_another_size_raises(berlin):
    _, g = berlin
    with pytest.raises(ValueError, match="update_from: the map is 3x2, this graph's map 256x256"):
        g.update_from(taut.Map(np.zeros((2, 3), dtype=bool)))


def test_no_change_and_empty_arrays(berlin, tmp_path):
    m, g = berlin
    g2 = g.update(blocked=np.zeros((0, 2), dtype=int), freed=[])
    assert graph_bytes(g2, tmp_path, "a") == graph_bytes(g, tmp_path, "b")
    assert g2.map.blocked_count == m.blocked_count
