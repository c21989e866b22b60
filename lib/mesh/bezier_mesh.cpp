#include "mesh/bezier_mesh.hpp"

#include <algorithm>
#include <array>
#include <map>

#include "bezier/degree_elevation.hpp"
#include "bezier/multi_index.hpp"
#include "core/verify.hpp"
#include "mesh/simplex_faces.hpp"

namespace codt::mesh {
int BezierMesh::control_points_per_element() const { return bezier::simplex_point_count(dim, order); }

ControlPointKey control_point_key(int dim, const int* corners, const bezier::MultiIndex& index) {
  ControlPointKey key;
  key.fill({-1, 0});
  int nonzero = 0;
  for (int k = 0; k <= dim; ++k)
    if (index[k] > 0) key[nonzero++] = {corners[k], index[k]};
  std::sort(key.begin(), key.begin() + nonzero);
  return key;
}

std::vector<int> corner_simplices(const BezierMesh& mesh) {
  const bezier::MultiIndexSet set(mesh.dim, mesh.order);
  const int nctrl = set.size();
  std::vector<int> simplices;
  for (int e = 0; e < mesh.num_elements(); ++e)
    for (int k = 0; k <= mesh.dim; ++k) simplices.push_back(mesh.elements[e * nctrl + set.corner(k)]);
  return simplices;
}

BezierMesh make_straight_bezier_mesh(int dim, int order, const std::vector<double>& vertices,
                                     const std::vector<int>& simplices) {
  CODT_INVARIANT(dim == 2 || dim == 3, "a Bézier mesh has dimension 2 or 3 (got " << dim << ")");
  CODT_INVARIANT(order >= 1, "a Bézier mesh has order at least 1 (got " << order << ")");
  const int nv = static_cast<int>(vertices.size()) / dim;
  const bezier::MultiIndexSet set(dim, order);
  BezierMesh mesh;
  mesh.dim = dim;
  mesh.order = order;
  mesh.control_points = vertices;
  std::map<ControlPointKey, int> ids;
  CODT_INVARIANT(simplices.size() % (dim + 1) == 0, "simplex list length " << simplices.size() << " is not a multiple of " << dim + 1);
  for (size_t s = 0; s < simplices.size(); s += dim + 1) {
    const int* v = &simplices[s];
    for (int k = 0; k <= dim; ++k) CODT_INVARIANT(v[k] >= 0 && v[k] < nv, "simplex " << s / (dim + 1) << " names vertex " << v[k] << " of " << nv);
    for (int a = 0; a < set.size(); ++a) {
      const bezier::MultiIndex& i = set[a];
      const ControlPointKey key = control_point_key(dim, v, i);
      if (key[1].first < 0) {  // a corner: the vertex itself
        mesh.elements.push_back(key[0].first);
        continue;
      }
      auto [it, inserted] = ids.try_emplace(key, mesh.num_control_points());
      if (inserted)
        for (int r = 0; r < dim; ++r) {
          double x = 0.0;
          for (int k = 0; k <= dim; ++k) x += static_cast<double>(i[k]) / order * vertices[v[k] * dim + r];
          mesh.control_points.push_back(x);
        }
      mesh.elements.push_back(it->second);
    }
  }
  return mesh;
}

std::vector<int> subsimplex_control_points(const BezierMesh& mesh, int element, const int* corners, int count) {
  const int d = mesh.dim;
  const bezier::MultiIndexSet element_set(d, mesh.order), sub_set(count - 1, mesh.order);
  const int* row = &mesh.elements[static_cast<size_t>(element) * element_set.size()];
  int position[4];
  for (int m = 0; m < count; ++m) {
    position[m] = -1;
    for (int k = 0; k <= d; ++k)
      if (row[element_set.corner(k)] == corners[m]) position[m] = k;
    CODT_INVARIANT(position[m] >= 0, "vertex " << corners[m] << " is not a corner of element " << element);
  }
  std::vector<int> ids(sub_set.size());
  for (int j = 0; j < sub_set.size(); ++j) {
    bezier::MultiIndex i{0, 0, 0, 0};
    for (int m = 0; m < count; ++m) i[position[m]] = sub_set[j][m];
    ids[j] = row[element_set.index_of(i)];
  }
  return ids;
}

std::vector<int> face_control_points(const BezierMesh& mesh, int element, const int* face) {
  return subsimplex_control_points(mesh, element, face, mesh.dim);
}

MeshBoundary mesh_boundary(const BezierMesh& mesh) {
  const int d = mesh.dim;
  const std::vector<int> simplices = corner_simplices(mesh);
  // Each face by its sorted ids: (count, element, opposite corner).
  std::map<std::array<int, 3>, std::array<int, 3>> faces;
  for (int e = 0; e < mesh.num_elements(); ++e)
    for (int k = 0; k <= d; ++k) {
      std::array<int, 3> key{-1, -1, -1};
      for (int j = 0, m = 0; j <= d; ++j)
        if (j != k) key[m++] = simplices[e * (d + 1) + j];
      std::sort(key.begin(), key.begin() + d);
      ++faces.try_emplace(key, std::array<int, 3>{0, e, k}).first->second[0];
    }
  MeshBoundary boundary;
  for (const auto& [key, info] : faces) {
    if (info[0] != 1) continue;
    const int e = info[1], k = info[2];
    const std::vector<int> face = opposite_face(d, mesh.control_points, &simplices[e * (d + 1)], k);
    boundary.faces.insert(boundary.faces.end(), face.begin(), face.end());
    boundary.face_element.push_back(e);
  }
  return boundary;
}

BezierMesh elevate_mesh(const BezierMesh& mesh, int order) {
  CODT_INVARIANT(order >= mesh.order, "cannot lower a Bézier mesh from order " << mesh.order << " to " << order);
  const int d = mesh.dim;
  const std::vector<int> simplices = corner_simplices(mesh);
  // The vertices come first among the control points.
  const int vertex_count = simplices.empty() ? 0 : *std::max_element(simplices.begin(), simplices.end()) + 1;
  BezierMesh elevated = make_straight_bezier_mesh(
      d, order, std::vector<double>(mesh.control_points.begin(), mesh.control_points.begin() + vertex_count * d), simplices);
  const bezier::MultiIndexSet from(d, mesh.order);
  const int nctrl = from.size(), nctrl_to = elevated.control_points_per_element();
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const std::vector<double> up = bezier::elevate_degree(from, element_control_points(mesh, e), d, order - mesh.order);
    for (int a = 0; a < nctrl_to; ++a)
      for (int r = 0; r < d; ++r) elevated.control_points[elevated.elements[e * nctrl_to + a] * d + r] = up[a * d + r];
  }
  return elevated;
}

void carry_control_points(const BezierMesh& previous, const std::vector<int>& previous_to_fresh, BezierMesh& fresh) {
  CODT_INVARIANT(previous.order == fresh.order && previous.dim == fresh.dim, "control points carry over between meshes of one order");
  const int d = fresh.dim;
  const bezier::MultiIndexSet set(d, fresh.order);
  const int nctrl = set.size();
  // Previous non-corner control points by key, in fresh vertex numbering.
  std::map<ControlPointKey, int> previous_points;
  for (int e = 0; e < previous.num_elements(); ++e) {
    int corners[4];
    bool kept = true;
    for (int k = 0; k <= d; ++k) kept &= (corners[k] = previous_to_fresh[previous.elements[e * nctrl + set.corner(k)]]) >= 0;
    if (!kept) continue;
    for (int a = 0; a < nctrl; ++a) {
      const ControlPointKey key = control_point_key(d, corners, set[a]);
      if (key[1].first >= 0) previous_points.emplace(key, previous.elements[e * nctrl + a]);
    }
  }
  for (int e = 0; e < fresh.num_elements(); ++e) {
    int corners[4];
    for (int k = 0; k <= d; ++k) corners[k] = fresh.elements[e * nctrl + set.corner(k)];
    for (int a = 0; a < nctrl; ++a) {
      const auto it = previous_points.find(control_point_key(d, corners, set[a]));
      if (it == previous_points.end()) continue;
      std::copy_n(&previous.control_points[it->second * d], d, &fresh.control_points[fresh.elements[e * nctrl + a] * d]);
    }
  }
}

std::vector<double> element_control_points(const BezierMesh& mesh, int e) {
  const int d = mesh.dim, nctrl = mesh.control_points_per_element();
  const int* row = &mesh.elements[static_cast<size_t>(e) * nctrl];
  std::vector<double> ctrl(static_cast<size_t>(nctrl) * d);
  for (int a = 0; a < nctrl; ++a) std::copy_n(&mesh.control_points[row[a] * d], d, &ctrl[a * d]);
  return ctrl;
}

std::vector<double> lattice_positions(const BezierMesh& mesh, const std::vector<double>& corners) {
  const bezier::MultiIndexSet set(mesh.dim, mesh.order);
  const int d = mesh.dim, n = mesh.order, nctrl = set.size();
  std::vector<double> out(mesh.control_points.size());
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const int* row = &mesh.elements[static_cast<size_t>(e) * nctrl];
    for (int a = 0; a < nctrl; ++a)
      for (int r = 0; r < d; ++r) {
        double p = 0.0;
        for (int k = 0; k <= d; ++k) p += static_cast<double>(set[a][k]) / n * corners[row[set.corner(k)] * d + r];
        out[row[a] * d + r] = p;
      }
  }
  return out;
}

void move_vertices(BezierMesh& mesh, const std::vector<double>& before, const std::vector<double>& after) {
  std::vector<double> moves(after.size());
  for (size_t k = 0; k < moves.size(); ++k) moves[k] = after[k] - before[k];
  const std::vector<double> shift = lattice_positions(mesh, moves);
  for (size_t k = 0; k < shift.size(); ++k) mesh.control_points[k] += shift[k];
}

}  // namespace codt::mesh
