#!/usr/bin/env python3
"""merge_runs.py BASE NEW OUT --methods best,paper: one taut-bench output from two runs.

Takes every row of BASE/runs.tsv except those of the given methods, and those methods' rows from
NEW/runs.tsv (for example: the baselines from a long run, the tangent searches rerun after a
change to them). Both runs must have the same maps, pairs, K values and limits. Writes
OUT/runs.tsv with both runs' header comments (the first run's as they are, the second's
prefixed "run 2: "), and OUT/graphs.tsv from NEW (what NEW left out, "-", from BASE); then run
`taut-bench summarize OUT`.
"""
import argparse
import os
import sys


def read(path):
    comments, header, rows = [], None, []
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("#"):
                comments.append(line[2:] if line.startswith("# ") else line[1:])
            elif header is None:
                header = line.split("\t")
            elif line:
                rows.append(line.split("\t"))
    if header is None:
        sys.exit("merge_runs.py: %s: no header line" % path)
    return comments, header, rows


def setting(comments, key):
    for c in comments:
        if c.startswith(key + ": "):
            return c[len(key) + 2:]
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("out")
    ap.add_argument("--methods", required=True, help="comma-separated methods taken from NEW")
    a = ap.parse_args()
    take = set(a.methods.split(","))
    bc, bh, brows = read(os.path.join(a.base, "runs.tsv"))
    nc, nh, nrows = read(os.path.join(a.new, "runs.tsv"))
    if bh != nh:
        sys.exit("merge_runs.py: the two runs.tsv have different columns")
    for key in ("maps", "queries", "k", "time_limit_ms", "grid_k_max", "repetitions"):
        if setting(bc, key) != setting(nc, key):
            sys.exit("merge_runs.py: the runs differ in '%s': %s / %s" %
                     (key, setting(bc, key), setting(nc, key)))
    m = bh.index("method")
    rows = [r for r in nrows if r[m] in take] + [r for r in brows if r[m] not in take]
    if not any(r[m] in take for r in nrows):
        sys.exit("merge_runs.py: %s has no rows of %s" % (a.new, a.methods))
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "runs.tsv"), "w", encoding="utf-8") as f:
        f.write("# merged by scripts/merge_runs.py: %s from the second run, the rest from the first\n"
                % ",".join(sorted(take)))
        for c in bc:  # as they were: the summary reads its settings from them
            f.write("# %s\n" % c)
        for c in nc:
            f.write("# run 2: %s\n" % c)
        f.write("\t".join(bh) + "\n")
        for r in rows:
            f.write("\t".join(r) + "\n")
    # Table I: the second run's rows, with the columns it did not fill ("-": the structures of
    # methods it did not run) taken from the first run.
    gc, gh, grows = read(os.path.join(a.new, "graphs.tsv"))
    _, bgh, bgrows = read(os.path.join(a.base, "graphs.tsv"))
    if gh != bgh:
        sys.exit("merge_runs.py: the two graphs.tsv have different columns")
    base_rows = {r[0]: r for r in bgrows}
    with open(os.path.join(a.out, "graphs.tsv"), "w", encoding="utf-8") as f:
        for c in gc:
            f.write("# %s\n" % c)
        f.write("\t".join(gh) + "\n")
        for r in grows:
            old = base_rows.get(r[0], r)
            f.write("\t".join(v if v != "-" else old[i] for i, v in enumerate(r)) + "\n")
    print("merge_runs.py: wrote %s (%d rows)" % (os.path.join(a.out, "runs.tsv"), len(rows)))


if __name__ == "__main__":
    main()
