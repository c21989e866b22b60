#!/usr/bin/env bash
# End-to-end checks of `codt mesh`, each in an empty temporary folder.
# Usage: mesh_checks.sh CHECK CODT [ARGS...]
#   determinism CODT            same seed: byte-identical .msh/.vtu across reruns and 1 vs 2 threads
#   interrupt CODT              SIGINT mid-run: exit status 130 and no output file
#   readers CODT                Gmsh's and VTK's own readers load the outputs, with the report's counts
#   curved_readers CODT         orders 2-5, 2D and 3D: Gmsh's nodes equal VTK's Bézier cells at Gmsh's reference nodes
#   config CODT CONFIG [INPUT...] [-- PYTHON-ASSERTION]  the schedule runs as is; optional assertion on the report r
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
      "$codt" mesh "${sphere[@]}" --vertices 300 -q --threads "${run#*:}" -o "${run%%:*}.msh" --vtu "${run%%:*}.vtu" --report "${run%%:*}.json" \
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
    "$codt" mesh "${sphere[@]}" --vertices 300 -q || fail "codt mesh exited $?"
    /usr/bin/python3 - <<'PY' || fail "a reader disagrees"
import json, gmsh, vtk
r = json.load(open("out.json"))
gmsh.initialize(); gmsh.option.setNumber("General.Verbosity", 0); gmsh.open("out.msh")
types, tags, _ = gmsh.model.mesh.getElements(3)
assert list(types) == [4] and len(tags[0]) == r["elements"], (types, len(tags[0]), r["elements"])
_, ftags, _ = gmsh.model.mesh.getElements(2)
assert len(ftags[0]) == r["boundary_faces"]
assert sorted(gmsh.model.getPhysicalGroups()) == [(2, 2), (3, 1)] and gmsh.model.getPhysicalName(3, 1) == "domain"
assert len(gmsh.model.mesh.getNodes()[0]) == r["vertices"]
gmsh.finalize()
reader = vtk.vtkXMLUnstructuredGridReader(); reader.SetFileName("out.vtu"); reader.Update()
g = reader.GetOutput()
assert g.GetNumberOfCells() == r["elements"] and g.GetNumberOfPoints() == r["vertices"]
assert g.GetCellType(0) == 10 and g.GetCellData().GetArray("scaled_jacobian") and g.GetPointData().GetArray("boundary")
print("ok: gmsh and vtk read", r["elements"], "tetrahedra")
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
        reader = vtk.vtkXMLUnstructuredGridReader(); reader.SetFileName(name + ".vtu"); reader.Update()
        grid = reader.GetOutput()
        assert grid.GetNumberOfCells() == r["elements"] and grid.GetCellType(0) == (78 if dim == 3 else 76), name
        scale, worst = max(abs(c) for c in coords), 0.0
        for e in range(len(etags[0])):
            cell = grid.GetCell(e)
            for k in range(nper):
                p = [local[dim * k + j] if j < dim else 0.0 for j in range(3)]
                x, w, sub = [0.0] * 3, [0.0] * cell.GetNumberOfPoints(), vtk.reference(0)
                cell.EvaluateLocation(sub, p, x, w)
                n = where[int(enodes[0][e * nper + k])]
                worst = max(worst, max(abs(x[j] - coords[3 * n + j]) for j in range(3)) / scale)
        assert worst <= 1e-12, (name, worst)
        print(f"{dim}D order {order}: {len(etags[0])} elements, Gmsh nodes = VTK Bezier map within {worst:.1e}")
gmsh.finalize()
PY
    ;;
  config)
    config=$1
    shift
    inputs=()
    while [ $# -gt 0 ] && [ "$1" != "--" ]; do inputs+=("$1"); shift; done
    [ $# -gt 0 ] && shift
    assertion=${1:-True}
    "$codt" mesh "${inputs[@]}" -s "$config" --report report.json -q || fail "codt mesh -s $config exited $?"
    /usr/bin/python3 -c "
import json; r = json.load(open('report.json'))
print({k: r[k] for k in ('vertices', 'elements', 'rounds', 'termination')}, r['quality'], 'hausdorff %.3f%%' % r['hausdorff']['two_sided_pct'])
assert r['jacobian']['certified_valid'], 'an element is not certified'
assert ($assertion), 'the report does not meet the test assertion'" || fail "report check: $assertion"
    ;;
  *) fail "unknown check $check" ;;
esac
echo "ok: $check"
