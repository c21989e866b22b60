#pragma once
// A Bézier mesh: elements that share the control points of their common faces and edges
// (Feng et al. 2018, Sec. 3.1, "Bézier mesh").
#include <vector>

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

/// The order-n Bézier mesh whose elements are the given straight simplices (d+1 vertex ids each,
/// vertices: d coordinates each), with control points at the lattice positions Σ_k (i_k / n) v_k.
/// Control points on a shared edge or face are shared: one global control point per distinct set of
/// (vertex, exponent) pairs. The vertices come first, with their input numbering.
BezierMesh make_straight_bezier_mesh(int dim, int order, const std::vector<double>& vertices,
                                     const std::vector<int>& simplices);

}  // namespace codt::mesh
