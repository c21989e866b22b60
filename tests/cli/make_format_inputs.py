#!/usr/bin/env python3
"""Writes data/torus.off in every surface format codt reads, plus multi-component surfaces, into the
folder given as second argument (first: the data/ folder), and two cubes as CGAL's data set has them."""
import os
import struct
import sys

data, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)

with open(os.path.join(data, "torus.off")) as f:
    words = [w for line in f if not line.startswith("#") for w in line.split()]
nv, nf = int(words[1]), int(words[2])
vals = words[4:]
V = [tuple(float(v) for v in vals[3 * i:3 * i + 3]) for i in range(nv)]
rest = vals[3 * nv:]
F = [tuple(int(v) for v in rest[4 * i + 1:4 * i + 4]) for i in range(nf)]

with open(os.path.join(out, "torus_binary.stl"), "wb") as f:
    f.write(b"binary torus".ljust(80, b" ") + struct.pack("<I", len(F)))
    for t in F:
        f.write(struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *V[i]) for i in t) + b"\0\0")
with open(os.path.join(out, "torus_ascii.stl"), "w") as f:
    f.write("solid torus\n")
    for t in F:
        f.write(" facet normal 0 0 0\n  outer loop\n")
        for i in t:
            f.write("   vertex %.17g %.17g %.17g\n" % V[i])
        f.write("  endloop\n endfacet\n")
    f.write("endsolid torus\n")
with open(os.path.join(out, "torus.obj"), "w") as f:
    f.writelines("v %.17g %.17g %.17g\n" % v for v in V)
    f.writelines("f %d %d %d\n" % tuple(i + 1 for i in t) for t in F)
with open(os.path.join(out, "torus.ply"), "w") as f:
    f.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty double x\nproperty double y\nproperty double z\n"
            "element face %d\nproperty list uchar int vertex_indices\nend_header\n" % (len(V), len(F)))
    f.writelines("%.17g %.17g %.17g\n" % v for v in V)
    f.writelines("3 %d %d %d\n" % t for t in F)


def cube(lo, hi, offset):
    corners = [(x, y, z) for z in (lo, hi) for y in (lo, hi) for x in (lo, hi)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    return corners, [(a + offset, b + offset, c + offset, d + offset) for a, b, c, d in quads]


def write_off(name, parts):
    verts, faces = [], []
    for lo, hi in parts:
        c, q = cube(lo, hi, len(verts))
        verts += c
        faces += q
    with open(os.path.join(out, name), "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(verts), len(faces)))
        f.writelines("%g %g %g\n" % v for v in verts)
        f.writelines("4 %d %d %d %d\n" % q for q in faces)  # quads, oriented at random: codt reorients


write_off("cube_with_cavity.off", [(0, 1), (0.25, 0.75)])  # volume 1 - 0.125
write_off("two_cubes.off", [(0, 1), (2, 3)])                # volume 2, two components

# CGAL's prim.off: a cube of quads (its top as two triangles) and 3 vertices no face names; the cube of
# its quads (the top one too) with every face turned inward.
prim_vertices = [(-1, -1, 1), (-1, 1, 1), (1, 1, 1), (1, -1, 1), (-1, -1, -1), (-1, 1, -1), (1, 1, -1), (1, -1, -1)]
prim_quads = [(0, 1, 5, 4), (6, 5, 1, 2), (3, 7, 6, 2), (4, 7, 3, 0), (4, 5, 6, 7)]
for name, spare, faces in (("cube_spare_vertices.off", [(2, 2, 2), (3, 2, 2), (3, 3, 3)], [(3, 2, 1), (3, 1, 0)] + prim_quads),
                           ("cube_inside_out.off", [], [tuple(reversed(f)) for f in [(3, 2, 1, 0)] + prim_quads])):
    with open(os.path.join(out, name), "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(prim_vertices) + len(spare), len(faces)))
        f.writelines("%g %g %g\n" % v for v in prim_vertices + spare)
        f.writelines("%d %s\n" % (len(q), " ".join(map(str, q))) for q in faces)
