#pragma once
// Interpolation of the domain boundary by the curved boundary faces: the last step of a curved run.
#include "domain/domain.hpp"
#include "mesh/bezier_mesh.hpp"
#include "mesh/proxy_delaunay.hpp"
#include "optimize/feature_fitting.hpp"

namespace codt::optimize {

/// The sharp features the boundary nodes go onto (Sec. 3.8): the nodes of each restricted edge and the
/// vertices at its ends onto the creases, each restricted vertex onto its corner, where the feature is
/// within a fifth of the edge (or of the vertex's spacing); none when `creases` is null. A vertex stays
/// on its closest boundary point where its move onto a crease would leave one of its boundary faces
/// with an angle under 10° (three vertices on one nearly straight crease: a flat face and tetrahedron).
struct FeatureTargets {
  const domain::CreaseCurves* creases = nullptr;
  const RestrictedFeatures* restricted = nullptr;
};

/// Makes each boundary face interpolate the domain boundary, as Gmsh's high-order curving does: its
/// Lagrange nodes move onto the boundary (the closest points either of the optimized nodes or of the
/// straight lattice between the projected corners, whichever leaves the smaller largest gap between
/// the nodes), and its control points become the Bézier form of these nodes. Shared control points stay
/// shared. The fitting force leaves the boundary where it balances E_CODT; this closes that gap.
/// The nodes on sharp features go onto them instead (`features`). Validity must be certified after it.
void interpolate_boundary(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy, mesh::BezierMesh& mesh,
                          const FeatureTargets& features);

/// `steps` Gauss-Newton steps of a least-squares fit of the boundary faces' non-vertex control points to
/// the domain, sampled on each face's order-3n lattice, holding each sample's closest point per step.
/// From an interpolating boundary it spreads the interpolation error, largest between the nodes, over
/// each face (blobby, 1000 vertices, order 3: 0.108 -> 0.089 % two-sided Hausdorff). Shared control
/// points stay shared, the control points of the restricted edges in `features` stay on their creases;
/// validity must be certified after it.
void fit_boundary(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy, mesh::BezierMesh& mesh, int steps,
                  const FeatureTargets& features);

/// The largest distance to the domain of the boundary faces' points on their order-4n lattice.
double boundary_gap(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy, const mesh::BezierMesh& mesh);

}  // namespace codt::optimize
