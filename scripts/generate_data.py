#!/usr/bin/env python3
"""Writes the project's own small reference shapes into data/ (committed; rerun to regenerate):

  torus.off       closed triangulated torus, R = 1, r = 0.35, 64 × 32 quads split in two
  two_loops.xy    2D annulus: a 96-gon of radius 1 with a 48-gon hole of radius 0.4 (R2 boundary file)
  blob.xy         a 2D blob: the closed curve r(t) = 1 + 0.25 cos 3t + 0.1 sin 5t, 200 vertices
"""
import math
import os

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")


def torus(path, R=1.0, r=0.35, nu=64, nv=32):
    verts, faces = [], []
    for i in range(nu):
        u = 2 * math.pi * i / nu
        for j in range(nv):
            v = 2 * math.pi * j / nv
            verts.append(((R + r * math.cos(v)) * math.cos(u), (R + r * math.cos(v)) * math.sin(u), r * math.sin(v)))
    idx = lambda i, j: (i % nu) * nv + (j % nv)
    for i in range(nu):
        for j in range(nv):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            faces += [(a, b, c), (a, c, d)]
    with open(path, "w") as f:
        f.write("OFF\n# torus R = %g, r = %g (scripts/generate_data.py)\n%d %d 0\n" % (R, r, len(verts), len(faces)))
        for p in verts:
            f.write("%.17g %.17g %.17g\n" % p)
        for t in faces:
            f.write("3 %d %d %d\n" % t)


def loop(radius_of, n):
    return [(radius_of(2 * math.pi * k / n) * math.cos(2 * math.pi * k / n),
             radius_of(2 * math.pi * k / n) * math.sin(2 * math.pi * k / n)) for k in range(n)]


def write_loops(path, comment, loops):
    with open(path, "w") as f:
        f.write("# %s (scripts/generate_data.py)\n" % comment)
        for k, pts in enumerate(loops):
            if k:
                f.write("\n")
            for x, y in pts:
                f.write("%.17g %.17g\n" % (x, y))


def main():
    os.makedirs(HERE, exist_ok=True)
    torus(os.path.join(HERE, "torus.off"))
    write_loops(os.path.join(HERE, "two_loops.xy"), "annulus: outer radius 1, hole radius 0.4",
                [loop(lambda t: 1.0, 96), loop(lambda t: 0.4, 48)])
    write_loops(os.path.join(HERE, "blob.xy"), "blob r(t) = 1 + 0.25 cos 3t + 0.1 sin 5t",
                [loop(lambda t: 1 + 0.25 * math.cos(3 * t) + 0.1 * math.sin(5 * t), 200)])


if __name__ == "__main__":
    main()
