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

template <int D>
std::array<double, 3> simplex_centroid(const typename Delaunay<D>::Handle& s) {
  std::array<double, 3> c{0, 0, 0};
  for (int k = 0; k <= D; ++k)
    for (int r = 0; r < D; ++r) c[r] += s->vertex(k)->point()[r] / (D + 1);
  return c;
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
    candidates.push_back(i);
    centroids.push_back(simplex_centroid<D>(handles[i]));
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

// The simplices around a ridge (an edge in 3D, a vertex in 2D) or a vertex (3D): star indices into
// the restriction's simplices (-1: infinite), and per star simplex the star simplices it shares a face
// on the centre with.
struct Star {
  std::vector<int> simplices;
  std::vector<std::vector<int>> adjacent;
};

// The components of the star's active (or inactive) simplices, through their shared faces.
std::vector<std::vector<int>> star_components(const Star& star, const std::vector<char>& active, bool on) {
  const auto state = [&](int k) { return star.simplices[k] >= 0 && active[star.simplices[k]]; };
  std::vector<int> component(star.simplices.size(), -1);
  std::vector<std::vector<int>> out;
  for (size_t start = 0; start < star.simplices.size(); ++start) {
    if (state(static_cast<int>(start)) != on || component[start] >= 0) continue;
    out.emplace_back();
    std::vector<int> stack{static_cast<int>(start)};
    component[start] = static_cast<int>(out.size()) - 1;
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      out.back().push_back(k);
      for (int j : star.adjacent[k])
        if (state(j) == on && component[j] < 0) component[j] = component[k], stack.push_back(j);
    }
  }
  return out;
}

// The activity of the simplices as the mending changes it. At first each simplex changes at most once
// (a change that would take one back is not made); where that leaves places to mend, the last passes
// only deactivate (`removing`), whatever changed before. Either way the passes end.
struct Mending {
  std::vector<char>& active;
  std::vector<char> changed;
  bool removing = false;
  int set(const Star& star, const std::vector<const std::vector<int>*>& components, bool on) {
    int count = 0;
    for (const auto* component : components)
      for (int k : *component) {
        const int s = star.simplices[k];
        if (active[s] == on || (removing ? on : changed[s])) continue;
        active[s] = on, changed[s] = 1, ++count;
      }
    return count;
  }
};

// A star whose active simplices, or inactive ones, fall in several components (the boundary is not a
// manifold at its centre), mended in the first of these ways that applies and changes a simplex (one
// the mending changed before stays):
// - around a ridge (`ridge`), the inactive components whose simplices are all inside the domain
//   (centroid) are activated when at most one other inactive component is left (a part thinner than
//   the elements is there);
// - with several active components (parts touching across a gap narrower than the elements), only the
//   largest stays active;
// - else (one active component around several inactive ones: outer space pinched at a vertex), the
//   smaller inactive components are activated when none of their simplices is infinite.
// Returns the simplices changed.
int mend_star(const Star& star, Mending& mending, const std::function<bool(int)>& inside, bool ridge) {
  const std::vector<std::vector<int>> on = star_components(star, mending.active, true), off = star_components(star, mending.active, false);
  if (on.size() < 2 && off.size() < 2) return 0;
  const auto finite = [&](const std::vector<int>& c) { return std::all_of(c.begin(), c.end(), [&](int k) { return star.simplices[k] >= 0; }); };
  const auto by_size = [](const auto& a, const auto& b) { return a.size() < b.size(); };
  const auto all_but = [](const std::vector<std::vector<int>>& components, auto largest, auto&& keep) {
    std::vector<const std::vector<int>*> out;
    for (auto c = components.begin(); c != components.end(); ++c)
      if (c != largest && keep(*c)) out.push_back(&*c);
    return out;
  };
  const auto largest_on = std::max_element(on.begin(), on.end(), by_size);
  if (mending.removing)  // all but the largest active component, or the one around pinched outer space
    return mending.set(star, all_but(on, on.size() >= 2 ? largest_on : on.end(), [](const auto&) { return true; }), false);
  int changed = 0;
  if (ridge) {  // the centroids are tested around ridges only
    std::vector<const std::vector<int>*> fillable;
    for (const auto& component : off)
      if (finite(component) && std::all_of(component.begin(), component.end(), [&](int k) { return inside(star.simplices[k]); }))
        fillable.push_back(&component);
    if (off.size() - fillable.size() <= 1) changed = mending.set(star, fillable, true);
  }
  if (changed == 0 && on.size() >= 2) changed = mending.set(star, all_but(on, largest_on, [](const auto&) { return true; }), false);
  if (changed == 0) changed = mending.set(star, all_but(off, std::max_element(off.begin(), off.end(), by_size), finite), true);
  return changed;
}

// The star of a cell's edge (local vertices a, b) in 3D, of a face's vertex a in 2D: the ring around it.
template <int D>
Star ring_star(const typename Delaunay<D>::type& dt, const typename Delaunay<D>::Handle& simplex, int a, int b,
               const std::map<typename Delaunay<D>::Handle, int>& index) {
  Star star;
  const auto add = [&](const typename Delaunay<D>::Handle& h) {
    const auto it = index.find(h);
    star.simplices.push_back(it == index.end() ? -1 : it->second);
  };
  if constexpr (D == 3) {
    const Dt3::Cell_circulator start = dt.incident_cells(Dt3::Edge(simplex, a, b));
    auto c = start;
    do add(c); while (++c != start);
  } else {
    const Dt2::Face_circulator start = dt.incident_faces(simplex->vertex(a), simplex);
    auto f = start;
    do add(f); while (++f != start);
  }
  const int n = static_cast<int>(star.simplices.size());
  for (int k = 0; k < n; ++k) star.adjacent.push_back({(k + 1) % n, (k + n - 1) % n});
  return star;
}

// The star of a vertex in 3D: every cell on it, adjacent through the faces on it.
Star vertex_star(const Dt3& dt, Dt3::Vertex_handle v, const std::map<Dt3::Cell_handle, int>& index) {
  std::vector<Dt3::Cell_handle> cells;
  dt.incident_cells(v, std::back_inserter(cells));
  std::map<Dt3::Cell_handle, int> position;
  for (size_t k = 0; k < cells.size(); ++k) position[cells[k]] = static_cast<int>(k);
  Star star;
  for (const auto& c : cells) {
    const auto it = index.find(c);
    star.simplices.push_back(it == index.end() ? -1 : it->second);
    star.adjacent.emplace_back();
    for (int k = 0; k < 4; ++k)
      if (c->vertex(k) != v) star.adjacent.back().push_back(position.at(c->neighbor(k)));
  }
  return star;
}

// The boundary of the active simplices made a manifold, in passes (a change can make another place
// non-manifold; see Mending for how they end): mend_star around each ridge (an edge in 3D, a vertex in
// 2D) on more than two boundary faces, then, in 3D, around each pinched boundary vertex. In a fixed
// order: deterministic. Returns the simplices changed.
template <int D>
int make_manifold(const typename Delaunay<D>::type& dt, const std::vector<typename Delaunay<D>::Handle>& handles,
                  const std::map<typename Delaunay<D>::Handle, int>& index, const domain::Domain& domain, std::vector<char>& active,
                  CircumcenterCache* cache) {
  using Handle = typename Delaunay<D>::Handle;
  const auto is_active = [&](const Handle& h) {
    const auto it = index.find(h);
    return it != index.end() && active[it->second];
  };
  std::vector<char> tested(handles.size(), -1);  // the centroid's inside test, once made
  const std::function<bool(int)> inside = [&](int s) {
    if (tested[s] >= 0) return tested[s] > 0;
    const std::array<double, 3> c = simplex_centroid<D>(handles[s]);
    const int known = cache ? cache->find(c) : -1;
    tested[s] = static_cast<char>(known >= 0 ? known : domain.inside(c.data()));
    if (cache && known < 0) cache->insert(c, tested[s]);
    return tested[s] > 0;
  };
  constexpr int passes = 8;  // of each kind
  Mending mending{active, std::vector<char>(handles.size(), 0)};
  int changed = 0;
  for (int pass = 0; pass < 2 * passes; ++pass) {
    // Per ridge (sorted vertex ids; a vertex twice in 2D): the boundary faces on it, and one simplex and
    // its local ids. Per boundary vertex (its id): one simplex and its local id.
    std::map<std::array<int, 2>, std::pair<int, std::tuple<Handle, int, int>>> ridges;
    std::map<int, std::pair<Handle, int>> boundary_vertices;
    std::vector<int> faces;  // 3D: the boundary faces' vertex ids, for the pinched vertices
    for (size_t i = 0; i < handles.size(); ++i)
      for (int k = 0; active[i] && k <= D; ++k) {
        if (is_active(handles[i]->neighbor(k))) continue;
        for (int j = 1; D == 3 && j <= D; ++j) faces.push_back(handles[i]->vertex((k + j) % (D + 1))->info());
        for (int a = 0; a <= D; ++a)
          for (int b = D == 3 ? a + 1 : a; a != k && b <= (D == 3 ? D : a); ++b) {
            if (b == k) continue;
            const int va = handles[i]->vertex(a)->info(), vb = handles[i]->vertex(b)->info();
            auto& entry = ridges[{std::min(va, vb), std::max(va, vb)}];
            if (entry.first++ == 0) entry.second = {handles[i], a, b};
            boundary_vertices.emplace(va, std::make_pair(handles[i], a));
            boundary_vertices.emplace(vb, std::make_pair(handles[i], b));
          }
      }
    int pass_changed = 0, places = 0;
    for (const auto& [ids, entry] : ridges) {
      if (entry.first <= 2) continue;
      const auto& [simplex, a, b] = entry.second;
      pass_changed += mend_star(ring_star<D>(dt, simplex, a, b, index), mending, inside, true);
      ++places;
    }
    if constexpr (D == 3)
      for (int id : pinched_vertices(faces)) {
        const auto& [simplex, local] = boundary_vertices.at(id);
        pass_changed += mend_star(vertex_star(dt, simplex->vertex(local), index), mending, inside, false);
        ++places;
      }
    changed += pass_changed;
    if (places == 0 || (pass_changed == 0 && mending.removing)) break;
    mending.removing = mending.removing || pass_changed == 0 || pass + 1 >= passes;
  }
  return changed;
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
  if (options.manifold) out.mended = make_manifold<D>(dt, handles, index, domain, active, cache);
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
