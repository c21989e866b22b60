#pragma once
// The zero level set of a function on a box, as a straight boundary mesh: marching tetrahedra (3D,
// each grid cube cut into 6 Kuhn tetrahedra) or marching triangles (2D). Watertight by construction.
#include <functional>

#include "domain/domain.hpp"

namespace codt::domain {

struct Polygonization {
  BoundaryMesh mesh;         ///< oriented with normals towards f > 0
  bool any_inside = false;   ///< some grid node has f < 0
  bool touches_box = false;  ///< some node on the box's boundary has f < 0
  Point touch_point{0, 0, 0};
  bool nonfinite = false;  ///< f is NaN or infinite at some node
  Point nonfinite_point{0, 0, 0};
};

/// Polygonizes {f = 0} over the box with `cells` grid cells along its longest side (square cells).
Polygonization polygonize(const std::function<double(const double*)>& f, int dim, const BoundingBox& box, int cells);

/// Number of connected components of a boundary mesh (cells sharing a vertex are connected).
int count_boundary_components(const BoundaryMesh& mesh);

}  // namespace codt::domain
