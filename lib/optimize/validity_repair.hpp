#pragma once
// Certified validity and the worst scaled Jacobians of a curved mesh: control points of poor elements
// are pulled back toward the straight proxies, which are positively oriented.
#include <vector>

#include "bezier/jacobian_determinant.hpp"
#include "mesh/bezier_mesh.hpp"

namespace codt::domain {
class Domain;
}

namespace codt::optimize {

struct RepairStats {
  int elements = 0;  ///< elements that were not certified valid before the repair
  int passes = 0;
};

/// Certifies every element (Bernstein coefficients of det J with subdivision) and moves the control
/// points of each element that is not certified toward their straight reference positions: the lattice
/// points of their edge, face or element between the reference corners, `reference` holding the control
/// points of a state whose straight proxies are positive (the Delaunay proxy before the boundary
/// interpolation moved vertices). Shared points move together, and the elements around a moved point
/// are certified again. With ranks per control point (0: free; higher: more of the boundary fit rests on
/// it, e.g. 1 for a boundary face's inner nodes, 2 for its edges' nodes, 3 for vertices), an element
/// first gives up its rank-0 points all the way; then, rank by rank, an eighth of the way per attempt,
/// first the points up to that rank on which its smallest Bernstein coefficient of det J depends (eight
/// attempts), then all its points up to that rank (eight more); then all its points all the way; until
/// every element is certified or nothing is left to move. Without ranks every point is rank 0.
RepairStats repair_invalid_elements(mesh::BezierMesh& mesh, const std::vector<double>& reference, const std::vector<char>* rank = nullptr);

/// Untangles before any repair: for each element not certified valid, each of its free control points
/// (rank 0) moves by compass search to raise the least Bernstein coefficient of det J, scaled by the
/// straight element's, over the elements that hold it, until that is positive; then, given the domain,
/// its boundary nodes (rank between 0 and the vertices' d) the same way, sliding along the boundary at
/// their distance to it (the fit stays as close); then its inner vertices (rank d, on no boundary face),
/// which move the elements' corners, each walk taken back when it leaves the least angle of the straight
/// elements on their corners under `angle_floor_deg` and under where it was (0: none). Each walk stops
/// after 100 moves per step length (a flat element's step is tiny). Over `passes` passes, certifying
/// again the elements around the moved points. The boundary vertices stay. Returns the moves.
int untangle_free_points(mesh::BezierMesh& mesh, const std::vector<char>& rank, const domain::Domain* domain = nullptr,
                         double angle_floor_deg = 0.0, int passes = 4);

/// Takes a change of the control points back (to `before`) on every element that the change left
/// uncertified though `signs_before` certified it valid, all its control points, until no such element is
/// left: the change is kept wherever it keeps certified elements certified. Returns the elements taken back.
int undo_where_uncertified(mesh::BezierMesh& mesh, const std::vector<double>& before, const std::vector<bezier::JacobianSign>& signs_before);

/// Raises the smallest scaled Jacobians (report::element_scaled_jacobians) without touching the
/// control points marked `fixed` (vertices and boundary nodes: the boundary fit stays as it is). Each
/// pass takes the elements whose scaled Jacobian is below `below`, worst first, and moves their free
/// control points halfway to their straight positions when that raises the smallest scaled Jacobian
/// among the elements sharing them. Returns the moves kept.
int raise_worst_jacobians(mesh::BezierMesh& mesh, const std::vector<char>& fixed, double below, int passes = 4);

}  // namespace codt::optimize
