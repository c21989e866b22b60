#!/usr/bin/env python3
"""A CAD-like part for scripts/bench_curved_vs_linear: a 1 x 1 plate THICKNESS thick with HOLES
through-holes of radius RADIUS on a circle of radius 0.3 (a flange's bolt holes), made with Gmsh's
OpenCASCADE kernel and written as a closed OFF surface. Thin walls, short closed creases and handles
smaller than the elements at 1000 vertices: the class of part (CGAL's turbine, couplingdown) where
the curved mesh beats the linear one least. Run with /usr/bin/python3 (python3-gmsh).
Usage: plate_with_holes.py OUT.off [HOLES=6] [RADIUS=0.012] [THICKNESS=0.04]
(plate_with_holes.py plate6.off: 15 891 vertices, 31 802 faces, genus 6; codt at 1000 vertices
0.814 %, 3 of its 6 holes lost, against CGAL Mesh_3's linear 1.582 %, every hole lost: 1.94x. The
same surface through an STL, its coordinates rounded to floats, gave 0.569 % with every hole kept:
whether a refinement catches a hole this small is that sensitive.)"""
import math
import sys

import gmsh

out = sys.argv[1]
holes = int(sys.argv[2]) if len(sys.argv) > 2 else 6
radius = float(sys.argv[3]) if len(sys.argv) > 3 else 0.012
thickness = float(sys.argv[4]) if len(sys.argv) > 4 else 0.04

gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
occ = gmsh.model.occ
plate = occ.addBox(-0.5, -0.5, 0, 1, 1, thickness)
tools = [(3, occ.addCylinder(0.3 * math.cos(2 * math.pi * k / holes), 0.3 * math.sin(2 * math.pi * k / holes), -0.1, 0, 0,
                             thickness + 0.2, radius)) for k in range(holes)]
occ.cut([(3, plate)], tools)
occ.synchronize()
gmsh.option.setNumber("Mesh.MeshSizeMax", 0.06)
gmsh.option.setNumber("Mesh.MeshSizeMin", 0.002)
gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 12)
gmsh.model.mesh.generate(2)
# One closed surface: the nodes of every surface's triangles, numbered once.
tags, coords, _ = gmsh.model.mesh.getNodes()
index = {int(t): i for i, t in enumerate(tags)}
_, triangles = gmsh.model.mesh.getElementsByType(2)
gmsh.finalize()
with open(out, "w") as f:
    f.write(f"OFF\n{len(tags)} {len(triangles) // 3} 0\n")
    for i in range(len(tags)):
        f.write("%.17g %.17g %.17g\n" % tuple(coords[3 * i:3 * i + 3]))
    for t in range(0, len(triangles), 3):
        f.write("3 %d %d %d\n" % tuple(index[int(v)] for v in triangles[t:t + 3]))
