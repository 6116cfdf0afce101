#!/usr/bin/env python3
"""merge_runs.py: one taut-bench output from several.

merge_runs.py --shards OUT SHARD_DIR...: the outputs of `taut-bench --shard I/N` for every I in
1..N (same settings otherwise) as the output of one run: OUT/runs.tsv with every row in the order
one run writes them (maps as given, then queries, methods as given, K), OUT/graphs.tsv with one
row per map (the first shard's that built it), and the first shard's header comments with the
shard line replaced. Refuses missing, repeated or foreign shards and a (map, query) unit in two
shards or in none. Then run `taut-bench summarize OUT`: the summary of one run over the same
units.

merge_runs.py BASE NEW OUT --methods best,paper:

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


SETTING_KEYS = ("maps", "queries", "k", "methods", "grid_k_max", "time_limit_ms", "repetitions",
                "build_threads", "infer", "rhcf_seed")


def merge_shards(out, dirs):
    shards = []
    for d in dirs:
        rc, rh, rrows = read(os.path.join(d, "runs.tsv"))
        gc, gh, grows = read(os.path.join(d, "graphs.tsv"))
        shard = (setting(rc, "shard") or "").split(" ")[0]
        try:
            i, n = (int(x) for x in shard.split("/"))
        except ValueError:
            sys.exit("merge_runs.py: %s: no 'shard: I/N' line (not made by taut-bench --shard)" % d)
        shards.append((i, n, d, rc, rh, rrows, gh, grows))
    shards.sort(key=lambda t: t[0])
    n = shards[0][1]
    if sorted(t[0] for t in shards) != list(range(1, n + 1)) or any(t[1] != n for t in shards):
        sys.exit("merge_runs.py: need shards 1..%d of %d once each, got %s" %
                 (n, n, ", ".join("%d/%d" % (t[0], t[1]) for t in shards)))
    first = shards[0]
    for i, _, d, rc, rh, _, gh, _ in shards[1:]:
        for key in SETTING_KEYS:
            if setting(rc, key) != setting(first[3], key):
                sys.exit("merge_runs.py: %s differs from %s in '%s': %s / %s" %
                         (d, first[2], key, setting(rc, key), setting(first[3], key)))
        if rh != first[4] or gh != first[6]:
            sys.exit("merge_runs.py: %s has other columns than %s" % (d, first[2]))
    header = first[4]
    c_map, c_query, c_method, c_k = (header.index(c) for c in ("map", "query", "method", "k"))
    maps = [os.path.basename(m)[:-4] if m.endswith(".map") else os.path.basename(m)
            for m in setting(first[3], "maps").split(",")]
    methods = setting(first[3], "methods").split(",")
    owner, rows = {}, []
    for i, _, d, _, _, rrows, _, _ in shards:
        for r in rrows:
            unit = (r[c_map], int(r[c_query]))
            if owner.setdefault(unit, i) != i:
                sys.exit("merge_runs.py: map %s query %d is in shards %d and %d" %
                         (unit[0], unit[1], owner[unit], i))
            rows.append(r)
    try:
        rows.sort(key=lambda r: (maps.index(r[c_map]), int(r[c_query]), methods.index(r[c_method]),
                                 int(r[c_k])))
    except ValueError as e:
        sys.exit("merge_runs.py: a row of a map or method the settings do not name (%s)" % e)
    # Every unit of the run: its queries per map are numbered from 0 in every shard's rows.
    per_map = {}
    for m, q in owner:
        per_map.setdefault(m, set()).add(q)
    for m in maps:
        if m not in per_map:
            sys.exit("merge_runs.py: map %s has no rows in any shard" % m)
    for m, qs in per_map.items():
        missing = sorted(set(range(max(qs) + 1)) - qs)
        if missing:
            sys.exit("merge_runs.py: map %s query %d is in no shard" % (m, missing[0]))
    graphs = {}
    for _, _, _, _, _, _, gh, grows in shards:
        for r in grows:
            graphs.setdefault(r[0], r)
    os.makedirs(out, exist_ok=True)
    comments = ["shard: merged from %d shards by scripts/merge_runs.py --shards" % n
                if c.startswith("shard: ") else c for c in first[3]]
    with open(os.path.join(out, "runs.tsv"), "w", encoding="utf-8") as f:
        for c in comments:
            f.write("# %s\n" % c)
        f.write("\t".join(header) + "\n")
        for r in rows:
            f.write("\t".join(r) + "\n")
    with open(os.path.join(out, "graphs.tsv"), "w", encoding="utf-8") as f:
        for c in comments:
            f.write("# %s\n" % c)
        f.write("\t".join(first[6]) + "\n")
        for m in maps:
            if m in graphs:
                f.write("\t".join(graphs[m]) + "\n")
    print("merge_runs.py: wrote %s (%d rows from %d shards)" %
          (os.path.join(out, "runs.tsv"), len(rows), n))


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--shards":
        if len(sys.argv) < 4:
            sys.exit("usage: merge_runs.py --shards OUT SHARD_DIR...")
        merge_shards(sys.argv[2], sys.argv[3:])
        return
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
