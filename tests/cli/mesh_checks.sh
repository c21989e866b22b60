#!/usr/bin/env bash
# End-to-end checks of `codt mesh`, each in an empty temporary folder.
# Usage: mesh_checks.sh CHECK CODT [ARGS...]
#   determinism CODT            same seed: byte-identical .msh/.vtu across reruns and 1 vs 2 threads
#   interrupt CODT              SIGINT mid-run: exit status 130 and no output file
#   readers CODT                Gmsh's and VTK's own readers load the outputs, with the report's counts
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
