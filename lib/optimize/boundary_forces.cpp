#include "optimize/boundary_forces.hpp"

#include <algorithm>
#include <cmath>

#include "bezier/bernstein.hpp"
#include "bezier/multi_index.hpp"
#include "codt_point.h"
#include "core/verify.hpp"
#include "domain/point_index.hpp"

namespace codt::optimize {
namespace {

// One sample of a curved face: position, outward unit normal, and area element w_q |∂x/∂v| (the
// weights sum to 1 over the reference face, of measure 1/2 in 3D and 1 in 2D).
struct FaceSample {
  double x[3] = {0, 0, 0};
  double normal[3] = {0, 0, 0};
  double area = 0.0;
};

FaceSample face_sample(const FaceBasis& basis, const std::vector<double>& x, const std::vector<int>& ids, int q) {
  const int d = basis.dim, nf = basis.nctrl;
  FaceSample s;
  double t[2][3] = {{0, 0, 0}, {0, 0, 0}};  // tangents ∂x/∂v_m - ∂x/∂v_0, m = 1..d-1
  for (int j = 0; j < nf; ++j) {
    const double* c = &x[ids[j] * d];
    const double b = basis.value[q * nf + j];
    const double* db = &basis.deriv[(q * nf + j) * d];
    for (int r = 0; r < d; ++r) {
      s.x[r] += b * c[r];
      for (int m = 1; m < d; ++m) t[m - 1][r] += (db[m] - db[0]) * c[r];
    }
  }
  double n[3];
  if (d == 2) {
    n[0] = t[0][1], n[1] = -t[0][0], n[2] = 0.0;  // the straight face's (b - a) turned clockwise
  } else {
    n[0] = t[0][1] * t[1][2] - t[0][2] * t[1][1];
    n[1] = t[0][2] * t[1][0] - t[0][0] * t[1][2];
    n[2] = t[0][0] * t[1][1] - t[0][1] * t[1][0];
  }
  const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int r = 0; r < 3; ++r) s.normal[r] = l > 0 ? n[r] / l : 0.0;
  s.area = basis.rule->weights[q] * l * (d == 3 ? 0.5 : 1.0);
  return s;
}

// |τ| = ∫ det J dū and ⟨‖J‖²⟩ = ∫ ‖J‖² det J dū / ∫ det J dū of one element, on the energy's rule
// (exact for det J ‖J‖², Sec. 3.2).
struct ElementAverages {
  double volume = 0.0;
  double frobenius2 = 0.0;
};

ElementAverages element_averages(const energy::ElementBasis& basis, const mesh::BezierMesh& mesh, const std::vector<double>& x, int element) {
  const int d = basis.dim, nctrl = basis.nctrl;
  std::vector<double> c(static_cast<size_t>(nctrl) * d);
  for (int a = 0; a < nctrl; ++a)
    for (int r = 0; r < d; ++r) c[a * d + r] = x[mesh.elements[static_cast<size_t>(element) * nctrl + a] * d + r];
  // basis.weight = w_q |τ̄| / (2(d+2)) (Eq. 12's factor): the factor 2(d+2) gives w_q |τ̄|.
  double volume = 0.0, moment = 0.0, J[9];
  for (int q = 0; q < basis.npoints; ++q) {
    codt_jacobian(d, nctrl, c.data(), &basis.grad[static_cast<size_t>(q) * nctrl * d], J);
    const double dv = 2.0 * (d + 2) * basis.weight[q] * codt_det(d, J);
    volume += dv;
    moment += dv * codt_frobenius2(d, J);
  }
  return {std::abs(volume), volume != 0.0 ? moment / volume : 0.0};
}

// Everything per boundary face: its control points, samples and element averages.
struct BoundaryFace {
  std::vector<int> ids;
  std::vector<FaceSample> samples;
  ElementAverages element;
};

std::vector<BoundaryFace> boundary_faces(const mesh::BezierMesh& mesh, const std::vector<double>& x, const mesh::RestrictedDelaunay& proxy,
                                         const BoundaryForceSettings& settings) {
  const int d = mesh.dim;
  const FaceBasis& fb = *settings.face;
  CODT_INVARIANT(fb.order == mesh.order && settings.element->order == mesh.order, "boundary force bases of order " << fb.order
                                                                                 << " on a mesh of order " << mesh.order);
  const int nfaces = static_cast<int>(proxy.face_simplex.size());
  std::vector<BoundaryFace> faces(nfaces);
#pragma omp parallel for schedule(static)
  for (int f = 0; f < nfaces; ++f) {
    BoundaryFace& face = faces[f];
    face.ids = mesh::face_control_points(mesh, proxy.face_simplex[f], &proxy.boundary_faces[f * d]);
    for (int q = 0; q < fb.rule->size(); ++q) face.samples.push_back(face_sample(fb, x, face.ids, q));
    face.element = element_averages(*settings.element, mesh, x, proxy.face_simplex[f]);
  }
  return faces;
}

// force[ids[j]] += B_j(v_q) · f
void spread(const FaceBasis& fb, const std::vector<int>& ids, int q, const double* f, std::vector<double>& force) {
  const int d = fb.dim;
  for (int j = 0; j < fb.nctrl; ++j)
    for (int r = 0; r < d; ++r) force[ids[j] * d + r] += fb.value[q * fb.nctrl + j] * f[r];
}

void add_face_tractions(const FaceBasis& fb, const std::vector<BoundaryFace>& faces, const sizing::SizingField* sizing,
                        std::vector<double>& force) {
  const int d = fb.dim;
  for (const BoundaryFace& face : faces)
    for (int q = 0; q < fb.rule->size(); ++q) {
      const FaceSample& s = face.samples[q];
      const double pressure = face.element.frobenius2 / (2.0 * d) * sizing_weight(d, s.x, sizing);  // Eq. (5): (1/2d)⟨‖J‖²⟩
      double f[3];
      for (int r = 0; r < d; ++r) f[r] = pressure * s.area * s.normal[r];
      spread(fb, face.ids, q, f, force);
    }
}

}  // namespace

double sizing_weight(int d, const double* x, const sizing::SizingField* sizing) {
  double g[3];
  return sizing ? codt_sizing_weight(d, sizing->value_and_gradient(x, g)) : 1.0;  // h^-(d+2), Sec. 3.6
}

FaceBasis make_face_basis(int dim, int order, const cubature::CubatureRule& rule) {
  CODT_INVARIANT(rule.dim == dim - 1, "a face rule of dimension " << rule.dim << " for faces of a " << dim << "D mesh");
  const bezier::MultiIndexSet set(dim - 1, order);
  FaceBasis b;
  b.dim = dim;
  b.order = order;
  b.nctrl = set.size();
  b.rule = &rule;
  b.value.resize(static_cast<size_t>(rule.size()) * b.nctrl);
  b.deriv.resize(b.value.size() * dim);
  for (int q = 0; q < rule.size(); ++q) {
    bezier::bernstein_values(set, &rule.points[q * dim], &b.value[q * b.nctrl]);  // Eq. (6)
    bezier::bernstein_barycentric_derivatives(set, &rule.points[q * dim], &b.deriv[q * b.nctrl * dim]);  // Eq. (7-8)
  }
  return b;
}

void add_traction(const mesh::BezierMesh& mesh, const std::vector<double>& x, const mesh::RestrictedDelaunay& proxy,
                  const BoundaryForceSettings& settings, std::vector<double>& force) {
  add_face_tractions(*settings.face, boundary_faces(mesh, x, proxy, settings), settings.sizing, force);
}

void add_boundary_forces(const domain::Domain& domain, const mesh::BezierMesh& mesh, const std::vector<double>& x,
                         const mesh::RestrictedDelaunay& proxy, const std::vector<double>& domain_samples,
                         const BoundaryForceSettings& settings, std::vector<double>& force, BoundaryForceStats* stats) {
  const std::vector<BoundaryFace> faces = boundary_faces(mesh, x, proxy, settings);
  const FaceBasis& fb = *settings.face;
  add_face_tractions(fb, faces, settings.sizing, force);
  const int d = mesh.dim;
  const int nfaces = static_cast<int>(faces.size());
  if (nfaces == 0 || settings.lambda == 0.0) return;
  const int nq = fb.rule->size();
  // Face samples and their projection gaps f_{τ→Ω} = Π(x) - x.
  std::vector<double> samples(static_cast<size_t>(nfaces) * nq * d), gaps(samples.size());
#pragma omp parallel for schedule(static)
  for (int f = 0; f < nfaces; ++f)
    for (int q = 0; q < nq; ++q) {
      const size_t i = (static_cast<size_t>(f) * nq + q) * d;
      std::copy_n(faces[f].samples[q].x, d, &samples[i]);
      const domain::Point p = domain.closest_point(&samples[i]);
      for (int r = 0; r < d; ++r) gaps[i + r] = p[r] - samples[i + r];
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
    const double scale = settings.lambda * std::pow(faces[f].element.volume, 1.0 / d);  // λ |τ|^{1/d}, Eq. (14)
    for (int q = 0; q < nq; ++q) {
      const FaceSample& s = faces[f].samples[q];
      const int i = f * nq + q;
      double fit[3], along = 0.0, gap = 0.0;
      if (count[i] > 0)
        for (int r = 0; r < d; ++r) along += (centroid[i * d + r] / count[i] - samples[i * d + r]) * s.normal[r];
      const double weight = scale * s.area * sizing_weight(d, s.x, settings.sizing);
      for (int r = 0; r < d; ++r) {
        fit[r] = weight * (gaps[i * d + r] + along * s.normal[r]);  // Eq. (14) with (15)
        gap += gaps[i * d + r] * gaps[i * d + r];
      }
      gap = std::sqrt(gap);
      gap_sum += gap;
      gap_max = std::max(gap_max, gap);
      spread(fb, faces[f].ids, q, fit, force);
    }
  }
  if (stats) {
    stats->mean_gap = gap_sum / nsamples;
    stats->max_gap = gap_max;
  }
}

}  // namespace codt::optimize
