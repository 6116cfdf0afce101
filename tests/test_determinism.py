#!/usr/bin/env python3
"""test_determinism.py: the same query gives byte-identical answer JSON whatever the number of
threads that built the graph, and whether the graph was built or loaded from its cache file; the
graph file itself is the same bytes for every thread count.

Usage: test_determinism.py TAUT_BINARY SOURCE_DIR"""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

TAUT = ""
SRC = ""


def run(*args):
    p = subprocess.run([TAUT, *map(str, args)], capture_output=True, timeout=300)
    return p.returncode, p.stdout, p.stderr.decode()


class Determinism(unittest.TestCase):
    maxDiff = None

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="taut_det_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def check_map(self, map_path, queries, extra=()):
        name = os.path.basename(map_path)
        # The graph file: the same bytes for 1, 2 and 4 build threads.
        files = []
        for t in (1, 2, 4):
            f = os.path.join(self.dir, "%s.%d.tgraph" % (name, t))
            code, _, err = run("graph", map_path, "-o", f, "--threads", t, *extra)
            self.assertEqual(code, 0, err)
            files.append(open(f, "rb").read())
        self.assertEqual(files[1], files[0], "graph file differs between 1 and 2 threads")
        self.assertEqual(files[2], files[0], "graph file differs between 1 and 4 threads")
        cache = os.path.join(self.dir, "%s.1.tgraph" % name)
        for start, goal, k, search in queries:
            q = ["paths", map_path, "--start", start, "--goal", goal, "-k", k, "--search", search,
                 "--json", "-", "--no-timing", *extra]
            answers = {}
            for t in (1, 2, 4):
                code, out, err = run(*q, "--threads", t)
                self.assertIn(code, (0, 1), err)
                answers["built with %d threads" % t] = out
            code, out, err = run(*q, "--graph", cache)
            self.assertIn(code, (0, 1), err)
            self.assertEqual(err, "", "the cache was not loaded")
            answers["loaded from the graph file"] = out
            first = answers["built with 1 threads"]
            self.assertIn(b'"paths"', first)
            for how, out in answers.items():
                self.assertEqual(out, first, "%s %s->%s k=%s %s: %s differs" % (
                    name, start, goal, k, search, how))

    def test_movingai_maps(self):
        self.check_map(os.path.join(SRC, "data", "maps", "Berlin_1_256.map"), [
            ("59,72", "109,214", "25", "best"), ("59,72", "109,214", "25", "paper"),
            ("233,225", "231,224", "10", "best")])
        self.check_map(os.path.join(SRC, "data", "maps", "room-64-64-8.map"), [
            ("1,1", "62,62", "30", "best"), ("1,1", "62,62", "30", "paper")])
        self.check_map(os.path.join(SRC, "data", "maps", "Denver_2_512.map"), [
            ("10,10", "500,500", "50", "best")])

    def test_trajectories_whatever_the_threads(self):
        # --threads also plans the trajectories: the same bytes for 1, 2 and 4.
        q = ["paths", os.path.join(SRC, "data", "maps", "Berlin_1_256.map"), "--start", "59,72",
             "--goal", "109,214", "-k", "40", "--smooth", "--clearance", "0.25",
             "--min-turn-radius", "1", "--max-speed", "2", "--max-accel", "1", "--json", "-",
             "--no-timing"]
        outs = []
        for t in (1, 2, 4):
            code, out, err = run(*q, "--threads", t)
            self.assertEqual(code, 0, err)
            outs.append(out)
        self.assertIn(b'"trajectory"', outs[0])
        self.assertEqual(outs[1], outs[0], "trajectories differ between 1 and 2 threads")
        self.assertEqual(outs[2], outs[0], "trajectories differ between 1 and 4 threads")

    def test_ros_map_with_inflation(self):
        self.check_map(os.path.join(SRC, "tests", "maps", "ros", "office.yaml"), [
            ("3,3", "30,20", "6", "best")], extra=("--inflate", "0.1"))


def main():
    global TAUT, SRC
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    TAUT, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)


if __name__ == "__main__":
    main()
