#!/usr/bin/env python3
"""Writes one broken input per case of the bad-input tests into the folder given as argument."""
import os
import random
import struct
import sys

out = sys.argv[1]
os.makedirs(out, exist_ok=True)


def write(name, text, mode="w"):
    with open(os.path.join(out, name), mode) as f:
        f.write(text)


def off(vertices, faces):
    lines = ["OFF", "%d %d 0" % (len(vertices), len(faces))]
    lines += ["%s %s %s" % v for v in vertices]
    lines += ["%d %s" % (len(f), " ".join(map(str, f))) for f in faces]
    return "\n".join(lines) + "\n"


TET_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TET_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def binary_stl(triangles, announced=None):
    data = b"codt test".ljust(80, b" ") + struct.pack("<I", len(triangles) if announced is None else announced)
    for t in triangles:
        data += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *p) for p in t) + b"\0\0"
    return data


write("unknown.xyz", "1 2 3\n")
write("empty.off", "")
tri = [TET_V[i] for i in TET_F[0]]
write("truncated.stl", binary_stl([tri, tri], announced=10), "wb")
random.seed(1)
write("garbage.off", bytes(random.randrange(256) for _ in range(4096)), "wb")
write("nan.off", off([("nan", 0, 0)] + TET_V[1:], TET_F))
write("inf.stl", binary_stl([[(float("inf"), 0, 0), (1, 0, 0), (0, 1, 0)]] * 4), "wb")
write("missing_vertex.off", off(TET_V, TET_F[:3] + [(1, 2, 7)]))
write("open.off", off(TET_V, TET_F[:3]))
shifted = [(x + 0.3, y + 0.3, z + 0.3) for x, y, z in TET_V]
write("self_intersecting.off", off(TET_V + shifted, TET_F + [tuple(i + 4 for i in f) for f in TET_F]))
# Two tetrahedra sharing the edge (0, 1): four faces around it.
second = [(0, 0, 0), (1, 0, 0), (0, -1, 0), (0, 0, -1)]
write("nonmanifold.off", off(TET_V + second[2:], TET_F + [(0, 4, 1), (0, 1, 5), (0, 5, 4), (1, 4, 5)]))
# Two tetrahedra touching at a vertex (the second is the first mirrored through it).
write("nonmanifold_vertex.off", off(TET_V + [(-1, 0, 0), (0, -1, 0), (0, 0, -1)], TET_F + [(0, 5, 4), (0, 4, 6), (0, 6, 5), (4, 5, 6)]))
write("flat.off", off([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0.3, 0.3, 0)], TET_F))
write("degenerate.off", off(TET_V, TET_F[:3] + [(1, 2, 2)]))
write("crossing.xy", "0 0\n1 1\n1 0\n0 1\n")
# A 2 x 2 x 2e-6 sheet: a million times thinner than the elements any budget here gives.
sheet = [(2 * x, 2 * y, 2e-6 * z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
write("sheet.off", off(sheet, [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]))
