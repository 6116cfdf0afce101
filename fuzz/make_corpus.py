#!/usr/bin/env python3
"""make_corpus.py TAUT_BINARY: writes the seed corpus of every fuzz target into fuzz/corpus/NAME/.

Seeds are small valid inputs (so the fuzzer starts from deep inside each format) and a few
typical bad ones. The files are committed; rerun this only to change the seeds."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(HERE)
ROS = os.path.join(SRC, "tests", "maps", "ros")

# The fixed maps of fuzz_common.hpp, in order.
FIXED = [
    [".......", ".......", "..@@...", ".......", "......."],
    ["..@..", "..@..", "..@.."],
    ["@....@", ".@..@.", "......", ".@@...", "....@."],
    ["."],
]


def map_text(rows):
    return "type octile\nheight %d\nwidth %d\nmap\n%s\n" % (len(rows), len(rows[0]), "\n".join(rows))


def put(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def main():
    taut = os.path.abspath(sys.argv[1])
    shutil.rmtree(os.path.join(HERE, "corpus"), ignore_errors=True)
    tmp = tempfile.mkdtemp()
    try:
        # Maps: the fixed ones, CRLF, every cell letter, and a few broken headers.
        for i, rows in enumerate(FIXED):
            put("fuzz_map", "fixed%d.map" % i, map_text(rows))
        put("fuzz_map", "crlf.map", map_text(FIXED[0]).replace("\n", "\r\n"))
        put("fuzz_map", "letters.map", "type octile\nheight 2\nwidth 4\nmap\n.GS@\nOTW.")
        put("fuzz_map", "short.map", "type octile\nheight 3\nwidth 2\nmap\n..\n.")
        put("fuzz_map", "huge.map", "type octile\nheight 30000\nwidth 30000\nmap\n")

        # Scenarios for the fixed maps.
        put("fuzz_scenario", "block.scen",
            "version 1\n0\tcli_block.map\t7\t5\t0\t2\t6\t2\t6.0\n"
            "1\tmaps/cli_block.map\t7\t5\t0\t0\t6\t4\t7.21110255\n")
        put("fuzz_scenario", "wall.scen", "version 1.0\n\n0 cli_wall.map 5 3 0 0 4 2 5.0\n")
        put("fuzz_scenario", "bad.scen", "version 1\n0\tx.map\t7\t5\t-1\t2\t6\t2\tnan\n")

        # Graph files of the fixed maps, each behind the byte that selects its map.
        for i, rows in enumerate(FIXED):
            m = os.path.join(tmp, "m%d.map" % i)
            with open(m, "w") as f:
                f.write(map_text(rows))
            g = os.path.join(tmp, "m%d.tgraph" % i)
            subprocess.run([taut, "graph", m, "-o", g], check=True, capture_output=True)
            put("fuzz_graph_file", "fixed%d.bin" % i, bytes([i]) + open(g, "rb").read())

        # Answers on the fixed maps.
        queries = [(0, "0,2", "6,2", "5"), (0, "0,0", "6,4", "3"), (1, "0,0", "4,0", "2"),
                   (2, "1,0", "5,4", "4"), (3, "0,0", "0,0", "1")]
        for n, (i, s, g, k) in enumerate(queries):
            m = os.path.join(tmp, "m%d.map" % i)
            p = subprocess.run([taut, "paths", m, "--start", s, "--goal", g, "-k", k, "--json",
                                "-", "--no-timing"], capture_output=True, text=True)
            a = json.loads(p.stdout)
            a["map"]["file"] = "m%d.map" % i
            put("fuzz_answer", "answer%d.json" % n, json.dumps(a))

        # ROS YAML files and images of tests/maps/ros (the small ones).
        for name in sorted(os.listdir(ROS)):
            path = os.path.join(ROS, name)
            if name.endswith(".yaml"):
                put("fuzz_ros_yaml", name, open(path, "rb").read())
            elif name.endswith((".pgm", ".png")) and os.path.getsize(path) <= 4096:
                put("fuzz_image", name, open(path, "rb").read())
        put("fuzz_image", "plain.ppm", "P3\n2 2\n255\n0 0 0 255 255 255\n1 2 3 4 5 6\n")

        # Differential: query bytes (sx sy gx gy K flags), then map size and cell bits.
        put("fuzz_graph_diff", "block.bin", bytes([0, 2, 6, 2, 4, 0, 6, 4]) +
            bytes([0, 0, 0b11000000, 0, 0]))
        put("fuzz_graph_diff", "random.bin", bytes([1, 1, 7, 7, 9, 2, 8, 8]) +
            bytes([0x81, 0x24, 0x00, 0x5a, 0x00, 0x18, 0x42, 0x00, 0x10]))
        put("fuzz_graph_diff", "dense.bin", bytes([0, 0, 9, 9, 11, 1, 9, 9]) +
            bytes([0x55, 0xaa, 0x33, 0xcc, 0x0f, 0xf0, 0x96, 0x69, 0x11, 0x22, 0x44]))

        # Updates: map size and cell bits, then changes (kind, x, y, size).
        put("fuzz_graph_update", "blocks.bin", bytes([9, 9]) + bytes(11) +
            bytes([1, 2, 2, 3, 0, 5, 5, 0, 2, 2, 2, 1, 4, 4, 4, 1, 3, 3, 3, 0]))
        put("fuzz_graph_update", "wall.bin", bytes([11, 7]) + bytes([0, 0, 0xff, 0xf0]) + bytes(7) +
            bytes([2, 4, 3, 1, 0, 6, 3, 0, 5, 0, 0, 7, 4, 2, 2, 0, 3, 0, 3, 0]))
        put("fuzz_graph_update", "random.bin", bytes([13, 12]) +
            bytes([0x81, 0x24, 0x00, 0x5a, 0x00, 0x18, 0x42, 0x00, 0x10, 0x96, 0x69, 0x11,
                   0x22, 0x44, 0x0f, 0xf0, 0x33, 0xcc, 0x55, 0xaa]) +
            bytes([0, 3, 4, 0, 1, 6, 6, 5, 3, 7, 7, 0, 4, 8, 8, 0, 5, 2, 9, 6, 2, 6, 6, 3,
                   0, 0, 0, 0, 1, 12, 11, 2]))

        # Trajectories: query bytes (sx sy gx gy K), R * 64, RHO * 32, spacing * 64 - 1, flags,
        # then map size and cell bits (the 7x5 block map; a random 9x9 map).
        put("fuzz_trajectory", "block.bin", bytes([0, 2, 6, 2, 4, 16, 32, 15, 0, 6, 4]) +
            bytes([0, 0, 0b11000000, 0, 0]))
        put("fuzz_trajectory", "tight.bin", bytes([0, 2, 6, 2, 4, 40, 96, 7, 1, 6, 4]) +
            bytes([0, 0, 0b11000000, 0, 0]))
        put("fuzz_trajectory", "random.bin", bytes([1, 1, 7, 7, 6, 20, 48, 31, 1, 8, 8]) +
            bytes([0x81, 0x24, 0x00, 0x5a, 0x00, 0x18, 0x42, 0x00, 0x10, 0x00, 0x00]))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
