#!/usr/bin/env python3
"""test_errors.py: every bad input of docs/errors.md, run through the real `taut` binary.

Each case writes its input files into a fresh folder, runs taut there (so messages show short
relative names) and checks the exact exit code and the exact stderr. The same table, printed with
--markdown, is the table of docs/errors.md; the Docs group checks that the two agree.

Usage: test_errors.py TAUT_BINARY SOURCE_DIR [GROUP ...] | test_errors.py TAUT_BINARY SOURCE_DIR
--markdown
"""

import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib
import ctypes
import ctypes.util


def xxh3_64(data):
    """XXH3-64 (seed 0), the graph file's checksum, from Debian's libxxhash (libxxhash0, which
    apt itself needs; libxxhash-dev builds taut): the same function the loader computes."""
    lib = ctypes.CDLL(ctypes.util.find_library("xxhash") or "libxxhash.so.0")
    lib.XXH3_64bits.restype = ctypes.c_uint64
    lib.XXH3_64bits.argtypes = [ctypes.c_char_p, ctypes.c_size_t]
    return lib.XXH3_64bits(bytes(data), len(data))

TAUT = ""
SRC = ""

BLOCK = ("type octile\nheight 5\nwidth 7\nmap\n"
         ".......\n.......\n..@@...\n.......\n.......\n")  # tests/maps/cli_block.map
WALL = "type octile\nheight 3\nwidth 5\nmap\n..@..\n..@..\n..@..\n"  # cli_wall.map
EDITED = BLOCK.replace("..@@...\n", "..@@@..\n")  # same size as BLOCK, one more obstacle cell


def garbage(n, seed=5):
    """n random bytes, all outside ASCII, so that no line ends in them."""
    rng = random.Random(seed)
    return bytes(rng.randrange(128, 256) for _ in range(n))


def map_of(height, width, rows=""):
    return "type octile\nheight %s\nwidth %s\nmap\n%s" % (height, width, rows)


def scen(*rows):
    return "version 1\n" + "".join("\t".join(map(str, r)) + "\n" for r in rows)


def png(width, height, colour_type, depth, idat, interlace=0):
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))
    ihdr = struct.pack(">IIBBBBB", width, height, depth, colour_type, 0, 0, interlace)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat) +
            chunk(b"IEND", b""))


YAML = ("image: {image}\nresolution: {res}\norigin: {origin}\nnegate: {negate}\n"
        "occupied_thresh: {occ}\nfree_thresh: {free}\n")


def yaml(image="room.pgm", res="0.05", origin="[0, 0, 0]", negate="0", occ="0.65", free="0.196",
         extra=""):
    return YAML.format(image=image, res=res, origin=origin, negate=negate, occ=occ,
                       free=free) + extra


ROOM_PGM = b"P5\n3 2\n255\n" + bytes([0, 254, 254, 254, 254, 0])

GOOD = "good.tgraph"  # the valid graph file of BLOCK, made by `taut graph` in every case folder


def good_graph(folder):
    return open(os.path.join(folder, GOOD), "rb").read()


def flip(at, bits=1):
    return lambda d: (lambda g: g[:at] + bytes([g[at] ^ bits]) + g[at + 1:])(good_graph(d))


def set_byte(at, value):
    return lambda d: (lambda g: g[:at] + bytes([value]) + g[at + 1:])(good_graph(d))


def cut(n):
    return lambda d: good_graph(d)[:n]


def graph_of(text):
    def make(folder):
        with open(os.path.join(folder, "other.map"), "w") as f:
            f.write(text)
        run(folder, "graph", "other.map", "-o", "other.tgraph")
        return open(os.path.join(folder, "other.tgraph"), "rb").read()
    return make


class Case:
    """One bad input: files to write, the command, the exit code and the exact stderr."""

    def __init__(self, group, what, files, args, code, err):
        self.group, self.what, self.files, self.args = group, what, files, args
        self.code, self.err = code, err


C = Case
Q = ["paths", "block.map", "--start", "0,2", "--goal", "6,2"]  # a good query
QG = Q + ["--graph", "c.tgraph"]
B = {"block.map": BLOCK}


def m(what, text, err, name="m.map"):
    return C("Map", what, {name: text}, ["graph", name], 3, err)


def s(what, text, err):
    return C("Scenario", what, {"block.map": BLOCK, "s.scen": text},
             ["paths", "block.map", "--scen", "s.scen"], 3, err)


def g(what, content, problem):
    """A bad cache file: refused with --strict, else a warning and a rebuild (two cases)."""
    files = {"block.map": BLOCK, "c.tgraph": content}
    return [C("Graph", what + ", `--strict`", files, QG + ["--strict"], 3,
              "taut: c.tgraph: " + problem),
            C("Graph", what, files, QG, 0,
              "taut: warning: c.tgraph: " + problem + "; rebuilding the graph")]


def a(what, text, code, err):
    return C("Answer", what, {"block.map": BLOCK, "a.json": text}, ["check", "block.map", "a.json"],
             code, err)


def r(what, files, err, args=None, code=3):
    files = dict(files)
    files.setdefault("room.pgm", ROOM_PGM)
    return C("Ros", what, files, args or ["graph", "m.yaml"], code, err)


def u(what, args, err, files=B):
    return C("Usage", what, files, args, 2, err)


def rp(what, text, err, code=3):
    return C("Changes", what, {"block.map": BLOCK, "c.txt": text},
             ["replay", "block.map", "c.txt"], code, err)


GOOD_ANSWER = ('{"map": {"file": "block.map", "width": 7, "height": 5}, "start": [0, 2], '
               '"goal": [6, 2], "k": 2, "paths": [%s]}')
P0 = '{"rank": 0, "length": 6.130648586880582, "waypoints": [[0.5, 2.5], [2, 2], [4, 2], [6.5, 2.5]]}'
P1 = '{"rank": 1, "length": 6.130648586880582, "waypoints": [[0.5, 2.5], [2, 3], [4, 3], [6.5, 2.5]]}'
P1_AS_P0 = P0.replace('"rank": 0', '"rank": 1')

SIZE = "is larger than the limit of 268435456"
FIFO = object()  # write_files makes a fifo for this content


def pinch(w):
    """A w x w map of diagonal pinch pairs (two blocked cells touching at a corner) every 4 cells:
    a few corners, and a tangent graph of almost all pairs of them."""
    rows = [["."] * w for _ in range(w)]
    for y in range(0, w - 1, 4):
        for x in range(0, w - 1, 4):
            rows[y][x] = rows[y + 1][x + 1] = "@"
    return map_of(w, w, "".join("".join(r) + "\n" for r in rows))


PINCH64, PINCH128 = pinch(64), pinch(128)


def crafted_graph(folder):
    """The good graph file with the first edge's successor range emptied and the checksum
    recomputed: every cheap check on loading passes."""
    data = bytearray(good_graph(folder))
    n, d = struct.unpack_from("<QQ", data, 32)
    at = 52 + 16 * n + 4 * d
    begin, _ = struct.unpack_from("<II", data, at)
    struct.pack_into("<II", data, at, begin, begin)  # an empty range, inside the target's edges
    struct.pack_into("<Q", data, len(data) - 8, xxh3_64(data[:-8]))
    return bytes(data)


def refused(what, content, problem):
    """A cache file that is no graph file: never overwritten, with or without --strict."""
    files = {"block.map": BLOCK, "c.tgraph": content}
    return [C("Graph", what + ", `--strict`", files, QG + ["--strict"], 3, "taut: c.tgraph: " + problem),
            C("Graph", what, files, QG, 3, "taut: c.tgraph: " + problem)]

CASES = [
    # ---- MovingAI maps ----
    m("empty file", "", "taut: m.map: empty file: expected a MovingAI map"),
    m("no header", "height 2\nwidth 2\nmap\n..\n..\n",
      "taut: m.map:1: expected 'type ...', found 'height 2'"),
    m("misspelled header", "type octile\nhieght 2\nwidth 2\nmap\n..\n..\n",
      "taut: m.map:2: expected 'height ...', found 'hieght 2'"),
    m("other map type", "type octagon\nheight 2\nwidth 2\nmap\n..\n..\n",
      "taut: m.map:1: map type must be 'octile', found 'octagon'"),
    m("height not a number", map_of("two", 2, "..\n..\n"),
      "taut: m.map:2: height must be a whole number, found 'two'"),
    m("height a fraction", map_of("2.5", 2, "..\n..\n"),
      "taut: m.map:2: height must be a whole number, found '2.5'"),
    m("height zero", map_of(0, 2), "taut: m.map:2: height 0 is outside 1..32768"),
    m("width negative", map_of(2, -3, "..\n..\n"), "taut: m.map:3: width -3 is outside 1..32768"),
    m("width above the largest side", map_of(2, 40000, "..\n..\n"),
      "taut: m.map:3: width 40000 is outside 1..32768"),
    m("height beyond any integer", map_of("99999999999999999999", 2, "..\n"),
      "taut: m.map:2: height 99999999999999999999 is outside 1..32768"),
    m("30000 x 30000 declared, two rows given (refused before allocating)",
      map_of(30000, 30000, "..\n..\n"),
      "taut: m.map:3: map of 30000x30000 cells " + SIZE),
    m("no `map` line", "type octile\nheight 2\nwidth 2\n..\n..\n",
      "taut: m.map:4: expected 'map' after the header, found '..'"),
    m("file ends after the header", "type octile\nheight 2\nwidth 2\n",
      "taut: m.map:4: unexpected end of file: expected 'map'"),
    m("fewer rows than declared", map_of(3, 2, "..\n..\n"),
      "taut: m.map:6: found 2 rows, expected height 3"),
    m("more rows than declared", map_of(2, 2, "..\n..\n..\n"),
      "taut: m.map:7: more rows than the declared height 2"),
    m("row too short", map_of(2, 3, "...\n..\n"),
      "taut: m.map:6: row 1 has 2 characters, expected width 3"),
    m("row too long", map_of(2, 3, "...\n....\n"),
      "taut: m.map:6: row 1 has 4 characters, expected width 3"),
    m("unknown character", map_of(2, 3, "...\n.x.\n"),
      "taut: m.map:6: unknown map character 'x' in column 1 (expected one of .GS@OTW)"),
    m("NUL byte in a row", map_of(2, 3, "...\n.\0.\n"),
      "taut: m.map:6: unknown map character '\\x00' in column 1 (expected one of .GS@OTW)"),
    m("non-ASCII character (UTF-8 \u00e9)", map_of(1, 2, "\u00e9\n"),
      "taut: m.map:5: unknown map character '\\xc3' in column 0 (expected one of .GS@OTW)"),
    m("binary garbage (.map)", garbage(64),
      "taut: m.map:1: expected 'type ...', found '\\xc1\\xdb\\x87\\xf7\\xbf\\x8d\\xa8\\x9c"
      "\\xdf\\xf8\\xbf\\xe1\\x9a\\xbf\\x83\\xb7\\xe8\\xc7\\xae\\xe3\\xa8\\x92\\xa3\\xf1"
      "\\xa0\\xa1\\x80\\x81\\xb5\\xb7\\xaa\\xaa\\xca\\xd0\\xb2\\xb4\\xae\\xb2\\xe2\\xcc...'"),
    m("binary garbage, no extension", garbage(64), "taut: m: unknown map format (expected a "
      "MovingAI .map file or a ROS map_server .yaml file)", name="m"),
    C("Map", "missing file", {}, ["graph", "none.map"], 3, "taut: none.map: cannot open file"),
    C("Map", "a directory", {"d/x": ""}, ["graph", "d"], 3, "taut: d: is a directory, not a map file"),
    C("Map", "bad map with `paths`", {"m.map": map_of(2, 3, "...\n.x.\n")},
      ["paths", "m.map", "--start", "0,0", "--goal", "1,0"], 3,
      "taut: m.map:6: unknown map character 'x' in column 1 (expected one of .GS@OTW)"),
    C("Map", "a device", {}, ["graph", "/dev/zero"], 3,
      "taut: /dev/zero: is a character device, not a regular file"),
    C("Map", "a fifo (refused without waiting for a writer)", {"f.map": FIFO}, ["graph", "f.map"],
      3, "taut: f.map: is a fifo, not a regular file"),
    m("70 KB of blank lines after a 2 x 2 map (refused before reading them)",
      map_of(2, 2, "..\n..\n") + "\n" * 70000,
      "taut: m.map: file is 70039 bytes, more than a 2x2 map can hold (at most 65577 bytes)"),
    m("a 2 x 2 header on a 4 GiB sparse file (refused before reading it)",
      (map_of(2, 2, "..\n..\n").encode(), 4 << 30),
      "taut: m.map: file is 4294967296 bytes, more than a 2x2 map can hold (at most 65577 "
      "bytes)"),
    C("Map", "bad map with `check`", {"m.map": "", "a.json": "{}"}, ["check", "m.map", "a.json"], 3,
      "taut: m.map: empty file: expected a MovingAI map"),

    # ---- scenarios (--scen) ----
    s("empty file", "", "taut: s.scen: empty file: expected 'version 1'"),
    s("no version line", "0\tblock.map\t7\t5\t0\t2\t6\t2\t6\n",
      "taut: s.scen:1: expected 'version 1', found '0\\x09block.map\\x097\\x095\\x090\\x092\\x096"
      "\\x092\\x096'"),
    s("version 2", "version 2\n", "taut: s.scen:1: unsupported scenario version '2', expected 1"),
    s("8 columns", scen([0, "block.map", 7, 5, 0, 2, 6, 2]),
      "taut: s.scen:2: expected 9 tab-separated fields (bucket map width height sx sy gx gy "
      "length), found 8"),
    s("10 columns", scen([0, "block.map", 7, 5, 0, 2, 6, 2, 6, 1]),
      "taut: s.scen:2: expected 9 tab-separated fields (bucket map width height sx sy gx gy "
      "length), found 10"),
    s("another map's name", scen([0, "other.map", 7, 5, 0, 2, 6, 2, 6]),
      "taut: s.scen:2: problem is for map 'other.map', not 'block.map'"),
    s("another map size", scen([0, "block.map", 8, 5, 0, 2, 6, 2, 6]),
      "taut: s.scen:2: problem declares a 8x5 map, the map is 7x5"),
    s("start outside the map", scen([0, "block.map", 7, 5, 7, 2, 6, 2, 6]),
      "taut: s.scen:2: start (7,2) is outside the 7x5 map"),
    s("goal outside the map", scen([0, "block.map", 7, 5, 0, 2, 6, 5, 6]),
      "taut: s.scen:2: goal (6,5) is outside the 7x5 map"),
    s("start on a blocked cell", scen([0, "block.map", 7, 5, 2, 2, 6, 2, 6]),
      "taut: s.scen:2: start (2,2) is a blocked cell"),
    s("negative coordinate", scen([0, "block.map", 7, 5, -1, 2, 6, 2, 6]),
      "taut: s.scen:2: start x must be a whole number in 0..32768, found '-1'"),
    s("huge coordinate", scen([0, "block.map", 7, 5, 0, 99999999999, 6, 2, 6]),
      "taut: s.scen:2: start y must be a whole number in 0..32768, found '99999999999'"),
    s("fractional coordinate", scen([0, "block.map", 7, 5, 0, 2, 6.5, 2, 6]),
      "taut: s.scen:2: goal x must be a whole number in 0..32768, found '6.5'"),
    s("length not a number", scen([0, "block.map", 7, 5, 0, 2, 6, 2, "far"]),
      "taut: s.scen:2: optimal length must be a non-negative number, found 'far'"),
    s("length NaN", scen([0, "block.map", 7, 5, 0, 2, 6, 2, "nan"]),
      "taut: s.scen:2: optimal length must be a non-negative number, found 'nan'"),
    s("bad row after good ones", scen([0, "block.map", 7, 5, 0, 2, 6, 2, 6]) + "0\tblock.map\n",
      "taut: s.scen:3: expected 9 tab-separated fields (bucket map width height sx sy gx gy "
      "length), found 2"),
    s("binary garbage", garbage(40, 7),
      "taut: s.scen:1: expected 'version 1', found '\\xd2\\xa6\\xe5\\x8c\\x92\\x98\\xdd\\x8e"
      "\\xb6\\x89\\x96\\xef\\xeb\\x91\\xbd\\x97\\xec\\x8f\\x9f\\xb9\\x8f\\xe5\\x8c\\xb8"
      "\\x8b\\xa2\\xca\\xeb\\xa4\\x9e\\xce\\xae\\x9a\\xb0\\xdf\\x98\\x90\\x8f\\xb4\\xff'"),
    C("Scenario", "a device", B, ["paths", "block.map", "--scen", "/dev/zero"], 3,
      "taut: /dev/zero: is a character device, not a regular file"),
    s("larger than 64 MiB (sparse, refused before reading)", (b"version 1\n", (64 << 20) + 1),
      "taut: s.scen: file is 67108865 bytes, larger than the limit of 67108864 bytes for a "
      "scenario file"),
    C("Scenario", "missing file", B, ["paths", "block.map", "--scen", "none.scen"], 3,
      "taut: none.scen: cannot open file"),
    C("Scenario", "bad row after the rows `--first` reads (not read: success)",
      {"block.map": BLOCK,
       "s.scen": scen([0, "block.map", 7, 5, 0, 2, 6, 2, 6]) + "0\tblock.map\n"},
      ["paths", "block.map", "--scen", "s.scen", "--first", "1", "--tsv", "o.tsv"], 0, ""),

    # ---- graph cache files (--graph) ----
    *g("empty file", b"", "truncated at byte 0 (the header is 48 bytes)"),
    *g("truncated in the header", cut(20), "truncated at byte 20 (the header is 48 bytes)"),
    *g("truncated in the body", cut(200),
       "truncated at byte 200 (4 nodes and 8 directed edges need 252 bytes)"),
    *g("one byte too many", lambda d: good_graph(d) + b"\0",
       "1 bytes after the end (4 nodes and 8 directed edges need 252)"),
    *g("a body byte corrupted", flip(60), "checksum mismatch (the file is corrupt)"),
    *g("the checksum corrupted", flip(251, 0x80), "checksum mismatch (the file is corrupt)"),
    *g("node count corrupted", flip(32, 0x40), "corrupt header: 68 nodes, a 7x5 map has at most 48"),
    *g("format version 9", set_byte(8, 9), "format version 9, expected 2"),
    *refused("wrong magic", set_byte(0, ord("X")),
             "not a taut graph file (wrong magic bytes): refusing to overwrite it"),
    *refused("binary garbage", garbage(300),
             "not a taut graph file (wrong magic bytes): refusing to overwrite it"),
    *g("made for another map (5x3)", graph_of(WALL),
       "made for a 5x3 map with hash 0x8299bbdfe73b6b13, this map is 7x5 with hash "
       "0x0df27e3568f820a7"),
    *g("made for an edited map (same size)", graph_of(EDITED),
       "made for a 7x5 map with hash 0x835ace351a7835f7, this map is 7x5 with hash "
       "0x0df27e3568f820a7"),
    C("Graph", "a directory, `--strict`", {"block.map": BLOCK, "c.tgraph/x": ""},
      QG + ["--strict"], 3,
      "taut: c.tgraph: is a directory, not a graph file: refusing to write over it"),
    C("Graph", "a directory", {"block.map": BLOCK, "c.tgraph/x": ""}, QG, 3,
      "taut: c.tgraph: is a directory, not a graph file: refusing to write over it"),
    C("Graph", "`--graph` names the map itself (the map is kept)", B,
      Q + ["--graph", "block.map"], 3,
      "taut: block.map: not a taut graph file (wrong magic bytes): refusing to overwrite it"),
    C("Graph", "`--graph` a device", B, Q + ["--graph", "/dev/null"], 3,
      "taut: /dev/null: is a character device, not a graph file: refusing to write over it"),
    C("Graph", "`-o` names a file that is not a graph file", {"block.map": BLOCK, "notes.txt": "x"},
      ["graph", "block.map", "-o", "notes.txt"], 3,
      "taut: notes.txt: not a taut graph file (wrong magic bytes): refusing to overwrite it"),
    C("Graph", "`-o` a device", B, ["graph", "block.map", "-o", "/dev/null"], 3,
      "taut: /dev/null: is a character device, not a graph file: refusing to write over it"),
    C("Graph", "graph above `--max-graph-mb` (the scan stops at the budget)",
      {"p.map": PINCH64}, ["graph", "p.map", "--max-graph-mb", "1"], 3,
      "taut: p.map: the tangent graph (1473 nodes) would take more than the budget of 1 MB "
      "(raise it with --max-graph-mb)"),
    C("Graph", "graph above `--max-graph-mb` (estimated from a sample of the nodes)",
      {"p.map": PINCH128}, ["paths", "p.map", "--start", "2,2", "--goal", "10,10",
                            "--max-graph-mb", "4"], 3,
      "taut: p.map: the tangent graph would take about 31 MB (6017 nodes, about 574651 edges), "
      "above the budget of 4 MB (raise it with --max-graph-mb)"),
    C("Graph", "`--verify` a file that is not the fresh build", {"block.map": BLOCK,
                                                                "o.tgraph": crafted_graph},
      ["graph", "block.map", "--verify", "o.tgraph"], 3,
      "taut: o.tgraph: differs from a fresh build of block.map: the taut successors of directed "
      "edge 0 are 2..2, in the fresh build 2..3"),
    C("Graph", "cache cannot be written", B, Q + ["--graph", "no/such/dir/c.tgraph"], 0,
      "taut: warning: no/such/dir/c.tgraph: cannot write file: No such file or directory; the "
      "graph is not cached"),
    C("Graph", "`taut graph --graph` with a stale file, `--strict`",
      {"block.map": BLOCK, "c.tgraph": graph_of(WALL)},
      ["graph", "block.map", "--graph", "c.tgraph", "--strict"], 3,
      "taut: c.tgraph: made for a 5x3 map with hash 0x8299bbdfe73b6b13, this map is 7x5 with "
      "hash 0x0df27e3568f820a7"),
    C("Graph", "`-o` cannot be written", B, ["graph", "block.map", "-o", "no/dir/g.tgraph"], 3,
      "taut: no/dir/g.tgraph: cannot write file: No such file or directory"),

    # ---- answers (taut check) ----
    a("empty file", "", 3, "taut: a.json:1: malformed JSON: syntax error while parsing value - "
      "unexpected end of input; expected '[', '{', or a literal"),
    a("truncated JSON", '{"map": ', 3, "taut: a.json:1: malformed JSON: syntax error while "
      "parsing value - unexpected end of input; expected '[', '{', or a literal"),
    a("not an object", "[]", 3, "taut: a.json: the answer must be a JSON object"),
    a("number beyond double", GOOD_ANSWER.replace('"k": 2', '"k": 1e999') % P0, 3,
      "taut: a.json: malformed JSON: number overflow parsing '1e999'"),
    a("`start` missing", GOOD_ANSWER.replace('"start": [0, 2], ', "") % P0, 3,
      "taut: a.json: start is missing"),
    a("`start` with 3 numbers", GOOD_ANSWER.replace("[0, 2]", "[0, 2, 1]") % P0, 3,
      "taut: a.json: start must be [x, y]"),
    a("`map.width` a string", GOOD_ANSWER.replace('"width": 7', '"width": "7"') % P0, 3,
      "taut: a.json: map.width must be a whole number"),
    a("`map.width` negative", GOOD_ANSWER.replace('"width": 7', '"width": -7') % P0, 3,
      "taut: a.json: map.width must be in 1..32768"),
    a("`k` zero", GOOD_ANSWER.replace('"k": 2', '"k": 0') % P0, 3, "taut: a.json: k must be in "
      "1..1073741824"),
    a("a waypoint not a pair", GOOD_ANSWER % P0.replace("[4, 2]", '[4, "x"]'), 3,
      "taut: a.json: paths[0].waypoints[2] must be [x, y]"),
    a("a waypoint off the half grid", GOOD_ANSWER % P0.replace("[2, 2]", "[2.25, 2]"), 3,
      "taut: a.json: paths[0].waypoints[1][0] must be a whole number or end in .5"),
    a("a waypoint far outside", GOOD_ANSWER % P0.replace("[2, 2]", "[1e300, 2]"), 3,
      "taut: a.json: paths[0].waypoints[1][0] is far outside any map"),
    a("a length not a number", GOOD_ANSWER % P0.replace("6.130648586880582", '"long"'), 3,
      "taut: a.json: paths[0].length must be a number"),
    a("a rank out of order", GOOD_ANSWER % P1, 3,
      "taut: a.json: paths[0].rank must be 0 (paths are listed by rank)"),
    a("deeply nested arrays", "[" * 100000 + "]" * 100000, 3,
      "taut: a.json:1: malformed JSON: nested deeper than 64 levels"),
    a("deeply nested value, then another key (200 KB)",
      GOOD_ANSWER.replace('"k": 2', '"x": ' + "[" * 100000 + "]" * 100000 + ', "k": 2') % P0, 3,
      "taut: a.json:1: malformed JSON: nested deeper than 64 levels"),
    a("nested 65 deep inside a string is fine, outside it is not",
      GOOD_ANSWER.replace('"k": 2', '"s": "' + "[" * 65 + '",\n"x": ' + "[" * 65 + "]" * 65) % P0,
      3, "taut: a.json:2: malformed JSON: nested deeper than 64 levels"),
    C("Answer", "larger than 64 MiB (sparse, refused before reading)",
      {"block.map": BLOCK, "a.json": (b"{", (64 << 20) + 1)}, ["check", "block.map", "a.json"], 3,
      "taut: a.json: file is 67108865 bytes, larger than the limit of 67108864 bytes for an "
      "answer JSON"),
    C("Answer", "a device", B, ["check", "block.map", "/dev/zero"], 3,
      "taut: /dev/zero: is a character device, not a regular file"),
    a("binary garbage", garbage(30, 3), 3, "taut: a.json:1: malformed JSON: syntax error while "
      "parsing value - invalid literal; last read: '\\xbc'"),
    a("fails a check: two paths in one class", GOOD_ANSWER % (P0 + ", " + P1_AS_P0), 1,
      "taut: a.json: 1 problem found"),
    a("fails a check: a zigzag of 4000 bends (report bounded)", GOOD_ANSWER % (
        '{"length": 1, "waypoints": [[0.5, 2.5], ' + "[2, 2], [4, 2], " * 2000 + "[6.5, 2.5]]}"),
      1, "taut: a.json: 21 problems found"),
    C("Answer", "missing file", B, ["check", "block.map", "none.json"], 3,
      "taut: none.json: cannot open file"),
    C("Answer", "a directory", {"block.map": BLOCK, "d/x": ""}, ["check", "block.map", "d"], 3,
      "taut: d: is a directory, not a JSON file"),

    # ---- ROS map_server maps (YAML + PGM/PNG) ----
    r("empty YAML", {"m.yaml": ""}, "taut: m.yaml: expected a map_server YAML mapping with keys "
      "image, resolution, origin, negate, occupied_thresh, free_thresh"),
    r("YAML list", {"m.yaml": "- a\n- b\n"}, "taut: m.yaml:1: expected a map_server YAML mapping "
      "with keys image, resolution, origin, negate, occupied_thresh, free_thresh"),
    r("YAML syntax error", {"m.yaml": "image: room.pgm\nresolution: [0.05\norigin: [0, 0, 0]\n"},
      "taut: m.yaml:3: YAML syntax error: end of sequence flow not found"),
    r("YAML nested 100000 deep", {"m.yaml": "image: " + "[" * 100000 + "]" * 100000},
      "taut: m.yaml:1: YAML syntax error: nested deeper than 500 levels"),
    r("YAML larger than 1 MiB (sparse, refused before reading)",
      {"m.yaml": (yaml().encode(), (1 << 20) + 1)},
      "taut: m.yaml: file is 1048577 bytes, larger than the limit of 1048576 bytes for a "
      "map_server YAML"),
    r("image a device", {"m.yaml": yaml(image="/dev/zero")},
      "taut: m.yaml:1: cannot read the image '/dev/zero' named by key 'image': is a character "
      "device, not a regular file"),
    r("key missing", {"m.yaml": yaml().replace("resolution: 0.05\n", "")},
      "taut: m.yaml: missing key 'resolution' (a map_server YAML needs image, resolution, "
      "origin, negate, occupied_thresh, free_thresh)"),
    r("image file missing", {"m.yaml": yaml(image="none.pgm")},
      "taut: m.yaml:1: cannot read the image 'none.pgm' named by key 'image': cannot open file"),
    r("image is a directory", {"m.yaml": yaml(image="."), },
      "taut: m.yaml:1: cannot read the image '.' named by key 'image': is a directory, not a file"),
    r("image a list", {"m.yaml": yaml(image="[a]")}, "taut: m.yaml:1: key 'image' must be a single "
      "value"),
    r("resolution not a number", {"m.yaml": yaml(res="fast")},
      "taut: m.yaml:2: key 'resolution' must be a finite number, got 'fast'"),
    r("resolution zero", {"m.yaml": yaml(res="0")},
      "taut: m.yaml:2: key 'resolution' must be > 0 (metres per pixel)"),
    r("resolution NaN", {"m.yaml": yaml(res=".nan")},
      "taut: m.yaml:2: key 'resolution' must be a finite number, got '.nan'"),
    r("origin with 2 numbers", {"m.yaml": yaml(origin="[0, 0]")},
      "taut: m.yaml:3: key 'origin' must be a list of 3 numbers [x, y, yaw], got 2 elements"),
    r("origin not numbers", {"m.yaml": yaml(origin="[a, 0, 0]")},
      "taut: m.yaml:3: key 'origin' must be a finite number, got 'a'"),
    r("negate not a boolean", {"m.yaml": yaml(negate="maybe")},
      "taut: m.yaml:4: key 'negate' must be 0, 1, true or false, got 'maybe'"),
    r("threshold above 1", {"m.yaml": yaml(occ="7")},
      "taut: m.yaml:5: key 'occupied_thresh' must be within 0..1"),
    r("thresholds reversed", {"m.yaml": yaml(occ="0.1", free="0.9")},
      "taut: m.yaml:6: key 'free_thresh' must be below occupied_thresh"),
    r("unknown mode", {"m.yaml": yaml(extra="mode: fuzzy\n")},
      "taut: m.yaml:7: key 'mode' must be trinary, scale or raw, got 'fuzzy'"),
    r("image not an image", {"m.yaml": yaml(image="g.bin"), "g.bin": garbage(100)},
      "taut: g.bin: unsupported image format (expected PGM P2/P5, PPM P3/P6 or PNG)"),
    r("PGM truncated", {"m.yaml": yaml(image="t.pgm"), "t.pgm": ROOM_PGM[:-2]},
      "taut: t.pgm: truncated pixel data: 3 x 2 pixels need 6 bytes, the file has 4"),
    r("PGM 30000 x 30000 header (refused before allocating)",
      {"m.yaml": yaml(image="b.pgm"), "b.pgm": b"P5\n30000 30000\n255\n\0\0"},
      "taut: b.pgm:3: image of 30000 x 30000 pixels is larger than supported (sides up to 32768, "
      "at most 268435456 pixels)"),
    r("plain PPM 16000 x 16000 header, 3 samples (refused before allocating)",
      {"m.yaml": yaml(image="b.ppm"), "b.ppm": b"P3\n16000 16000\n255\n0 0 0"},
      "taut: b.ppm:3: truncated pixel data: 16000 x 16000 pixels need at least 1536000000 bytes "
      "of plain samples, the file has 6 after the header"),
    r("PNG 16384 x 16384 header, 69 bytes (refused before allocating)",
      {"m.yaml": yaml(image="b.png"), "b.png": png(16384, 16384, 6, 16, zlib.compress(b"\0" * 99))},
      "taut: b.png: bad PNG image: 16384 x 16384 pixels cannot be compressed into 69 bytes (the "
      "file is truncated or corrupt)"),
    r("PNG pixel data corrupt", {"m.yaml": yaml(image="c.png"),
                                 "c.png": png(3, 2, 0, 8, b"\x78\x9c\xff\xff\xff")},
      "taut: c.png: bad PNG image (pixel data): IDAT stream error"),
    r("PNG truncated", {"m.yaml": yaml(image="c.png"),
                        "c.png": png(3, 2, 0, 8, zlib.compress(b"\0" * 8))[:40]},
      "taut: c.png: bad PNG image (chunks): the file is truncated"),
    r("PBM (P1) image", {"m.yaml": yaml(image="p.pbm"), "p.pbm": b"P1\n3 2\n0 0 0 0 0 0\n"},
      "taut: p.pbm:1: unsupported Netpbm variant P1 (expected PGM P2/P5 or PPM P3/P6)"),
    r("image with no pixels", {"m.yaml": yaml(image="z.pgm"), "z.pgm": b"P5\n0 5\n255\n"},
      "taut: z.pgm:3: image has no pixels (0 x 5)"),
    r("PGM maximum value 0", {"m.yaml": yaml(image="z.pgm"), "z.pgm": b"P5\n3 2\n0\n" + bytes(6)},
      "taut: z.pgm:3: maximum value must be 1..65535, got 0"),
    r("pixel above the maximum value", {"m.yaml": yaml(image="v.pgm"),
                                        "v.pgm": b"P2\n3 2\n255\n0 0 0 0 300 0\n"},
      "taut: v.pgm:4: pixel value 300 exceeds the maximum value 255"),
    r("`--frame world` point outside the map", {"m.yaml": yaml()},
      "taut: m.yaml: --start 5,5 m is outside the map: it would be cell 100,-99 of a 3x2 map",
      ["paths", "m.yaml", "--frame", "world", "--start", "5,5", "--goal", "0.1,0.05"]),
    r("`--frame world` point on a blocked cell", {"m.yaml": yaml()},
      "taut: m.yaml: --start 0.01,0.09 m lies in cell 0,0, a blocked cell",
      ["paths", "m.yaml", "--frame", "world", "--start", "0.01,0.09", "--goal", "0.1,0.05"]),
    r("`--frame world` with a MovingAI map", B,
      "taut: --frame world needs a map with a world frame (a ROS map_server .yaml); block.map is "
      "a movingai map", ["paths", "block.map", "--frame", "world", "--start", "1,1", "--goal",
                         "2,2"], code=2),
    r("`--frame world` malformed point", {"m.yaml": yaml()},
      "taut: --start: expected X,Y in metres, found 'nan,0'",
      ["paths", "m.yaml", "--frame", "world", "--start", "nan,0", "--goal", "0.1,0.05"], code=2),
    r("`--avoid` in metres malformed", {"m.yaml": yaml()},
      "taut: --avoid: expected X0,Y0,X1,Y1 in metres (--frame world), found '0,0,1'",
      ["paths", "m.yaml", "--frame", "world", "--start", "0.1,0.05", "--goal", "0.1,0.05",
       "--avoid", "0,0,1"], code=2),
    r("`--avoid` in metres without an inside", {"m.yaml": yaml()},
      "taut: --avoid 0,0,0,1: in metres X0 must be below X1 and Y0 below Y1 (a rectangle with an "
      "inside)", ["paths", "m.yaml", "--frame", "world", "--start", "0.1,0.05", "--goal",
                  "0.1,0.05", "--avoid", "0,0,0,1"], code=2),
    r("`--avoid` in metres with a MovingAI map", B,
      "taut: --frame world needs a map with a world frame (a ROS map_server .yaml); block.map is "
      "a movingai map", ["paths", "block.map", "--frame", "world", "--start", "1,1", "--goal",
                         "2,2", "--avoid", "0,0,1,1"], code=2),

    # ---- the query: cells ----
    C("Query", "start outside the map", B, Q[:3] + ["7,2"] + Q[4:], 3,
      "taut: block.map: --start 7,2 is outside the 7x5 map"),
    C("Query", "goal outside the map", B, Q[:5] + ["6,5"], 3,
      "taut: block.map: --goal 6,5 is outside the 7x5 map"),
    C("Query", "start on a blocked cell", B, Q[:3] + ["2,2"] + Q[4:], 3,
      "taut: block.map: --start 2,2 is a blocked cell"),
    C("Query", "goal on a blocked cell", B, Q[:5] + ["3,2"], 3,
      "taut: block.map: --goal 3,2 is a blocked cell"),
    C("Query", "every cell blocked by `--inflate 1e9`", B, Q + ["--inflate", "1e9"], 3,
      "taut: block.map: --start 0,2 is a blocked cell"),
    C("Query", "goal in another free region (no path)", {"wall.map": WALL},
      ["paths", "wall.map", "--start", "0,0", "--goal", "4,0"], 1, ""),
    C("Query", "`--json` cannot be written", B, Q + ["--json", "no/dir/a.json"], 3,
      "taut: no/dir/a.json: cannot write file"),
    C("Query", "`--svg` cannot be written", B, Q + ["--svg", "no/dir/a.svg"], 3,
      "taut: no/dir/a.svg: cannot write file"),
    C("Query", "`--tsv` cannot be written", {"block.map": BLOCK, "s.scen": scen(
        [0, "block.map", 7, 5, 0, 2, 6, 2, 6])},
      ["paths", "block.map", "--scen", "s.scen", "--tsv", "no/dir/a.tsv"], 3,
      "taut: no/dir/a.tsv: cannot write file"),

    # ---- usage errors ----
    u("no command", [], "taut: A subcommand is required (see taut --help)"),
    u("unknown command", ["frobnicate"],
      "taut: unknown command 'frobnicate' (expected graph, paths, check, serve or replay; see taut --help)"),
    u("unknown option", Q + ["--bogus"],
      "taut: The following argument was not expected: --bogus (see taut --help)"),
    u("extra argument", ["graph", "block.map", "extra"],
      "taut: The following argument was not expected: extra (see taut --help)"),
    u("MAP missing", ["paths"], "taut: MAP is required (see taut --help)"),
    u("ANSWER missing", ["check", "block.map"], "taut: ANSWER is required (see taut --help)"),
    u("K zero", Q + ["-k", "0"], "taut: -k must be at least 1, found 0"),
    u("K negative", Q + ["-k", "-4"], "taut: -k must be at least 1, found -4"),
    u("K not a number", Q + ["-k", "many"], "taut: Could not convert: --k = many (see taut --help)"),
    u("K a fraction", Q + ["-k", "1.5"], "taut: Could not convert: --k = 1.5 (see taut --help)"),
    u("K beyond int", Q + ["-k", "99999999999"],
      "taut: Could not convert: --k = 99999999999 (see taut --help)"),
    u("K without a value", Q + ["-k"], "taut: --k: 1 required K missing (see taut --help)"),
    u("time limit negative", Q + ["--time-limit", "-5"],
      "taut: --time-limit must be 0 (none) or a positive number of ms, found -5"),
    u("time limit NaN", Q + ["--time-limit", "nan"],
      "taut: --time-limit must be 0 (none) or a positive number of ms, found nan"),
    u("time limit not a number", Q + ["--time-limit", "soon"],
      "taut: Could not convert: --time-limit = soon (see taut --help)"),
    u("partial-path cap negative", Q + ["--max-partial", "-3"],
      "taut: --max-partial must be 0 (none) or a positive number of partial paths, found -3"),
    u("partial-path cap beyond any integer", Q + ["--max-partial", "99999999999999999999"],
      "taut: Could not convert: --max-partial = 99999999999999999999 (see taut --help)"),
    u("`--start` given twice", Q + ["--start", "1,2"], "taut: --start given 2 times: give it once"),
    u("`-k` given twice", Q + ["-k", "3", "-k", "4"], "taut: --k given 2 times: give it once"),
    u("graph budget negative", Q + ["--max-graph-mb", "-1"],
      "taut: --max-graph-mb: Value -1 not in range 0 to 16777216 (see taut --help)"),
    u("unknown search", Q + ["--search", "fast"],
      "taut: --search: fast not in {best,paper} (see taut --help)"),
    u("coordinate with `;`", ["paths", "block.map", "--start", "0;2", "--goal", "6,2"],
      "taut: --start: expected X,Y with whole numbers 0..32768 (column,row), found '0;2'"),
    u("coordinate with one number", ["paths", "block.map", "--start", "0,2", "--goal", "6"],
      "taut: --goal: expected X,Y with whole numbers 0..32768 (column,row), found '6'"),
    u("coordinate negative", ["paths", "block.map", "--start", "-1,2", "--goal", "6,2"],
      "taut: --start: expected X,Y with whole numbers 0..32768 (column,row), found '-1,2'"),
    u("coordinate with 3 numbers", ["paths", "block.map", "--start", "0,2,1", "--goal", "6,2"],
      "taut: --start: expected X,Y with whole numbers 0..32768 (column,row), found '0,2,1'"),
    u("coordinate in hex", ["paths", "block.map", "--start", "0x1,2", "--goal", "6,2"],
      "taut: --start: expected X,Y with whole numbers 0..32768 (column,row), found '0x1,2'"),
    u("coordinate beyond the largest side", ["paths", "block.map", "--start", "40000,2", "--goal",
                                             "6,2"],
      "taut: --start: expected X,Y with whole numbers 0..32768 (column,row), found '40000,2'"),
    u("goal missing", ["paths", "block.map", "--start", "0,2"],
      "taut: --goal X,Y is required (or --scen FILE)"),
    u("threads negative", Q + ["--threads", "-1"],
      "taut: --threads: Value -1 not in range 0 to 1024 (see taut --help)"),
    u("threads absurd", Q + ["--threads", "4000000000"],
      "taut: --threads: Value 4000000000 not in range 0 to 1024 (see taut --help)"),
    u("inflation negative", Q + ["--inflate", "-1"], "taut: --inflate must be a radius >= 0, "
      "found -1"),
    u("unknown-cell policy unknown", Q + ["--unknown", "maybe"],
      "taut: --unknown: maybe not in {free,blocked} (see taut --help)"),
    u("`--first` without `--scen`", Q + ["--first", "-3"], "taut: --first needs --scen FILE"),
    u("`--svg-graph` without `--svg`", Q + ["--svg-graph"], "taut: --svg-graph needs --svg FILE"),
    u("`--scen` with `--start`", ["paths", "block.map", "--scen", "s.scen", "--start", "0,2"],
      "taut: --scen runs the scenario's problems: leave out --start and --goal"),
    u("`--scen` with `--json`", ["paths", "block.map", "--scen", "s.scen", "--json", "-"],
      "taut: --json and --svg answer one query: leave them out with --scen"),
    u("memory budget negative", Q + ["--max-memory", "-1"],
      "taut: --max-memory: Value -1 not in range 0 to 16777216 (see taut --help)"),
    u("memory budget not a whole number", Q + ["--max-memory", "1.5"],
      "taut: --max-memory: Value 1.5 not in range 0 to 16777216 (see taut --help)"),
    u("memory budget beyond its range", Q + ["--max-memory", "99999999999999999999"],
      "taut: --max-memory: Value 99999999999999999999 not in range 0 to 16777216 (see taut "
      "--help)"),
    u("server memory budget zero", ["serve", "block.map", "--max-memory", "0"],
      "taut: --max-memory: Value 0 not in range 1 to 16777216 (see taut --help)"),
    u("`--svg-crop` without `--svg`", Q + ["--svg-crop", "2"], "taut: --svg-crop needs --svg FILE"),
    u("`--svg-crop` negative", Q + ["--svg", "a.svg", "--svg-crop=-1"],
      "taut: --svg-crop must be a margin of 0 to 1e6 (cells, or metres with --frame world), "
      "found -1"),
    u("trajectory option without `--smooth`", Q + ["--clearance", "1"],
      "taut: --clearance needs --smooth"),
    u("trajectory clearance negative", Q + ["--smooth", "--clearance", "-1"],
      "taut: --smooth: trajectory clearance must be in [0, 1024] cells, found -1"),
    u("trajectory sample spacing zero", Q + ["--smooth", "--sample-spacing", "0"],
      "taut: --smooth: trajectory sample spacing must be in [1/1024, 16] cells, found 0"),
    u("trajectory acceleration without a speed", Q + ["--smooth", "--max-accel", "1"],
      "taut: --smooth: a trajectory maximum acceleration needs a maximum speed"),
    u("`--smooth` with `--scen`", ["paths", "block.map", "--scen", "s.scen", "--smooth"],
      "taut: --smooth answers one query: leave it out with --scen"),

    # ---- replay files ----
    rp("unknown command", "0 query 0,2 6,2\n1 blok 3,3\n",
       "taut: c.txt:2: unknown command 'blok' (expected block, free, block-rect, free-rect or "
       "query)"),
    rp("no time first", "block 3,3\n",
       "taut: c.txt:1: expected a time in seconds (>= 0) first, found 'block'"),
    rp("time going back", "2 block 3,3\n1 free 3,3\n",
       "taut: c.txt:2: time 1 is before the previous line's"),
    rp("cell outside the map", "0 block 7,0\n",
       "taut: c.txt:1: expected a column X from 0 to 6, found '7'"),
    rp("cell without a comma", "0 free 3\n", "taut: c.txt:1: expected a cell X,Y, found '3'"),
    rp("no cells", "0 block # nothing\n",
       "taut: c.txt:1: expected at least one cell X,Y after block"),
    rp("rectangle corners swapped", "0 block-rect 4,4 1,1\n",
       "taut: c.txt:1: the first corner must be the top-left one (X0 <= X1, Y0 <= Y1)"),
    rp("query without a goal", "0 query 0,2\n",
       "taut: c.txt:1: expected query START GOAL [K]: two cells X,Y and the paths wanted"),
    rp("K zero", "0 query 0,2 6,2 0\n", "taut: c.txt:1: expected K from 1 to 100000, found '0'"),
    C("Changes", "missing file", B, ["replay", "block.map", "none.txt"], 3,
      "taut: none.txt: cannot open file"),
]

GROUPS = ["Map", "Scenario", "Graph", "Answer", "Ros", "Query", "Usage", "Changes"]


def run(folder, *args):
    p = subprocess.run([TAUT, *map(str, args)], capture_output=True, cwd=folder, timeout=60)
    return p.returncode, p.stdout, p.stderr.decode("utf-8", "backslashreplace")


def prepare(folder):
    with open(os.path.join(folder, "good.map"), "w") as f:
        f.write(BLOCK)
    assert run(folder, "graph", "good.map", "-o", GOOD)[0] == 0


def write_files(folder, files):
    for name, content in files.items():
        path = os.path.join(folder, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        if content is FIFO:
            os.mkfifo(path)
            continue
        if callable(content):
            content = content(folder)
        size = None
        if isinstance(content, tuple):  # (first bytes, size): a sparse file
            content, size = content
        with open(path, "wb") as f:
            f.write(content.encode() if isinstance(content, str) else content)
            if size is not None:
                f.truncate(size)


class Base(unittest.TestCase):
    maxDiff = None

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="taut_errors_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def check_case(self, case):
        folder = tempfile.mkdtemp(dir=self.dir)
        prepare(folder)
        write_files(folder, case.files)
        code, out, err = run(folder, *case.args)
        label = "%s: %s: taut %s" % (case.group, case.what, " ".join(case.args)[:200])
        self.assertEqual(code, case.code, label + "\n" + err)
        self.assertEqual(err.rstrip("\n"), case.err, label)
        if case.err:
            self.assertTrue(err.endswith("\n") and err.count("\n") == 1, label + ": " + repr(err))


def add_group_tests():
    """One test class per group, one test method per case, named after the case."""
    for group in GROUPS:
        methods = {}
        for i, case in enumerate(c for c in CASES if c.group == group):
            name = "test_%02d_%s" % (i, "".join(ch if ch.isalnum() else "_" for ch in case.what))
            methods[name] = (lambda c: lambda self: self.check_case(c))(case)
        globals()[group] = type(group, (Base,), methods)


add_group_tests()


class Sweep(Base):
    """Truncations and single-byte corruptions of a graph file through the program, with and
    without --strict: refused with one line naming the file, or rebuilt with one warning line.
    Every byte of the header and every fifth of the body (test_graph_file.cpp tries every byte
    in-process; a process per byte is slow under the sanitizers)."""

    def test_truncations_and_corruptions(self):
        prepare(self.dir)
        write_files(self.dir, B)
        good = good_graph(self.dir)
        at = list(range(56)) + list(range(56, len(good), 5))
        variants = [good[:n] for n in at]
        variants += [good[:i] + bytes([good[i] ^ 0x5a]) + good[i + 1:] for i in at]
        for k, data in enumerate(variants):
            with open(os.path.join(self.dir, "c.tgraph"), "wb") as f:
                f.write(data)
            code, _, err = run(self.dir, *QG, "--strict")
            self.assertEqual(code, 3, err)
            self.assertTrue(err.startswith("taut: c.tgraph: ") and err.count("\n") == 1, err)
            if k % 4:
                continue  # the rebuild, on every fourth variant
            if not good.startswith(data[:8]):  # no graph file: refused, never overwritten
                code, _, err = run(self.dir, *QG)
                self.assertEqual(code, 3, err)
                self.assertTrue(err.endswith(": refusing to overwrite it\n"), err)
                self.assertEqual(open(os.path.join(self.dir, "c.tgraph"), "rb").read(), data)
                continue
            code, _, err = run(self.dir, *QG)
            self.assertEqual(code, 0, err)
            self.assertTrue(err.startswith("taut: warning: c.tgraph: ") and err.count("\n") == 1)
            self.assertTrue(err.endswith("; rebuilding the graph\n"), err)
            self.assertEqual(open(os.path.join(self.dir, "c.tgraph"), "rb").read(), good)

    def test_every_truncation_of_a_map(self):
        for n in range(len(BLOCK)):
            write_files(self.dir, {"m.map": BLOCK[:n]})
            code, _, err = run(self.dir, "graph", "m.map")
            if n >= len(BLOCK) - 1:  # only the final newline is missing
                self.assertEqual(code, 0, err)
                continue
            self.assertEqual(code, 3, "%d bytes: %s" % (n, err))
            self.assertTrue(err.startswith("taut: m.map") and err.count("\n") == 1, err)


class Docs(unittest.TestCase):
    def test_table_is_current(self):
        text = open(os.path.join(SRC, "docs", "errors.md"), encoding="utf-8").read()
        begin, end = "<!-- cases: begin -->\n", "<!-- cases: end -->"
        self.assertIn(begin, text)
        table = text[text.index(begin) + len(begin):text.index(end)]
        self.assertEqual(table, markdown(),
                         "docs/errors.md is out of date: regenerate its table with "
                         "tests/test_errors.py build/taut . --markdown")


def md(text):
    return text.replace("|", "\\|")


def code_span(text):
    # A message with a backtick in it would need a longer fence; none has one.
    return "`" + md(text) + "`" if text else "(none)"


def markdown():
    rows = []
    for group in GROUPS:
        rows.append("\n### %s\n\n| # | input | command | exit | stderr | test |\n"
                    "|---|---|---|---:|---|---|" % {
                        "Map": "MovingAI maps", "Scenario": "Scenarios (`--scen`)",
                        "Graph": "Graph cache files (`--graph`, `-o`)",
                        "Answer": "Answers (`taut check`)", "Ros": "ROS map_server maps",
                        "Query": "Query cells and output files", "Usage": "Usage errors",
                        "Changes": "Replay files (`taut replay`)"}[group])
        for i, case in enumerate(c for c in CASES if c.group == group):
            args = " ".join(a if len(a) < 40 else a[:20] + "..." for a in case.args)
            rows.append("| %s%d | %s | `taut %s` | %d | %s | `%s.test_%02d_*` |" % (
                group[0], i, md(case.what), md(args), case.code, code_span(case.err), group, i))
    return "\n".join(rows).lstrip("\n") + "\n"


def main():
    global TAUT, SRC
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    TAUT, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    if sys.argv[3:] == ["--markdown"]:
        sys.stdout.write(markdown())
        return
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=1)


if __name__ == "__main__":
    main()
