#!/usr/bin/env python3
"""test_cli.py: runs the built `taut` program on good and bad input and checks exit codes,
stderr messages and the JSON/SVG/TSV it writes. Usage: test_cli.py TAUT_BINARY SOURCE_DIR"""

import json
import math
import os
import re
import shutil
import subprocess
import sys
import signal
import struct
import tempfile
import time
import unittest
import zlib
import xml.etree.ElementTree as ET

TAUT = ""
SRC = ""


def run(*args, cwd=None):
    p = subprocess.run([TAUT, *map(str, args)], capture_output=True, text=True, timeout=120,
                       cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def maps(name):
    return os.path.join(SRC, "data", "maps", name)


def tiny(name):
    return os.path.join(SRC, "tests", "maps", name)


BERLIN = None  # set in main()
BLOCK = None   # 7x5 map with one 2x1 obstacle: exactly two classes between its sides
WALL = None    # 5x3 map cut in two by a wall


class Base(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="taut_cli_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.dir, name)

    def expect_error(self, code, args, *fragments):
        rc, out, err = run(*args)
        self.assertEqual(rc, code, f"{args}: rc {rc}, stderr {err!r}")
        lines = err.strip().split("\n")
        self.assertEqual(len(lines), 1, f"{args}: stderr is not one line: {err!r}")
        self.assertTrue(lines[0].startswith("taut: "), err)
        for f in fragments:
            self.assertIn(f, lines[0], f"{args}: {err!r}")
        return err


class Basics(Base):
    def test_help_and_version(self):
        rc, out, err = run("--help")
        self.assertEqual(rc, 0)
        for word in ("graph", "paths", "check", "Exit codes"):
            self.assertIn(word, out)
        for cmd in ("graph", "paths", "check"):
            rc, out, _ = run(cmd, "--help")
            self.assertEqual(rc, 0)
            self.assertIn("MAP", out)
        rc, out, _ = run("--version")
        self.assertEqual(rc, 0)
        self.assertRegex(out.strip(), r"^taut \d+\.\d+\.\d+$")

    def test_usage_errors_exit_2(self):
        self.expect_error(2, [], "subcommand")
        self.expect_error(2, ["frobnicate"], "unknown command 'frobnicate'")
        self.expect_error(2, ["graph"], "MAP")
        self.expect_error(2, ["graph", BLOCK, "--bogus"], "--bogus")
        self.expect_error(2, ["graph", BLOCK, "--threads", "-1"], "--threads")
        q = ["paths", BLOCK, "--start", "0,2", "--goal", "6,2"]
        self.expect_error(2, q + ["-k", "0"], "-k must be at least 1")
        self.expect_error(2, q + ["-k", "-4"], "-k")
        self.expect_error(2, q + ["-k", "many"], "-k", "many")
        self.expect_error(2, q + ["--time-limit", "-5"], "--time-limit")
        self.expect_error(2, q + ["--time-limit", "soon"], "--time-limit")
        self.expect_error(2, q + ["--max-partial", "-1"], "--max-partial")
        self.expect_error(2, q + ["--max-memory", "-1"], "--max-memory")
        self.expect_error(2, q + ["--search", "fast"], "--search")
        self.expect_error(2, q + ["--first", "3"], "--first needs --scen")
        self.expect_error(2, q + ["--svg-graph"], "--svg-graph needs --svg")
        self.expect_error(2, ["paths", BLOCK, "--start", "0;2", "--goal", "6,2"], "--start",
                          "0;2")
        self.expect_error(2, ["paths", BLOCK, "--start", "0,2", "--goal", "6"], "--goal")
        self.expect_error(2, ["paths", BLOCK, "--start", "-1,2", "--goal", "6,2"], "--start")
        self.expect_error(2, ["paths", BLOCK, "--start", "0,2"], "--goal X,Y is required")
        self.expect_error(2, ["paths", BLOCK, "--goal", "0,2"], "--start X,Y is required")
        self.expect_error(2, ["check", BLOCK], "ANSWER")

    def test_bad_input_exit_3(self):
        self.expect_error(3, ["graph", tiny("no_such.map")], "no_such.map", "cannot open")
        self.expect_error(3, ["graph", tiny("cli_bad.map")], "cli_bad.map:6",
                          "unknown map character 'x'")
        self.expect_error(3, ["graph", self.dir], "is a directory")
        q = ["paths", BLOCK, "--goal", "6,2"]
        self.expect_error(3, q + ["--start", "7,2"], "--start 7,2 is outside the 7x5 map")
        self.expect_error(3, q + ["--start", "2,2"], "--start 2,2 is a blocked cell")
        self.expect_error(3, ["paths", BLOCK, "--start", "0,0", "--goal", "3,2"],
                          "--goal 3,2 is a blocked cell")
        self.expect_error(3, ["paths", tiny("cli_bad.map"), "--start", "0,0", "--goal", "1,0"],
                          "cli_bad.map")


class Graph(Base):
    def test_node_and_edge_counts_and_cache(self):
        gfile = self.path("berlin.tgraph")
        rc, out, err = run("graph", BERLIN, "-o", gfile, "--json")
        self.assertEqual(rc, 0, err)
        j = json.loads(out)
        self.assertEqual(list(j), ["map", "width", "height", "nodes", "edges", "build_ms",
                                   "loaded", "file", "file_bytes"])
        self.assertEqual((j["width"], j["height"], j["nodes"]), (256, 256, 1631))  # Table I
        self.assertEqual(j["edges"], 13501)
        self.assertFalse(j["loaded"])
        self.assertEqual(j["file"], gfile)
        self.assertEqual(j["file_bytes"], os.path.getsize(gfile))
        self.assertEqual(out.count("\n"), 1)  # one object, one line
        # A valid cache is loaded, not rebuilt.
        rc, out, err = run("graph", BERLIN, "--graph", gfile, "--json")
        self.assertEqual(rc, 0, err)
        self.assertEqual(err, "")
        j2 = json.loads(out)
        self.assertTrue(j2["loaded"])
        self.assertEqual((j2["nodes"], j2["edges"]), (1631, 13501))

    def test_tiny_map_summary(self):
        rc, out, err = run("graph", BLOCK)
        self.assertEqual(rc, 0, err)
        self.assertIn("7x5, 4 nodes, 4 edges", out)

    def test_bad_cache_is_rebuilt_or_refused(self):
        gfile = self.path("block.tgraph")
        self.assertEqual(run("graph", BLOCK, "-o", gfile)[0], 0)
        good = open(gfile, "rb").read()
        cases = {
            "checksum mismatch": good[:60] + bytes([good[60] ^ 1]) + good[61:],
            "truncated at byte 100": good[:100],
            "format version 9, expected 2": good[:8] + b"\x09" + good[9:],
        }
        for problem, data in cases.items():
            with open(gfile, "wb") as f:
                f.write(data)
            # --strict: an error naming the file and the problem, exit 3.
            self.expect_error(3, ["paths", BLOCK, "--start", "0,2", "--goal", "6,2", "--graph",
                                  gfile, "--strict"], gfile, problem)
            # Otherwise: a one-line warning, the graph rebuilt and the file rewritten.
            rc, out, err = run("paths", BLOCK, "--start", "0,2", "--goal", "6,2", "--graph", gfile)
            self.assertEqual(rc, 0, err)
            self.assertEqual(err.count("\n"), 1, err)
            self.assertIn("warning", err)
            self.assertIn(problem, err)
            self.assertEqual(open(gfile, "rb").read(), good, problem)
        # A file that is not a graph file is never overwritten, --strict or not.
        with open(gfile, "wb") as f:
            f.write(b"X" + good[1:])
        for strict in ([], ["--strict"]):
            self.expect_error(3, ["paths", BLOCK, "--start", "0,2", "--goal", "6,2", "--graph",
                                  gfile, *strict], gfile, "wrong magic", "refusing to overwrite")
            self.assertEqual(open(gfile, "rb").read(), b"X" + good[1:])
        # A file made for another map is stale.
        other = self.path("other.tgraph")
        self.assertEqual(run("graph", WALL, "-o", other)[0], 0)
        err = self.expect_error(3, ["graph", BLOCK, "--graph", other, "--strict"], "made for a 5x3 map")
        self.assertIn("this map is 7x5", err)
        rc, out, err = run("graph", BLOCK, "--graph", other, "--json")
        self.assertEqual(rc, 0, err)
        self.assertIn("made for a 5x3 map", err)
        self.assertFalse(json.loads(out)["loaded"])
        rc, out, err = run("graph", BLOCK, "--graph", other, "--json")
        self.assertTrue(json.loads(out)["loaded"])  # rewritten for this map


class Cache(Base):
    """The graph cache never destroys what it did not write, and two writers do not collide."""

    def copy_map(self):
        m = self.path("m.map")
        shutil.copy(BLOCK, m)
        return m, open(m, "rb").read()

    def test_map_survives_being_named_as_the_cache(self):
        m, text = self.copy_map()
        for args in (["paths", m, "--start", "0,2", "--goal", "6,2", "--graph", m],
                     ["graph", m, "--graph", m], ["graph", m, "-o", m]):
            self.expect_error(3, args, m, "not a taut graph file", "refusing to overwrite it")
            self.assertEqual(open(m, "rb").read(), text, args)
        self.assertEqual(sorted(os.listdir(self.dir)), ["m.map"])  # no temporary left behind

    def test_special_files_are_never_written(self):
        fifo = self.path("f.tgraph")
        os.mkfifo(fifo)
        for target, kind in ((fifo, "a fifo"), ("/dev/null", "a character device"),
                             (self.dir, "a directory")):
            for args in (["graph", BLOCK, "-o", target], ["graph", BLOCK, "--graph", target]):
                self.expect_error(3, args, target, "is " + kind, "refusing to write")
        link = self.path("l.tgraph")
        os.symlink("/dev/null", link)
        self.expect_error(3, ["graph", BLOCK, "-o", link], link, "a character device")
        dangling = self.path("d.tgraph")
        os.symlink(self.path("missing/x"), dangling)
        self.expect_error(3, ["graph", BLOCK, "-o", dangling], dangling, "a missing file")

    def test_symlink_to_a_graph_file_keeps_the_link(self):
        real, link = self.path("real.tgraph"), self.path("link.tgraph")
        self.assertEqual(run("graph", WALL, "-o", real)[0], 0)
        os.symlink("real.tgraph", link)
        rc, out, err = run("graph", BLOCK, "--graph", link)  # stale: rebuilt, written through
        self.assertEqual(rc, 0, err)
        self.assertTrue(os.path.islink(link))
        rc, out, err = run("graph", BLOCK, "--graph", real, "--json")
        self.assertTrue(json.loads(out)["loaded"], err)

    def test_concurrent_cache_writes_both_succeed(self):
        gfile = self.path("b.tgraph")
        for attempt in range(5):
            if os.path.exists(gfile):
                os.remove(gfile)
            procs = [subprocess.Popen([TAUT, "graph", maps("Berlin_1_256.map"), "--graph", gfile],
                                      stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                     for _ in range(4)]
            for p in procs:
                out, err = p.communicate(timeout=120)
                self.assertEqual(p.returncode, 0, err)
                self.assertEqual(err, "")
            self.assertEqual(sorted(os.listdir(self.dir)), ["b.tgraph"])
            rc, out, err = run("graph", maps("Berlin_1_256.map"), "--graph", gfile, "--json",
                               "--strict")
            self.assertEqual(rc, 0, err)
            self.assertTrue(json.loads(out)["loaded"])

    def test_verify(self):
        gfile = self.path("b.tgraph")
        self.assertEqual(run("graph", BERLIN, "-o", gfile)[0], 0)
        rc, out, err = run("graph", BERLIN, "--verify", gfile)
        self.assertEqual(rc, 0, err)
        self.assertIn("ok, 1631 nodes, 13501 edges and every successor range equal", out)
        self.expect_error(3, ["graph", BLOCK, "--verify", gfile], gfile, "made for a 256x256 map")
        self.expect_error(2, ["graph", BERLIN, "--verify", gfile, "-o", gfile], "--verify")


class Paths(Base):
    def answer(self, *extra):
        rc, out, err = run("paths", BLOCK, "--start", "0,2", "--goal", "6,2", "--json", "-",
                           *extra)
        self.assertEqual(rc, 0, err)
        return out, json.loads(out)

    def test_answer_json(self):
        text, a = self.answer("-k", "5")
        self.assertEqual(list(a), ["map", "start", "goal", "k", "search", "status", "reachable",
                                   "paths", "graph", "timing_ms", "stats"])
        self.assertEqual(a["map"], {"file": BLOCK, "width": 7, "height": 5})
        self.assertEqual((a["start"], a["goal"], a["k"]), ([0, 2], [6, 2], 5))
        self.assertEqual((a["search"], a["status"], a["reachable"]), ("best", "exhausted", True))
        self.assertEqual(a["graph"], {"nodes": 4, "edges": 4})
        self.assertEqual(list(a["timing_ms"]), ["map", "graph", "connect", "search", "total"])
        t = a["timing_ms"]
        self.assertGreaterEqual(t["total"] + 0.002,
                                t["map"] + t["graph"] + t["connect"] + t["search"])
        self.assertEqual(list(a["stats"]), ["expansions", "peak_partial_paths", "memory_bytes"])
        self.assertGreater(a["stats"]["memory_bytes"], 0)
        self.assertEqual(len(a["paths"]), 2)  # above and below the obstacle
        want = [[[0.5, 2.5], [2, 2], [4, 2], [6.5, 2.5]], [[0.5, 2.5], [2, 3], [4, 3], [6.5, 2.5]]]
        for rank, p in enumerate(a["paths"]):
            self.assertEqual(list(p), ["rank", "length", "class", "waypoints"])
            self.assertEqual(p["rank"], rank)
            self.assertAlmostEqual(p["length"], (1.5**2 + 0.25) ** 0.5 + 2 + (2.5**2 + 0.25) ** 0.5,
                                   places=12)
        self.assertEqual(sorted(p["waypoints"] for p in a["paths"]), sorted(want))
        # Corners print as integers, centres with .5 (in the paths; a timing may read 2.089).
        paths_text = text[text.index('"paths"'):text.index('"graph"')]
        self.assertIn("[0.5, 2.5], [2, ", paths_text)
        self.assertNotIn("2.0", paths_text)

    def test_min_obstacle_merges_classes_around_small_obstacles(self):
        # BLOCK's one obstacle has 2 cells: smaller than 3, above and below are one class.
        _, a = self.answer("-k", "5", "--min-obstacle", "2")
        self.assertEqual(len(a["paths"]), 2)
        _, a = self.answer("-k", "5", "--min-obstacle", "3")
        self.assertEqual((len(a["paths"]), a["status"]), (1, "exhausted"))
        rc, _, err = run("paths", BLOCK, "--start", "0,2", "--goal", "6,2", "--min-obstacle", "-1")
        self.assertEqual(rc, 2)
        self.assertIn("--min-obstacle must be an area >= 0", err)

    def test_deterministic_without_timing(self):
        a, _ = self.answer("--no-timing")
        b, _ = self.answer("--no-timing")
        self.assertEqual(a, b)
        self.assertNotIn("timing_ms", a)
        self.assertNotIn("stats", a)

    def test_human_summary(self):
        rc, out, err = run("paths", BERLIN, "--start", "59,72", "--goal", "109,214", "-k", "3")
        self.assertEqual(rc, 0, err)
        self.assertIn("3 paths from (59,72) to (109,214), search best, status k_reached", out)
        lines = out.splitlines()
        rows = [l.split() for l in lines[lines.index("rank  length      bends") + 1:]]
        self.assertEqual([r[0] for r in rows], ["0", "1", "2"])
        lengths = [float(r[1]) for r in rows]
        self.assertEqual(lengths, sorted(lengths))

    def test_files_and_check(self):
        jfile, sfile = self.path("a.json"), self.path("a.svg")
        for search in ("best", "paper"):
            rc, out, err = run("paths", BERLIN, "--start", "59,72", "--goal", "109,214", "-k", "20",
                               "--search", search, "--json", jfile, "--svg", sfile)
            self.assertEqual(rc, 0, err)
            a = json.load(open(jfile))
            self.assertEqual(len(a["paths"]), 20)
            self.assertEqual(a["search"], search)
            svg = ET.parse(sfile).getroot()
            polylines = svg.findall(".//{http://www.w3.org/2000/svg}polyline")
            self.assertEqual(len(polylines), 21)  # rank 0 has a white halo under it
            rc, out, err = run("check", BERLIN, jfile)
            self.assertEqual(rc, 0, out + err)
            self.assertIn("ok, 20 paths", out)

    def test_unreachable_goal_exits_1(self):
        rc, out, err = run("paths", WALL, "--start", "0,0", "--goal", "4,0", "--json", "-")
        self.assertEqual(rc, 1, err)
        a = json.loads(out)
        self.assertFalse(a["reachable"])
        self.assertEqual(a["paths"], [])
        rc, out, err = run("paths", WALL, "--start", "0,0", "--goal", "4,0")
        self.assertEqual(rc, 1)
        self.assertIn("no path", out)

    def test_start_equals_goal(self):
        _, a = None, None
        rc, out, err = run("paths", BLOCK, "--start", "1,1", "--goal", "1,1", "--json", "-")
        self.assertEqual(rc, 0, err)
        a = json.loads(out)
        self.assertEqual(a["paths"][0]["waypoints"], [[1.5, 1.5], [1.5, 1.5]])
        self.assertEqual(a["paths"][0]["length"], 0)


class Batch(Base):
    HEADER = ["id", "start", "goal", "k", "paths", "status", "shortest", "longest", "connect_ms",
              "search_ms", "total_ms", "expansions"]

    def scen(self):
        name = self.path("block.scen")
        with open(name, "w") as f:
            f.write("version 1\n")
            f.write("0\tcli_block.map\t7\t5\t0\t2\t6\t2\t6.0\n")
            f.write("0\tcli_block.map\t7\t5\t0\t0\t6\t4\t7.0\n")
            f.write("0\tcli_block.map\t7\t5\t1\t1\t1\t1\t0\n")
        return name

    def test_tsv_rows(self):
        rc, out, err = run("paths", BLOCK, "--scen", self.scen(), "-k", "4")
        self.assertEqual(rc, 0, err)
        rows = [l.split("\t") for l in out.strip().split("\n")]
        self.assertEqual(rows[0], self.HEADER)
        self.assertEqual(len(rows), 4)
        for i, r in enumerate(rows[1:]):
            self.assertEqual(len(r), 12)
            self.assertEqual(r[0], str(i))
            self.assertEqual(r[3], "4")
        self.assertEqual(rows[1][1:3], ["0,2", "6,2"])
        self.assertEqual((rows[1][4], rows[1][5]), ("2", "exhausted"))
        # --first and --tsv FILE.
        tsv = self.path("out.tsv")
        rc, out, err = run("paths", BLOCK, "--scen", self.scen(), "--first", "2", "--tsv", tsv)
        self.assertEqual(rc, 0, err)
        self.assertEqual(len(open(tsv).read().strip().split("\n")), 3)
        self.assertIn("2 problems", out)

    def test_real_scenario(self):
        rc, out, err = run("paths", BERLIN, "--scen",
                           os.path.join(SRC, "data", "scen", "Berlin_1_256.map.scen"), "--first",
                           "3", "-k", "5", "--time-limit", "2000")
        self.assertEqual(rc, 0, err)
        self.assertEqual(len(out.strip().split("\n")), 4)

    def test_first_reads_only_the_first_rows(self):
        # A malformed row after the first N is never read with --first N.
        name = self.path("bad_later.scen")
        with open(name, "w") as f:
            f.write("version 1\n")
            f.write("0\tcli_block.map\t7\t5\t0\t2\t6\t2\t6.0\n")
            f.write("0\tcli_block.map\t7\t5\t0\t0\t6\t4\t7.0\n")
            f.write("this row is not a problem\n")
        rc, out, err = run("paths", BLOCK, "--scen", name, "--first", "2")
        self.assertEqual(rc, 0, err)
        self.assertEqual(len(out.strip().split("\n")), 3)
        self.expect_error(3, ["paths", BLOCK, "--scen", name, "--first", "3"], "bad_later.scen:4",
                          "expected 9 tab-separated fields")
        self.expect_error(3, ["paths", BLOCK, "--scen", name], "bad_later.scen:4")

    def slow_scenario(self, n):
        # Berlin problems with K far beyond what 150 ms finds: each runs to its time limit.
        name = self.path("slow.scen")
        with open(name, "w") as f:
            f.write("version 1\n")
            for i in range(n):
                f.write("0\tBerlin_1_256.map\t256\t256\t59\t72\t109\t214\t170.0\n")
        return name

    def test_rows_are_written_as_problems_end(self):
        # A run killed midway keeps every finished row in its --tsv file, each row whole.
        tsv = self.path("killed.tsv")
        p = subprocess.Popen([TAUT, "paths", BERLIN, "--scen", self.slow_scenario(200), "-k",
                              "1000000", "--time-limit", "150", "--tsv", tsv],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            deadline = time.time() + 60
            while time.time() < deadline:
                if os.path.exists(tsv) and open(tsv).read().count("\n") >= 4:
                    break
                time.sleep(0.05)
            self.assertIsNone(p.poll(), "the batch ended before it was killed")
            p.send_signal(signal.SIGTERM)
            p.communicate(timeout=30)
        finally:
            if p.poll() is None:
                p.kill()
        text = open(tsv).read()
        self.assertTrue(text.endswith("\n"), text)
        rows = [l.split("\t") for l in text.strip().split("\n")]
        self.assertEqual(rows[0], self.HEADER)
        self.assertGreaterEqual(len(rows), 4)
        self.assertLess(len(rows), 201)
        for i, r in enumerate(rows[1:]):
            self.assertEqual(len(r), 12, r)
            self.assertEqual(r[0], str(i))
            self.assertEqual(r[5], "time_limit")

    def test_rows_reach_stdout_before_the_end(self):
        # On stdout each row is flushed too: the first rows arrive while the batch still runs.
        p = subprocess.Popen([TAUT, "paths", BERLIN, "--scen", self.slow_scenario(100), "-k",
                              "1000000", "--time-limit", "150"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            header = p.stdout.readline()
            first = p.stdout.readline()
            self.assertEqual(header.rstrip("\n").split("\t"), self.HEADER)
            self.assertEqual(first.split("\t")[0], "0")
            self.assertIsNone(p.poll(), "the batch ended before its first row was read")
        finally:
            p.kill()
            p.communicate(timeout=30)

    def test_no_progress_when_stderr_is_not_a_terminal(self):
        rc, out, err = run("paths", BLOCK, "--scen", self.scen(), "--tsv", self.path("o.tsv"))
        self.assertEqual(rc, 0, err)
        self.assertEqual(err, "")

    def test_progress_on_a_terminal(self):
        # stderr on a pseudo-terminal: one progress line, rewritten with carriage returns.
        import pty
        master, slave = pty.openpty()
        try:
            p = subprocess.run([TAUT, "paths", BLOCK, "--scen", self.scen(), "--tsv",
                                self.path("o.tsv")], stdout=subprocess.PIPE, stderr=slave,
                               timeout=60)
            os.close(slave)
            slave = None
            got = b""
            while True:
                try:
                    chunk = os.read(master, 4096)
                except OSError:
                    break
                if not chunk:
                    break
                got += chunk
        finally:
            if slave is not None:
                os.close(slave)
            os.close(master)
        self.assertEqual(p.returncode, 0)
        text = got.decode()
        self.assertIn("3/3 problems, 3 with paths", text)
        self.assertIn("\r", text)

    def test_batch_errors(self):
        s = self.scen()
        self.expect_error(2, ["paths", BLOCK, "--scen", s, "--start", "0,2"], "--scen")
        self.expect_error(2, ["paths", BLOCK, "--scen", s, "--json", "-"], "--json")
        self.expect_error(3, ["paths", WALL, "--scen", s], "block.scen", "cli_wall.map")
        self.expect_error(3, ["paths", BLOCK, "--scen", self.path("none.scen")], "none.scen")


class Check(Base):
    def test_map_name_in_warning_is_escaped(self):
        rc, out, _ = run("paths", BLOCK, "--start", "0,2", "--goal", "6,2", "--json", "-")
        a = json.loads(out)
        a["map"]["file"] = "evil\x1b]0;owned\x07\n.map"
        answer = self.path("a.json")
        with open(answer, "w") as f:
            json.dump(a, f)
        rc, out, err = run("check", BLOCK, answer)
        self.assertEqual(rc, 0, err)
        self.assertEqual(err, "taut: warning: %s names map evil\\x1b]0;owned\\x07\\x0a.map, "
                         "checking it against cli_block.map\n" % answer)

    def write(self, obj):
        name = self.path("answer.json")
        with open(name, "w") as f:
            f.write(obj if isinstance(obj, str) else json.dumps(obj))
        return name

    def good(self):
        rc, out, _ = run("paths", BLOCK, "--start", "0,2", "--goal", "6,2", "--json", "-")
        return json.loads(out)

    def test_valid_answer(self):
        rc, out, err = run("check", BLOCK, self.write(self.good()))
        self.assertEqual(rc, 0, out + err)

    def test_invalid_answers_exit_1(self):
        a = self.good()
        a["paths"][1]["waypoints"] = a["paths"][0]["waypoints"]  # same class twice
        rc, out, err = run("check", BLOCK, self.write(a))
        self.assertEqual(rc, 1)
        self.assertIn("same homotopy class", out)
        a = self.good()
        a["paths"][0]["waypoints"][1] = [3, 2]  # through the obstacle
        rc, out, err = run("check", BLOCK, self.write(a))
        self.assertEqual(rc, 1)
        self.assertIn("path 0", out)
        a = self.good()
        a["map"]["width"] = 8
        rc, out, err = run("check", BLOCK, self.write(a))
        self.assertEqual(rc, 1)
        self.assertIn("8x5 map", out)

    def test_malformed_answers_exit_3(self):
        self.expect_error(3, ["check", BLOCK, self.write("{\"map\": ")], "answer.json:1",
                          "malformed JSON")
        self.expect_error(3, ["check", BLOCK, self.write("[]")], "must be a JSON object")
        a = self.good()
        del a["start"]
        self.expect_error(3, ["check", BLOCK, self.write(a)], "start is missing")
        a = self.good()
        a["paths"][1]["waypoints"][2] = [4, "x"]
        self.expect_error(3, ["check", BLOCK, self.write(a)], "paths[1].waypoints[2] must be [x, y]")
        a = self.good()
        a["paths"][0]["waypoints"][1] = [2.25, 2]
        self.expect_error(3, ["check", BLOCK, self.write(a)], "paths[0].waypoints[1][0]", ".5")
        a = self.good()
        a["paths"][0]["length"] = "long"
        self.expect_error(3, ["check", BLOCK, self.write(a)], "paths[0].length must be a number")
        self.expect_error(3, ["check", BLOCK, self.path("none.json")], "none.json", "cannot open")


class Constraints(Base):
    def answer(self, *extra):
        out = self.path("a.json")
        rc, _, err = run("paths", BERLIN, "--start", "59,72", "--goal", "109,214", "--json", out,
                         "--no-timing", *extra)
        self.assertIn(rc, (0, 1), err)
        with open(out) as f:
            return rc, json.load(f)

    def test_ratio_without_k_gives_every_class_within_the_bound(self):
        _, wide = self.answer("-k", "60")
        best = wide["paths"][0]["length"]
        within = [p for p in wide["paths"] if p["length"] <= 1.05 * best * (1 + 1e-12)]
        self.assertLess(len(within), len(wide["paths"]))
        _, a = self.answer("--max-length-ratio", "1.05")
        self.assertIsNone(a["k"])
        self.assertEqual(a["status"], "exhausted")
        self.assertEqual([p["waypoints"] for p in a["paths"]], [p["waypoints"] for p in within])
        rc, _, err = run("check", BERLIN, self.path("a.json"))
        self.assertEqual(rc, 0, err)

    def test_turn_and_avoid_hold_and_check_passes(self):
        _, a = self.answer("-k", "25", "--max-turn", "60", "--avoid", "60,100,70,110",
                           "--avoid", "90,150,95,160")
        self.assertGreater(len(a["paths"]), 0)
        for p in a["paths"]:
            w = p["waypoints"]
            for i in range(1, len(w) - 1):
                d1 = (w[i][0] - w[i - 1][0], w[i][1] - w[i - 1][1])
                d2 = (w[i + 1][0] - w[i][0], w[i + 1][1] - w[i][1])
                c = (d1[0] * d2[0] + d1[1] * d2[1]) / math.hypot(*d1) / math.hypot(*d2)
                self.assertLessEqual(math.degrees(math.acos(max(-1, min(1, c)))), 60 + 1e-7)
        rc, _, err = run("check", BERLIN, self.path("a.json"))
        self.assertEqual(rc, 0, err)

    def test_bad_constraint_values_are_usage_errors(self):
        base = ["paths", BERLIN, "--start", "59,72", "--goal", "109,214"]
        self.expect_error(2, base + ["--max-turn", "0"], "--max-turn")
        self.expect_error(2, base + ["--max-turn", "200"], "--max-turn")
        self.expect_error(2, base + ["--max-length-ratio", "0.9"], "--max-length-ratio")
        self.expect_error(2, base + ["--avoid", "1,2,3"], "--avoid", "1,2,3")
        self.expect_error(2, base + ["--avoid", "5,5,4,6"], "--avoid")


def ros_map(directory, name, rows, resolution=0.1, origin=(0.0, 0.0, 0.0)):
    """Writes NAME.yaml and NAME.pgm: rows of '.' free, '@' occupied, '?' unknown."""
    h, w = len(rows), len(rows[0])
    shade = {".": 254, "@": 0, "?": 205}
    with open(os.path.join(directory, name + ".pgm"), "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (w, h))
        f.write(bytes(shade[c] for row in rows for c in row))
    with open(os.path.join(directory, name + ".yaml"), "w") as f:
        f.write("image: %s.pgm\nresolution: %r\norigin: [%r, %r, %r]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n" % ((name, resolution) + origin))
    return os.path.join(directory, name + ".yaml")


def ros(name):
    return os.path.join(SRC, "data", "ros", name)


def segment_enters_open_rect(a, b, rect, shrink=1e-7):
    """Does segment ab meet the interior of rect (x0, y0, x1, y1), shrunk by `shrink` for the
    rounding of waypoints_world? Liang-Barsky in floating point."""
    x0, y0, x1, y1 = rect[0] + shrink, rect[1] + shrink, rect[2] - shrink, rect[3] - shrink
    t0, t1 = 0.0, 1.0
    for p, q in ((-(b[0] - a[0]), a[0] - x0), (b[0] - a[0], x1 - a[0]),
                 (-(b[1] - a[1]), a[1] - y0), (b[1] - a[1], y1 - a[1])):
        if p == 0:
            if q <= 0:
                return False
            continue
        t = q / p
        if p < 0:
            t0 = max(t0, t)
        else:
            t1 = min(t1, t)
    return t0 < t1


class Ros(Base):
    """ROS maps: --frame world for every coordinate option, metres in the answer and the SVG."""
    DEPOT = None

    def answer(self, *extra):
        out = self.path("a.json")
        rc, stdout, err = run("paths", *extra, "--json", out)
        self.assertIn(rc, (0, 1), err)
        with open(out) as f:
            return json.load(f), stdout

    def test_avoid_in_metres_keeps_paths_out(self):
        q = [ros("depot.yaml"), "--frame", "world", "--start", "2,2", "--goal", "28,13", "-k", "8"]
        rect = (13.0, 5.0, 17.0, 9.0)
        free, _ = self.answer(*q)
        # Without the zone the shortest path crosses it, so the test means something.
        w = free["paths"][0]["waypoints_world"]
        self.assertTrue(any(segment_enters_open_rect(w[i], w[i + 1], rect)
                            for i in range(len(w) - 1)))
        a, stdout = self.answer(*q, "--avoid", "13,5,17,9")
        self.assertEqual(len(a["paths"]), 8)
        # 13 m / 0.05 m = cell 260; world y 9 m is map row 307 - 180 = 127 (rows count down).
        self.assertIn("--avoid 13,5,17,9 m: cells 260,127 to 339,206", stdout)
        for p in a["paths"]:
            w = p["waypoints_world"]
            for i in range(len(w) - 1):
                self.assertFalse(segment_enters_open_rect(w[i], w[i + 1], rect), (p["rank"], i))
        # The same zone in cells gives the same answer.
        cells, _ = self.answer(ros("depot.yaml"), "--start", "40,266", "--goal", "560,46", "-k",
                               "8", "--avoid", "260,127,339,206")
        self.assertEqual(cells["paths"], a["paths"])
        # And taut check still verifies it (the zone is a constraint, the paths are taut).
        rc, out, err = run("check", ros("depot.yaml"), self.path("a.json"))
        self.assertEqual(rc, 0, out + err)

    def test_avoid_on_a_rotated_map(self):
        # A map turned by 0.5 rad: the cells cover the zone's bounding box in map units. A room
        # with a pillar (x 1.8..2.2 m, y 1.3..1.7 m up the map): one path above it, one below.
        rows = ["." * 40 for _ in range(30)]
        for y in range(13, 17):
            rows[y] = "." * 18 + "@" * 4 + "." * 18
        yaml = ros_map(self.dir, "turned", rows, 0.1, (1.0, -2.0, 0.5))

        def world(gx, gy):  # metres along the map's columns and up its rows
            c, s = math.cos(0.5), math.sin(0.5)
            return 1.0 + c * gx - s * gy, -2.0 + s * gx + c * gy
        start, goal, above = world(0.55, 1.55), world(3.45, 1.55), world(2.0, 1.8)
        q = [yaml, "--frame", "world", "--start=%.6f,%.6f" % start,
             "--goal=%.6f,%.6f" % goal, "-k", "6"]
        free, _ = self.answer(*q)
        self.assertEqual((free["status"], len(free["paths"])), ("exhausted", 2))
        # A zone (axis-aligned in the world) over the path above the pillar.
        rect = (above[0] - 0.15, above[1] - 0.15, above[0] + 0.15, above[1] + 0.15)
        self.assertEqual(sum(any(segment_enters_open_rect(w[i], w[i + 1], rect)
                                 for i in range(len(w) - 1))
                             for w in (p["waypoints_world"] for p in free["paths"])), 1)
        zone = "%.6f,%.6f,%.6f,%.6f" % rect
        a, _ = self.answer(*q, "--avoid=" + zone)
        self.assertEqual(len(a["paths"]), 1)
        for p in a["paths"]:
            w = p["waypoints_world"]
            for i in range(len(w) - 1):
                self.assertFalse(segment_enters_open_rect(w[i], w[i + 1], rect), (p["rank"], i))

    def test_world_coordinates_need_a_world_frame(self):
        self.expect_error(2, ["paths", BERLIN, "--frame", "world", "--start", "1,1", "--goal",
                              "2,2", "--avoid", "1,1,2,2"], "--frame world needs a map with a "
                          "world frame", "movingai")
        base = ["paths", ros("depot.yaml"), "--frame", "world", "--start", "2,2", "--goal",
                "28,13"]
        self.expect_error(2, base + ["--avoid", "1,2,3"], "--avoid", "in metres", "'1,2,3'")
        self.expect_error(2, base + ["--avoid", "1,2,x,4"], "--avoid", "in metres")
        self.expect_error(2, base + ["--avoid", "3,2,3,4"], "--avoid 3,2,3,4",
                          "X0 must be below X1")
        # Far outside the map: still a zone, it just holds nothing.
        rc, out, err = run(*base, "--avoid=-900,-900,-800,-800")
        self.assertEqual(rc, 0, err)

    def test_lengths_in_metres(self):
        a, stdout = self.answer(ros("depot.yaml"), "--frame", "world", "--start", "2,2", "--goal",
                                "28,13", "-k", "3")
        self.assertEqual(list(a["paths"][0]), ["rank", "length", "length_world", "class",
                                               "waypoints", "waypoints_world"])
        for p in a["paths"]:
            self.assertAlmostEqual(p["length_world"], p["length"] * 0.05, delta=1e-9)
        self.assertIn("rank  length      metres      bends", stdout)
        t = a["timing_ms"]
        self.assertEqual(list(t), ["map", "graph", "connect", "search", "total"])
        self.assertGreater(t["map"], 0)
        self.assertGreaterEqual(t["total"] + 0.002,
                                t["map"] + t["graph"] + t["connect"] + t["search"])
        # A MovingAI map has no metres.
        rc, out, err = run("paths", BLOCK, "--start", "0,2", "--goal", "6,2", "--json", "-")
        self.assertNotIn("length_world", out)

    def test_svg_in_metres_with_kinds_of_cells(self):
        svg = self.path("d.svg")
        rc, out, err = run("paths", ros("depot.yaml"), "--frame", "world", "--start", "2,2",
                           "--goal", "28,13", "-k", "3", "--inflate", "0.2", "--avoid",
                           "13,5,17,9", "--svg", svg)
        self.assertEqual(rc, 0, err)
        doc = ET.parse(svg).getroot()
        ns = "{http://www.w3.org/2000/svg}"
        classes = [e.get("class") for e in doc.iter()]
        for c in ("cells-occupied", "cells-inflated", "avoid", "scale-bar"):
            self.assertIn(c, classes)
        texts = [e.text or "" for e in doc.iter(ns + "text")]
        self.assertIn("5 m", texts)  # the scale bar: a quarter of 30.2 m, rounded down
        self.assertTrue(any(t.startswith("0: ") and t.endswith(" m") for t in texts), texts)
        for label in ("occupied", "inflated (clearance)", "keep-out (--avoid)"):
            self.assertIn(label, texts)
        avoid = [e for e in doc.iter(ns + "rect") if e.get("class") == "avoid"][0]
        self.assertEqual([avoid.get(k) for k in ("x", "y", "width", "height")],
                         ["260", "127", "80", "80"])
        # A MovingAI map: no scale bar, lengths in cells.
        rc, out, err = run("paths", BLOCK, "--start", "0,2", "--goal", "6,2", "--svg", svg)
        doc = ET.parse(svg).getroot()
        self.assertNotIn("scale-bar", [e.get("class") for e in doc.iter()])

    def test_svg_crop_to_the_free_area(self):
        # A SLAM-like map: a small known room in a sea of unknown cells.
        rows = ["?" * 200 for _ in range(120)]
        for y in range(50, 70):
            rows[y] = "?" * 80 + "@" + "." * 30 + "@" + "?" * 88
        rows[49] = rows[70] = "?" * 80 + "@" * 32 + "?" * 88
        yaml = ros_map(self.dir, "slam", rows, 0.05)
        svg = self.path("slam.svg")
        rc, out, err = run("paths", yaml, "--start", "85,55", "--goal", "105,65", "--svg", svg)
        self.assertEqual(rc, 0, err)
        def area(path):
            doc = ET.parse(path).getroot()
            ns = "{http://www.w3.org/2000/svg}"
            r = next(doc.iter(ns + "clipPath"))[0]
            return [int(r.get(k)) for k in ("x", "y", "width", "height")], doc
        box, doc = area(svg)
        self.assertEqual(box, [0, 0, 200, 120])
        self.assertIn("cells-unknown", [e.get("class") for e in doc.iter()])
        # Free cells 81..110 x 50..69, plus a margin of 0.25 m = 5 cells.
        rc, out, err = run("paths", yaml, "--frame", "world", "--start", "4.275,3.225", "--goal",
                           "5.275,2.725", "--svg", svg, "--svg-crop", "0.25")
        self.assertEqual(rc, 0, err)
        box, doc = area(svg)
        self.assertEqual(box, [76, 45, 40, 30])
        self.assertLess(float(doc.get("width")), 1200)
        # In cells without --frame world.
        rc, out, err = run("paths", yaml, "--start", "85,55", "--goal", "105,65", "--svg", svg,
                           "--svg-crop", "0")
        self.assertEqual(area(svg)[0], [81, 50, 30, 20])
        self.expect_error(2, ["paths", yaml, "--start", "85,55", "--goal", "105,65",
                              "--svg-crop", "1"], "--svg-crop needs --svg")
        self.expect_error(2, ["paths", yaml, "--start", "85,55", "--goal", "105,65", "--svg",
                              svg, "--svg-crop", "-1"], "--svg-crop must be")


class Replay(Base):
    """taut replay: changes and queries from a file, one TSV row per step."""
    HEADER = ["step", "line", "time", "kind", "cells", "update_ms", "nodes", "edges", "status",
              "paths", "shortest", "query_ms"]

    def write(self, name, text):
        with open(self.path(name), "w") as f:
            f.write(text)
        return self.path(name)

    def test_rows_and_answers_equal_the_changed_maps(self):
        changes = self.write("c.txt", "# the obstacle grows, a wall closes and opens\n"
                             "0 query 0,2 6,2 5\n"
                             "0.5 block 4,2\n"
                             "1 query 0,2 6,2 5\n"
                             "2 block-rect 5,0 5,4   # a wall from top to bottom\n"
                             "2.5 query 0,2 6,2 5\n"
                             "3 free-rect 5,0 5,4\n"
                             "4 query 0,2 6,2 5\n")
        saved = self.path("after.tgraph")
        rc, out, err = run("replay", BLOCK, changes, "--check", "--no-timing", "--save-graph",
                           saved)
        self.assertEqual(rc, 0, err)
        rows = [r.split("\t") for r in out.strip("\n").split("\n")]
        self.assertEqual(rows[0], self.HEADER)
        rows = [dict(zip(self.HEADER, r)) for r in rows[1:]]
        self.assertEqual([r["kind"] for r in rows],
                         ["query", "block", "query", "block", "query", "free", "query"])
        self.assertEqual([r["line"] for r in rows], ["2", "3", "4", "5", "6", "7", "8"])
        self.assertEqual([r["cells"] for r in rows if r["kind"] != "query"], ["1", "5", "5"])
        self.assertEqual([r["status"] for r in rows if r["kind"] == "query"],
                         ["exhausted", "exhausted", "unreachable", "exhausted"])
        self.assertTrue(all(r["update_ms"] in ("", "0.000") for r in rows))
        # The answers are those of the changed maps, loaded from files.
        with open(BLOCK) as f:
            edited = self.write("edited.map", f.read().replace("..@@...", "..@@@.."))
        for r, m in ((rows[0], BLOCK), (rows[2], edited), (rows[6], edited)):
            rc, a, err = run("paths", m, "--start", "0,2", "--goal", "6,2", "-k", "5", "--json",
                             "-")
            self.assertEqual(rc, 0, err)
            a = json.loads(a)
            self.assertEqual(int(r["paths"]), len(a["paths"]))
            self.assertAlmostEqual(float(r["shortest"]), a["paths"][0]["length"], places=6)
        # The graph saved after the changes is a valid cache of the changed map.
        rc, out, err = run("graph", edited, "--verify", saved)
        self.assertEqual(rc, 0, err)
        rc, out, err = run("paths", edited, "--start", "0,2", "--goal", "6,2", "--graph", saved,
                           "--strict")
        self.assertEqual((rc, err), (0, ""))

    def test_blocked_query_cells_and_output_file(self):
        changes = self.write("c.txt", "0 block 0,2\n0 query 0,2 6,2\n")
        tsv = self.path("out.tsv")
        rc, out, err = run("replay", BLOCK, changes, "-o", tsv)
        self.assertEqual((rc, out), (0, ""), err)
        with open(tsv) as f:
            rows = f.read().strip("\n").split("\n")
        self.assertEqual(len(rows), 3)
        self.assertEqual(rows[2].split("\t")[8], "start_blocked")
        self.assertGreaterEqual(float(rows[1].split("\t")[5]), 0.0)


def read_movingai(path):
    with open(path) as f:
        lines = f.read().split("\n")
    h, w = int(lines[1].split()[1]), int(lines[2].split()[1])
    return [[c in "@OTW" for c in row[:w]] for row in lines[4:4 + h]]


def segment_square(a, b, x, y):
    """Distance from segment ab to the closed square [x, x+1] x [y, y+1] (floating point):
    sampled finely along the segment, exact enough for a check at 1e-4."""
    best = 1e300
    n = 16
    for i in range(n + 1):
        px = a[0] + (b[0] - a[0]) * i / n
        py = a[1] + (b[1] - a[1]) * i / n
        dx = max(x - px, 0, px - x - 1)
        dy = max(y - py, 0, py - y - 1)
        best = min(best, (dx * dx + dy * dy) ** 0.5)
    return best


class Smooth(Base):
    """--smooth: a trajectory per path, rechecked here from the JSON alone."""

    def answer(self, *args):
        out = self.path("a.json")
        rc, stdout, err = run("paths", *args, "--json", out)
        self.assertEqual(rc, 0, err)
        with open(out) as f:
            return json.load(f), stdout

    def test_berlin_trajectories_keep_clear_and_smooth(self):
        R, rho = 0.25, 1.0
        a, stdout = self.answer(BERLIN, "--start", "59,72", "--goal", "109,214", "-k", "6",
                                "--smooth", "--clearance", R, "--min-turn-radius", rho,
                                "--sample-spacing", "0.2", "--max-speed", "2", "--max-accel", "1")
        self.assertIn("trajectory", stdout)
        blocked = read_movingai(BERLIN)
        feasible = 0
        for p in a["paths"]:
            t = p["trajectory"]
            self.assertEqual(list(t)[:8], ["status", "reason", "detail", "length", "taut_length",
                                           "arcs", "spacing", "points"])
            self.assertEqual(t["taut_length"], round(p["length"], 9))
            if t["status"] != "ok":
                self.assertTrue(t["reason"] and t["detail"])
                self.assertEqual(t["points"], [])
                continue
            feasible += 1
            pts = t["points"]
            self.assertEqual(pts[0], p["waypoints"][0])
            self.assertEqual(pts[-1], p["waypoints"][-1])
            n = len(pts)
            for key in ("heading", "curvature", "s", "time", "speed"):
                self.assertEqual(len(t[key]), n, key)
            self.assertTrue(all(abs(k) <= 1 / rho + 1e-9 for k in t["curvature"]))
            self.assertTrue(all(t["time"][i] <= t["time"][i + 1] for i in range(n - 1)))
            self.assertTrue(all(0 <= v <= 2 for v in t["speed"]))
            self.assertEqual((t["speed"][0], t["speed"][-1]), (0, 0))
            self.assertGreaterEqual(t["length"], p["length"])
            # Clearance from the JSON's points (rounded to 1e-6) to every occupied square near.
            for i in range(n - 1):
                a0, b0 = pts[i], pts[i + 1]
                for y in range(int(min(a0[1], b0[1])) - 2, int(max(a0[1], b0[1])) + 3):
                    for x in range(int(min(a0[0], b0[0])) - 2, int(max(a0[0], b0[0])) + 3):
                        if blocked[y][x]:
                            self.assertGreaterEqual(segment_square(a0, b0, x, y), R - 1e-5)
        self.assertGreaterEqual(feasible, 4)

    def test_ros_map_in_metres(self):
        a, _ = self.answer(ros("depot.yaml"), "--frame", "world", "--start", "2,2", "--goal",
                           "28,13", "-k", "4", "--smooth", "--clearance", "0.2",
                           "--min-turn-radius", "0.3", "--sample-spacing", "0.05")
        res, height = a["frame"]["resolution"], a["map"]["height"]
        ok = 0
        for p in a["paths"]:
            t, w = p["trajectory"], p["trajectory_world"]
            if t["status"] != "ok":
                self.assertIsNone(w)
                continue
            ok += 1
            self.assertEqual(t["spacing"], 0.05 / res)
            self.assertAlmostEqual(w["length"], t["length"] * res, places=8)
            for (x, y), (wx, wy) in zip(t["points"], w["points"]):  # origin 0, yaw 0
                self.assertAlmostEqual(wx, x * res, places=6)
                self.assertAlmostEqual(wy, (height - y) * res, places=6)
            self.assertTrue(all(abs(k) <= 1 / 0.3 + 1e-6 for k in w["curvature"]))
        self.assertGreaterEqual(ok, 1)

    def test_infeasible_class_is_reported_and_the_rest_answered(self):
        # Clearance 1 on Berlin: the shortest class squeezes through a gap under 2 cells.
        a, stdout = self.answer(BERLIN, "--start", "59,72", "--goal", "109,214", "-k", "20",
                                "--smooth", "--clearance", "1", "--min-turn-radius", "2")
        t = a["paths"][0]["trajectory"]
        self.assertEqual((t["status"], t["reason"]), ("infeasible", "gap_too_narrow"))
        self.assertIn("infeasible: gap_too_narrow", stdout)
        self.assertTrue(any(p["trajectory"]["status"] == "ok" for p in a["paths"]))

def main():
    global TAUT, SRC, BERLIN, BLOCK, WALL
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    TAUT, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    BERLIN, BLOCK, WALL = maps("Berlin_1_256.map"), tiny("cli_block.map"), tiny("cli_wall.map")
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)


if __name__ == "__main__":
    main()
