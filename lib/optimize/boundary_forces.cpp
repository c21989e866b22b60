#include "optimize/boundary_forces.hpp"

#include <algorithm>
#include <cmath>

#include "bezier/bezier_simplex.hpp"
#include "bezier/multi_index.hpp"
#include "codt_point.h"
#include "domain/point_index.hpp"

namespace codt::optimize {
namespace {

struct Face {
  std::array<double, 3> normal{0, 0, 0};  // outward unit normal
  double measure = 0.0;                    // area (3D) or length (2D)
};

Face face_geometry(int d, const std::vector<double>& x, const int* f) {
  Face face;
  const double* a = &x[f[0] * d];
  const double* b = &x[f[1] * d];
  if (d == 2) {
    face.normal = {b[1] - a[1], a[0] - b[0], 0.0};
    face.measure = std::hypot(b[0] - a[0], b[1] - a[1]);
  } else {
    const double* c = &x[f[2] * d];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    face.normal = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    face.measure = 0.5 * std::sqrt(face.normal[0] * face.normal[0] + face.normal[1] * face.normal[1] + face.normal[2] * face.normal[2]);
  }
  const double l = std::sqrt(face.normal[0] * face.normal[0] + face.normal[1] * face.normal[1] + face.normal[2] * face.normal[2]);
  for (double& c : face.normal) c /= l;
  return face;
}

// J of a straight simplex (Eq. 10 at order 1) and its volume |τ| = |τ̄| det J.
double simplex_frobenius2(int d, const std::vector<double>& x, const int* s, double* volume) {
  static const std::vector<double> g2 = [] {
    std::vector<double> g(3 * 2);
    const double u[3] = {1.0 / 3, 1.0 / 3, 1.0 / 3};
    bezier::bernstein_reference_gradients(bezier::MultiIndexSet(2, 1), u, g.data());
    return g;
  }();
  static const std::vector<double> g3 = [] {
    std::vector<double> g(4 * 3);
    const double u[4] = {0.25, 0.25, 0.25, 0.25};
    bezier::bernstein_reference_gradients(bezier::MultiIndexSet(3, 1), u, g.data());
    return g;
  }();
  double c[12], J[9];
  for (int k = 0; k <= d; ++k)
    for (int r = 0; r < d; ++r) c[k * d + r] = x[s[k] * d + r];
  codt_jacobian(d, d + 1, c, d == 2 ? g2.data() : g3.data(), J);
  const double reference_volume = d == 2 ? std::sqrt(3.0) / 4 : 1.0 / (6 * std::sqrt(2.0));
  *volume = reference_volume * std::abs(codt_det(d, J));
  return codt_frobenius2(d, J);
}

// h^-(d+2) at the centroid of a face (1 for uniform sizing).
double sizing_weight(int d, const std::vector<double>& x, const int* face, const sizing::SizingField* sizing) {
  if (!sizing) return 1.0;
  double c[3] = {0, 0, 0}, g[3];
  for (int k = 0; k < d; ++k)
    for (int r = 0; r < d; ++r) c[r] += x[face[k] * d + r] / d;
  return std::pow(sizing->value_and_gradient(c, g), -(d + 2));
}

}  // namespace

void add_traction(const std::vector<double>& x, const mesh::RestrictedDelaunay& proxy, const sizing::SizingField* sizing,
                  std::vector<double>& force) {
  const int d = proxy.dim;
  const int nfaces = static_cast<int>(proxy.face_simplex.size());
  for (int f = 0; f < nfaces; ++f) {
    const int* face = &proxy.boundary_faces[f * d];
    double volume = 0.0;
    const double frob2 = simplex_frobenius2(d, x, &proxy.simplices[proxy.face_simplex[f] * (d + 1)], &volume);
    const Face g = face_geometry(d, x, face);
    const double pressure = frob2 / (2.0 * d) * sizing_weight(d, x, face, sizing);  // Eq. (5): (1/2d) ‖J‖²
    for (int k = 0; k < d; ++k)
      for (int r = 0; r < d; ++r) force[face[k] * d + r] += pressure * g.normal[r] * g.measure / d;
  }
}

void add_boundary_forces(const domain::Domain& domain, const std::vector<double>& x, const mesh::RestrictedDelaunay& proxy,
                         const std::vector<double>& domain_samples, const BoundaryForceSettings& settings, std::vector<double>& force,
                         BoundaryForceStats* stats) {
  add_traction(x, proxy, settings.sizing, force);
  const int d = proxy.dim;
  const int nfaces = static_cast<int>(proxy.face_simplex.size());
  if (nfaces == 0 || settings.lambda == 0.0) return;
  const cubature::CubatureRule& rule = *settings.face_rule;
  const int nq = rule.size();
  // Face samples x_q, their projection gaps f_{τ→Ω}, and the geometry of their faces.
  std::vector<double> samples(static_cast<size_t>(nfaces) * nq * d), gaps(samples.size());
  std::vector<Face> faces(nfaces);
  std::vector<double> scale(nfaces);
#pragma omp parallel for schedule(static)
  for (int f = 0; f < nfaces; ++f) {
    const int* face = &proxy.boundary_faces[f * d];
    faces[f] = face_geometry(d, x, face);
    double volume = 0.0;
    simplex_frobenius2(d, x, &proxy.simplices[proxy.face_simplex[f] * (d + 1)], &volume);
    scale[f] = settings.lambda * std::pow(volume, 1.0 / d) * sizing_weight(d, x, face, settings.sizing);  // λ |τ|^{1/d}, Eq. (14)
    for (int q = 0; q < nq; ++q) {
      double* xq = &samples[(static_cast<size_t>(f) * nq + q) * d];
      for (int r = 0; r < d; ++r) {
        xq[r] = 0.0;
        for (int k = 0; k < d; ++k) xq[r] += rule.points[q * d + k] * x[face[k] * d + r];
      }
      const domain::BoundaryProjection p = domain.project(xq);
      for (int r = 0; r < d; ++r) gaps[(static_cast<size_t>(f) * nq + q) * d + r] = p.point[r] - xq[r];  // Π(x) - x
    }
  }
  // f_{Ω→τ}: each domain sample pulls the face sample nearest to it (Eq. 15).
  const int nsamples = static_cast<int>(samples.size()) / d;
  std::vector<int> nearest(domain_samples.size() / d);
  const domain::PointIndex index(samples, d);
#pragma omp parallel for schedule(static)
  for (int s = 0; s < static_cast<int>(nearest.size()); ++s) nearest[s] = index.nearest(&domain_samples[s * d]);
  std::vector<double> centroid(samples.size(), 0.0);
  std::vector<int> count(nsamples, 0);
  for (size_t s = 0; s < nearest.size(); ++s) {  // in sample order: deterministic
    ++count[nearest[s]];
    for (int r = 0; r < d; ++r) centroid[nearest[s] * d + r] += domain_samples[s * d + r];
  }
  double gap_sum = 0.0, gap_max = 0.0;
  for (int f = 0; f < nfaces; ++f) {
    const int* face = &proxy.boundary_faces[f * d];
    const Face& g = faces[f];
    for (int q = 0; q < nq; ++q) {
      const int i = f * nq + q;
      double fit[3], along = 0.0, gap = 0.0;
      if (count[i] > 0)
        for (int r = 0; r < d; ++r) along += (centroid[i * d + r] / count[i] - samples[i * d + r]) * g.normal[r];
      for (int r = 0; r < d; ++r) {
        fit[r] = scale[f] * (gaps[i * d + r] + along * g.normal[r]);  // Eq. (14) with (15)
        gap += gaps[i * d + r] * gaps[i * d + r];
      }
      gap = std::sqrt(gap);
      gap_sum += gap;
      gap_max = std::max(gap_max, gap);
      const double da = rule.weights[q] * g.measure;
      for (int k = 0; k < d; ++k)
        for (int r = 0; r < d; ++r) force[face[k] * d + r] += da * rule.points[q * d + k] * fit[r];
    }
  }
  if (stats) {
    stats->mean_gap = gap_sum / nsamples;
    stats->max_gap = gap_max;
  }
}

}  // namespace codt::optimize
