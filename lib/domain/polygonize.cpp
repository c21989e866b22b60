#include "domain/polygonize.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace codt::domain {
namespace {

struct Grid {
  int dim;
  std::array<int, 3> n{1, 1, 1};  // nodes per axis
  Point origin;
  double h;
  long node(int i, int j, int k) const { return i + static_cast<long>(n[0]) * (j + static_cast<long>(n[1]) * k); }
  Point position(long id) const {
    const long i = id % n[0], j = (id / n[0]) % n[1], k = id / (static_cast<long>(n[0]) * n[1]);
    return {origin[0] + i * h, origin[1] + j * h, dim == 3 ? origin[2] + k * h : 0.0};
  }
};

class Builder {
 public:
  Builder(const Grid& grid, const std::vector<double>& values) : grid_(grid), values_(values) { mesh_.dim = grid.dim; }

  // One simplex of the grid (dim + 1 node ids): emits the piece of the level set inside it.
  void simplex(const long* nodes) {
    const int d = grid_.dim;
    std::vector<long> neg, pos;
    for (int k = 0; k <= d; ++k) (values_[nodes[k]] < 0 ? neg : pos).push_back(nodes[k]);
    if (neg.empty() || pos.empty()) return;
    if (d == 2) {
      const long a = neg.size() == 1 ? neg[0] : pos[0];  // the lone vertex
      const std::vector<long>& others = neg.size() == 1 ? pos : neg;
      emit({crossing(a, others[0]), crossing(a, others[1])}, neg, pos);
    } else if (neg.size() == 2) {
      const int p = crossing(neg[0], pos[0]), q = crossing(neg[0], pos[1]), r = crossing(neg[1], pos[1]),
                s = crossing(neg[1], pos[0]);
      emit({p, q, r}, neg, pos);
      emit({p, r, s}, neg, pos);
    } else {
      const long a = neg.size() == 1 ? neg[0] : pos[0];
      const std::vector<long>& others = neg.size() == 1 ? pos : neg;
      emit({crossing(a, others[0]), crossing(a, others[1]), crossing(a, others[2])}, neg, pos);
    }
  }

  BoundaryMesh take() { return std::move(mesh_); }

 private:
  // The level-set vertex on grid edge (a, b), shared by every simplex around that edge.
  int crossing(long a, long b) {
    const std::uint64_t key = static_cast<std::uint64_t>(std::min(a, b)) << 32 | static_cast<std::uint64_t>(std::max(a, b));
    auto [it, inserted] = vertex_of_edge_.try_emplace(key, static_cast<int>(mesh_.vertices.size()) / grid_.dim);
    if (inserted) {
      const double fa = values_[a], fb = values_[b];
      const double t = fa / (fa - fb);
      const Point pa = grid_.position(a), pb = grid_.position(b);
      for (int r = 0; r < grid_.dim; ++r) mesh_.vertices.push_back(pa[r] + t * (pb[r] - pa[r]));
    }
    return it->second;
  }

  // Appends a cell, flipped if needed so that its normal points from the f < 0 nodes to the f >= 0 ones.
  void emit(std::array<int, 3> cell, const std::vector<long>& neg, const std::vector<long>& pos) {
    const int d = grid_.dim;
    Point out{0, 0, 0};
    for (long v : pos) {
      const Point p = grid_.position(v);
      for (int r = 0; r < d; ++r) out[r] += p[r] / pos.size();
    }
    for (long v : neg) {
      const Point p = grid_.position(v);
      for (int r = 0; r < d; ++r) out[r] -= p[r] / neg.size();
    }
    auto at = [&](int id, int r) { return mesh_.vertices[id * d + r]; };
    double dot = 0.0;
    if (d == 2) {
      dot = (at(cell[1], 1) - at(cell[0], 1)) * out[0] - (at(cell[1], 0) - at(cell[0], 0)) * out[1];
    } else {
      double u[3], v[3];
      for (int r = 0; r < 3; ++r) u[r] = at(cell[1], r) - at(cell[0], r), v[r] = at(cell[2], r) - at(cell[0], r);
      dot = (u[1] * v[2] - u[2] * v[1]) * out[0] + (u[2] * v[0] - u[0] * v[2]) * out[1] + (u[0] * v[1] - u[1] * v[0]) * out[2];
    }
    if (dot < 0) std::swap(cell[0], cell[1]);
    for (int k = 0; k < d; ++k) mesh_.cells.push_back(cell[k]);
  }

  const Grid& grid_;
  const std::vector<double>& values_;
  BoundaryMesh mesh_;
  std::unordered_map<std::uint64_t, int> vertex_of_edge_;
};

}  // namespace

Polygonization polygonize(const std::function<double(const double*)>& f, int dim, const BoundingBox& box, int cells) {
  Grid grid;
  grid.dim = dim;
  double longest = 0.0;
  for (int r = 0; r < dim; ++r) longest = std::max(longest, box.max[r] - box.min[r]);
  grid.h = longest / cells;
  for (int r = 0; r < dim; ++r) {
    grid.n[r] = std::max(2, static_cast<int>(std::ceil((box.max[r] - box.min[r]) / grid.h - 1e-9)) + 1);
    grid.origin[r] = box.min[r];
  }
  const long total = static_cast<long>(grid.n[0]) * grid.n[1] * grid.n[2];
  std::vector<double> values(total);
#pragma omp parallel for schedule(static)
  for (long id = 0; id < total; ++id) {
    const Point p = grid.position(id);
    values[id] = f(p.data());
  }
  Polygonization out;
  for (long id = 0; id < total; ++id) {
    const Point p = grid.position(id);
    if (!std::isfinite(values[id]) && !out.nonfinite) out.nonfinite = true, out.nonfinite_point = p;
    if (values[id] < 0) {
      out.any_inside = true;
      const long i = id % grid.n[0], j = (id / grid.n[0]) % grid.n[1], k = id / (static_cast<long>(grid.n[0]) * grid.n[1]);
      const bool on_box = i == 0 || i == grid.n[0] - 1 || j == 0 || j == grid.n[1] - 1 ||
                          (dim == 3 && (k == 0 || k == grid.n[2] - 1));
      if (on_box && !out.touches_box) out.touches_box = true, out.touch_point = p;
    }
  }
  if (out.nonfinite) return out;
  Builder builder(grid, values);
  std::array<int, 3> axes = {0, 1, 2};
  const int kmax = dim == 3 ? grid.n[2] - 1 : 1;
  for (int k = 0; k < kmax; ++k)
    for (int j = 0; j < grid.n[1] - 1; ++j)
      for (int i = 0; i < grid.n[0] - 1; ++i) {
        std::array<int, 3> perm = axes;
        do {  // Kuhn simplices of the cell: walk from its lowest corner one axis at a time
          if (dim == 2 && perm[2] != 2) continue;
          int c[3] = {i, j, k};
          long nodes[4] = {grid.node(c[0], c[1], c[2])};
          for (int s = 0; s < dim; ++s) {
            ++c[perm[s]];
            nodes[s + 1] = grid.node(c[0], c[1], c[2]);
          }
          builder.simplex(nodes);
        } while (std::next_permutation(perm.begin(), perm.end()));
      }
  out.mesh = builder.take();
  return out;
}

int count_boundary_components(const BoundaryMesh& mesh) {
  const int nv = static_cast<int>(mesh.vertices.size()) / mesh.dim;
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<bool> used(nv, false);
  for (size_t c = 0; c < mesh.cells.size(); c += mesh.dim)
    for (int k = 0; k < mesh.dim; ++k) {
      used[mesh.cells[c + k]] = true;
      parent[find(mesh.cells[c + k])] = find(mesh.cells[c]);
    }
  int components = 0;
  for (int v = 0; v < nv; ++v) components += used[v] && find(v) == v;
  return components;
}

}  // namespace codt::domain
