#pragma once
// Output of Bézier meshes of orders 1-5: Gmsh MSH 4.1, VTK .vtu, and an SVG picture of 2D meshes.
// Each is produced as text; write_atomically puts it in place (temporary file, then rename; straight
// into a device or pipe such as /dev/null).
#include <string>
#include <vector>

#include "mesh/bezier_mesh.hpp"

namespace codt::io {

struct MeshOutput {
  int dim = 3;
  std::vector<double> vertices;        ///< dim coordinates each
  std::vector<int> simplices;          ///< dim + 1 ids each: the straight proxies
  std::vector<int> boundary_faces;     ///< dim ids each, outward
  std::vector<int> face_element;       ///< per boundary face, its element
  mesh::BezierMesh bezier;             ///< the elements themselves (element k: simplex k), any order
  std::vector<double> scaled_jacobian; ///< per simplex
  std::vector<double> sizing;          ///< per simplex: h at its centroid
};

/// MSH 4.1 ASCII: one volume (2D: surface) entity in the physical group "domain" (tag 1) with the
/// elements, one surface (2D: curve) entity in "boundary" (tag 2) with the boundary faces; complete
/// elements of the mesh's order, whose nodes are the Bézier map at the lattice points (FORMATS.md).
std::string msh_text(const MeshOutput& mesh);
/// VTK XML unstructured grid: cell data scaled_jacobian and sizing, point data boundary (0/1). Order 1:
/// linear cells; higher orders: Bézier cells (76, 78) carrying the control points, or with `lagrange`
/// Lagrange cells (69, 71) carrying the map at the lattice points.
std::string vtu_text(const MeshOutput& mesh, bool lagrange = false);
/// 2D only: the triangles filled by their scaled Jacobian (red 0 → green 1), boundary in black.
std::string svg_text(const MeshOutput& mesh);

/// Writes `text` to `path` through a temporary file in the same folder renamed at the end, so a
/// failed or interrupted run never leaves a partial file. Throws codt::Error when it cannot.
void write_atomically(const std::string& path, const std::string& text);

}  // namespace codt::io
