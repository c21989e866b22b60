// The CGAL-heavy part of sizing: Delaunay triangulations for the poles, kd-trees for the queries.
#include "sizing/lfs.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/verify.hpp"
#include "domain/point_index.hpp"

namespace codt::sizing {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = K::Point_3;
using P2 = K::Point_2;

P3 point3(const std::vector<double>& xs, int dim, int i) {
  return P3(xs[i * dim], xs[i * dim + 1], dim == 3 ? xs[i * dim + 2] : 0.0);
}

// Keeps, per sample, the farthest Voronoi vertex on each side of the boundary.
struct PoleCandidates {
  std::vector<double> inner_dist, outer_dist;
  std::vector<std::array<double, 3>> inner, outer;
  explicit PoleCandidates(int n) : inner_dist(n, -1), outer_dist(n, -1), inner(n), outer(n) {}
  void offer(int i, const double* sample, const double* normal, const std::array<double, 3>& center, int dim) {
    double side = 0.0, d2 = 0.0;
    for (int r = 0; r < dim; ++r) {
      side += (center[r] - sample[r]) * normal[r];
      d2 += (center[r] - sample[r]) * (center[r] - sample[r]);
    }
    const double d = std::sqrt(d2);
    if (side < 0 && d > inner_dist[i]) inner_dist[i] = d, inner[i] = center;
    if (side >= 0 && d > outer_dist[i]) outer_dist[i] = d, outer[i] = center;
  }
  // The outer pole of a sample on the convex hull is at infinity (its Voronoi cell is unbounded):
  // its finite outer candidates are artifacts of the hull's flat cells (Amenta and Bern 1999).
  std::vector<double> poles(int dim, const std::vector<bool>& on_hull) const {
    std::vector<double> out;
    for (size_t i = 0; i < inner.size(); ++i) {
      if (inner_dist[i] > 0) out.insert(out.end(), inner[i].begin(), inner[i].begin() + dim);
      if (outer_dist[i] > 0 && !on_hull[i]) out.insert(out.end(), outer[i].begin(), outer[i].begin() + dim);
    }
    return out;
  }
};

// A circumcenter is trusted only if it is equidistant from the cell's vertices to 1e-6 relative:
// nearly flat cells of nearly cospherical samples give unstable centers.
template <class Points>
bool equidistant(const std::array<double, 3>& c, const Points& vertices, int dim) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const auto& v : vertices) {
    double d2 = 0.0;
    for (int r = 0; r < dim; ++r) d2 += (c[r] - v[r]) * (c[r] - v[r]);
    lo = std::min(lo, d2), hi = std::max(hi, d2);
  }
  return hi - lo <= 2e-6 * hi;
}

// The λ-medial axis (Chazal and Lieutier 2005): a Voronoi vertex counts only if the samples on its
// empty ball span at least λ. Creases between facets of a polyhedral input put Voronoi vertices close
// to the surface whose samples are close together; the medial axis of the smooth shape has far ones.
template <class Points>
bool spans_at_least(const Points& vertices, int dim, double lambda) {
  double widest = 0.0;
  for (size_t a = 0; a < vertices.size(); ++a)
    for (size_t b = a + 1; b < vertices.size(); ++b) {
      double d2 = 0.0;
      for (int r = 0; r < dim; ++r) d2 += (vertices[a][r] - vertices[b][r]) * (vertices[a][r] - vertices[b][r]);
      widest = std::max(widest, d2);
    }
  return widest >= lambda * lambda;
}

// Whether two samples on a Voronoi vertex's empty ball face away from each other, their normals more
// than 120° apart: the ball of a part (or a gap) thinner than λ touches both of its sides, whose normals
// are opposite, while the samples of a ball between two facets at a crease have normals apart by 180°
// less the crease's inner angle (a smooth model's facets: a few degrees; a CAD part's 90° crease: 90°).
// The λ test alone left such parts out: a slab thinner than λ had no pole at all.
template <class Simplex>
bool faces_across(const Simplex& simplex, const std::vector<double>& normals, int dim) {
  constexpr double across_cos = -0.5;  // cos 120°
  for (int a = 0; a <= dim; ++a)
    for (int b = a + 1; b <= dim; ++b) {
      const int i = simplex->vertex(a)->info(), j = simplex->vertex(b)->info();
      double dot = 0.0;
      for (int r = 0; r < dim; ++r) dot += normals[dim * i + r] * normals[dim * j + r];
      if (dot <= across_cos) return true;
    }
  return false;
}

// Delaunay triangulations of the samples, each vertex carrying its sample index.
template <int D>
struct DelaunayOf;
template <>
struct DelaunayOf<3> {
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb, CGAL::Delaunay_triangulation_cell_base_3<K>>;
  using type = CGAL::Delaunay_triangulation_3<K, Tds>;
  static auto point(const std::vector<double>& xs, int i) { return point3(xs, 3, i); }
  static auto finite_simplices(const type& dt) { return dt.finite_cell_handles(); }
  static auto all_simplices(const type& dt) { return dt.all_cell_handles(); }
};
template <>
struct DelaunayOf<2> {
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
  using type = CGAL::Delaunay_triangulation_2<K, CGAL::Triangulation_data_structure_2<Vb>>;
  static auto point(const std::vector<double>& xs, int i) { return P2(xs[2 * i], xs[2 * i + 1]); }
  static auto finite_simplices(const type& dt) { return dt.finite_face_handles(); }
  static auto all_simplices(const type& dt) { return dt.all_face_handles(); }
};

// The poles of every sample (flat, D coordinates each), from the circumcenters of the Delaunay simplices.
template <int D>
std::vector<double> poles(const std::vector<double>& samples, const std::vector<double>& normals, double lambda, bool thin_parts) {
  using Traits = DelaunayOf<D>;
  const int n = static_cast<int>(samples.size()) / D;
  std::vector<std::pair<decltype(Traits::point(samples, 0)), int>> points;
  for (int i = 0; i < n; ++i) points.emplace_back(Traits::point(samples, i), i);
  const typename Traits::type dt(points.begin(), points.end());
  PoleCandidates candidates(n);
  for (auto simplex : Traits::finite_simplices(dt)) {
    std::array<decltype(Traits::point(samples, 0)), D + 1> corners;
    for (int k = 0; k <= D; ++k) corners[k] = simplex->vertex(k)->point();
    std::array<double, 3> center{0, 0, 0};
    if constexpr (D == 3) {
      const P3 c = CGAL::circumcenter(corners[0], corners[1], corners[2], corners[3]);
      center = {c.x(), c.y(), c.z()};
    } else {
      const P2 c = CGAL::circumcenter(corners[0], corners[1], corners[2]);
      center = {c.x(), c.y(), 0.0};
    }
    if (!equidistant(center, corners, D) || !(spans_at_least(corners, D, lambda) || (thin_parts && faces_across(simplex, normals, D)))) continue;
    for (int k = 0; k <= D; ++k) {
      const int i = simplex->vertex(k)->info();
      candidates.offer(i, &samples[D * i], &normals[D * i], center, D);
    }
  }
  std::vector<bool> on_hull(n, false);
  for (auto simplex : Traits::all_simplices(dt))
    if (dt.is_infinite(simplex))
      for (int k = 0; k <= D; ++k)
        if (!dt.is_infinite(simplex->vertex(k))) on_hull[simplex->vertex(k)->info()] = true;
  return candidates.poles(D, on_hull);
}

}  // namespace

double FeatureSizeSamples::min() const { return lfs.empty() ? 0.0 : *std::min_element(lfs.begin(), lfs.end()); }
double FeatureSizeSamples::max() const { return lfs.empty() ? 0.0 : *std::max_element(lfs.begin(), lfs.end()); }

FeatureSizeSamples estimate_local_feature_size(const domain::Domain& domain, int count, unsigned seed, bool thin_parts) {
  CODT_VERIFY(count >= 16, "lfs estimation needs at least 16 boundary samples (got " << count << ")");
  const int d = domain.dimension();
  FeatureSizeSamples out;
  out.dim = d;
  // The boundary mesh's own vertices (a dense input samples itself without facet artifacts), topped up
  // with uniform samples where it has fewer than `count`.
  const domain::BoundaryMesh& mesh = domain.boundary_mesh();
  out.points = mesh.vertices;
  const int own = static_cast<int>(mesh.vertices.size()) / d;
  if (own < count) {
    const std::vector<double> extra = domain.boundary_samples(count - own, seed);
    out.points.insert(out.points.end(), extra.begin(), extra.end());
  }
  count = static_cast<int>(out.points.size()) / d;
  std::vector<double> normals(out.points.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < count; ++i) {
    const domain::BoundaryProjection p = domain.project(&out.points[i * d]);
    for (int r = 0; r < d; ++r) normals[i * d + r] = p.normal[r];
  }
  // λ: three sample spacings, (boundary measure / count)^(1/(d-1)).
  const double lambda = 3.0 * std::pow(domain.boundary_measure() / count, 1.0 / (d - 1));
  const std::vector<double> medial = d == 3 ? poles<3>(out.points, normals, lambda, thin_parts) : poles<2>(out.points, normals, lambda, thin_parts);
  CODT_VERIFY(!medial.empty(), "lfs estimation found no Voronoi poles (are the boundary samples degenerate?)");
  const domain::PointIndex poles_index(medial, d);
  out.lfs.resize(count);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < count; ++i) poles_index.nearest(&out.points[i * d], &out.lfs[i]);
  return out;
}

struct LipschitzSizing::Impl {
  std::unique_ptr<domain::PointIndex> index;
};

LipschitzSizing::LipschitzSizing(FeatureSizeSamples samples, double kappa, double lipschitz)
    : impl_(std::make_unique<Impl>()), samples_(std::move(samples)), kappa_(kappa), lipschitz_(lipschitz) {
  CODT_VERIFY(std::isfinite(kappa) && kappa > 0, "lfs sizing: kappa must be positive (got " << kappa << ")");
  CODT_VERIFY(std::isfinite(lipschitz) && lipschitz > 0, "lfs sizing: the Lipschitz constant K must be positive (got " << lipschitz << ")");
  min_lfs_ = samples_.min();
  CODT_VERIFY(min_lfs_ > 0, "lfs sizing: the estimated local feature size is zero somewhere");
  impl_->index = std::make_unique<domain::PointIndex>(samples_.points, samples_.dim);
}

LipschitzSizing::~LipschitzSizing() = default;

double LipschitzSizing::value_and_gradient(const double* x, double* grad) const {
  const int d = samples_.dim;
  double best = std::numeric_limits<double>::infinity();
  int best_sample = -1;
  impl_->index->by_distance(x, [&](int s, double distance) {
    if (lipschitz_ * distance + kappa_ * min_lfs_ >= best) return false;  // no farther sample can do better
    const double h = kappa_ * samples_.lfs[s] + lipschitz_ * distance;
    if (h < best) best = h, best_sample = s;
    return true;
  });
  double dist2 = 0.0;
  for (int r = 0; r < d; ++r) dist2 += std::pow(x[r] - samples_.points[best_sample * d + r], 2);
  const double distance = std::sqrt(dist2);
  for (int r = 0; r < d; ++r)
    grad[r] = distance > 0 ? lipschitz_ * (x[r] - samples_.points[best_sample * d + r]) / distance : 0.0;
  return best;
}

}  // namespace codt::sizing
