#include "report/quality.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "bezier/bernstein.hpp"
#include "bezier/multi_index.hpp"
#include "domain/boundary_tree.hpp"
#include "domain/point_index.hpp"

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

Certificates certify(const mesh::BezierMesh& mesh) {
  const bezier::MultiIndexSet set(mesh.dim, mesh.order);
  Certificates c;
  c.signs.resize(mesh.num_elements());
#pragma omp parallel for schedule(dynamic, 64)
  for (int e = 0; e < mesh.num_elements(); ++e) {
    c.signs[e] = bezier::classify_jacobian(set, mesh::element_control_points(mesh, e).data());
  }
  for (bezier::JacobianSign s : c.signs) {
    c.valid += s == bezier::JacobianSign::certified_valid;
    c.invalid += s == bezier::JacobianSign::invalid;
    c.uncertain += s == bezier::JacobianSign::uncertain;
  }
  return c;
}

std::string to_string(bezier::JacobianSign sign) {
  switch (sign) {
    case bezier::JacobianSign::certified_valid: return "certified valid";
    case bezier::JacobianSign::invalid: return "invalid";
    default: return "uncertain";
  }
}

ScaledJacobianSampler::ScaledJacobianSampler(int dim, int order) : dim_(dim), nctrl_(bezier::MultiIndexSet(dim, order).size()) {
  const bezier::MultiIndexSet set(dim, order), samples(dim, 2 * order);
  nsamples_ = samples.size();
  deriv_.resize(static_cast<size_t>(nsamples_) * nctrl_ * (dim + 1));
  for (int q = 0; q < nsamples_; ++q) {
    double u[4];
    for (int k = 0; k <= dim; ++k) u[k] = static_cast<double>(samples[q][k]) / (2 * order);
    bezier::bernstein_barycentric_derivatives(set, u, &deriv_[static_cast<size_t>(q) * nctrl_ * (dim + 1)]);  // Eq. (7-8)
  }
}

double ScaledJacobianSampler::operator()(const mesh::BezierMesh& mesh, int e) const {
  const int d = dim_;
  const double regular = d == 3 ? std::sqrt(2.0) : 2 / std::sqrt(3.0);
  double worst = INFINITY;
  for (int q = 0; q < nsamples_; ++q) {
    V3 D[4] = {};  // ∂φ/∂u_k
    for (int a = 0; a < nctrl_; ++a) {
      const double* c = &mesh.control_points[mesh.elements[static_cast<size_t>(e) * nctrl_ + a] * d];
      const double* g = &deriv_[(static_cast<size_t>(q) * nctrl_ + a) * (d + 1)];
      for (int k = 0; k <= d; ++k)
        for (int r = 0; r < d; ++r) D[k][r] += g[k] * c[r];
    }
    for (int k = 0; k <= d; ++k) {
      V3 t[3];
      for (int j = 1; j <= d; ++j)
        for (int r = 0; r < 3; ++r) t[j - 1][r] = D[(k + j) % (d + 1)][r] - D[k][r];
      double sj;
      if (d == 2) {
        sj = cross(t[0], t[1])[2] / (norm(t[0]) * norm(t[1]));
      } else {
        const double sign = k % 2 == 0 ? 1.0 : -1.0;  // (k+1, k+2, k+3) is an odd permutation for odd k
        sj = sign * dot(t[0], cross(t[1], t[2])) / (norm(t[0]) * norm(t[1]) * norm(t[2]));
      }
      worst = std::min(worst, sj * regular);
    }
  }
  return worst;
}

std::vector<double> element_scaled_jacobians(const mesh::BezierMesh& mesh) {
  const ScaledJacobianSampler sampler(mesh.dim, mesh.order);
  std::vector<double> out(mesh.num_elements());
#pragma omp parallel for schedule(static)
  for (int e = 0; e < mesh.num_elements(); ++e) out[e] = sampler(mesh, e);
  return out;
}

domain::BoundaryMesh refine_boundary(const mesh::BezierMesh& mesh, const std::vector<int>& faces, const std::vector<int>& face_element,
                                     int per_edge) {
  const int d = mesh.dim;
  const bezier::MultiIndexSet face_set(d - 1, mesh.order), lattice(d - 1, per_edge);
  std::vector<double> values(static_cast<size_t>(lattice.size()) * face_set.size());
  for (int l = 0; l < lattice.size(); ++l) {
    double v[3];
    for (int m = 0; m < d; ++m) v[m] = static_cast<double>(lattice[l][m]) / per_edge;
    bezier::bernstein_values(face_set, v, &values[static_cast<size_t>(l) * face_set.size()]);  // Eq. (6)
  }
  // The small cells of the lattice, as lattice indices: segments in 2D; "up" and "down" triangles in 3D.
  std::vector<int> cells;
  for (int l = 0; l < lattice.size(); ++l) {
    const bezier::MultiIndex& i = lattice[l];
    if (d == 2) {
      if (i[0] > 0) cells.insert(cells.end(), {l, lattice.index_of({i[0] - 1, i[1] + 1, 0, 0})});
      continue;
    }
    if (i[0] > 0) {
      cells.insert(cells.end(), {l, lattice.index_of({i[0] - 1, i[1] + 1, i[2], 0}), lattice.index_of({i[0] - 1, i[1], i[2] + 1, 0})});
      if (i[1] > 0)
        cells.insert(cells.end(), {lattice.index_of({i[0], i[1] - 1, i[2] + 1, 0}), l, lattice.index_of({i[0] - 1, i[1], i[2] + 1, 0})});
    }
  }
  domain::BoundaryMesh out;
  out.dim = d;
  const int nfaces = static_cast<int>(face_element.size());
  for (int f = 0; f < nfaces; ++f) {
    const std::vector<int> ids = mesh::face_control_points(mesh, face_element[f], &faces[f * d]);
    const int first = static_cast<int>(out.vertices.size()) / d;
    for (int l = 0; l < lattice.size(); ++l)
      for (int r = 0; r < d; ++r) {
        double x = 0.0;
        for (size_t j = 0; j < ids.size(); ++j) x += values[static_cast<size_t>(l) * ids.size() + j] * mesh.control_points[ids[j] * d + r];
        out.vertices.push_back(x);
      }
    for (int c : cells) out.cells.push_back(first + c);
  }
  return out;
}

namespace {

// The closest point to p of a curved face (control points c, face set `set`), from face parameters v
// (dim barycentrics): Gauss-Newton on |φ(v) - p|², kept inside the face. Returns the distance.
double curved_face_distance(const bezier::MultiIndexSet& set, const std::vector<double>& c, int d, const double* p, double* v) {
  const int nf = set.size();
  std::vector<double> b(nf), db(static_cast<size_t>(nf) * d);
  double best = INFINITY;
  for (int it = 0; it < 8; ++it) {
    bezier::bernstein_values(set, v, b.data());                   // Eq. (6)
    bezier::bernstein_barycentric_derivatives(set, v, db.data());  // Eq. (7-8)
    double x[3] = {0, 0, 0}, t[2][3] = {{0, 0, 0}, {0, 0, 0}};
    for (int j = 0; j < nf; ++j)
      for (int r = 0; r < d; ++r) {
        x[r] += b[j] * c[j * d + r];
        for (int m = 1; m < d; ++m) t[m - 1][r] += (db[j * d + m] - db[j * d]) * c[j * d + r];
      }
    double e[3], dist = 0.0;
    for (int r = 0; r < d; ++r) e[r] = p[r] - x[r], dist += e[r] * e[r];
    best = std::min(best, std::sqrt(dist));
    // Normal equations (TᵀT) δ = Tᵀ e for the d-1 parameters v_1..v_{d-1}.
    double step[2] = {0, 0};
    if (d == 2) {
      const double tt = dot(V3{t[0][0], t[0][1], 0}, V3{t[0][0], t[0][1], 0});
      if (tt > 0) step[0] = (t[0][0] * e[0] + t[0][1] * e[1]) / tt;
    } else {
      const V3 t0{t[0][0], t[0][1], t[0][2]}, t1{t[1][0], t[1][1], t[1][2]}, ev{e[0], e[1], e[2]};
      const double a = dot(t0, t0), bb = dot(t0, t1), cc = dot(t1, t1), det = a * cc - bb * bb;
      if (det > 0) {
        const double r0 = dot(t0, ev), r1 = dot(t1, ev);
        step[0] = (cc * r0 - bb * r1) / det, step[1] = (a * r1 - bb * r0) / det;
      }
    }
    for (int m = 1; m < d; ++m) v[m] += step[m - 1];
    double rest = 1.0;  // back inside the face: clamp, then renormalize v_0
    for (int m = 1; m < d; ++m) v[m] = std::clamp(v[m], 0.0, 1.0), rest -= v[m];
    if (rest < 0)
      for (int m = 1; m < d; ++m) v[m] /= 1.0 - rest;
    v[0] = std::max(0.0, rest);
  }
  return best;
}

// Points of a boundary cell (a segment, a triangle) about `spacing` apart: its corners, its edges
// divided at the spacing, and in a triangle the inner points of the lattice whose triangles have about
// the area of equilateral ones of that side (so a needle costs points by its length, not its square).
std::vector<double> cell_samples(const domain::BoundaryMesh& boundary, int cell, double spacing) {
  const int d = boundary.dim;
  const int* v = &boundary.cells[static_cast<size_t>(cell) * d];
  std::vector<double> points;
  auto add = [&](const double* b) {
    for (int r = 0; r < d; ++r) {
      double x = 0.0;
      for (int c = 0; c < d; ++c) x += b[c] * boundary.vertices[v[c] * d + r];
      points.push_back(x);
    }
  };
  auto divisions = [&](double length) {
    return !(spacing > 0) || !(length > spacing) ? 1 : static_cast<int>(std::min(1e6, std::ceil(length / spacing)));
  };
  const int edges = d == 2 ? 1 : 3;
  for (int e = 0; e < edges; ++e) {  // edge e from corner e to corner e + 1, its far end left to the next
    const int a = e, b = (e + 1) % d;
    const V3 t = sub(&boundary.vertices[v[b] * d], &boundary.vertices[v[a] * d], d);
    const int k = divisions(std::sqrt(dot(t, t)));
    for (int i = 0; i < k + (d == 2 ? 1 : 0); ++i) {
      double w[3] = {0, 0, 0};
      w[a] = static_cast<double>(k - i) / k, w[b] = static_cast<double>(i) / k;
      add(w);
    }
  }
  if (d == 3) {
    const int k = divisions(std::sqrt(domain::boundary_cell_measure(boundary, cell) / (std::sqrt(3.0) / 4.0)));  // k² triangles of the cell's area
    for (int i = 1; i < k; ++i)
      for (int j = 1; i + j < k; ++j) {
        const double w[3] = {static_cast<double>(k - i - j) / k, static_cast<double>(i) / k, static_cast<double>(j) / k};
        add(w);
      }
  }
  return points;
}

struct DomainSamples {
  std::vector<double> points;
  std::vector<int> cell;  ///< per point, its boundary cell (facet samples only; else empty)
  double spacing = 0.0;   ///< of the facet samples
};

// Samples of the domain's boundary, about n: with `facets`, where the boundary is a mesh (a surface or
// loops read from a file), every cell's points at the spacing n samples of its area (length) would
// have (cell_samples), so every cell, however small, and every corner is sampled, the same whatever the
// seed; else n random samples.
DomainSamples domain_boundary_samples(const domain::Domain& domain, int n, unsigned seed, DomainSampling sampling) {
  DomainSamples out;
  if (sampling == DomainSampling::random || !domain.boundary_mesh_is_exact()) {
    out.points = domain.boundary_samples(n, seed);
    return out;
  }
  const domain::BoundaryMesh& boundary = domain.boundary_mesh();
  const int d = boundary.dim, cells = static_cast<int>(boundary.cells.size()) / d;
  const double size = domain::boundary_mesh_measure(boundary);  // area (length)
  // The spacing s of n points: n segments of the length; in 3D, a point per two equilateral lattice
  // triangles of the area (√3/2 s² each).
  out.spacing = d == 2 ? size / std::max(n, 1) : std::sqrt(2.0 * size / (std::sqrt(3.0) * std::max(n, 1)));
  for (int c = 0; c < cells; ++c) {
    const std::vector<double> points = cell_samples(boundary, c, out.spacing);
    out.points.insert(out.points.end(), points.begin(), points.end());
    out.cell.insert(out.cell.end(), points.size() / d, c);
  }
  return out;
}

// The distance to the mesh of each sample point (to_mesh(p, face)), and the face of its closest point.
template <class ToMesh>
void measure_samples(const std::vector<double>& points, int d, const ToMesh& to_mesh, std::vector<double>& dist, std::vector<int>& face) {
  const int count = static_cast<int>(points.size()) / d;
  dist.assign(count, 0.0);
  face.assign(count, 0);
#pragma omp parallel for schedule(static)
  for (int s = 0; s < count; ++s) dist[s] = to_mesh(&points[static_cast<size_t>(s) * d], face[s]);
}

}  // namespace

Hausdorff boundary_hausdorff(const domain::Domain& domain, const mesh::BezierMesh& mesh, const std::vector<int>& faces,
                             const std::vector<int>& face_element, int per_edge, int domain_samples, unsigned seed,
                             DomainSampling sampling) {
  const int d = domain.dimension();
  const domain::BoundaryMesh lattice_mesh = refine_boundary(mesh, faces, face_element, per_edge);
  Hausdorff h;
  // Mesh to domain: every vertex of the lattice.
  const int nv = static_cast<int>(lattice_mesh.vertices.size()) / d;
  std::vector<double> to_domain(nv);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < nv; ++v) to_domain[v] = domain.distance_to_boundary(&lattice_mesh.vertices[v * d]);
  double total = 0.0;
  const int nfaces = static_cast<int>(face_element.size());
  const int points_per_face = nfaces > 0 ? nv / nfaces : 0;
  h.face_distance.assign(nfaces, 0.0);
  h.face_farthest_at.assign(nfaces, domain::Point{0, 0, 0});
  auto farther = [&](int f, double distance, const double* at) {
    if (distance <= h.face_distance[f]) return;
    h.face_distance[f] = distance;
    std::copy_n(at, d, h.face_farthest_at[f].begin());
  };
  for (int v = 0; v < nv; ++v) {
    total += to_domain[v];
    farther(v / points_per_face, to_domain[v], &lattice_mesh.vertices[v * d]);
    if (to_domain[v] <= h.mesh_to_domain) continue;
    h.mesh_to_domain = to_domain[v];
    std::copy_n(&lattice_mesh.vertices[v * d], d, h.mesh_to_domain_at.begin());
  }
  // Domain to mesh: the closest lattice cell, then the curved face it lies on.
  const int cells_per_face = nfaces > 0 ? static_cast<int>(lattice_mesh.cells.size()) / d / nfaces : 0;
  const bezier::MultiIndexSet face_set(d - 1, mesh.order), lattice(d - 1, per_edge);
  const domain::BoundaryTree tree(lattice_mesh);
  // The distance from p to the mesh's boundary, and the face of its closest point.
  auto to_mesh = [&](const double* p, int& face) {
    const domain::BoundaryTree::Closest near = tree.closest(p);
    const int f = face = near.cell / cells_per_face;
    // Face parameters of the closest point: the cell's lattice corners weighted by the point's
    // barycentrics in the cell (least squares in the cell's plane).
    const int* cell = &lattice_mesh.cells[near.cell * d];
    double v[3] = {0, 0, 0};
    double w[3] = {1.0 / d, 1.0 / d, 1.0 / d};
    {
      const double* a = &lattice_mesh.vertices[cell[0] * d];
      V3 e1 = sub(&lattice_mesh.vertices[cell[1] * d], a, d), q = sub(near.point.data(), a, d);
      if (d == 2) {
        const double t = dot(e1, e1) > 0 ? dot(q, e1) / dot(e1, e1) : 0.5;
        w[0] = 1 - t, w[1] = t;
      } else {
        const V3 e2 = sub(&lattice_mesh.vertices[cell[2] * d], a, d);
        const double a11 = dot(e1, e1), a12 = dot(e1, e2), a22 = dot(e2, e2), det = a11 * a22 - a12 * a12;
        if (det > 0) {
          const double r1 = dot(q, e1), r2 = dot(q, e2);
          w[1] = (a22 * r1 - a12 * r2) / det, w[2] = (a11 * r2 - a12 * r1) / det, w[0] = 1 - w[1] - w[2];
        }
      }
    }
    for (int k = 0; k < d; ++k) {
      const bezier::MultiIndex& i = lattice[cell[k] - f * points_per_face];
      for (int m = 0; m < d; ++m) v[m] += w[k] * static_cast<double>(i[m]) / per_edge;
    }
    const std::vector<int> ids = mesh::face_control_points(mesh, face_element[f], &faces[f * d]);
    std::vector<double> c(ids.size() * d);
    for (size_t j = 0; j < ids.size(); ++j) std::copy_n(&mesh.control_points[ids[j] * d], d, &c[j * d]);
    return std::min(near.distance, curved_face_distance(face_set, c, d, p, v));
  };
  DomainSamples samples = domain_boundary_samples(domain, domain_samples, seed, sampling);
  std::vector<double> dist;
  std::vector<int> closest_face;
  measure_samples(samples.points, d, to_mesh, dist, closest_face);
  // Where the domain's boundary is a mesh, its cells that come within half the farthest get a lattice
  // four times finer, farthest first, up to as many points again: the maximum sits on a small part of
  // the boundary (a corner of the facets, a tip) that the first lattice may step over.
  if (!samples.cell.empty() && !dist.empty()) {
    const int cells = static_cast<int>(domain.boundary_mesh().cells.size()) / d;
    std::vector<double> cell_farthest(cells, 0.0);
    for (size_t s = 0; s < dist.size(); ++s) cell_farthest[samples.cell[s]] = std::max(cell_farthest[samples.cell[s]], dist[s]);
    const double farthest = *std::max_element(dist.begin(), dist.end());
    std::vector<int> order;
    for (int c = 0; c < cells; ++c)
      if (cell_farthest[c] >= 0.5 * farthest) order.push_back(c);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cell_farthest[a] > cell_farthest[b]; });
    std::vector<double> finer;
    for (int c : order) {
      if (static_cast<int>(finer.size()) / d >= domain_samples) break;
      const std::vector<double> points = cell_samples(domain.boundary_mesh(), c, samples.spacing / 4);
      finer.insert(finer.end(), points.begin(), points.end());
    }
    std::vector<double> finer_dist;
    std::vector<int> finer_face;
    measure_samples(finer, d, to_mesh, finer_dist, finer_face);
    samples.points.insert(samples.points.end(), finer.begin(), finer.end());
    dist.insert(dist.end(), finer_dist.begin(), finer_dist.end());
    closest_face.insert(closest_face.end(), finer_face.begin(), finer_face.end());
  }
  const int count = static_cast<int>(dist.size());
  for (int s = 0; s < count; ++s) {
    total += dist[s];
    farther(closest_face[s], dist[s], &samples.points[s * d]);
    if (dist[s] <= h.domain_to_mesh) continue;
    h.domain_to_mesh = dist[s];
    std::copy_n(&samples.points[s * d], d, h.domain_to_mesh_at.begin());
  }
  h.mean = total / (nv + count);
  return h;
}

namespace {

// The largest distance from a sample of `from` (polylines, each sampled at its vertices and `between`
// points inside each segment) to the segments of `to`.
double polylines_distance(const std::vector<std::vector<domain::Point>>& from, const std::vector<std::vector<domain::Point>>& to, int between) {
  std::vector<domain::Point> samples;
  for (const auto& line : from)
    for (size_t k = 0; k + 1 < line.size(); ++k)
      for (int j = 0; j <= between; ++j) {
        const double t = static_cast<double>(j) / (between + 1);
        samples.push_back({(1 - t) * line[k][0] + t * line[k + 1][0], (1 - t) * line[k][1] + t * line[k + 1][1],
                           (1 - t) * line[k][2] + t * line[k + 1][2]});
      }
  // The segments of `to`, indexed by their midpoints: a segment within δ of a sample has its midpoint
  // within δ + half its length, so the search by distance stops past best + the longest half.
  std::vector<std::array<const double*, 2>> segments;
  std::vector<double> midpoints;
  double half = 0.0;
  for (const auto& line : to)
    for (size_t k = 0; k + 1 < line.size(); ++k) {
      segments.push_back({line[k].data(), line[k + 1].data()});
      for (int r = 0; r < 3; ++r) midpoints.push_back(0.5 * (line[k][r] + line[k + 1][r]));
      half = std::max(half, 0.5 * std::hypot(line[k + 1][0] - line[k][0], line[k + 1][1] - line[k][1], line[k + 1][2] - line[k][2]));
    }
  if (samples.empty() || segments.empty()) return 0.0;
  const domain::PointIndex index(midpoints, 3);
  double worst = 0.0;
#pragma omp parallel for schedule(dynamic, 64) reduction(max : worst)
  for (int s = 0; s < static_cast<int>(samples.size()); ++s) {
    double best = INFINITY;
    index.by_distance(samples[s].data(), [&](int k, double distance) {
      if (distance > best + half) return false;
      best = std::min(best, domain::point_segment_distance(samples[s].data(), segments[k][0], segments[k][1]));
      return true;
    });
    worst = std::max(worst, best);
  }
  return worst;
}

// A curved boundary face: its control points (in MultiIndexSet(2, n) order) and corner vertex ids.
struct CurvedFace {
  std::vector<int> ids;
  std::vector<int> corners;
  // Barycentric coordinates of the point at fraction t from corner vertex a to corner vertex b.
  std::array<double, 3> on_edge(int a, int b, double t) const {
    std::array<double, 3> u{0, 0, 0};
    u[std::find(corners.begin(), corners.end(), a) - corners.begin()] = 1.0 - t;
    u[std::find(corners.begin(), corners.end(), b) - corners.begin()] += t;
    return u;
  }
};

domain::Point face_point(const mesh::BezierMesh& mesh, const bezier::MultiIndexSet& set, const CurvedFace& f, const std::array<double, 3>& u) {
  std::vector<double> b(set.size());
  bezier::bernstein_values(set, u.data(), b.data());  // Eq. (6)
  domain::Point p{0, 0, 0};
  for (size_t c = 0; c < f.ids.size(); ++c)
    for (int r = 0; r < 3; ++r) p[r] += b[c] * mesh.control_points[3 * f.ids[c] + r];
  return p;
}

// Unit normal of the curved face at u: the cross product of the map's derivatives along its edges
// from corner 0 (Eq. 7-8), oriented as the face's vertex order.
std::array<double, 3> face_normal_at(const mesh::BezierMesh& mesh, const bezier::MultiIndexSet& set, const CurvedFace& f,
                                     const std::array<double, 3>& u) {
  std::vector<double> db(set.size() * 3);
  bezier::bernstein_barycentric_derivatives(set, u.data(), db.data());
  double t1[3] = {0, 0, 0}, t2[3] = {0, 0, 0};
  for (size_t c = 0; c < f.ids.size(); ++c)
    for (int r = 0; r < 3; ++r) {
      const double x = mesh.control_points[3 * f.ids[c] + r];
      t1[r] += x * (db[3 * c + 1] - db[3 * c]);
      t2[r] += x * (db[3 * c + 2] - db[3 * c]);
    }
  std::array<double, 3> n{t1[1] * t2[2] - t1[2] * t2[1], t1[2] * t2[0] - t1[0] * t2[2], t1[0] * t2[1] - t1[1] * t2[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (double& v : n) v = len > 0 ? v / len : 0.0;
  return n;
}

}  // namespace

Hausdorff reported_hausdorff(const domain::Domain& domain, const mesh::BezierMesh& mesh, const std::vector<int>& faces,
                             const std::vector<int>& face_element, unsigned seed, int density) {
  const int samples = hausdorff_samples(static_cast<int>(face_element.size()), mesh.order) * static_cast<int>(std::pow(density, mesh.dim - 1));
  return boundary_hausdorff(domain, mesh, faces, face_element, density * hausdorff_lattice(mesh.order), samples, seed, DomainSampling::facets);
}

CreaseFit crease_fit(const domain::Domain& domain, const mesh::BezierMesh& mesh, const std::vector<int>& faces,
                     const std::vector<int>& face_element, double angle_deg, int per_edge) {
  CreaseFit fit;
  const domain::SharpFeatures features = domain.sharp_features(angle_deg);
  const std::vector<std::vector<domain::Point>> creases = domain::crease_polylines(features);
  fit.creases = static_cast<int>(creases.size());
  fit.corners = static_cast<int>(features.corners.size());
  // The mesh's boundary edges and their two faces (as positions in `faces`).
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;
  const int nfaces = static_cast<int>(face_element.size());
  for (int f = 0; f < nfaces; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = faces[3 * f + k], b = faces[3 * f + (k + 1) % 3];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  const double crease_cos = std::cos(angle_deg * M_PI / 180.0);
  const bezier::MultiIndexSet face_set(2, mesh.order);
  auto curved_face = [&](int f) {
    CurvedFace c;
    c.corners.assign(&faces[3 * f], &faces[3 * f] + 3);
    c.ids = mesh::face_control_points(mesh, face_element[f], c.corners.data());
    return c;
  };
  std::vector<std::vector<domain::Point>> mesh_edges, mesh_creases;
  for (const auto& [edge, incident] : edge_faces) {
    if (incident.size() != 2) continue;
    const CurvedFace fa = curved_face(incident[0]), fb = curved_face(incident[1]);
    std::vector<domain::Point> line;
    for (int j = 0; j <= per_edge; ++j)
      line.push_back(face_point(mesh, face_set, fa, fa.on_edge(edge.first, edge.second, static_cast<double>(j) / per_edge)));
    mesh_edges.push_back(line);
    // Sharp where the curved faces' normals at the edge's midpoint differ by more than the angle.
    const std::array<double, 3> na = face_normal_at(mesh, face_set, fa, fa.on_edge(edge.first, edge.second, 0.5));
    const std::array<double, 3> nb = face_normal_at(mesh, face_set, fb, fb.on_edge(edge.first, edge.second, 0.5));
    if (na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2] < crease_cos) mesh_creases.push_back(std::move(line));
  }
  fit.mesh_crease_edges = static_cast<int>(mesh_creases.size());
  fit.crease_to_mesh = creases.empty() ? 0.0 : polylines_distance(creases, mesh_edges, 7);
  // A mesh edge sharper than the angle may lie where the input's crease fades just under it (its curved
  // faces add their own normal error): the mesh's sharp edges are measured against the input's edges
  // sharper than half the angle.
  const std::vector<std::vector<domain::Point>> faded = domain::crease_polylines(domain.sharp_features(angle_deg / 2));
  fit.mesh_to_crease = mesh_creases.empty() ? 0.0 : faded.empty() ? INFINITY : polylines_distance(mesh_creases, faded, 0);
  return fit;
}

}  // namespace codt::report
