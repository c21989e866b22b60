#include "report/quality.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "domain/boundary_tree.hpp"

namespace codt::report {
namespace {

using V3 = std::array<double, 3>;

V3 sub(const double* a, const double* b, int d) { return {a[0] - b[0], a[1] - b[1], d == 3 ? a[2] - b[2] : 0.0}; }
V3 cross(const V3& a, const V3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const V3& a) { return std::sqrt(dot(a, a)); }
double degrees(double cosine) { return std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / M_PI; }

}  // namespace

ProxyQuality proxy_quality(int d, const std::vector<double>& x, const std::vector<int>& simplices) {
  ProxyQuality q;
  const int n = static_cast<int>(simplices.size()) / (d + 1);
  for (int s = 0; s < n; ++s) {
    const int* v = &simplices[s * (d + 1)];
    const double* p[4];
    for (int k = 0; k <= d; ++k) p[k] = &x[v[k] * d];
    double lo = 180.0, hi = 0.0, sj = INFINITY;
    if (d == 2) {
      for (int k = 0; k < 3; ++k) {
        const V3 a = sub(p[(k + 1) % 3], p[k], 2), b = sub(p[(k + 2) % 3], p[k], 2);
        const double angle = degrees(dot(a, b) / (norm(a) * norm(b)));
        lo = std::min(lo, angle), hi = std::max(hi, angle);
        sj = std::min(sj, cross(a, b)[2] / (norm(a) * norm(b)) * 2 / std::sqrt(3.0));  // regular: sin 60° → 1
      }
    } else {
      // Dihedral angle at edge (i, j): between the faces (i, j, k) and (i, j, l).
      static const int edges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}, {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
      for (const auto& e : edges) {
        const V3 axis = sub(p[e[1]], p[e[0]], 3);
        V3 a = sub(p[e[2]], p[e[0]], 3), b = sub(p[e[3]], p[e[0]], 3);
        const double t = 1.0 / dot(axis, axis);  // keep the components orthogonal to the edge
        const double ta = dot(a, axis) * t, tb = dot(b, axis) * t;
        for (int r = 0; r < 3; ++r) a[r] -= ta * axis[r], b[r] -= tb * axis[r];
        const double angle = degrees(dot(a, b) / (norm(a) * norm(b)));
        lo = std::min(lo, angle), hi = std::max(hi, angle);
      }
      for (int k = 0; k < 4; ++k) {  // corner k: det(e1, e2, e3) / (|e1||e2||e3|), √2 for the regular tetrahedron
        const V3 e1 = sub(p[(k + 1) % 4], p[k], 3), e2 = sub(p[(k + 2) % 4], p[k], 3), e3 = sub(p[(k + 3) % 4], p[k], 3);
        const double sign = k % 2 == 0 ? 1.0 : -1.0;  // (k+1, k+2, k+3) is an odd permutation for odd k
        sj = std::min(sj, sign * dot(e1, cross(e2, e3)) / (norm(e1) * norm(e2) * norm(e3)) * std::sqrt(2.0));
      }
    }
    q.min_angle_deg = std::min(q.min_angle_deg, lo);
    q.max_angle_deg = std::max(q.max_angle_deg, hi);
    q.below_20_deg += lo < 20.0;
    q.scaled_jacobian.push_back(sj);
    q.min_scaled_jacobian = std::min(q.min_scaled_jacobian, sj);
  }
  return q;
}

Hausdorff boundary_hausdorff(const domain::Domain& domain, const std::vector<double>& x, const std::vector<int>& faces,
                             int per_edge, int domain_samples, unsigned seed) {
  const int d = domain.dimension();
  Hausdorff h;
  // Mesh to domain: a lattice of barycentric points on every face.
  std::vector<std::array<double, 3>> lattice;
  for (int i = 0; i <= per_edge; ++i)
    for (int j = 0; j <= (d == 3 ? per_edge - i : 0); ++j) {
      const double a = static_cast<double>(i) / per_edge, b = static_cast<double>(j) / per_edge;
      lattice.push_back({1 - a - b, a, b});
    }
  const int nfaces = static_cast<int>(faces.size()) / d;
  std::vector<double> worst(nfaces, 0.0), sum(nfaces, 0.0);
#pragma omp parallel for schedule(static)
  for (int f = 0; f < nfaces; ++f)
    for (const auto& w : lattice) {
      double p[3] = {0, 0, 0};
      for (int k = 0; k < d; ++k)
        for (int r = 0; r < d; ++r) p[r] += w[k] * x[faces[f * d + k] * d + r];
      const double dist = domain.project(p).distance;
      worst[f] = std::max(worst[f], dist);
      sum[f] += dist;
    }
  double total = 0.0;
  for (int f = 0; f < nfaces; ++f) h.mesh_to_domain = std::max(h.mesh_to_domain, worst[f]), total += sum[f];
  const double count_mesh = static_cast<double>(nfaces) * lattice.size();
  // Domain to mesh: domain samples against the faces.
  domain::BoundaryMesh boundary;
  boundary.dim = d;
  boundary.vertices = x;
  boundary.cells = faces;
  const domain::BoundaryTree tree(boundary);
  const std::vector<double> samples = domain.boundary_samples(domain_samples, seed);
  std::vector<double> dist(domain_samples);
#pragma omp parallel for schedule(static)
  for (int s = 0; s < domain_samples; ++s) dist[s] = tree.closest(&samples[s * d]).distance;
  for (double v : dist) h.domain_to_mesh = std::max(h.domain_to_mesh, v), total += v;
  h.mean = total / (count_mesh + domain_samples);
  return h;
}

}  // namespace codt::report
