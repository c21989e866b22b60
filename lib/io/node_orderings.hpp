#pragma once
// Node orderings of complete high-order simplices in Gmsh MSH and VTK files (../shared/FORMATS.md),
// as barycentric multi-indices: node k of the file sits at the lattice point index/order of the
// element's corners 0..d, the node whose map value (MSH) or control point (VTK Bézier) it carries.
#include <vector>

#include "bezier/multi_index.hpp"

namespace codt::io {

/// Gmsh: corners; the interior nodes of each edge, triangle (0,1),(1,2),(2,0), tetrahedron
/// (0,1),(1,2),(2,0),(3,0),(3,2),(3,1); each face's interior, tetrahedron faces (0,2,1),(0,1,3),(0,3,2),(3,1,2),
/// as a recursive triangle in the face's frame; then the interior, recursively. dim 1 is a line.
std::vector<bezier::MultiIndex> gmsh_node_order(int dim, int order);

/// VTK Lagrange / Bézier cells: triangles as Gmsh; tetrahedra with edges (0,1),(1,2),(2,0),(0,3),(1,3),(2,3)
/// and faces (0,1,3),(2,3,1),(0,3,2),(0,2,1), then the interior, recursively.
std::vector<bezier::MultiIndex> vtk_node_order(int dim, int order);

/// Gmsh element type of a complete order-n simplex of dimension dim (1 line, 2 triangle, 3 tetrahedron).
int gmsh_element_type(int dim, int order);
/// The inverse: dimension and order of a Gmsh complete simplex type; false for other types.
bool gmsh_simplex_type(int type, int* dim, int* order);

}  // namespace codt::io
