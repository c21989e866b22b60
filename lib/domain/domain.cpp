#include "domain/domain.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/verify.hpp"

namespace codt::domain {
namespace {

// Measure (length or area) of boundary cell c.
double cell_measure(const BoundaryMesh& m, int c) {
  const int d = m.dim;
  const double* a = &m.vertices[m.cells[c * d] * d];
  const double* b = &m.vertices[m.cells[c * d + 1] * d];
  if (d == 2) return std::hypot(b[0] - a[0], b[1] - a[1]);
  const double* p = &m.vertices[m.cells[c * d + 2] * d];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  return 0.5 * std::sqrt(std::pow(u[1] * v[2] - u[2] * v[1], 2) + std::pow(u[2] * v[0] - u[0] * v[2], 2) +
                         std::pow(u[0] * v[1] - u[1] * v[0], 2));
}

}  // namespace

double BoundingBox::diagonal() const {
  return std::sqrt(std::pow(max[0] - min[0], 2) + std::pow(max[1] - min[1], 2) + std::pow(max[2] - min[2], 2));
}

double Domain::distance_to_boundary(const double* x) const {
  const Point c = closest_point(x);
  double s = 0.0;
  for (int r = 0; r < dimension(); ++r) s += (x[r] - c[r]) * (x[r] - c[r]);
  return std::sqrt(s);
}

double boundary_mesh_measure(const BoundaryMesh& mesh) {
  double total = 0.0;
  const int ncells = static_cast<int>(mesh.cells.size()) / mesh.dim;
  for (int c = 0; c < ncells; ++c) total += cell_measure(mesh, c);
  return total;
}

double boundary_mesh_enclosed_volume(const BoundaryMesh& m) {
  const int d = m.dim;
  const int ncells = static_cast<int>(m.cells.size()) / d;
  double total = 0.0;
  for (int c = 0; c < ncells; ++c) {
    const double* a = &m.vertices[m.cells[c * d] * d];
    const double* b = &m.vertices[m.cells[c * d + 1] * d];
    if (d == 2) {
      total += 0.5 * (a[0] * b[1] - a[1] * b[0]);  // shoelace
    } else {
      const double* p = &m.vertices[m.cells[c * d + 2] * d];
      total += (a[0] * (b[1] * p[2] - b[2] * p[1]) - a[1] * (b[0] * p[2] - b[2] * p[0]) +
                a[2] * (b[0] * p[1] - b[1] * p[0])) / 6.0;
    }
  }
  return total;
}

std::vector<double> sample_boundary_mesh(const BoundaryMesh& mesh, int n, unsigned seed) {
  const int d = mesh.dim;
  const int ncells = static_cast<int>(mesh.cells.size()) / d;
  CODT_VERIFY(ncells > 0, "the boundary has no faces to sample");
  std::vector<double> cumulative(ncells);
  double total = 0.0;
  for (int c = 0; c < ncells; ++c) cumulative[c] = (total += cell_measure(mesh, c));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> out;
  out.reserve(static_cast<size_t>(n) * d);
  for (int s = 0; s < n; ++s) {
    const int c = static_cast<int>(std::lower_bound(cumulative.begin(), cumulative.end(), unit(rng) * total) -
                                   cumulative.begin());
    const int cell = std::min(c, ncells - 1);
    double w[3];
    if (d == 2) {
      w[1] = unit(rng);
      w[0] = 1 - w[1];
    } else {  // uniform on a triangle: reflect the unit square's upper half
      double r1 = unit(rng), r2 = unit(rng);
      if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
      w[0] = 1 - r1 - r2, w[1] = r1, w[2] = r2;
    }
    for (int r = 0; r < d; ++r) {
      double x = 0.0;
      for (int k = 0; k < d; ++k) x += w[k] * mesh.vertices[mesh.cells[cell * d + k] * d + r];
      out.push_back(x);
    }
  }
  return out;
}

}  // namespace codt::domain
