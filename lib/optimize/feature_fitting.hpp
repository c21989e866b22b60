#pragma once
// Sharp features (Feng et al. 2018, Sec. 3.8): the proxy's edges and vertices restricted to the input's
// creases and corners, and the fitting forces that pull their curved edges onto the creases and their
// vertices onto the corners.
#include <vector>

#include "domain/crease_curves.hpp"
#include "mesh/bezier_mesh.hpp"
#include "mesh/proxy_delaunay.hpp"
#include "optimize/boundary_forces.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::optimize {

struct RestrictedFeatures {
  struct Edge {
    int a = 0, b = 0;   ///< vertex ids
    int element = 0;    ///< a simplex of the proxy on the edge (one of its boundary faces' simplex)
  };
  struct Corner {
    int vertex = 0, corner = 0;  ///< the vertex and the index of its corner in CreaseCurves::corners()
    double spacing = 0.0;        ///< s: the mean length of the vertex's boundary edges
  };
  std::vector<Edge> edges;  ///< boundary edges whose dual Voronoi face a crease crosses
  std::vector<Corner> corners;
  bool empty() const { return edges.empty() && corners.empty(); }
};

/// The restricted features of the proxy at these vertex positions (dim coordinates each). An edge is
/// restricted when its dual Voronoi face meets a crease: where two consecutive samples of a crease have
/// a different nearest vertex, the crease crosses the face between their Voronoi cells; the edge is kept
/// when it is a boundary edge of the proxy. A boundary vertex is restricted to the corner in its
/// Voronoi cell (the nearest corner when several are).
RestrictedFeatures restrict_features(const domain::CreaseCurves& creases, const mesh::RestrictedDelaunay& proxy,
                                     const std::vector<double>& vertices);

/// Adds the feature fitting forces to `force` (at control points x): on each restricted edge, at the
/// edge rule's samples, λ e² (f_{τ→C} + f_{C→τ}) |x'| w with f_{τ→C} = Π_C(x) - x toward the closest
/// crease point and f_{C→τ} the part across the edge of (centroid of the crease samples
/// whose nearest edge sample is x) - x, e the edge's chord; on each restricted vertex λ s³ (corner - x) (Sec. 3.8,
/// Eq. 14-15 with e² and s³ for |τ|^{1/d}). Both are modulated by h^-(d+2) as the face forces are.
/// The edge forces move the edges' inner control points only: pulled onto a crease as well, the
/// vertices at their ends flatten the tetrahedra between them (hand at 1000 vertices: a least
/// dihedral angle of 2°), and the end's interpolation puts them on the crease anyway.
/// `edge_basis` is make_face_basis(2, order, a 1D rule): an order-n curve's Bernstein values.
void add_feature_forces(const domain::CreaseCurves& creases, const RestrictedFeatures& features, const mesh::BezierMesh& mesh,
                        const std::vector<double>& x, const FaceBasis& edge_basis, double lambda, const sizing::SizingField* sizing,
                        std::vector<double>& force);

/// The control points of the restricted edges (their ends included), which the end of a run puts on
/// the creases and holds there.
std::vector<int> crease_control_points(const RestrictedFeatures& features, const mesh::BezierMesh& mesh);

}  // namespace codt::optimize
