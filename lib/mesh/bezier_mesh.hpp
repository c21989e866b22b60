#pragma once
// A Bézier mesh: elements that share the control points of their common faces and edges
// (Feng et al. 2018, Sec. 3.1, "Bézier mesh").
#include <array>
#include <utility>
#include <vector>

#include "bezier/multi_index.hpp"

namespace codt::mesh {

struct BezierMesh {
  int dim = 3;    ///< 2: triangles in the plane, 3: tetrahedra in space
  int order = 1;  ///< Bézier order n of every element
  std::vector<double> control_points;  ///< num_control_points() × dim
  std::vector<int> elements;           ///< num_elements() × nctrl, each row in MultiIndexSet(dim, order) order

  int control_points_per_element() const;
  int num_control_points() const { return static_cast<int>(control_points.size()) / dim; }
  int num_elements() const { return static_cast<int>(elements.size()) / control_points_per_element(); }
};

/// The name of a control point: its (vertex id, exponent) pairs with a non-zero exponent, sorted by
/// id (unused entries {-1, 0}). Elements that share an edge or a face give its control points the same key.
using ControlPointKey = std::array<std::pair<int, int>, 4>;
ControlPointKey control_point_key(int dim, const int* corners, const bezier::MultiIndex& index);

/// The corner vertex ids of every element (dim + 1 each): the straight simplices of the mesh.
std::vector<int> corner_simplices(const BezierMesh& mesh);

/// The order-n Bézier mesh whose elements are the given straight simplices (d+1 vertex ids each,
/// vertices: d coordinates each), with control points at the lattice positions Σ_k (i_k / n) v_k.
/// Control points on a shared edge or face are shared: one global control point per distinct set of
/// (vertex, exponent) pairs. The vertices come first, with their input numbering.
BezierMesh make_straight_bezier_mesh(int dim, int order, const std::vector<double>& vertices,
                                     const std::vector<int>& simplices);

/// The control points of one face of an element, in MultiIndexSet(dim - 1, order) order for the
/// face's vertex order `face` (dim vertex ids, all corners of the element): the element's control
/// points whose exponent at the opposite corner is 0. The face's map is the element's map restricted.
std::vector<int> face_control_points(const BezierMesh& mesh, int element, const int* face);

/// The same for any sub-simplex of an element: `count` of its corners (2: an edge, in
/// MultiIndexSet(1, order) order from corners[0] to corners[1]).
std::vector<int> subsimplex_control_points(const BezierMesh& mesh, int element, const int* corners, int count);

/// The faces that belong to exactly one element, oriented outward (dim vertex ids each), with their elements.
struct MeshBoundary {
  std::vector<int> faces;
  std::vector<int> face_element;
};
MeshBoundary mesh_boundary(const BezierMesh& mesh);

/// The same maps at a higher order: exact degree elevation of every element (Farin 1986). Shared
/// control points stay shared, since an edge's or face's elevation depends only on its own points.
BezierMesh elevate_mesh(const BezierMesh& mesh, int order);

/// After a topology update (Sec. 3.7): every control point of `fresh` (a new straight mesh of the
/// same order) whose key names vertices that `previous` also had takes its previous position, so
/// unchanged simplices keep their control points and new ones take those of the edges and faces they
/// share with old ones; the others stay straight. previous_to_fresh maps vertex ids (-1: dropped).
void carry_control_points(const BezierMesh& previous, const std::vector<int>& previous_to_fresh, BezierMesh& fresh);

/// The control points of element e, in MultiIndexSet(dim, order) order (dim coordinates each).
std::vector<double> element_control_points(const BezierMesh& mesh, int e);

/// Per control point, its lattice position Σ_k (α_k / n) c_k between its element's corners, the c_k
/// read from `corners` (per vertex id, dim coordinates each): the same from every element that shares
/// the point. With the vertices as corners, the straight positions of every control point.
std::vector<double> lattice_positions(const BezierMesh& mesh, const std::vector<double>& corners);

/// Moves the vertices (the first control points) from `before` to `after` (dim coordinates each) and
/// every other control point by the affine interpolation of its element's corner moves (Σ_k α_k/n δ_k,
/// the lattice position of the moves): a straight element stays straight, a curved one keeps its
/// curving relative to its corners.
void move_vertices(BezierMesh& mesh, const std::vector<double>& before, const std::vector<double>& after);

}  // namespace codt::mesh
