#pragma once
// Interpolation of the domain boundary by the curved boundary faces: the last step of a curved run.
#include "domain/domain.hpp"
#include "mesh/bezier_mesh.hpp"
#include "mesh/proxy_delaunay.hpp"

namespace codt::optimize {

/// Makes each boundary face interpolate the domain boundary, as Gmsh's high-order curving does: its
/// Lagrange nodes move onto the boundary (the closest points either of the optimized nodes or of the
/// straight lattice between the projected corners, whichever leaves the smaller largest gap between
/// the nodes), and its control points become the Bézier form of these nodes. Shared control points stay
/// shared. The fitting force leaves the boundary where it balances E_CODT; this closes that gap.
/// Validity must be certified after it.
void interpolate_boundary(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy, mesh::BezierMesh& mesh);

}  // namespace codt::optimize
