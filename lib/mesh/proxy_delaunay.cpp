// The CGAL-heavy part of the mesh module: Delaunay triangulations of the proxy vertices.
#include "mesh/proxy_delaunay.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>

#include "core/verify.hpp"
#include "mesh/simplex_faces.hpp"

namespace codt::mesh {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Dt3 = CGAL::Delaunay_triangulation_3<
    K, CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_with_info_3<int, K>,
                                            CGAL::Delaunay_triangulation_cell_base_3<K>>>;
using Dt2 = CGAL::Delaunay_triangulation_2<K, CGAL::Triangulation_data_structure_2<CGAL::Triangulation_vertex_base_with_info_2<int, K>>>;

template <int D>
struct Delaunay;
template <>
struct Delaunay<3> {
  using type = Dt3;
  using Handle = Dt3::Cell_handle;
  using Point = K::Point_3;
  static Point point(const double* x) { return Point(x[0], x[1], x[2]); }
  static auto finite(const type& dt) { return dt.finite_cell_handles(); }
  static std::array<double, 3> circumcenter(const Dt3::Cell_handle& c) {
    const Point p = CGAL::circumcenter(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point());
    return {p.x(), p.y(), p.z()};
  }
};
template <>
struct Delaunay<2> {
  using type = Dt2;
  using Handle = Dt2::Face_handle;
  using Point = K::Point_2;
  static Point point(const double* x) { return Point(x[0], x[1]); }
  static auto finite(const type& dt) { return dt.finite_face_handles(); }
  static std::array<double, 3> circumcenter(const Dt2::Face_handle& f) {
    const Point p = CGAL::circumcenter(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    return {p.x(), p.y(), 0.0};
  }
};

template <int D>
typename Delaunay<D>::type triangulate(const std::vector<double>& points) {
  std::vector<std::pair<typename Delaunay<D>::Point, int>> indexed;
  for (size_t i = 0; i < points.size() / D; ++i) indexed.emplace_back(Delaunay<D>::point(&points[i * D]), static_cast<int>(i));
  return typename Delaunay<D>::type(indexed.begin(), indexed.end());
}

// The vertex ids of a simplex, sorted (unused entries -1): its name, whatever its orientation.
template <int D>
std::array<int, 4> sorted_ids(const typename Delaunay<D>::Handle& s) {
  std::array<int, 4> ids{-1, -1, -1, -1};
  for (int k = 0; k <= D; ++k) ids[k] = s->vertex(k)->info();
  std::sort(ids.begin(), ids.begin() + D + 1);
  return ids;
}

template <int D>
std::vector<std::array<int, 4>> signature(const typename Delaunay<D>::type& dt) {
  std::vector<std::array<int, 4>> out;
  for (auto s : Delaunay<D>::finite(dt)) out.push_back(sorted_ids<D>(s));
  std::sort(out.begin(), out.end());
  return out;
}

// Whether each simplex's circumcenter is inside the domain: the cached ones looked up, the others tested
// in parallel (then cached).
template <int D>
std::vector<char> circumcenters_inside(const std::vector<typename Delaunay<D>::Handle>& handles, const domain::Domain& domain,
                                       CircumcenterCache* cache) {
  const int n = static_cast<int>(handles.size());
  std::vector<std::array<double, 3>> centers(n);
  std::vector<char> active(n);
  std::vector<int> untested;
  for (int i = 0; i < n; ++i) {
    centers[i] = Delaunay<D>::circumcenter(handles[i]);
    const int known = cache ? cache->find(centers[i]) : -1;
    if (known < 0) untested.push_back(i);
    else active[i] = static_cast<char>(known);
  }
#pragma omp parallel for schedule(dynamic, 64)
  for (int k = 0; k < static_cast<int>(untested.size()); ++k) active[untested[k]] = domain.inside(centers[untested[k]].data());
  if (cache)
    for (int i : untested) cache->insert(centers[i], active[i]);
  return active;
}

template <int D>
RestrictedDelaunay restrict_to_domain(const std::vector<double>& points, const domain::Domain& domain, const RestrictionOptions& options,
                                      CircumcenterCache* cache) {
  using Dt = typename Delaunay<D>::type;
  const Dt dt = triangulate<D>(points);
  RestrictedDelaunay out;
  out.dim = D;
  // Active: circumcenter inside. Simplices are numbered in the order of their sorted ids (deterministic),
  // which is also the topology signature.
  std::map<std::array<int, 4>, typename Delaunay<D>::Handle> by_ids;
  for (auto s : Delaunay<D>::finite(dt)) by_ids.emplace(sorted_ids<D>(s), s);
  for (const auto& entry : by_ids) out.delaunay.push_back(entry.first);
  std::vector<typename Delaunay<D>::Handle> handles;
  for (const auto& entry : by_ids) handles.push_back(entry.second);
  std::vector<char> active = circumcenters_inside<D>(handles, domain, cache);
  std::map<typename Delaunay<D>::Handle, int> index;
  for (size_t i = 0; i < handles.size(); ++i) index[handles[i]] = static_cast<int>(i);
  auto neighbor_active = [&](int i, int k) {
    const auto n = handles[i]->neighbor(k);
    const auto it = index.find(n);
    return it != index.end() && active[it->second];
  };
  auto simplex_ids = [&](int i) {
    std::array<int, 4> v{-1, -1, -1, -1};
    for (int k = 0; k <= D; ++k) v[k] = handles[i]->vertex(k)->info();
    return v;
  };
  if (options.peel_slivers) {  // one pass over the boundary simplices of the restriction
    const double crease_cos = std::cos(options.sharp_angle_deg * M_PI / 180.0);
    std::vector<int> peel;
    for (size_t i = 0; i < handles.size(); ++i) {
      if (!active[i]) continue;
      std::vector<std::array<double, 3>> normals;
      const std::array<int, 4> v = simplex_ids(static_cast<int>(i));
      for (int k = 0; k <= D; ++k)
        if (!neighbor_active(static_cast<int>(i), k)) normals.push_back(face_normal(D, points, opposite_face(D, points, v.data(), k)));
      if (normals.size() < 2) continue;
      bool crease = false;  // two boundary faces meeting at a sharp angle lie on a feature: keep
      for (size_t a = 0; a < normals.size(); ++a)
        for (size_t b = a + 1; b < normals.size(); ++b)
          crease |= normals[a][0] * normals[b][0] + normals[a][1] * normals[b][1] + normals[a][2] * normals[b][2] < crease_cos;
      if (!crease) peel.push_back(static_cast<int>(i));
    }
    for (int i : peel) active[i] = 0;
    out.peeled = static_cast<int>(peel.size());
  }
  for (size_t i = 0; i < handles.size(); ++i) {
    if (!active[i]) continue;
    const std::array<int, 4> v = simplex_ids(static_cast<int>(i));
    const int simplex = static_cast<int>(out.simplices.size()) / (D + 1);
    out.simplices.insert(out.simplices.end(), v.begin(), v.begin() + D + 1);
    for (int k = 0; k <= D; ++k) {
      if (neighbor_active(static_cast<int>(i), k)) continue;
      const std::vector<int> face = opposite_face(D, points, v.data(), k);
      out.boundary_faces.insert(out.boundary_faces.end(), face.begin(), face.end());
      out.face_simplex.push_back(simplex);
    }
  }
  return out;
}

// Dart throwing: keeps a candidate when no kept point lies within radius(x); the triangulation of the
// kept points answers the nearest-point queries.
template <int D>
void throw_darts(const std::vector<double>& candidates, const std::function<double(const double*)>& radius, int limit,
                 typename Delaunay<D>::type& kept, std::vector<double>& out) {
  for (size_t c = 0; c < candidates.size() / D && static_cast<int>(out.size() / D) < limit; ++c) {
    const double* x = &candidates[c * D];
    const auto p = Delaunay<D>::point(x);
    if (kept.number_of_vertices() > 0) {
      const auto nearest = kept.nearest_vertex(p);
      if (CGAL::squared_distance(nearest->point(), p) < std::pow(radius(x), 2)) continue;
    }
    kept.insert(p)->info() = static_cast<int>(out.size() / D);
    out.insert(out.end(), x, x + D);
  }
}

// Points that the restricted triangulation must cover: the interior candidates, and each boundary
// sample moved inward by the local radius (halved until inside where the domain is thinner), so that
// thin parts with little volume are probed too.
template <int D>
std::vector<double> coverage_probes(const domain::Domain& domain, const std::vector<double>& inside, const std::vector<double>& boundary,
                                    const std::function<double(const double*)>& radius) {
  std::vector<double> probes = inside;
  for (size_t i = 0; i < boundary.size() / D; ++i) {
    const double* p = &boundary[i * D];
    const domain::BoundaryProjection b = domain.project(p);
    double q[3] = {0, 0, 0};
    for (double depth = radius(p), halvings = 0; halvings < 6; depth *= 0.5, ++halvings) {
      for (int r = 0; r < D; ++r) q[r] = p[r] - depth * b.normal[r];
      if (domain.inside(q)) {
        probes.insert(probes.end(), q, q + D);
        break;
      }
    }
  }
  return probes;
}

// Delaunay refinement for the domain's topology (in the spirit of CGAL Mesh_3's refinement, with the
// restriction of Sec. 3.3 as the criterion): a probe is covered when the Delaunay simplex containing it
// is active (circumcenter inside), or when it lies within a quarter of the local radius of the boundary
// (the faceted boundary may cut it off). The closest boundary points of the uncovered probes are thrown
// as darts with a radius shrunk by 0.6 per pass, until at most 0.2 % of the probes are uncovered (at most
// 6 passes). Thin parts thus get the surface vertices they need to be meshed.
template <int D>
void refine_coverage(const domain::Domain& domain, const std::vector<double>& probes, const std::function<double(const double*)>& radius,
                     typename Delaunay<D>::type& kept, std::vector<double>& out) {
  const size_t nprobes = probes.size() / D;
  double shrink = 1.0;
  for (int pass = 0; pass < 6; ++pass) {
    std::map<typename Delaunay<D>::Handle, bool> active;
    std::vector<double> uncovered;
    for (size_t i = 0; i < nprobes; ++i) {
      const auto s = kept.locate(Delaunay<D>::point(&probes[i * D]));
      if (kept.is_infinite(s)) continue;
      auto [it, fresh] = active.emplace(s, false);
      if (fresh) it->second = domain.inside(Delaunay<D>::circumcenter(s).data());
      if (it->second) continue;
      const double* q = &probes[i * D];
      const domain::BoundaryProjection b = domain.project(q);
      if (b.distance > 0.25 * radius(q)) uncovered.insert(uncovered.end(), b.point.begin(), b.point.begin() + D);
    }
    if (uncovered.size() / D <= nprobes / 500) return;
    shrink *= 0.6;
    throw_darts<D>(uncovered, [&](const double* x) { return shrink * radius(x); }, std::numeric_limits<int>::max(), kept, out);
  }
}

template <int D>
std::vector<double> darts(const domain::Domain& domain, const sizing::SizingField* shape, int count, unsigned seed, double* h_scale) {
  std::mt19937_64 rng(seed);
  const domain::BoundingBox box = domain.bounding_box();
  auto h_shape = [&](const double* x) {
    double g[3];
    return shape ? shape->value_and_gradient(x, g) : 1.0;
  };
  // Interior candidates: uniform in the box, kept inside, then thinned to density ∝ h^-D.
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> inside;
  const int wanted = 12 * count;
  for (long tries = 0; static_cast<int>(inside.size() / D) < wanted && tries < 200L * wanted; ++tries) {
    double x[3] = {0, 0, 0};
    for (int r = 0; r < D; ++r) x[r] = box.min[r] + unit(rng) * (box.max[r] - box.min[r]);
    if (domain.inside(x)) inside.insert(inside.end(), x, x + D);
  }
  CODT_VERIFY(!inside.empty(), "no point of the box is inside the domain: is it empty or too thin?");
  std::vector<double> boundary = domain.boundary_samples(8 * count, seed + 1);
  // Scale: count = 1.4 ∫Ω h^-3 + ∫∂Ω h^-2 in 3D (1.155 ∫Ω h^-2 + ∫∂Ω h^-1 in 2D), for h = s · shape:
  // the vertex densities of regular tetrahedra / triangles of edge h, inside and on the boundary.
  double mean_interior = 0.0, mean_boundary = 0.0, h_min = INFINITY;
  for (size_t i = 0; i < inside.size() / D; ++i) {
    const double h = h_shape(&inside[i * D]);
    mean_interior += std::pow(h, -D) / (inside.size() / D);
    h_min = std::min(h_min, h);
  }
  for (size_t i = 0; i < boundary.size() / D; ++i) mean_boundary += std::pow(h_shape(&boundary[i * D]), 1 - D) / (boundary.size() / D);
  const double volume = domain.volume(), area = domain.boundary_measure();
  const double cv = D == 3 ? 1.4 : 1.155;
  auto estimate = [&](double s) { return cv * volume * mean_interior / std::pow(s, D) + area * mean_boundary / std::pow(s, D - 1); };
  double lo = 1e-9 * box.diagonal(), hi = 10 * box.diagonal();
  for (int it = 0; it < 200; ++it) {
    const double mid = std::sqrt(lo * hi);
    (estimate(mid) > count ? lo : hi) = mid;
  }
  // Thin the interior candidates to density ∝ h^-D (rejection against the smallest h).
  std::vector<double> thinned;
  for (size_t i = 0; i < inside.size() / D; ++i)
    if (unit(rng) < std::pow(h_min / h_shape(&inside[i * D]), D)) thinned.insert(thinned.end(), &inside[i * D], &inside[(i + 1) * D]);
  // Darts at scale s, then the coverage refinement; s is corrected until the total is within 5 % of
  // the budget (the refinement adds vertices to thin parts, which coarsens the rest).
  std::vector<double> out;
  double s = hi;
  for (int attempt = 0; attempt < 5; ++attempt) {
    typename Delaunay<D>::type kept;
    out.clear();
    auto radius = [&](const double* x) { return 0.7 * s * h_shape(x); };
    throw_darts<D>(boundary, radius, count, kept, out);
    throw_darts<D>(thinned, radius, count, kept, out);
    refine_coverage<D>(domain, coverage_probes<D>(domain, inside, boundary, radius), radius, kept, out);
    const double ratio = static_cast<double>(out.size() / D) / count;
    *h_scale = s;
    if (std::abs(ratio - 1.0) < 0.05) break;
    s *= std::pow(ratio, 1.0 / D);
  }
  return out;
}

}  // namespace

int CircumcenterCache::find(const std::array<double, 3>& c) const {
  const auto it = tested_.find(c);
  return it == tested_.end() ? -1 : it->second;
}

size_t CircumcenterCache::Hash::operator()(const std::array<double, 3>& c) const {
  const std::hash<double> h;
  return h(c[0]) ^ (h(c[1]) * 0x9e3779b97f4a7c15ULL) ^ (h(c[2]) * 0xc2b2ae3d27d4eb4fULL);
}

RestrictedDelaunay restricted_delaunay(int dim, const std::vector<double>& points, const domain::Domain& domain,
                                       const RestrictionOptions& options, CircumcenterCache* cache) {
  return dim == 3 ? restrict_to_domain<3>(points, domain, options, cache) : restrict_to_domain<2>(points, domain, options, cache);
}

std::vector<std::array<int, 4>> delaunay_signature(int dim, const std::vector<double>& points) {
  return dim == 3 ? signature<3>(triangulate<3>(points)) : signature<2>(triangulate<2>(points));
}

std::vector<double> initial_points(const domain::Domain& domain, const sizing::SizingField* shape, int count, unsigned seed,
                                   double* h_scale) {
  return domain.dimension() == 3 ? darts<3>(domain, shape, count, seed, h_scale) : darts<2>(domain, shape, count, seed, h_scale);
}

}  // namespace codt::mesh
