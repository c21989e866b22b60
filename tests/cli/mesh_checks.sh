#!/usr/bin/env bash
# End-to-end checks of `codt mesh`, each in an empty temporary folder.
# Usage: mesh_checks.sh CHECK CODT [ARGS...]
#   determinism CODT            same seed: byte-identical .msh/.vtu across reruns and 1 vs 2 threads
#   interrupt CODT              SIGINT mid-run: exit status 130 and no output file
#   readers CODT                Gmsh's and VTK's own readers load the default run's order-3 outputs, with the report's counts
#   curved_readers CODT         orders 2-5, 2D and 3D: Gmsh's nodes equal VTK's Bézier (and Lagrange) cells at Gmsh's reference nodes
#   curved_blob CODT CONFIG     2D blob at orders 1 and 3: Hausdorff factor >= 8
#   report_gmsh CODT            codt report on a damaged Gmsh order-3 mesh agrees with Gmsh's minJ/maxJ sign per element
#   special_outputs CODT        a named pipe is written into, not replaced; a link to a file stays a link
#   feature_return CODT         one run of a faceted cylinder: its rim vertices go back onto the rims at the end (boundary.return_to_features)
#   warnings CODT               a lost part and a vertex count far from the budget are warned of (-q prints them), a good run warns of nothing
#   config CODT CONFIG [INPUT...] [-- PYTHON-ASSERTION]  the schedule runs as is; optional assertion on the report r;
#                               a curved mesh must also be valid for Gmsh (minJ > 0 on every element)
set -u
check=$1 codt=$2
shift 2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
sphere=(--implicit "x^2+y^2+z^2-1" --box -1.2,-1.2,-1.2,1.2,1.2,1.2)
case "$check" in
  determinism)
    for run in a:1 b:1 c:2; do
      "$codt" mesh "${sphere[@]}" --vertices 150 -q --threads "${run#*:}" -o "${run%%:*}.msh" --vtu "${run%%:*}.vtu" --report "${run%%:*}.json" \
        || fail "run ${run} exited $?"
    done
    cmp a.msh b.msh && cmp a.msh c.msh && cmp a.vtu c.vtu || fail "outputs differ"
    ;;
  interrupt)
    "$codt" mesh "${sphere[@]}" --vertices 2000 --set stages.0.max_rounds=100000 --set stages.0.move_tolerance=0 -q &
    pid=$!
    sleep 3
    kill -INT "$pid"
    wait "$pid"
    rc=$?
    [ "$rc" -eq 130 ] || fail "exit status $rc after SIGINT, expected 130"
    left=$(ls -A)
    [ -z "$left" ] || fail "files left behind: $left"
    ;;
  readers)
    "$codt" mesh "${sphere[@]}" --vertices 150 -q || fail "codt mesh exited $?"
    /usr/bin/python3 - <<'PY' || fail "a reader disagrees"
import json, gmsh, vtk
r = json.load(open("out.json"))
gmsh.initialize(); gmsh.option.setNumber("General.Verbosity", 0); gmsh.open("out.msh")
order = r["order"]  # the default schedule: orders 1 then 3
assert order == 3, order
types, tags, _ = gmsh.model.mesh.getElements(3)
assert list(types) == [29] and len(tags[0]) == r["elements"], (types, len(tags[0]), r["elements"])
ftypes, ftags, _ = gmsh.model.mesh.getElements(2)
assert list(ftypes) == [21] and len(ftags[0]) == r["boundary_faces"]
assert sorted(gmsh.model.getPhysicalGroups()) == [(2, 2), (3, 1)] and gmsh.model.getPhysicalName(3, 1) == "domain"
nodes = len(gmsh.model.mesh.getNodes()[0])
gmsh.finalize()
reader = vtk.vtkXMLUnstructuredGridReader(); reader.SetFileName("out.vtu"); reader.Update()
g = reader.GetOutput()
assert g.GetNumberOfCells() == r["elements"] and g.GetNumberOfPoints() == nodes > r["vertices"]
assert g.GetCellType(0) == 78 and g.GetCellData().GetArray("scaled_jacobian") and g.GetPointData().GetArray("boundary")
print("ok: gmsh and vtk read", r["elements"], "order-3 tetrahedra with", nodes, "nodes")
PY
    ;;
  curved_readers)
    # Orders 2-5 in 2D and 3D: Gmsh's nodes (the map at its own reference nodes) and VTK's Bézier
    # cells evaluated at those reference nodes must agree, through both real readers.
    for dim in 2 3; do
      if [ "$dim" = 3 ]; then input=("${sphere[@]}"); vertices=120; else input=(--implicit "x^2+0.5*y^2-1" --box -1.2,-1.6,1.2,1.6); vertices=60; fi
      for order in 2 3 4 5; do  # short stages (1, then up by 2): the files, not the optimum, are tested
        stages='{"order": 1, "max_rounds": 2, "ramp_rounds": 1}'
        for o in 3 5; do [ $o -le $order ] && stages="$stages, {\"order\": $o, \"max_rounds\": 1, \"ramp_rounds\": 1, \"iterations_per_round\": 4}"; done
        [ $((order % 2)) = 0 ] && stages="$stages, {\"order\": $order, \"max_rounds\": 1, \"ramp_rounds\": 1, \"iterations_per_round\": 4}"
        echo "{\"vertices\": $vertices, \"stages\": [$stages]}" > "s$dim$order.json"
        "$codt" mesh "${input[@]}" -s "s$dim$order.json" -q --set optimizer.perturb_below_deg=0 \
          -o "m$dim$order.msh" --vtu "m$dim$order.vtu" --report "m$dim$order.json" --svg "m$dim$order.svg" || fail "codt mesh ${dim}D order $order exited $?"
        "$codt" mesh "${input[@]}" -s "s$dim$order.json" -q --set optimizer.perturb_below_deg=0 --vtu-lagrange \
          --vtu "m$dim${order}_lagrange.vtu" || fail "codt mesh ${dim}D order $order --vtu-lagrange exited $?"
      done
    done
    /usr/bin/python3 - <<'PY' || fail "the readers disagree"
import json, gmsh, vtk
gmsh.initialize(); gmsh.option.setNumber("General.Verbosity", 0)
types = {2: {2: 9, 3: 21, 4: 23, 5: 25}, 3: {2: 11, 3: 29, 4: 30, 5: 31}}
for dim in (2, 3):
    for order in (2, 3, 4, 5):
        name = f"m{dim}{order}"
        r = json.load(open(name + ".json"))
        assert r["order"] == order and r["jacobian"]["certified_valid"], (name, r["order"], r["jacobian"])
        gmsh.open(name + ".msh")
        etypes, etags, enodes = gmsh.model.mesh.getElements(dim)
        assert list(etypes) == [types[dim][order]] and len(etags[0]) == r["elements"], (name, etypes)
        _, _, _, nper, local, _ = gmsh.model.mesh.getElementProperties(etypes[0])
        tags, coords, _ = gmsh.model.mesh.getNodes()
        where = {int(t): k for k, t in enumerate(tags)}
        scale = max(abs(c) for c in coords)
        for vtu, cell_type in ((name + ".vtu", 78 if dim == 3 else 76), (name + "_lagrange.vtu", 71 if dim == 3 else 69)):
            reader = vtk.vtkXMLUnstructuredGridReader(); reader.SetFileName(vtu); reader.Update()
            grid = reader.GetOutput()
            assert grid.GetNumberOfCells() == r["elements"] and grid.GetCellType(0) == cell_type, (vtu, grid.GetCellType(0))
            worst = 0.0
            for e in range(len(etags[0])):
                cell = grid.GetCell(e)
                for k in range(nper):
                    p = [local[dim * k + j] if j < dim else 0.0 for j in range(3)]
                    x, w, sub = [0.0] * 3, [0.0] * cell.GetNumberOfPoints(), vtk.reference(0)
                    cell.EvaluateLocation(sub, p, x, w)
                    n = where[int(enodes[0][e * nper + k])]
                    worst = max(worst, max(abs(x[j] - coords[3 * n + j]) for j in range(3)) / scale)
            assert worst <= 1e-12, (vtu, worst)
            print(f"{dim}D order {order}: {len(etags[0])} elements, Gmsh nodes = VTK cells {cell_type} within {worst:.1e}")
gmsh.finalize()
PY
    ;;
  curved_blob)
    # The 2D implicit blob at 110 vertices: order 3 fits its boundary at least 8 times closer than order 1.
    blob=(--implicit "sqrt(x^2+y^2)-(1+0.25*cos(3*atan2(y,x))+0.1*sin(5*atan2(y,x)))" --box -1.5,-1.5,1.5,1.5)
    for order in 1 3; do
      "$codt" mesh "${blob[@]}" -s "$1" --order $order -q --report "blob$order.json" || fail "order $order exited $?"
    done
    /usr/bin/python3 - <<'PY' || fail "the order-3 fit is not 8 times closer"
import json
h = {o: json.load(open(f"blob{o}.json"))["hausdorff"]["two_sided_pct"] for o in (1, 3)}
r3 = json.load(open("blob3.json"))
assert r3["order"] == 3 and r3["jacobian"]["certified_valid"], r3["jacobian"]
print(f"Hausdorff order 1 {h[1]:.4f}%, order 3 {h[3]:.4f}%: factor {h[1] / h[3]:.1f}")
assert h[1] / h[3] >= 8
PY
    ;;
  corner_fitting)
    # A 2D L-shape at 200 vertices, order 3: with boundary.feature_fitting its six corners are mesh
    # vertices (0.0048 % without: the vertices next to them are pulled by the faces alone).
    printf "0 0\n1 0\n1 0.6\n0.5 0.6\n0.5 1\n0 1\n" > lshape.xy
    for fitting in false true; do
      "$codt" mesh lshape.xy --vertices 200 --order 3 --set boundary.feature_fitting=$fitting -q -o "l_$fitting.msh" --vtu "" --svg "" \
        --report "l_$fitting.json" || fail "feature_fitting=$fitting exited $?"
    done
    /usr/bin/python3 - <<'PY' || fail "the corners are not fitted"
import json
h = {f: json.load(open(f"l_{f}.json"))["hausdorff"]["two_sided_pct"] for f in ("false", "true")}
r = json.load(open("l_true.json"))
assert r["jacobian"]["certified_valid"], r["jacobian"]
print(f"L-shape Hausdorff {h['false']:.2e}% without the corner force, {h['true']:.2e}% with it")
assert h["true"] < 1e-8 and h["false"] > 1e-4
PY
    ;;
  feature_return)
    # A cylinder of 48 facets around, radius 0.5, height 0.6, at 300 vertices, order 3, one run: the
    # vertices Mesh_3 put on its two protected rims drift off them in the geometry updates; at the end
    # they go back where that leaves no tetrahedron flatter than 10 degrees, and the rims fit closer
    # (26 of them: crease Hausdorff 0.1010 -> 0.0969 %, Hausdorff 0.1002 -> 0.0961 %).
    /usr/bin/python3 - <<'PY' || fail "could not write the cylinder"
import math
n, r, h = 48, 0.5, 0.6
rim = [(r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n)) for k in range(n)]
points = [(x, y, z) for z in (0, h) for x, y in rim] + [(0, 0, 0), (0, 0, h)]
faces = []
for a in range(n):
    b = (a + 1) % n
    faces += [(a, n + b, b), (a, n + a, n + b), (2 * n, b, a), (2 * n + 1, n + a, n + b)]
with open("cylinder.off", "w") as f:
    f.write(f"OFF\n{len(points)} {len(faces)} 0\n" + "".join("%.17g %.17g %.17g\n" % p for p in points) + "".join("3 %d %d %d\n" % t for t in faces))
PY
    for back in false true; do
      "$codt" mesh cylinder.off --vertices 300 --order 3 --threads 1 --set boundary.adapt=false --set boundary.return_to_features=$back -q \
        -o "c_$back.msh" --vtu "" --svg "" --report "c_$back.json" || fail "return_to_features=$back exited $?"
    done
    /usr/bin/python3 - <<'PY' || fail "the rim vertices did not go back"
import json
r = {b: json.load(open(f"c_{b}.json")) for b in ("false", "true")}
back = {b: r[b]["sliver_flips"]["returned_to_features"] for b in r}
h = {b: r[b]["hausdorff"]["two_sided_pct"] for b in r}
crease = {b: r[b]["features"]["crease_hausdorff_pct"] for b in r}
print(f"returned {back['true']} vertices: Hausdorff {h['false']:.4f} -> {h['true']:.4f} %, rims {crease['false']:.4f} -> {crease['true']:.4f} %")
assert r["true"]["initial_mesh"]["protected_creases"] == 2, r["true"]["initial_mesh"]
assert back["false"] == 0 and back["true"] >= 10, back
assert crease["true"] < crease["false"] and h["true"] <= h["false"], (crease, h)
assert r["true"]["jacobian"]["certified_valid"] and r["true"]["quality"]["min_dihedral_deg"] >= 10, r["true"]["quality"]
PY
    ;;
  special_outputs)
    # A named pipe is written into, not replaced (as /dev/null or /dev/stdout would be by a rename), and
    # a link to a file stays a link, the file it names replaced.
    quick=("${sphere[@]}" --vertices 60 --order 1 --set stages.0.max_rounds=4 -q)
    mkfifo pipe.json && echo old > kept.msh && ln -s kept.msh link.msh
    timeout 120 cat pipe.json > piped.json &
    reader=$!
    "$codt" mesh "${quick[@]}" -o link.msh --report pipe.json || fail "codt mesh exited $?"
    wait "$reader"
    [ -p pipe.json ] || fail "the named pipe was replaced"
    /usr/bin/python3 -c "import json; assert json.load(open('piped.json'))['vertices'] > 0" || fail "the report did not come through the pipe"
    [ -L link.msh ] || fail "the link was replaced"
    grep -q "^\$MeshFormat" kept.msh || fail "the linked file does not hold the mesh"
    ;;
  warnings)
    quick=(--order 1 --set stages.0.max_rounds=8 -q -o m.msh --report r.json)
    # A sphere of radius 0.05 beside one of 0.5, at 100 vertices: the small one is not in the mesh.
    out=$("$codt" mesh --implicit "min((x-0.5)^2+y^2+z^2-0.25, (x+0.9)^2+y^2+z^2-0.0025)" --box -1.2,-0.8,-0.8,1.2,0.8,0.8 \
      --vertices 100 "${quick[@]}") || fail "two spheres: exit $?"
    grep -q "^codt: warning: the mesh boundary's topology (1 components, Euler characteristic 2) is not the domain's (2, 4)" <<< "$out" \
      || fail "two spheres: no warning of the lost one: $out"
    # Mesh_3 puts 30 vertices on the unit sphere asked for 8.
    out=$("$codt" mesh "${sphere[@]}" --vertices 8 "${quick[@]}") || fail "8 vertices: exit $?"
    grep -q "^codt: warning: [0-9]* vertices, [0-9]* % over the budget of 8$" <<< "$out" || fail "8 vertices: no warning of the count: $out"
    out=$("$codt" mesh "${sphere[@]}" --vertices 150 "${quick[@]}") || fail "150 vertices: exit $?"
    [ -z "$out" ] || fail "150 vertices on the sphere: warned of $out"
    ;;
  report_manifold)
    # Three straight tetrahedra: two share only the edge 1-2, the third only the vertex 3 with the first.
    # The report counts that edge (on four boundary faces) and that vertex (two fans), the warning too.
    printf '%s\n' '$MeshFormat' '4.1 0 8' '$EndMeshFormat' '$Entities' '0 0 0 1' '1 -1 -1 -1 3 3 3 0 0' '$EndEntities' \
      '$Nodes' '1 9 1 9' '3 1 0 9' 1 2 3 4 5 6 7 8 9 '0 0 0' '0 0 1' '1 0 0' '0 1 0' '-1 0 0' '0 -1 0' '2 0 0' '2 1 0' '2 0 1' \
      '$EndNodes' '$Elements' '1 3 1 3' '3 1 4 3' '1 1 2 3 4' '2 1 2 5 6' '3 3 7 8 9' '$EndElements' > pinched.msh
    "$codt" report pinched.msh --json > report.json || fail "codt report on the pinched mesh: exit $?"
    /usr/bin/python3 -c "
import json; t = json.load(open('report.json'))['boundary_topology']
assert (t['non_manifold_edges'], t['non_manifold_vertices']) == (1, 1), t
print('pinched mesh:', t)" || fail "the report does not count the pinched edge and vertex"
    ;;
  report_gmsh)
    # codt report on a Gmsh order-3 sphere, some of whose high-order nodes are pushed to fold elements:
    # its certificate agrees on every element with the sign of Gmsh's own minJ/maxJ (AnalyseMeshQuality).
    /usr/bin/python3 - <<'PY' || fail "could not make the Gmsh mesh"
import gmsh, random
gmsh.initialize(); gmsh.option.setNumber("General.Verbosity", 0)
gmsh.model.occ.addSphere(0, 0, 0, 1); gmsh.model.occ.synchronize()
gmsh.option.setNumber("Mesh.MeshSizeMax", 0.4)
gmsh.model.mesh.generate(3); gmsh.model.mesh.setOrder(3)
types, tags, nodes = gmsh.model.mesh.getElements(3)
random.seed(3)
for tet in random.sample(range(len(tags[0])), 25):  # an edge node of 25 tetrahedra, moved by up to 0.3
    n = int(nodes[0][tet * 20 + 4])
    x = gmsh.model.mesh.getNode(n)[0]
    gmsh.model.mesh.setNode(n, [c + random.uniform(-0.3, 0.3) for c in x], [])
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.write("gmsh3.msh")
gmsh.plugin.setNumber("AnalyseMeshQuality", "JacobianDeterminant", 1)
gmsh.plugin.setNumber("AnalyseMeshQuality", "CreateView", 1)
gmsh.plugin.run("AnalyseMeshQuality")
_, elements, data, _, _ = gmsh.view.getModelData(gmsh.view.getTags()[0], 0)
index = {int(t): k for k, t in enumerate(tags[0])}
with open("gmsh_signs.txt", "w") as f:
    for t, d in sorted(zip(elements, data), key=lambda p: index[int(p[0])]):
        f.write(f"{index[int(t)]} {d[0]}\n")
gmsh.finalize()
PY
    "$codt" report gmsh3.msh --json --implicit "x^2+y^2+z^2-1" --box -1.2,-1.2,-1.2,1.2,1.2,1.2 > report.json
    rc=$?
    /usr/bin/python3 - "$rc" <<'PY' || fail "codt report and Gmsh disagree"
import json, sys
r = json.load(open("report.json"))
gmsh = {int(e): float(v) for e, v in (line.split() for line in open("gmsh_signs.txt"))}
invalid_gmsh = sum(v <= 0 for v in gmsh.values())
j = r["jacobian"]
assert j["uncertain_elements"] == 0, j
assert j["invalid_elements"] == invalid_gmsh > 0, (j["invalid_elements"], invalid_gmsh)
worst = {w["id"] for w in j["worst_elements"] if w["certificate"] == "invalid"}
assert worst <= {e for e, v in gmsh.items() if v <= 0}, worst
assert int(sys.argv[1]) == 4, "codt report should exit 4 on a mesh with invalid elements"
print(f"{r['elements']} tetrahedra: {invalid_gmsh} invalid for both Gmsh and codt; Hausdorff {r['hausdorff']['two_sided_pct']:.3f}%")
PY
    ;;
  config)
    config=$1
    shift
    inputs=()
    while [ $# -gt 0 ] && [ "$1" != "--" ]; do inputs+=("$1"); shift; done
    [ $# -gt 0 ] && shift
    assertion=${1:-True}
    "$codt" mesh "${inputs[@]}" -s "$config" -o mesh.msh --report report.json -q || fail "codt mesh -s $config exited $?"
    /usr/bin/python3 -c "
import json; r = json.load(open('report.json'))
print({k: r[k] for k in ('vertices', 'elements', 'order', 'rounds', 'termination')}, r['quality'], 'hausdorff %.4f%%' % r['hausdorff']['two_sided_pct'],
      'min scaled Jacobian %.4f' % r['jacobian']['min_scaled'], 'total %.1f s' % r['timings']['total_s'], r['boundary_topology'])
assert r['jacobian']['certified_valid'], 'an element is not certified'
assert ($assertion), 'the report does not meet the test assertion'" || fail "report check: $assertion"
    # A curved mesh: Gmsh's own Jacobian analysis (AnalyseMeshQuality, minJ per element) agrees that every element is valid.
    /usr/bin/python3 - <<'PY' || fail "Gmsh finds an element with minJ <= 0"
import json, gmsh
r = json.load(open("report.json"))
if r["order"] > 1:
    gmsh.initialize(); gmsh.option.setNumber("General.Verbosity", 0); gmsh.open("mesh.msh")
    gmsh.plugin.setNumber("AnalyseMeshQuality", "JacobianDeterminant", 1)
    gmsh.plugin.setNumber("AnalyseMeshQuality", "CreateView", 1)
    gmsh.plugin.run("AnalyseMeshQuality")
    _, elements, data, _, _ = gmsh.view.getModelData(gmsh.view.getTags()[0], 0)
    gmsh.finalize()
    assert len(elements) == r["elements"], (len(elements), r["elements"])
    worst = min(d[0] for d in data)
    print(f"Gmsh: {len(elements)} order-{r['order']} elements, smallest minJ {worst:.3e}")
    assert worst > 0
PY
    ;;
  *) fail "unknown check $check" ;;
esac
echo "ok: $check"
