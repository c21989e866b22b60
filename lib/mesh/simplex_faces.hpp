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

}  // namespace codt::mesh
