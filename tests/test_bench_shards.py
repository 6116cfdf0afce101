#!/usr/bin/env python3
"""test_bench_shards.py TAUT_BENCH MERGE_RUNS SOURCE_DIR: a sharded taut-bench run merges into
the single run's output, and --resume keeps what was finished (quick: two small maps, 3 pairs
each, K = 2 and 4, best, paper and RHCF; a few seconds).

Every column but the times must be equal row by row (the searches and RHCF's seeded walks are
deterministic); the summary made from the merged rows, with the single run's times put in, must
be the single run's summary except for the block of settings (date, command, shard)."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

BENCH = MERGE = SRC = ""
TIME_COLUMNS = {"time_ms", "build_ms", "hastar_build_ms", "rhcf_build_ms"}


def read(path):
    comments, header, rows = [], None, []
    with open(path, encoding="utf-8") as f:
        for line in f.read().split("\n"):
            if line.startswith("#"):
                comments.append(line)
            elif header is None:
                header = line.split("\t")
            elif line:
                rows.append(line.split("\t"))
    return comments, header, rows


def without_times(path):
    _, header, rows = read(path)
    keep = [i for i, c in enumerate(header) if c not in TIME_COLUMNS]
    return [[r[i] for i in keep] for r in rows]


def summary_without_settings(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    start = text.index("## Machine and settings")
    end = text.index("```\n\n", text.index("```\n", start) + 4)
    return text[:start] + text[end:]


class Shards(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="taut_shards_")
        tiny = os.path.join(SRC, "tests", "data", "bench_tiny.map")
        self.args = ["--maps", tiny + ",Sydney_1_256",
                     "--queries", "3", "--k", "2,4", "--methods", "best,paper,rhcf",
                     "--time-limit", "20"]

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def bench(self, out, *extra, code=0):
        r = subprocess.run([BENCH] + self.args + ["--out", os.path.join(self.tmp, out)] +
                           list(extra), capture_output=True, text=True)
        self.assertEqual(r.returncode, code, r.stderr)
        return os.path.join(self.tmp, out)

    def test_three_shards_merge_into_the_single_run(self):
        single = self.bench("single")
        parts = [self.bench("part%d" % i, "--shard", "%d/3" % i, "--no-summary")
                 for i in (1, 2, 3)]
        # Every shard ran a share: 6 units round robin over 3 shards, 2 each.
        for p in parts:
            self.assertEqual(len(read(os.path.join(p, "runs.tsv"))[2]), 2 * 3 * 2)
        merged = os.path.join(self.tmp, "merged")
        r = subprocess.run([sys.executable, MERGE, "--shards", merged] + parts[::-1],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        for f in ("runs.tsv", "graphs.tsv"):
            self.assertEqual(without_times(os.path.join(merged, f)),
                             without_times(os.path.join(single, f)), f)
        # The single run's times in the merged rows: then the summary is the single run's.
        for f in ("runs.tsv", "graphs.tsv"):
            comments, header, rows = read(os.path.join(merged, f))
            _, _, single_rows = read(os.path.join(single, f))
            for r_, s_ in zip(rows, single_rows):
                for i, c in enumerate(header):
                    if c in TIME_COLUMNS:
                        r_[i] = s_[i]
            with open(os.path.join(merged, f), "w", encoding="utf-8") as out:
                out.write("\n".join(comments + ["\t".join(header)] +
                                     ["\t".join(x) for x in rows]) + "\n")
        r = subprocess.run([BENCH, "summarize", merged], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(summary_without_settings(os.path.join(merged, "summary.md")),
                         summary_without_settings(os.path.join(single, "summary.md")))

    def test_merge_refuses_a_missing_or_repeated_shard(self):
        parts = [self.bench("part%d" % i, "--shard", "%d/3" % i, "--no-summary") for i in (1, 2)]
        for dirs in (parts, parts + [parts[0]]):
            r = subprocess.run([sys.executable, MERGE, "--shards", os.path.join(self.tmp, "m")] +
                               dirs, capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("need shards 1..3 of 3", r.stderr)

    def test_resume_runs_only_the_unfinished_units(self):
        full = self.bench("full", "--shard", "2/3", "--no-summary")
        part = self.bench("part", "--shard", "2/3", "--no-summary")
        runs = os.path.join(part, "runs.tsv")
        with open(runs, encoding="utf-8") as f:
            lines = f.read().split("\n")
        # A stop in the middle of the second unit: its first rows written, then half a line.
        header_at = next(i for i, l in enumerate(lines) if not l.startswith("#"))
        kept = lines[header_at + 1:header_at + 1 + 6]  # the first unit: 3 methods x 2 K
        with open(runs, "w", encoding="utf-8") as f:
            f.write("\n".join(lines[:header_at + 1] + kept + lines[header_at + 7:header_at + 9]) +
                    "\n" + lines[header_at + 9][:10])
        self.bench("part", "--shard", "2/3", "--no-summary", "--resume")
        self.assertEqual(without_times(runs), without_times(os.path.join(full, "runs.tsv")))
        _, _, rows = read(runs)
        self.assertEqual(["\t".join(r) for r in rows[:6]], kept)  # kept as they were, times too
        comments, _, _ = read(runs)
        self.assertIn("# resumed: 1 finished (map, query) units kept from the previous runs.tsv",
                      comments)
        # Other settings: refused, the file left as it was.
        with open(runs, encoding="utf-8") as f:
            before = f.read()
        self.bench("part", "--shard", "2/3", "--no-summary", "--resume", "--seed", "7", code=3)
        with open(runs, encoding="utf-8") as f:
            self.assertEqual(f.read(), before)

    def test_bad_shards_are_usage_errors(self):
        for bad in ("0/3", "4/3", "1/0", "x", "1/", "/2", "1/2/3"):
            self.bench("bad", "--shard", bad, code=2)


if __name__ == "__main__":
    BENCH, MERGE, SRC = sys.argv[1], sys.argv[2], sys.argv[3]
    unittest.main(argv=sys.argv[:1], verbosity=2)
