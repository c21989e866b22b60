#pragma once
// Reading triangle and tetrahedron meshes of orders 1-5 from Gmsh MSH files (4.1 and 2.2, ASCII),
// ours or another mesher's, as Bézier meshes.
#include <string>

#include "mesh/bezier_mesh.hpp"

namespace codt::io {

/// The elements of the highest dimension (triangles in the plane z = 0, or tetrahedra) of complete
/// simplex types of one order; their Lagrange nodes (Gmsh order, FORMATS.md) converted to Bézier
/// control points element by element (exact: the same polynomial space). Nodes shared by elements
/// stay shared. Throws codt::Error naming the file and the problem.
mesh::BezierMesh read_msh(const std::string& path);

}  // namespace codt::io
