#include "mesh/simplex_faces.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <utility>

namespace codt::mesh {

// Unit normal of a face (dim vertex ids), by the right-hand rule of its vertex order.
std::array<double, 3> face_normal(int dim, const std::vector<double>& x, const std::vector<int>& face) {
  std::array<double, 3> n{0, 0, 0};
  if (dim == 2) {
    const double* a = &x[face[0] * 2];
    const double* b = &x[face[1] * 2];
    n = {b[1] - a[1], a[0] - b[0], 0.0};
  } else {
    const double* a = &x[face[0] * 3];
    const double* b = &x[face[1] * 3];
    const double* c = &x[face[2] * 3];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  }
  const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (double& c : n) c /= l;
  return n;
}

// The face of `simplex` opposite vertex k, ordered so that its normal points away from that vertex.
std::vector<int> opposite_face(int dim, const std::vector<double>& x, const int* simplex, int k) {
  std::vector<int> face;
  for (int j = 0; j <= dim; ++j)
    if (j != k) face.push_back(simplex[j]);
  const std::array<double, 3> n = face_normal(dim, x, face);
  const double* apex = &x[simplex[k] * dim];
  const double* a = &x[face[0] * dim];
  double side = 0.0;
  for (int r = 0; r < dim; ++r) side += n[r] * (apex[r] - a[r]);
  if (side > 0) std::swap(face[0], face[1]);
  return face;
}

SurfaceTopology surface_topology(int dim, const std::vector<int>& cells) {
  std::map<int, int> parent;  // union-find over the vertex ids
  std::function<int(int)> root = [&](int v) { return parent[v] == v ? v : parent[v] = root(parent[v]); };
  std::set<std::pair<int, int>> edges;
  for (size_t c = 0; c < cells.size() / dim; ++c) {
    const int* cell = &cells[c * dim];
    for (int k = 0; k < dim; ++k) parent.emplace(cell[k], cell[k]);
    for (int k = 0; k < dim; ++k) {
      const int a = cell[k], b = cell[(k + 1) % dim];
      parent[root(a)] = root(b);
      if (dim == 3) edges.emplace(std::min(a, b), std::max(a, b));
    }
  }
  SurfaceTopology t;
  for (const auto& [v, p] : parent) t.components += root(v) == v;
  const int faces = static_cast<int>(cells.size()) / dim;
  t.euler = dim == 3 ? static_cast<int>(parent.size()) - static_cast<int>(edges.size()) + faces : static_cast<int>(parent.size()) - faces;
  return t;
}

std::vector<int> pinched_vertices(const std::vector<int>& triangles) {
  std::map<int, std::map<int, std::vector<int>>> links;  // per vertex: the edges opposite it, as adjacency
  for (size_t t = 0; t < triangles.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles[t + (k + 1) % 3], b = triangles[t + (k + 2) % 3];
      auto& link = links[triangles[t + k]];
      link[a].push_back(b), link[b].push_back(a);
    }
  std::vector<int> out;
  for (const auto& [vertex, link] : links) {  // one fan: a connected link
    std::set<int> reached{link.begin()->first};
    std::vector<int> stack{link.begin()->first};
    while (!stack.empty()) {
      const int a = stack.back();
      stack.pop_back();
      for (int b : link.at(a))
        if (reached.insert(b).second) stack.push_back(b);
    }
    if (reached.size() != link.size()) out.push_back(vertex);
  }
  return out;
}

NonManifold non_manifold_places(int dim, const std::vector<int>& cells) {
  NonManifold out;
  std::map<std::pair<int, int>, int> ridges;  // 3D: edges; 2D: vertices (twice the same id)
  for (size_t c = 0; c < cells.size(); c += dim)
    for (int k = 0; k < dim; ++k) {
      const int a = cells[c + k], b = dim == 3 ? cells[c + (k + 1) % 3] : a;
      ++ridges[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [ridge, count] : ridges) (dim == 3 ? out.edges : out.vertices) += count != 2;
  if (dim == 3) out.vertices = static_cast<int>(pinched_vertices(cells).size());
  return out;
}

}  // namespace codt::mesh
