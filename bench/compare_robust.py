#!/usr/bin/env python3
"""compare_robust.py BEFORE.tsv AFTER.tsv: two `bench_query --robust ... ROWS_TSV` runs, query by query.

Per K: whether any answer changed (status or number of paths), the totals of the search's own
counters (deterministic: bounds, their edges, expansions), the time percentiles of both runs and
the queries whose time changed most. Times on a loaded machine are noisy; the counters are not.
"""
import csv
import math
import sys


def load(path):
    with open(path, newline="") as f:
        return {(r["map"], r["problem"], r["k"]): r for r in csv.DictReader(f, delimiter="\t")}


def pct(values, q):
    v = sorted(values)
    return v[min(len(v) - 1, int(q * len(v)))] if v else 0.0


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = load(sys.argv[1]), load(sys.argv[2])
    keys = sorted(set(a) & set(b))
    if len(keys) != len(a) or len(keys) != len(b):
        print(f"warning: {len(a)} and {len(b)} rows, {len(keys)} in both")
    for k in sorted({key[2] for key in keys}, key=int):
        ks = [key for key in keys if key[2] == k]
        changed = [key for key in ks if (a[key]["status"], a[key]["paths"]) != (b[key]["status"], b[key]["paths"])]
        print(f"K={k}: {len(ks)} queries, {len(changed)} answers changed")
        for key in changed[:10]:
            print(f"  changed: {key[0]} {key[1]}: {a[key]['status']} {a[key]['paths']} -> {b[key]['status']} {b[key]['paths']}")
        for f in ("bounds", "bound_steps", "expansions"):
            sa = sum(int(a[key][f]) for key in ks)
            sb = sum(int(b[key][f]) for key in ks)
            print(f"  {f}: {sa} -> {sb}")
        ta = [float(a[key]["ms"]) for key in ks]
        tb = [float(b[key]["ms"]) for key in ks]
        for name, q in (("p50", 0.5), ("p90", 0.9), ("p99", 0.99)):
            print(f"  {name}: {pct(ta, q):.3f} -> {pct(tb, q):.3f} ms")
        print(f"  max: {max(ta):.3f} -> {max(tb):.3f} ms")
        ratios = sorted((float(b[key]["ms"]) + 0.01) / (float(a[key]["ms"]) + 0.01) for key in ks)
        print(f"  time ratio after/before: geometric mean {math.exp(sum(map(math.log, ratios)) / len(ratios)):.3f}")


if __name__ == "__main__":
    main()
