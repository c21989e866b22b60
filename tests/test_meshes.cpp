#include "test_meshes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>

#include "bezier/multi_index.hpp"

namespace codt::testing {
namespace {

double signed_volume(int dim, const double* v, const int* ids) {
  auto p = [&](int k, int r) { return v[ids[k] * dim + r] - v[ids[0] * dim + r]; };
  if (dim == 2) return p(1, 0) * p(2, 1) - p(1, 1) * p(2, 0);
  return p(1, 0) * (p(2, 1) * p(3, 2) - p(2, 2) * p(3, 1)) - p(1, 1) * (p(2, 0) * p(3, 2) - p(2, 2) * p(3, 0)) +
         p(1, 2) * (p(2, 0) * p(3, 1) - p(2, 1) * p(3, 0));
}

}  // namespace

SimplexMesh make_box_mesh(int dim, int cells, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> shift(-jitter, jitter);
  SimplexMesh m;
  m.dim = dim;
  const int side = cells + 1;
  const int nv = dim == 2 ? side * side : side * side * side;
  const double h = 1.0 / cells;
  for (int id = 0; id < nv; ++id) {
    int c[3] = {id % side, (id / side) % side, id / (side * side)};
    for (int r = 0; r < dim; ++r) {
      const bool interior = c[r] > 0 && c[r] < cells;
      bool all_interior = true;
      for (int t = 0; t < dim; ++t) all_interior &= c[t] > 0 && c[t] < cells;
      m.vertices.push_back(c[r] * h + (interior && all_interior ? shift(rng) * h : 0.0));
    }
  }
  auto vertex = [&](int x, int y, int z) { return x + side * (y + side * z); };
  std::array<int, 3> axes = {0, 1, 2};
  const int ncells = dim == 2 ? cells * cells : cells * cells * cells;
  for (int cell = 0; cell < ncells; ++cell) {
    const int base[3] = {cell % cells, (cell / cells) % cells, dim == 3 ? cell / (cells * cells) : 0};
    std::array<int, 3> perm = axes;
    do {
      if (dim == 2 && perm[2] != 2) continue;  // 2D: the two orders of (x, y)
      int p[3] = {base[0], base[1], base[2]};
      std::vector<int> simplex = {vertex(p[0], p[1], p[2])};
      for (int k = 0; k < dim; ++k) {
        ++p[perm[k]];
        simplex.push_back(vertex(p[0], p[1], p[2]));
      }
      if (signed_volume(dim, m.vertices.data(), simplex.data()) < 0) std::swap(simplex[1], simplex[2]);
      m.simplices.insert(m.simplices.end(), simplex.begin(), simplex.end());
    } while (std::next_permutation(perm.begin(), perm.end()));
  }
  return m;
}

std::vector<double> random_simplex(int dim, std::mt19937& rng) {
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  const int ids[4] = {0, 1, 2, 3};
  for (;;) {
    std::vector<double> v((dim + 1) * dim);
    for (double& x : v) x = coord(rng);
    double vol = signed_volume(dim, v.data(), ids);
    if (std::abs(vol) < 0.05) continue;
    if (vol < 0)
      for (int r = 0; r < dim; ++r) std::swap(v[1 * dim + r], v[2 * dim + r]);
    return v;
  }
}

std::vector<double> random_curved_element(int dim, int order, double curving, std::mt19937& rng) {
  const std::vector<double> v = random_simplex(dim, rng);
  const bezier::MultiIndexSet set(dim, order);
  std::uniform_real_distribution<double> shift(-curving, curving);
  std::vector<double> ctrl;
  for (int a = 0; a < set.size(); ++a) {
    bool corner = false;
    for (int k = 0; k <= dim; ++k) corner |= set[a][k] == order;
    for (int r = 0; r < dim; ++r) {
      double x = 0.0;
      for (int k = 0; k <= dim; ++k) x += static_cast<double>(set[a][k]) / order * v[k * dim + r];
      ctrl.push_back(x + (corner ? 0.0 : shift(rng)));
    }
  }
  return ctrl;
}

mesh::BezierMesh make_curved_box_mesh(int dim, int order, int cells, double jitter, double curving, unsigned seed) {
  const SimplexMesh m = make_box_mesh(dim, cells, jitter, seed);
  mesh::BezierMesh bezier = mesh::make_straight_bezier_mesh(dim, order, m.vertices, m.simplices);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> shift(-curving / cells, curving / cells);
  const int nv = static_cast<int>(m.vertices.size()) / dim;
  for (size_t k = static_cast<size_t>(nv) * dim; k < bezier.control_points.size(); ++k) bezier.control_points[k] += shift(rng);
  return bezier;
}

double WavySizing::value_and_gradient(const double* x, double* grad) const {
  const double z = x[dim_ - 1];
  const double s = std::sin(2 * x[0]), c = std::cos(3 * x[1]);
  grad[0] = 0.6 * std::cos(2 * x[0]) * c;
  grad[1] = -0.9 * s * std::sin(3 * x[1]);
  if (dim_ == 3) grad[2] = 0.4 * z;
  else grad[1] += 0.4 * z;
  return 1.0 + 0.3 * s * c + 0.2 * z * z;
}

void write_torus_off(const std::string& path, double R, double r, int nu, int nv) {
  std::ofstream off(path);
  off.precision(17);
  off << "OFF\n" << nu * nv << " " << 2 * nu * nv << " 0\n";
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      off << (R + r * std::cos(v)) * std::cos(u) << " " << (R + r * std::cos(v)) * std::sin(u) << " " << r * std::sin(v) << "\n";
    }
  const auto id = [&](int i, int j) { return (i % nu) * nv + j % nv; };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      off << "3 " << id(i, j) << " " << id(i + 1, j) << " " << id(i + 1, j + 1) << "\n";
      off << "3 " << id(i, j) << " " << id(i + 1, j + 1) << " " << id(i, j + 1) << "\n";
    }
}

}  // namespace codt::testing
