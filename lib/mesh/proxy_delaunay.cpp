// The CGAL-heavy part of the mesh module: Delaunay triangulations of the proxy vertices.
#include "mesh/proxy_delaunay.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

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

// Inside tests of points: the cached ones looked up, the others tested in parallel (then cached).
std::vector<char> points_inside(const std::vector<std::array<double, 3>>& points, const domain::Domain& domain, CircumcenterCache* cache) {
  const int n = static_cast<int>(points.size());
  std::vector<char> inside(n);
  std::vector<int> untested;
  for (int i = 0; i < n; ++i) {
    const int known = cache ? cache->find(points[i]) : -1;
    if (known < 0) untested.push_back(i);
    else inside[i] = static_cast<char>(known);
  }
#pragma omp parallel for schedule(dynamic, 64)
  for (int k = 0; k < static_cast<int>(untested.size()); ++k) inside[untested[k]] = domain.inside(points[untested[k]].data());
  if (cache)
    for (int i : untested) cache->insert(points[i], inside[i]);
  return inside;
}

// Radius ratio d·r_in / R of a simplex: 1 when regular, 0 when flat.
template <int D>
double radius_ratio(const typename Delaunay<D>::Handle& s, const std::array<double, 3>& circumcenter) {
  std::array<std::array<double, 3>, D + 1> v;
  for (int k = 0; k <= D; ++k)
    for (int r = 0; r < 3; ++r) v[k][r] = r < D ? s->vertex(k)->point()[r] : 0.0;
  auto sub = [](const std::array<double, 3>& a, const std::array<double, 3>& b) { return std::array<double, 3>{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto cross = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  auto norm = [](const std::array<double, 3>& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); };
  const double R = norm(sub(v[0], circumcenter));
  if (!(R > 0) || !std::isfinite(R)) return 0.0;
  double measure = 0.0, facets = 0.0;  // r_in = d · |simplex| / Σ |facet|
  if (D == 3) {
    const std::array<double, 3> n = cross(sub(v[1], v[0]), sub(v[2], v[0]));
    const std::array<double, 3> e = sub(v[3], v[0]);
    measure = std::abs(n[0] * e[0] + n[1] * e[1] + n[2] * e[2]) / 6.0;
    for (int k = 0; k <= D; ++k) facets += 0.5 * norm(cross(sub(v[(k + 2) % 4], v[(k + 1) % 4]), sub(v[(k + 3) % 4], v[(k + 1) % 4])));
  } else {
    measure = 0.5 * std::abs(cross(sub(v[1], v[0]), sub(v[2], v[0]))[2]);
    for (int k = 0; k <= D; ++k) facets += norm(sub(v[(k + 1) % 3], v[k]));
  }
  return facets > 0 ? D * (D * measure / facets) / R : 0.0;
}

// Active simplices: circumcenter inside (Sec. 3.3), or, for a simplex of radius ratio at least
// `rescue_ratio` whose circumcenter is out, centroid inside and a face shared with an active simplex
// (grown face to face from the circumcenter-active ones). Where the domain is thinner than the
// elements, the circumcenters of well-shaped simplices that fill it fall outside; the rescue keeps
// them without keeping the flat slivers on the boundary, nor pieces that touch the rest at an edge.
template <int D>
std::vector<char> active_simplices(const std::vector<typename Delaunay<D>::Handle>& handles,
                                   const std::map<typename Delaunay<D>::Handle, int>& index, const domain::Domain& domain,
                                   double rescue_ratio, CircumcenterCache* cache) {
  const int n = static_cast<int>(handles.size());
  std::vector<std::array<double, 3>> centers(n);
  for (int i = 0; i < n; ++i) centers[i] = Delaunay<D>::circumcenter(handles[i]);
  std::vector<char> active = points_inside(centers, domain, cache);
  if (rescue_ratio > 1.0) return active;
  std::vector<int> candidates;
  std::vector<std::array<double, 3>> centroids;
  for (int i = 0; i < n; ++i) {
    if (active[i] || radius_ratio<D>(handles[i], centers[i]) < rescue_ratio) continue;
    std::array<double, 3> c{0, 0, 0};
    for (int k = 0; k <= D; ++k)
      for (int r = 0; r < D; ++r) c[r] += handles[i]->vertex(k)->point()[r] / (D + 1);
    candidates.push_back(i);
    centroids.push_back(c);
  }
  const std::vector<char> rescued = points_inside(centroids, domain, cache);
  std::vector<int> pending;
  for (size_t k = 0; k < candidates.size(); ++k)
    if (rescued[k]) pending.push_back(candidates[k]);
  for (bool grown = true; grown;) {  // in a fixed order: deterministic
    grown = false;
    for (int& i : pending) {
      if (i < 0) continue;
      for (int k = 0; k <= D && i >= 0; ++k) {
        const auto it = index.find(handles[i]->neighbor(k));
        if (it == index.end() || !active[it->second]) continue;
        active[i] = 1;
        i = -1;
        grown = true;
      }
    }
  }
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
  std::map<typename Delaunay<D>::Handle, int> index;
  for (size_t i = 0; i < handles.size(); ++i) index[handles[i]] = static_cast<int>(i);
  std::vector<char> active = active_simplices<D>(handles, index, domain, options.rescue_ratio, cache);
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

// Restricts the Delaunay triangulation of the points. A vertex of no active simplex is moved onto the
// boundary (its closest point) once: in a thin part, a vertex on the surface brings back the simplices
// that cover it. If it is still unused, it is dropped, and so is every unused vertex after four passes:
// removing a vertex of no active simplex only retriangulates inactive ones, so the circumcenter-active
// simplices stay (a rescued one may lose the face it grew from; the passes go on until none is unused,
// 12 at most, else an internal error). The proxy returned is always that of the final points. `renumbering` maps the input vertex
// ids to the output ones (-1: dropped or moved).
RestrictedDelaunay restrict_and_compact(const domain::Domain& domain, std::vector<double>& x, const RestrictionOptions& options,
                                       std::vector<int>& renumbering, CompactionCounts& counts) {
  const int d = domain.dimension();
  renumbering.resize(x.size() / d);
  std::iota(renumbering.begin(), renumbering.end(), 0);
  std::vector<int> origin = renumbering;  // per current vertex: its input id, -1 once moved
  RestrictedDelaunay proxy = restricted_delaunay(d, x, domain, options);
  for (int pass = 0;; ++pass) {
    const int nv = static_cast<int>(x.size()) / d;
    std::vector<int> used(nv, 0);
    for (int v : proxy.simplices) used[v] = 1;
    if (std::all_of(used.begin(), used.end(), [](int u) { return u; })) break;
    CODT_INVARIANT(pass < 12, "unused vertices remain after " << pass << " compactions of the restricted Delaunay triangulation");
    std::vector<double> kept;
    std::vector<int> kept_origin;
    for (int v = 0; v < nv; ++v) {
      if (!used[v] && (origin[v] < 0 || pass >= 4)) {
        ++counts.dropped;
        continue;
      }
      if (!used[v]) {
        std::copy_n(domain.closest_point(&x[v * d]).begin(), d, &x[v * d]);
        ++counts.relocated;
      }
      kept.insert(kept.end(), &x[v * d], &x[(v + 1) * d]);
      kept_origin.push_back(used[v] ? origin[v] : -1);
    }
    x = std::move(kept);
    origin = std::move(kept_origin);
    CODT_VERIFY(!x.empty(), "no simplex of the Delaunay triangulation of the vertices is inside the domain (too few vertices?)");
    proxy = restricted_delaunay(d, x, domain, options);
  }
  CODT_VERIFY(!proxy.simplices.empty(), "no simplex of the initial Delaunay triangulation is inside the domain (too few vertices?)");
  std::fill(renumbering.begin(), renumbering.end(), -1);
  for (size_t v = 0; v < origin.size(); ++v)
    if (origin[v] >= 0) renumbering[origin[v]] = static_cast<int>(v);
  return proxy;
}

}  // namespace codt::mesh
