#pragma once
// Faces of straight simplices: their normals and outward orientation.
#include <array>
#include <vector>

namespace codt::mesh {

/// Unit normal of a face (dim vertex ids into x, dim coordinates each), by the right-hand rule of its
/// vertex order (2D: the segment's direction turned clockwise).
std::array<double, 3> face_normal(int dim, const std::vector<double>& x, const std::vector<int>& face);

/// The face of `simplex` (dim + 1 vertex ids) opposite its vertex k, ordered so that its normal points
/// away from that vertex.
std::vector<int> opposite_face(int dim, const std::vector<double>& x, const int* simplex, int k);

/// The topology of a boundary given by its cells (dim vertex ids each: triangles in 3D, segments in 2D).
struct SurfaceTopology {
  int components = 0;  ///< connected through shared vertices
  int euler = 0;       ///< V - E + F (3D; 2 per sphere, 2 - 2g per genus-g surface); V - E in 2D (0 per loop)
  bool operator==(const SurfaceTopology& o) const { return components == o.components && euler == o.euler; }
};
SurfaceTopology surface_topology(int dim, const std::vector<int>& cells);

/// Where a boundary given by its cells is not a manifold: in 3D the edges on other than two triangles
/// and the vertices whose triangles do not make one fan (two parts touching at the vertex); in 2D the
/// vertices on other than two segments.
struct NonManifold {
  int edges = 0;
  int vertices = 0;
};
NonManifold non_manifold_places(int dim, const std::vector<int>& cells);

/// The vertices of a triangulated surface (3 ids per triangle) whose triangles do not make one fan, in
/// increasing order.
std::vector<int> pinched_vertices(const std::vector<int>& triangles);

}  // namespace codt::mesh
