#include "mesh/bezier_mesh.hpp"

#include <algorithm>
#include <array>
#include <map>

#include "bezier/multi_index.hpp"
#include "core/verify.hpp"

namespace codt::mesh {

int BezierMesh::control_points_per_element() const { return bezier::simplex_point_count(dim, order); }

BezierMesh make_straight_bezier_mesh(int dim, int order, const std::vector<double>& vertices,
                                     const std::vector<int>& simplices) {
  CODT_VERIFY(dim == 2 || dim == 3, "a Bézier mesh has dimension 2 or 3 (got " << dim << ")");
  CODT_VERIFY(order >= 1, "a Bézier mesh has order at least 1 (got " << order << ")");
  const int nv = static_cast<int>(vertices.size()) / dim;
  const bezier::MultiIndexSet set(dim, order);
  BezierMesh mesh;
  mesh.dim = dim;
  mesh.order = order;
  mesh.control_points = vertices;
  // Key of a control point: its (vertex id, exponent) pairs with a non-zero exponent, sorted by id.
  using Key = std::array<std::pair<int, int>, 4>;
  std::map<Key, int> ids;
  CODT_VERIFY(simplices.size() % (dim + 1) == 0, "simplex list length " << simplices.size() << " is not a multiple of " << dim + 1);
  for (size_t s = 0; s < simplices.size(); s += dim + 1) {
    const int* v = &simplices[s];
    for (int k = 0; k <= dim; ++k) CODT_VERIFY(v[k] >= 0 && v[k] < nv, "simplex " << s / (dim + 1) << " names vertex " << v[k] << " of " << nv);
    for (int a = 0; a < set.size(); ++a) {
      const bezier::MultiIndex& i = set[a];
      Key key;
      key.fill({-1, 0});
      int nonzero = 0;
      for (int k = 0; k <= dim; ++k)
        if (i[k] > 0) key[nonzero++] = {v[k], i[k]};
      if (nonzero == 1) {  // a corner: the vertex itself
        mesh.elements.push_back(key[0].first);
        continue;
      }
      std::sort(key.begin(), key.begin() + nonzero);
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

}  // namespace codt::mesh
