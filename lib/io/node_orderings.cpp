#include "io/node_orderings.hpp"

#include <array>

#include "core/verify.hpp"

namespace codt::io {
namespace {

using bezier::MultiIndex;

MultiIndex add(MultiIndex a, const MultiIndex& b, int times = 1) {
  for (int k = 0; k < 4; ++k) a[k] += times * b[k];
  return a;
}
MultiIndex step(const MultiIndex& from, const MultiIndex& to, int order) {  // (to - from) / order
  MultiIndex s{0, 0, 0, 0};
  for (int k = 0; k < 4; ++k) s[k] = (to[k] - from[k]) / order;
  return s;
}

// The nodes of an order-m sub-simplex with corners c (lattice points), in the file's recursive order.
struct Layout {
  std::vector<std::array<int, 2>> edges;
  std::vector<std::array<int, 3>> faces;
};

void simplex_nodes(int dim, int m, const std::vector<MultiIndex>& c, const Layout& tet, std::vector<MultiIndex>& out);

void edge_interior(const MultiIndex& a, const MultiIndex& b, int m, std::vector<MultiIndex>& out) {
  const MultiIndex s = step(a, b, m);
  for (int k = 1; k < m; ++k) out.push_back(add(a, s, k));
}

// Interior of a triangle (a, b, c) of order m: the order m-3 triangle in the frame (a; b - a, c - a).
void triangle_interior(const MultiIndex& a, const MultiIndex& b, const MultiIndex& c, int m, const Layout& tet, std::vector<MultiIndex>& out) {
  if (m < 3) return;
  const MultiIndex u = step(a, b, m), v = step(a, c, m);
  const MultiIndex origin = add(add(a, u), v);
  simplex_nodes(2, m - 3, {origin, add(origin, u, m - 3), add(origin, v, m - 3)}, tet, out);
}

void simplex_nodes(int dim, int m, const std::vector<MultiIndex>& c, const Layout& tet, std::vector<MultiIndex>& out) {
  if (m < 0) return;
  if (m == 0) {
    out.push_back(c[0]);
    return;
  }
  for (int k = 0; k <= dim; ++k) out.push_back(c[k]);
  if (dim == 1) {
    edge_interior(c[0], c[1], m, out);
    return;
  }
  static const Layout triangle{{{0, 1}, {1, 2}, {2, 0}}, {}};
  const Layout& layout = dim == 2 ? triangle : tet;
  for (const auto& e : layout.edges) edge_interior(c[e[0]], c[e[1]], m, out);
  if (dim == 2) {
    triangle_interior(c[0], c[1], c[2], m, tet, out);
    return;
  }
  for (const auto& f : layout.faces) triangle_interior(c[f[0]], c[f[1]], c[f[2]], m, tet, out);
  if (m < 4) return;
  const MultiIndex origin = add(add(add(c[0], step(c[0], c[1], m)), step(c[0], c[2], m)), step(c[0], c[3], m));
  std::vector<MultiIndex> inner{origin};
  for (int k = 1; k <= 3; ++k) inner.push_back(add(origin, step(c[0], c[k], m), m - 4));
  simplex_nodes(3, m - 4, inner, tet, out);
}

std::vector<MultiIndex> order_of(int dim, int order, const Layout& tet) {
  CODT_VERIFY(dim >= 1 && dim <= 3 && order >= 1, "no node order for dimension " << dim << ", order " << order);
  std::vector<MultiIndex> corners;
  for (int k = 0; k <= dim; ++k) {
    MultiIndex c{0, 0, 0, 0};
    c[k] = order;
    corners.push_back(c);
  }
  std::vector<MultiIndex> out;
  simplex_nodes(dim, order, corners, tet, out);
  return out;
}

}  // namespace

std::vector<bezier::MultiIndex> gmsh_node_order(int dim, int order) {
  static const Layout tet{{{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {3, 1, 2}}};
  return order_of(dim, order, tet);
}

std::vector<bezier::MultiIndex> vtk_node_order(int dim, int order) {
  static const Layout tet{{{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}}, {{0, 1, 3}, {2, 3, 1}, {0, 3, 2}, {0, 2, 1}}};
  return order_of(dim, order, tet);
}

namespace {
// Complete simplex types for orders 1..5: lines, triangles, tetrahedra (FORMATS.md).
constexpr int kTypes[3][5] = {{1, 8, 26, 27, 28}, {2, 9, 21, 23, 25}, {4, 11, 29, 30, 31}};
}  // namespace

int gmsh_element_type(int dim, int order) {
  CODT_VERIFY(dim >= 1 && dim <= 3 && order >= 1 && order <= 5, "no Gmsh element type for dimension " << dim << ", order " << order);
  return kTypes[dim - 1][order - 1];
}

bool gmsh_simplex_type(int type, int* dim, int* order) {
  for (int d = 0; d < 3; ++d)
    for (int n = 0; n < 5; ++n)
      if (kTypes[d][n] == type) {
        *dim = d + 1, *order = n + 1;
        return true;
      }
  return false;
}

}  // namespace codt::io
