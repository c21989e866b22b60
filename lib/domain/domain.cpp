#include "domain/domain.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "core/verify.hpp"

namespace codt::domain {

double boundary_cell_measure(const BoundaryMesh& m, int c) {
  const int d = m.dim;
  const double* a = &m.vertices[m.cells[c * d] * d];
  const double* b = &m.vertices[m.cells[c * d + 1] * d];
  if (d == 2) return std::hypot(b[0] - a[0], b[1] - a[1]);
  const double* p = &m.vertices[m.cells[c * d + 2] * d];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  return 0.5 * std::sqrt(std::pow(u[1] * v[2] - u[2] * v[1], 2) + std::pow(u[2] * v[0] - u[0] * v[2], 2) +
                         std::pow(u[0] * v[1] - u[1] * v[0], 2));
}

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
  for (int c = 0; c < ncells; ++c) total += boundary_cell_measure(mesh, c);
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
  for (int c = 0; c < ncells; ++c) cumulative[c] = (total += boundary_cell_measure(mesh, c));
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

namespace codt::domain {

std::vector<std::vector<Point>> crease_polylines(const SharpFeatures& features) {
  // Points numbered in sorted order; each vertex lists its crease edges.
  std::map<Point, int> id;
  for (const auto& e : features.crease_edges) id.emplace(e[0], 0), id.emplace(e[1], 0);
  std::vector<Point> points;
  for (auto& [p, i] : id) i = static_cast<int>(points.size()), points.push_back(p);
  std::vector<std::vector<std::pair<int, int>>> incident(points.size());  // (other end, edge)
  for (size_t k = 0; k < features.crease_edges.size(); ++k) {
    const int a = id[features.crease_edges[k][0]], b = id[features.crease_edges[k][1]];
    incident[a].push_back({b, static_cast<int>(k)});
    incident[b].push_back({a, static_cast<int>(k)});
  }
  std::vector<char> used(features.crease_edges.size(), 0);
  std::vector<std::vector<Point>> out;
  auto walk = [&](int start, std::pair<int, int> first) {
    std::vector<Point> line{points[start]};
    for (std::pair<int, int> step = first;;) {
      used[step.second] = 1;
      line.push_back(points[step.first]);
      const auto& next = incident[step.first];
      if (next.size() != 2) break;  // a corner or an end
      const auto it = std::find_if(next.begin(), next.end(), [&](const auto& n) { return !used[n.second]; });
      if (it == next.end()) break;  // a closed loop is back at its start
      step = *it;
    }
    out.push_back(std::move(line));
  };
  for (size_t v = 0; v < points.size(); ++v)  // open chains from their corners and ends
    if (incident[v].size() != 2)
      for (const auto& e : incident[v])
        if (!used[e.second]) walk(static_cast<int>(v), e);
  for (size_t v = 0; v < points.size(); ++v)  // what is left are closed loops
    for (const auto& e : incident[v])
      if (!used[e.second]) walk(static_cast<int>(v), e);
  return out;
}

double distance(const double* a, const double* b, int dim) {
  double s = 0.0;
  for (int r = 0; r < dim; ++r) s += (a[r] - b[r]) * (a[r] - b[r]);
  return std::sqrt(s);
}

Point closest_point_on_segment(const double* p, const double* a, const double* b) {
  double ab[3], ap[3];
  for (int r = 0; r < 3; ++r) ab[r] = b[r] - a[r], ap[r] = p[r] - a[r];
  const double len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  const double t = len2 > 0 ? std::clamp((ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / len2, 0.0, 1.0) : 0.0;
  return {a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]};
}

double point_segment_distance(const double* p, const double* a, const double* b) {
  return distance(p, closest_point_on_segment(p, a, b).data(), 3);
}

double polyline_length(const std::vector<Point>& polyline) {
  double length = 0.0;
  for (size_t i = 1; i < polyline.size(); ++i)
    length += std::sqrt(std::pow(polyline[i][0] - polyline[i - 1][0], 2) + std::pow(polyline[i][1] - polyline[i - 1][1], 2) +
                        std::pow(polyline[i][2] - polyline[i - 1][2], 2));
  return length;
}

}  // namespace codt::domain
