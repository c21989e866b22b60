#pragma once
// Certified validity and the worst scaled Jacobians of a curved mesh: control points of poor elements
// are pulled back toward the straight proxies, which are positively oriented.
#include <vector>

#include "mesh/bezier_mesh.hpp"

namespace codt::optimize {

struct RepairStats {
  int elements = 0;  ///< elements that were not certified valid before the repair
  int passes = 0;
};

/// Each pass certifies every element (Bernstein coefficients of det J with subdivision) and moves every
/// control point of each element that is not certified toward its straight reference position: the
/// lattice point of its edge, face or element between the reference corners, `reference` holding the
/// control points of a state whose straight proxies are positive (the Delaunay proxy before the boundary
/// interpolation moved vertices). Shared points move together. The first `halving_passes` go halfway,
/// the later ones all the way, until every element is certified or nothing is left to move.
RepairStats repair_invalid_elements(mesh::BezierMesh& mesh, const std::vector<double>& reference, int halving_passes = 8);

/// Raises the smallest scaled Jacobians (report::element_scaled_jacobians) without touching the
/// control points marked `fixed` (vertices and boundary nodes: the boundary fit stays as it is). Each
/// pass takes the elements whose scaled Jacobian is below `below`, worst first, and moves their free
/// control points halfway to their straight positions when that raises the smallest scaled Jacobian
/// among the elements sharing them. Returns the moves kept.
int raise_worst_jacobians(mesh::BezierMesh& mesh, const std::vector<char>& fixed, double below, int passes = 4);

}  // namespace codt::optimize
