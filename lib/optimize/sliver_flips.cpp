#include "optimize/sliver_flips.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/verify.hpp"
#include "domain/domain.hpp"
#include "mesh/simplex_faces.hpp"
#include "report/quality.hpp"

namespace codt::optimize {
namespace {

using Tet = std::array<int, 4>;
using Face = std::array<int, 3>;

Face sorted_face(int a, int b, int c) {
  Face f{a, b, c};
  std::sort(f.begin(), f.end());
  return f;
}

Face opposite(const Tet& t, int k) { return sorted_face(t[(k + 1) % 4], t[(k + 2) % 4], t[(k + 3) % 4]); }

// Six times the signed volume of the tetrahedron (a, b, c, d): det[b - a, c - a, d - a].
double signed_volume(const std::vector<double>& x, const Tet& t) {
  double e[3][3];
  for (int k = 0; k < 3; ++k)
    for (int r = 0; r < 3; ++r) e[k][r] = x[t[k + 1] * 3 + r] - x[t[0] * 3 + r];
  return e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
         e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
}

double least_dihedral(const std::vector<double>& x, const std::vector<Tet>& tets) {
  std::vector<int> flat;
  for (const Tet& t : tets) flat.insert(flat.end(), t.begin(), t.end());
  return report::proxy_quality(3, x, flat).min_angle_deg;
}

// A tetrahedralization that flips edit: live tetrahedra, the live ones around each face and vertex.
class Tetrahedralization {
 public:
  Tetrahedralization(const std::vector<int>& simplices, int vertices) : around_vertex_(vertices) {
    for (size_t s = 0; s < simplices.size(); s += 4) add({simplices[s], simplices[s + 1], simplices[s + 2], simplices[s + 3]});
  }
  const Tet& tet(int s) const { return tets_[s]; }
  int size() const { return static_cast<int>(tets_.size()); }
  bool alive(int s) const { return alive_[s]; }
  bool boundary(const Face& f) const { return holders(f).size() == 1; }  // a new face is held by none yet
  const std::vector<int>& holders(const Face& f) const {
    static const std::vector<int> none;
    const auto it = around_face_.find(f);
    return it == around_face_.end() ? none : it->second;
  }
  // The live tetrahedra that hold both a and b.
  std::vector<int> around_edge(int a, int b) const {
    std::vector<int> out;
    for (int s : around_vertex_[a])
      if (alive_[s] && std::find(tets_[s].begin(), tets_[s].end(), b) != tets_[s].end()) out.push_back(s);
    return out;
  }
  // The live tetrahedra that hold v.
  std::vector<int> star(int v) const {
    std::vector<int> out;
    for (int s : around_vertex_[v])
      if (alive_[s]) out.push_back(s);
    return out;
  }
  // How many live tetrahedra hold v.
  int degree(int v) const {
    return static_cast<int>(std::count_if(around_vertex_[v].begin(), around_vertex_[v].end(), [&](int s) { return alive_[s]; }));
  }
  void add_vertex() { around_vertex_.emplace_back(); }
  void add(const Tet& t) {
    const int s = size();
    tets_.push_back(t);
    alive_.push_back(1);
    for (int k = 0; k < 4; ++k) around_face_[opposite(t, k)].push_back(s), around_vertex_[t[k]].push_back(s);
  }
  void remove(int s) {
    alive_[s] = 0;
    for (int k = 0; k < 4; ++k) {
      std::vector<int>& h = around_face_[opposite(tets_[s], k)];
      h.erase(std::find(h.begin(), h.end(), s));
    }
  }
  std::vector<int> live_simplices() const {
    std::vector<int> out;
    for (int s = 0; s < size(); ++s)
      if (alive_[s]) out.insert(out.end(), tets_[s].begin(), tets_[s].end());
    return out;
  }

 private:
  std::vector<Tet> tets_;
  std::vector<char> alive_;
  std::map<Face, std::vector<int>> around_face_;
  std::vector<std::vector<int>> around_vertex_;
};

struct Flip {
  std::vector<int> removed;
  std::vector<Tet> added;
  double angle = -1.0;     ///< least dihedral angle of the added tetrahedra
  int fewer_two_face = 0;  ///< removed minus added tetrahedra with more than one boundary face
};

// The flip that replaces `removed` by `added`, the added ones oriented positively; empty when they do
// not tile the removed ones (a flat one, or more total volume), or more of them than of the removed
// ones have two boundary faces (a face is on the boundary when one tetrahedron alone holds it now; a
// new inner face is not).
Flip make_flip(const std::vector<double>& x, const Tetrahedralization& m, const std::vector<int>& removed, std::vector<Tet> added) {
  auto two_boundary_faces = [&](const Tet& t) {
    int on_boundary = 0;
    for (int k = 0; k < 4; ++k) on_boundary += m.boundary(opposite(t, k));
    return on_boundary > 1;
  };
  double old_volume = 0.0, new_volume = 0.0;
  int two_face = 0;  // removed minus added tetrahedra with two boundary faces: never negative
  for (int s : removed) old_volume += std::abs(signed_volume(x, m.tet(s))), two_face += two_boundary_faces(m.tet(s));
  for (Tet& t : added) {
    const double volume = signed_volume(x, t);
    if (std::abs(volume) < 1e-6 * old_volume) return {};
    if (volume < 0) std::swap(t[0], t[1]);
    new_volume += std::abs(volume);
    two_face -= two_boundary_faces(t);
  }
  if (two_face < 0 || new_volume > old_volume * (1 + 1e-9)) return {};
  Flip f{removed, std::move(added), 0.0, two_face};
  f.angle = least_dihedral(x, f.added);
  return f;
}

// The 2-3 flip of s with its neighbor across the face opposite its vertex k: three tetrahedra around
// the edge from that vertex to the neighbor's far vertex.
Flip two_to_three(const std::vector<double>& x, const Tetrahedralization& m, int s, int k) {
  const Face face = opposite(m.tet(s), k);
  const std::vector<int>& holders = m.holders(face);
  if (holders.size() != 2) return {};
  const int n = holders[0] == s ? holders[1] : holders[0];
  const int p = m.tet(s)[k];
  int e = -1;
  for (int v : m.tet(n))
    if (std::find(face.begin(), face.end(), v) == face.end()) e = v;
  return make_flip(x, m, {s, n}, {{face[0], face[1], p, e}, {face[1], face[2], p, e}, {face[2], face[0], p, e}});
}

// The 3-2 flip removing the inner edge (a, b) when three tetrahedra close a ring around it: the two
// tetrahedra joining the ring's triangle to a and to b.
Flip three_to_two(const std::vector<double>& x, const Tetrahedralization& m, int a, int b) {
  const std::vector<int> ring = m.around_edge(a, b);
  if (ring.size() != 3) return {};
  std::map<int, int> seen;  // the other vertices of the ring's tetrahedra: twice each when it closes
  for (int s : ring)
    for (int v : m.tet(s))
      if (v != a && v != b) ++seen[v];
  if (seen.size() != 3) return {};
  std::vector<int> c;
  for (const auto& [v, count] : seen) c.push_back(v);
  return make_flip(x, m, ring, {{c[0], c[1], c[2], a}, {c[0], c[1], c[2], b}});
}

// The flip around s (2-3 through each of its faces, 3-2 of each of its edges) with the largest least
// dihedral angle among those `wanted` takes, or an empty one.
Flip best_flip(const std::vector<double>& x, const Tetrahedralization& m, int s, const std::function<bool(const Flip&)>& wanted) {
  std::vector<Flip> candidates;
  for (int k = 0; k < 4; ++k) candidates.push_back(two_to_three(x, m, s, k));
  const Tet& t = m.tet(s);
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) candidates.push_back(three_to_two(x, m, t[i], t[j]));
  Flip best;
  for (Flip& f : candidates)
    if (!f.added.empty() && f.angle > best.angle && wanted(f)) best = std::move(f);
  return best;
}

void apply_flip(Tetrahedralization& m, const Flip& f) {
  for (int r : f.removed) m.remove(r);
  for (const Tet& t : f.added) m.add(t);
}

// Per vertex: 0 inside, 1 on a smooth part of the boundary (its boundary faces' normals within
// `smooth_deg` of each other), 2 on a crease or corner of the mesh's boundary.
std::vector<char> vertex_kinds(const mesh::RestrictedDelaunay& proxy, const std::vector<double>& x, double smooth_deg) {
  std::vector<char> kind(x.size() / 3, 0);
  std::vector<std::vector<std::array<double, 3>>> normals(kind.size());
  for (size_t f = 0; f < proxy.face_simplex.size(); ++f) {
    const std::array<double, 3> n = mesh::face_normal(3, x, {proxy.boundary_faces.begin() + f * 3, proxy.boundary_faces.begin() + f * 3 + 3});
    for (int k = 0; k < 3; ++k) normals[proxy.boundary_faces[f * 3 + k]].push_back(n);
  }
  const double smooth_cos = std::cos(smooth_deg * M_PI / 180.0);
  for (size_t v = 0; v < kind.size(); ++v) {
    if (normals[v].empty()) continue;
    kind[v] = 1;
    for (const auto& a : normals[v])
      for (const auto& b : normals[v])
        if (a[0] * b[0] + a[1] * b[1] + a[2] * b[2] < smooth_cos) kind[v] = 2;
  }
  return kind;
}

// The live tetrahedra of m become proxy's simplices, each boundary face naming the one that holds it.
void take_simplices(const Tetrahedralization& m, mesh::RestrictedDelaunay& proxy) {
  proxy.simplices = m.live_simplices();
  std::map<Face, int> holder;
  for (int s = 0; s < static_cast<int>(proxy.simplices.size()) / 4; ++s)
    for (int k = 0; k < 4; ++k) {
      const Tet t{proxy.simplices[s * 4], proxy.simplices[s * 4 + 1], proxy.simplices[s * 4 + 2], proxy.simplices[s * 4 + 3]};
      holder[opposite(t, k)] = s;
    }
  for (size_t f = 0; f < proxy.face_simplex.size(); ++f) {
    const int* b = &proxy.boundary_faces[f * 3];
    proxy.face_simplex[f] = holder.at(sorted_face(b[0], b[1], b[2]));
  }
}

// Cuts the live tetrahedra around edge (a, b) in two at its midpoint (for b in one half, for a in
// the other), when `accept(halves, the tetrahedra they replace)` holds. Returns the new vertex (appended
// to `vertices`), or -1.
int split_edge(Tetrahedralization& m, std::vector<double>& vertices, int a, int b, const double* midpoint,
               const std::function<bool(const std::vector<Tet>&, const std::vector<Tet>&)>& accept) {
  const int v = static_cast<int>(vertices.size()) / 3;
  vertices.insert(vertices.end(), midpoint, midpoint + 3);
  const std::vector<int> around = m.around_edge(a, b);
  std::vector<Tet> halves, old;
  for (int r : around) {
    Tet near = m.tet(r), far = m.tet(r);
    std::replace(near.begin(), near.end(), b, v);
    std::replace(far.begin(), far.end(), a, v);
    halves.push_back(near);
    halves.push_back(far);
    old.push_back(m.tet(r));
  }
  if (!accept(halves, old)) {
    vertices.resize(vertices.size() - 3);
    return -1;
  }
  m.add_vertex();
  for (int r : around) m.remove(r);
  for (const Tet& t : halves) m.add(t);
  return v;
}

// Whether the boundary faces of `tets` can be curved onto the domain without folding: on each, the
// domain's boundary is at most half the tetrahedron's height inward of the face (sampled at the face's
// order-3 lattice points that lie outside the domain), the faces `on_boundary` tells.
bool curvable(const domain::Domain& domain, const std::function<bool(const Face&)>& on_boundary, const std::vector<double>& x,
              const std::vector<Tet>& tets) {
  for (const Tet& t : tets)
    for (int k = 0; k < 4; ++k) {
      if (!on_boundary(opposite(t, k))) continue;
      const double *p = &x[t[(k + 1) % 4] * 3], *q = &x[t[(k + 2) % 4] * 3], *r = &x[t[(k + 3) % 4] * 3], *apex = &x[t[k] * 3];
      const Eigen::Vector3d P(p[0], p[1], p[2]), Q(q[0], q[1], q[2]), R(r[0], r[1], r[2]), A(apex[0], apex[1], apex[2]);
      const Eigen::Vector3d n = (Q - P).cross(R - P);
      if (!(n.norm() > 0)) return false;
      const double height = std::abs(n.dot(A - P)) / n.norm();
      constexpr int steps = 3;
      for (int i = 0; i <= steps; ++i)
        for (int j = 0; i + j <= steps; ++j) {
          const Eigen::Vector3d y = P + (Q - P) * (double(i) / steps) + (R - P) * (double(j) / steps);
          if (!domain.inside(y.data()) && domain.distance_to_boundary(y.data()) > 0.5 * height) return false;
        }
    }
  return true;
}

// Whether p is within `tolerance` of an input crease edge.
bool near_crease(const std::vector<std::array<domain::Point, 2>>& creases, const double* p, double tolerance) {
  return std::any_of(creases.begin(), creases.end(),
                     [&](const auto& c) { return domain::point_segment_distance(p, c[0].data(), c[1].data()) <= tolerance; });
}

// How near an input corner or crease a vertex counts as on it, times the shortest edge at the vertex.
constexpr double feature_tolerance = 0.05;

// Whether p is within `tolerance` of an input corner or crease edge.
bool on_input_feature(const domain::SharpFeatures& features, const double* p, double tolerance) {
  const bool at_corner = std::any_of(features.corners.begin(), features.corners.end(),
                                     [&](const domain::Point& c) { return Eigen::Vector3d(p[0] - c[0], p[1] - c[1], p[2] - c[2]).norm() <= tolerance; });
  return at_corner || near_crease(features.crease_edges, p, tolerance);
}

// The largest distance of a cap's apex from its fourth face that remove_flat_caps takes as flat,
// times the face's longest edge.
constexpr double flat_cap_height = 0.2;

// Distance from p to the triangle (a, b, c): to its plane where p projects inside it, else to its
// nearest edge.
double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const bool inside = n.dot((b - a).cross(p - a)) >= 0 && n.dot((c - b).cross(p - b)) >= 0 && n.dot((a - c).cross(p - c)) >= 0;
  if (inside) return std::abs(n.normalized().dot(p - a));
  return std::min({domain::point_segment_distance(p.data(), a.data(), b.data()), domain::point_segment_distance(p.data(), b.data(), c.data()),
                   domain::point_segment_distance(p.data(), c.data(), a.data())});
}

// Whether the segments (a, b) and (c, d) cross in a flat sliver: the nearest points of their lines
// inside both, nearer than flat_cap_height times the longer segment (the sliver's diagonals).
bool crosses_flat(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  const Eigen::Vector3d u = b - a, v = d - c, w = a - c;
  const double uu = u.dot(u), uv = u.dot(v), vv = v.dot(v), uw = u.dot(w), vw = v.dot(w);
  const double det = uu * vv - uv * uv;
  if (!(det > 0)) return false;
  const double s = (uv * vw - vv * uw) / det, t = (uu * vw - uv * uw) / det;  // the nearest points a + s u, c + t v
  if (s <= 0 || s >= 1 || t <= 0 || t >= 1) return false;
  return (w + s * u - t * v).norm() <= flat_cap_height * std::sqrt(std::max(uu, vv));
}

// The edges of the proxy's boundary faces, each as (least vertex, other).
std::set<std::pair<int, int>> edges_of_boundary(const mesh::RestrictedDelaunay& proxy) {
  std::set<std::pair<int, int>> edges;
  for (size_t f = 0; f < proxy.face_simplex.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = proxy.boundary_faces[f * 3 + k], b = proxy.boundary_faces[f * 3 + (k + 1) % 3];
      edges.emplace(std::min(a, b), std::max(a, b));
    }
  return edges;
}

double distance(const std::vector<double>& x, int a, int b) {
  const double *p = &x[a * 3], *q = &x[b * 3];
  return std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
}

// Takes the vertices marked -1 in new_id out of `vertices` and renumbers the rest in their order (new_id
// becomes their new ids) in proxy's simplices, boundary faces and Delaunay simplices; those of the
// Delaunay simplices that held a removed vertex go (the simplices and faces hold none).
void drop_vertices(mesh::RestrictedDelaunay& proxy, std::vector<double>& vertices, std::vector<int>& new_id) {
  int next = 0;
  for (int& id : new_id)
    if (id >= 0) id = next++;
  for (int& v : proxy.simplices) v = new_id[v];
  for (int& v : proxy.boundary_faces) v = new_id[v];
  std::vector<std::array<int, 4>> delaunay;
  for (const auto& d : proxy.delaunay)
    if (std::all_of(d.begin(), d.end(), [&](int v) { return new_id[v] >= 0; })) delaunay.push_back({new_id[d[0]], new_id[d[1]], new_id[d[2]], new_id[d[3]]});
  proxy.delaunay = std::move(delaunay);
  std::vector<double> kept_vertices;
  for (size_t v = 0; v < new_id.size(); ++v)
    if (new_id[v] >= 0) kept_vertices.insert(kept_vertices.end(), &vertices[v * 3], &vertices[v * 3] + 3);
  vertices = std::move(kept_vertices);
}

}  // namespace

int smooth_slivers(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy, std::vector<double>& vertices, const SmoothingSettings& settings) {
  if (proxy.dim != 3 || settings.target_deg <= 0) return 0;
  const int ntets = static_cast<int>(proxy.simplices.size()) / 4;
  std::vector<std::vector<int>> around(vertices.size() / 3);
  for (int s = 0; s < ntets; ++s)
    for (int k = 0; k < 4; ++k) around[proxy.simplices[s * 4 + k]].push_back(s);
  const std::vector<char> kind = vertex_kinds(proxy, vertices, settings.smooth_deg);
  const domain::SharpFeatures features = domain.sharp_features(settings.smooth_deg);
  auto tet = [&](int s) { return Tet{proxy.simplices[s * 4], proxy.simplices[s * 4 + 1], proxy.simplices[s * 4 + 2], proxy.simplices[s * 4 + 3]}; };
  // The least dihedral angle around v, or -1 when a tetrahedron around it is not positive.
  auto worst_around = [&](const std::vector<double>& x, int v) {
    std::vector<Tet> star;
    for (int s : around[v]) {
      if (signed_volume(x, tet(s)) <= 0) return -1.0;
      star.push_back(tet(s));
    }
    return least_dihedral(x, star);
  };
  std::mt19937_64 rng(settings.seed);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int moves = 0;
  for (int s = 0; s < ntets; ++s) {
    if (least_dihedral(vertices, {tet(s)}) >= settings.target_deg) continue;
    for (int v : tet(s)) {
      if (kind[v] == 2) continue;  // a crease or corner stays where it is
      double shortest = INFINITY;
      for (int t : around[v])
        for (int u : tet(t))
          if (u != v) shortest = std::min(shortest, std::hypot(vertices[u * 3] - vertices[v * 3], vertices[u * 3 + 1] - vertices[v * 3 + 1], vertices[u * 3 + 2] - vertices[v * 3 + 2]));
      // where the mesh's faces meet flatter than the input's (a fading crease's end): the input's feature holds it
      if (kind[v] == 1 && on_input_feature(features, &vertices[v * 3], feature_tolerance * shortest)) continue;
      double worst = worst_around(vertices, v);
      for (int trial = 0; trial < settings.trials; ++trial) {
        const double step = settings.max_move * shortest * unit(rng);
        double dir[3] = {gauss(rng), gauss(rng), gauss(rng)};
        const double l = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        double* p = &vertices[v * 3];
        const double kept[3] = {p[0], p[1], p[2]};
        for (int r = 0; r < 3; ++r) p[r] += step * dir[r] / l;
        if (kind[v] == 1) {
          const domain::Point on = domain.closest_point(p);
          std::copy(on.begin(), on.end(), p);
        }
        const double candidate = worst_around(vertices, v);
        if (candidate > worst) worst = candidate, ++moves;
        else std::copy(kept, kept + 3, p);
      }
    }
  }
  return moves;
}

FlipStats flip_slivers(mesh::RestrictedDelaunay& proxy, const std::vector<double>& vertices, double target_deg) {
  FlipStats stats;
  if (proxy.dim != 3 || target_deg <= 0) return stats;
  Tetrahedralization m(proxy.simplices, static_cast<int>(vertices.size()) / 3);
  auto slivers = [&] {
    std::vector<std::pair<double, int>> out;
    for (int s = 0; s < m.size(); ++s)
      if (m.alive(s)) {
        const double angle = least_dihedral(vertices, {m.tet(s)});
        if (angle < target_deg) out.emplace_back(angle, s);
      }
    std::sort(out.begin(), out.end());  // worst first, ties by index: deterministic
    return out;
  };
  std::vector<std::pair<double, int>> bad = slivers();
  stats.slivers_before = static_cast<int>(bad.size());
  for (int pass = 0; pass < 4 && !bad.empty(); ++pass) {
    int flipped = 0;
    for (const auto& [angle, s] : bad) {
      if (!m.alive(s)) continue;
      const Flip f = best_flip(vertices, m, s, [&](const Flip& candidate) {  // it raises the least angle of what it replaces
        std::vector<Tet> old;
        for (int r : candidate.removed) old.push_back(m.tet(r));
        return candidate.angle > least_dihedral(vertices, old);
      });
      if (f.added.empty()) continue;
      apply_flip(m, f);
      ++flipped;
    }
    stats.flips += flipped;
    bad = slivers();
    if (flipped == 0) break;
  }
  stats.slivers_after = static_cast<int>(bad.size());
  if (stats.flips == 0) return stats;
  take_simplices(m, proxy);
  return stats;
}

namespace {

enum class FlatShape { cap, two_face };

struct FlatRemoval {
  std::vector<int> new_id;  // per previous vertex, its new id (-1: removed)
  int removed = 0;          // tetrahedra removed
};

// The removal of remove_flat_caps (shape cap) and remove_flat_two_face_slivers (two_face: those whose
// least dihedral angle is under below_deg).
FlatRemoval remove_flat(const domain::Domain& domain, mesh::RestrictedDelaunay& proxy, std::vector<double>& vertices, double sharp_angle_deg,
                        FlatShape shape, double below_deg = 0.0) {
  const int nv = static_cast<int>(vertices.size()) / 3, ns = static_cast<int>(proxy.simplices.size()) / 4;
  FlatRemoval out;
  out.new_id.resize(nv);
  std::iota(out.new_id.begin(), out.new_id.end(), 0);
  if (proxy.dim != 3) return out;
  const domain::SharpFeatures features = domain.sharp_features(sharp_angle_deg);
  const Tetrahedralization m(proxy.simplices, nv);
  std::vector<std::vector<int>> faces_of(ns);  // the boundary faces of each simplex
  for (int f = 0; f < static_cast<int>(proxy.face_simplex.size()); ++f) faces_of[proxy.face_simplex[f]].push_back(f);
  const std::set<std::pair<int, int>> boundary_edges = shape == FlatShape::two_face ? edges_of_boundary(proxy) : std::set<std::pair<int, int>>{};
  auto point = [&](int v) { return Eigen::Vector3d(vertices[v * 3], vertices[v * 3 + 1], vertices[v * 3 + 2]); };
  std::vector<char> dropped_simplex(ns, 0), dropped_face(proxy.face_simplex.size(), 0);
  std::vector<int> added_faces, added_holders;  // the inner faces that become boundary, and their simplices
  std::vector<int> faces_added(ns, 0);          // per simplex, how many of those it holds
  std::vector<int> degree_left(nv);             // per vertex, the tetrahedra left around it
  for (int v = 0; v < nv; ++v) degree_left[v] = m.degree(v);
  // The simplex across s's inner face `face`, when it has at most `most` boundary faces before it gets this one.
  auto under = [&](int s, const Face& face, size_t most) {
    const std::vector<int>& holders = m.holders(face);
    const int u = holders[0] == s ? holders[1] : holders[0];
    return dropped_simplex[u] || faces_of[u].size() + faces_added[u] > most ? -1 : u;
  };
  // The face oriented outward of u: away from u's vertex off it.
  auto outward = [&](Face face, int u) {
    const Tet& t = m.tet(u);
    const int off = *std::find_if(t.begin(), t.end(), [&](int v) { return std::find(face.begin(), face.end(), v) == face.end(); });
    const Eigen::Vector3d a = point(face[0]);
    if ((point(face[1]) - a).cross(point(face[2]) - a).dot(point(off) - a) > 0) std::swap(face[1], face[2]);
    return face;
  };
  auto drop = [&](int s, const std::vector<std::pair<Face, int>>& inner) {
    dropped_simplex[s] = 1;
    for (int f : faces_of[s]) dropped_face[f] = 1;
    for (const auto& [face, u] : inner) {
      const Face f = outward(face, u);
      added_faces.insert(added_faces.end(), f.begin(), f.end());
      added_holders.push_back(u);
      ++faces_added[u];
    }
    for (int v : m.tet(s))
      if (--degree_left[v] == 0) out.new_id[v] = -1;
  };
  for (int s = 0; s < ns; ++s) {
    const Tet& t = m.tet(s);
    if (shape == FlatShape::cap && faces_of[s].size() == 3) {
      int base = -1;  // the fourth face, the one not on the boundary, is opposite the apex
      for (int k = 0; k < 4; ++k)
        if (!m.boundary(opposite(t, k))) base = k;
      if (base < 0) continue;
      const int apex = t[base];
      const Face base_face = opposite(t, base);
      const int u = under(s, base_face, 1);
      if (u < 0) continue;  // it would become a cap
      double longest = 0.0, shortest = INFINITY;  // of the base's edges; of the apex's
      for (int k = 0; k < 3; ++k)
        longest = std::max(longest, distance(vertices, base_face[k], base_face[(k + 1) % 3])),
        shortest = std::min(shortest, distance(vertices, apex, base_face[k]));
      // A spike, or an apex off to the side of the fourth face: the domain's tip or rim may be there.
      if (point_triangle_distance(point(apex), point(base_face[0]), point(base_face[1]), point(base_face[2])) > flat_cap_height * longest) continue;
      if (on_input_feature(features, &vertices[apex * 3], feature_tolerance * shortest)) continue;
      drop(s, {{base_face, u}});
      ++out.removed;
    } else if (shape == FlatShape::two_face && faces_of[s].size() == 2 && least_dihedral(vertices, {t}) < below_deg) {
      std::vector<int> common, inner;  // the edge of the two boundary faces; the opposite (inner) edge
      for (int k = 0; k < 4; ++k) (m.boundary(opposite(t, k)) ? inner : common).push_back(t[k]);
      const int a = common[0], b = common[1], c = inner[0], d = inner[1];
      if (boundary_edges.count({std::min(c, d), std::max(c, d)})) continue;  // it would be on four boundary faces
      const Eigen::Vector3d mid = 0.5 * (point(a) + point(b));
      if (on_input_feature(features, mid.data(), feature_tolerance * distance(vertices, a, b))) continue;  // (a, b) on a crease
      if (!crosses_flat(point(a), point(b), point(c), point(d))) continue;
      const Face across_a = opposite(t, static_cast<int>(std::find(t.begin(), t.end(), a) - t.begin()));
      const Face across_b = opposite(t, static_cast<int>(std::find(t.begin(), t.end(), b) - t.begin()));
      const int ua = under(s, across_a, 0), ub = under(s, across_b, 0);
      if (ua < 0 || ub < 0) continue;  // either would have two boundary faces
      const auto new_face = [&](const Face& f) { return f == across_a || f == across_b; };
      if (!curvable(domain, new_face, vertices, {m.tet(ua), m.tet(ub)})) continue;
      drop(s, {{across_a, ua}, {across_b, ub}});
      ++out.removed;
    }
  }
  if (added_holders.empty()) return out;
  std::vector<int> new_simplex(ns, -1);  // the simplices left keep their order
  for (int s = 0, kept = 0; s < ns; ++s)
    if (!dropped_simplex[s]) new_simplex[s] = kept++;
  std::vector<int> simplices, boundary_faces, face_simplex;
  for (int s = 0; s < ns; ++s)
    if (!dropped_simplex[s]) simplices.insert(simplices.end(), &proxy.simplices[s * 4], &proxy.simplices[s * 4] + 4);
  for (size_t f = 0; f < proxy.face_simplex.size(); ++f) {
    if (dropped_face[f]) continue;
    boundary_faces.insert(boundary_faces.end(), &proxy.boundary_faces[f * 3], &proxy.boundary_faces[f * 3] + 3);
    face_simplex.push_back(new_simplex[proxy.face_simplex[f]]);
  }
  boundary_faces.insert(boundary_faces.end(), added_faces.begin(), added_faces.end());
  for (int holder : added_holders) face_simplex.push_back(new_simplex[holder]);
  proxy.simplices = std::move(simplices);
  proxy.boundary_faces = std::move(boundary_faces);
  proxy.face_simplex = std::move(face_simplex);
  drop_vertices(proxy, vertices, out.new_id);
  return out;
}

}  // namespace

std::vector<int> remove_flat_caps(const domain::Domain& domain, mesh::RestrictedDelaunay& proxy, std::vector<double>& vertices,
                                  double sharp_angle_deg) {
  return remove_flat(domain, proxy, vertices, sharp_angle_deg, FlatShape::cap).new_id;
}

int remove_flat_two_face_slivers(const domain::Domain& domain, mesh::RestrictedDelaunay& proxy, const std::vector<double>& vertices,
                                 double sharp_angle_deg, double below_deg) {
  std::vector<double> kept = vertices;  // it drops no vertex: each is in a tetrahedron on the sliver's inner faces
  const FlatRemoval removed = remove_flat(domain, proxy, kept, sharp_angle_deg, FlatShape::two_face, below_deg);
  CODT_INVARIANT(kept == vertices, "a flat sliver's removal dropped a vertex");
  return removed.removed;
}

std::vector<int> collapse_short_edges(const domain::Domain& domain, mesh::RestrictedDelaunay& proxy, std::vector<double>& vertices,
                                      double sharp_angle_deg, double target_deg, bool onto_domain) {
  const int nv = static_cast<int>(vertices.size()) / 3;
  std::vector<int> new_id(nv);
  std::iota(new_id.begin(), new_id.end(), 0);
  if (proxy.dim != 3 || target_deg <= 0) return new_id;
  const domain::SharpFeatures features = domain.sharp_features(sharp_angle_deg);
  std::vector<char> boundary_vertex(nv, 0);
  for (int v : proxy.boundary_faces) boundary_vertex[v] = 1;
  // The link condition below holds for a manifold boundary: the ends of a boundary edge held by other
  // than two boundary faces neither go nor take another vertex.
  std::map<std::pair<int, int>, int> edge_faces;
  for (size_t f = 0; f < proxy.boundary_faces.size() / 3; ++f)
    for (int k = 0; k < 3; ++k) {
      const int u = proxy.boundary_faces[f * 3 + k], w = proxy.boundary_faces[f * 3 + (k + 1) % 3];
      ++edge_faces[{std::min(u, w), std::max(u, w)}];
    }
  std::vector<char> pinned(nv, 0);
  for (const auto& [edge, faces] : edge_faces)
    if (faces != 2) pinned[edge.first] = pinned[edge.second] = 1;
  // Judged where the boundary interpolation puts the vertices: those on the boundary at their closest
  // points of the domain (two that land close together make the needle), where the end is curved.
  std::vector<double> at = vertices;
  for (int v = 0; v < nv && onto_domain; ++v)
    if (boundary_vertex[v]) {
      const domain::Point q = domain.closest_point(&vertices[v * 3]);
      std::copy(q.begin(), q.end(), &at[v * 3]);
    }
  Tetrahedralization m(proxy.simplices, nv);
  auto point = [&](int v) { return Eigen::Vector3d(at[v * 3], at[v * 3 + 1], at[v * 3 + 2]); };
  // Whether v may go: inside, or on the boundary away from the input's creases and corners.
  auto removable = [&](int v, double shortest) {
    if (!boundary_vertex[v]) return true;
    return !on_input_feature(features, point(v).data(), feature_tolerance * shortest);
  };
  // The farthest the faces stand from the domain, sampled at their order-3 lattice points.
  auto farthest_from_domain = [&](const std::vector<Face>& faces) {
    double farthest = 0.0;
    constexpr int steps = 3;
    for (const Face& f : faces)
      for (int i = 0; i <= steps; ++i)
        for (int j = 0; i + j <= steps; ++j) {
          const Eigen::Vector3d y = point(f[0]) + (point(f[1]) - point(f[0])) * (double(i) / steps) + (point(f[2]) - point(f[0])) * (double(j) / steps);
          farthest = std::max(farthest, domain.distance_to_boundary(y.data()));
        }
    return farthest;
  };
  // Whether the boundary faces `kept` takes from `gone` stand no farther from the domain than those
  // around both ends did, give or take surface_tolerance of the edge's length: the collapse does not cut
  // off a tip or a rim.
  constexpr double surface_tolerance = 0.1;
  auto keeps_the_surface = [&](int gone, int kept, const std::vector<Tet>& added, const std::function<bool(Face)>& was_boundary) {
    std::vector<Face> before, after;
    for (int v : {gone, kept})
      for (int s : m.star(v))
        for (int k = 0; k < 4; ++k)
          if (const Face f = opposite(m.tet(s), k); m.boundary(f) && std::count(f.begin(), f.end(), v)) before.push_back(f);
    for (const Tet& t : added)
      for (int k = 0; k < 4; ++k)
        if (const Face f = opposite(t, k); std::count(f.begin(), f.end(), kept) && was_boundary(f)) after.push_back(f);
    return farthest_from_domain(after) <= farthest_from_domain(before) + surface_tolerance * distance(at, gone, kept);
  };
  // The link of v (its star's vertices and its faces' far edges), the outside joined to a virtual vertex -1.
  auto link = [&](int v) {
    std::set<int> around;
    std::set<std::pair<int, int>> edges;
    for (int s : m.star(v)) {
      const Tet& t = m.tet(s);
      for (int k = 0; k < 4; ++k) {
        if (t[k] == v) {
          const Face f = opposite(t, k);
          edges.insert({f[0], f[1]}), edges.insert({f[0], f[2]}), edges.insert({f[1], f[2]});
          continue;
        }
        around.insert(t[k]);
        const Face f = opposite(t, k);  // holds v
        if (!m.boundary(f)) continue;
        around.insert(-1);
        for (int u : f)
          if (u != v) edges.insert({-1, u});
      }
    }
    return std::make_pair(around, edges);
  };
  // The collapse of `gone` into `kept`: the tetrahedra around the edge go, the others around `gone` take
  // `kept` in its place. Empty when it changes the topology (Lk(gone) ∩ Lk(kept) ≠ Lk(edge)), leaves a
  // tetrahedron that is not positive, one more with two boundary faces, or one that cannot be curved onto
  // the domain, or does not raise the least dihedral angle around `gone`.
  auto collapse = [&](int gone, int kept) {
    Flip out;
    const auto [around_gone, edges_gone] = link(gone);
    const auto [around_kept, edges_kept] = link(kept);
    std::set<int> ring;
    std::set<std::pair<int, int>> ring_edges;
    for (int s : m.around_edge(gone, kept)) {
      std::vector<int> other;
      for (int v : m.tet(s))
        if (v != gone && v != kept) other.push_back(v), ring.insert(v);
      ring_edges.insert({std::min(other[0], other[1]), std::max(other[0], other[1])});
      for (int k = 0; k < 4; ++k) {
        const Face f = opposite(m.tet(s), k);
        if (!m.boundary(f) || std::count(f.begin(), f.end(), gone) == 0 || std::count(f.begin(), f.end(), kept) == 0) continue;
        ring.insert(-1);
        for (int u : f)
          if (u != gone && u != kept) ring_edges.insert({-1, u});
      }
    }
    std::set<int> common_vertices;
    std::set_intersection(around_gone.begin(), around_gone.end(), around_kept.begin(), around_kept.end(),
                          std::inserter(common_vertices, common_vertices.begin()));
    common_vertices.erase(gone), common_vertices.erase(kept);
    std::set<std::pair<int, int>> common_edges;
    std::set_intersection(edges_gone.begin(), edges_gone.end(), edges_kept.begin(), edges_kept.end(), std::inserter(common_edges, common_edges.begin()));
    if (common_vertices != ring || common_edges != ring_edges) return out;
    // After it, a face of a new tetrahedron is on the boundary when the face it comes from was.
    auto was_boundary = [&](Face f) {
      std::replace(f.begin(), f.end(), kept, gone);
      return m.boundary(sorted_face(f[0], f[1], f[2]));
    };
    const auto on_boundary = [&](const Face& f) { return std::count(f.begin(), f.end(), kept) ? was_boundary(f) : m.boundary(f); };
    auto boundary_faces_of = [&](const Tet& t, bool fresh) {
      int count = 0;
      for (int k = 0; k < 4; ++k) count += fresh ? on_boundary(opposite(t, k)) : m.boundary(opposite(t, k));
      return count;
    };
    std::vector<Tet> old;
    int two_face = 0;
    for (int s : m.star(gone)) {
      old.push_back(m.tet(s));
      two_face += boundary_faces_of(m.tet(s), false) > 1;
      out.removed.push_back(s);
      if (std::count(m.tet(s).begin(), m.tet(s).end(), kept)) continue;
      Tet t = m.tet(s);
      std::replace(t.begin(), t.end(), gone, kept);
      if (signed_volume(at, t) <= 0) return Flip{};
      two_face -= boundary_faces_of(t, true) > 1;
      out.added.push_back(t);
    }
    if (out.added.empty()) return Flip{};
    if (boundary_vertex[gone] && !keeps_the_surface(gone, kept, out.added, was_boundary)) return Flip{};
    if (two_face < 0 || !curvable(domain, on_boundary, at, out.added)) return Flip{};
    out.angle = least_dihedral(at, out.added);
    if (!(out.angle > least_dihedral(at, old))) return Flip{};
    return out;
  };
  constexpr double short_ratio = 0.25;  // an edge under this fraction of its tetrahedron's longest is short
  std::vector<int> merged_into(nv, -1);
  std::vector<std::pair<double, int>> bad;
  for (int s = 0; s < m.size(); ++s) {
    const double angle = least_dihedral(at, {m.tet(s)});
    if (angle < target_deg) bad.emplace_back(angle, s);
  }
  std::sort(bad.begin(), bad.end());  // worst first, ties by index: deterministic
  for (const auto& [angle, s] : bad) {
    if (!m.alive(s)) continue;
    const Tet t = m.tet(s);
    int a = -1, b = -1;
    double shortest = INFINITY, longest = 0.0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const double l = distance(at, t[i], t[j]);
        longest = std::max(longest, l);
        if (l < shortest) shortest = l, a = t[i], b = t[j];
      }
    if (!(shortest < short_ratio * longest)) continue;
    // A boundary end goes only into the other end of a boundary edge: the link condition tells (the
    // virtual vertex is in both links but not the edge's otherwise).
    Flip best;
    int gone = -1;
    for (const auto& [g, k] : {std::pair{a, b}, std::pair{b, a}}) {
      if (pinned[g] || pinned[k] || !removable(g, shortest) || boundary_vertex[k] < boundary_vertex[g]) continue;
      Flip f = collapse(g, k);
      if (!f.removed.empty() && f.angle > best.angle) best = std::move(f), gone = g;
    }
    if (gone < 0) continue;
    apply_flip(m, best);
    merged_into[gone] = gone == a ? b : a;
    new_id[gone] = -1;
  }
  if (std::find(new_id.begin(), new_id.end(), -1) == new_id.end()) return new_id;
  // The boundary faces follow the merges; those that held both ends of a collapsed edge go.
  auto survivor = [&](int v) {
    while (merged_into[v] >= 0) v = merged_into[v];
    return v;
  };
  std::vector<int> boundary_faces;
  for (size_t f = 0; f < proxy.face_simplex.size(); ++f) {
    const int a = survivor(proxy.boundary_faces[f * 3]), b = survivor(proxy.boundary_faces[f * 3 + 1]), c = survivor(proxy.boundary_faces[f * 3 + 2]);
    if (a != b && b != c && a != c) boundary_faces.insert(boundary_faces.end(), {a, b, c});
  }
  proxy.boundary_faces = std::move(boundary_faces);
  proxy.face_simplex.assign(proxy.boundary_faces.size() / 3, -1);
  take_simplices(m, proxy);
  drop_vertices(proxy, vertices, new_id);
  return new_id;
}

TwoFaceRemoval remove_two_face_tetrahedra(const domain::Domain& domain, mesh::RestrictedDelaunay& proxy, std::vector<double>& vertices,
                                          double sharp_angle_deg, double floor_deg, int max_splits) {
  if (proxy.dim != 3) return {};
  const std::vector<std::array<domain::Point, 2>> creases = domain.sharp_features(sharp_angle_deg).crease_edges;
  auto length = [&](int a, int b) { return distance(vertices, a, b); };
  // Whether the segment (a, b) runs along an input crease: its midpoint within 5 % of its length of one.
  auto on_crease = [&](int a, int b) {
    const double *p = &vertices[a * 3], *q = &vertices[b * 3];
    const double mid[3] = {0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])};
    return near_crease(creases, mid, 0.05 * length(a, b));
  };
  std::vector<int> boundary_count(proxy.simplices.size() / 4, 0);
  for (int s : proxy.face_simplex) ++boundary_count[s];
  const std::set<std::pair<int, int>> boundary_edges = edges_of_boundary(proxy);
  Tetrahedralization m(proxy.simplices, static_cast<int>(vertices.size()) / 3);
  const auto on_boundary = [&](const Face& f) { return m.boundary(f); };
  // Candidates, most needed first: the caps, then the two-face tetrahedra by their common edge's length
  // (the longer the edge a repair would straighten, the farther it leaves the boundary).
  std::vector<std::pair<double, int>> candidates;
  for (int s = 0; s < static_cast<int>(boundary_count.size()); ++s) {
    const Tet& t = m.tet(s);
    if (boundary_count[s] == 3) candidates.emplace_back(-INFINITY, s);
    if (boundary_count[s] != 2) continue;
    std::vector<int> common;  // the vertices on both boundary faces
    for (int k = 0; k < 4; ++k)
      if (!m.boundary(opposite(t, k))) common.push_back(t[k]);
    if (common.size() == 2 && !on_crease(common[0], common[1])) candidates.emplace_back(-length(common[0], common[1]), s);
  }
  std::sort(candidates.begin(), candidates.end());
  // A flip is taken when it leaves fewer tetrahedra with more than one boundary face and its new ones
  // have a least dihedral angle of at least floor_deg (it replaces a neighbor too, which may be good); a
  // split when its new ones have at least floor_deg or that of those they replace; either when the new
  // ones can be curved onto the domain.
  const auto flip_wanted = [&](const Flip& f) { return f.fewer_two_face > 0 && f.angle >= floor_deg && curvable(domain, on_boundary, vertices, f.added); };
  const auto accept = [&](const std::vector<Tet>& parts, const std::vector<Tet>& replaced) {
    return least_dihedral(vertices, parts) >= std::min(floor_deg, least_dihedral(vertices, replaced)) && curvable(domain, on_boundary, vertices, parts);
  };
  TwoFaceRemoval done;
  for (const auto& [priority, s] : candidates) {
    if (!m.alive(s)) continue;
    if (const Flip f = best_flip(vertices, m, s, flip_wanted); !f.added.empty()) {
      apply_flip(m, f);
      ++done.flips;
      continue;
    }
    if (done.splits >= max_splits) continue;
    const Tet t = m.tet(s);
    if (boundary_count[s] == 3) {  // a cap: split at its centroid into four, each with one of its faces
      double centroid[3] = {0, 0, 0};
      for (int v : t)
        for (int r = 0; r < 3; ++r) centroid[r] += 0.25 * vertices[v * 3 + r];
      if (!domain.inside(centroid)) continue;
      const int v = static_cast<int>(vertices.size()) / 3;
      vertices.insert(vertices.end(), centroid, centroid + 3);
      std::vector<Tet> parts(4, t);
      for (int k = 0; k < 4; ++k) parts[k][k] = v;
      if (!curvable(domain, on_boundary, vertices, parts)) {  // its inner part is flat whatever the point: no dihedral floor
        vertices.resize(vertices.size() - 3);
        continue;
      }
      m.add_vertex();
      m.remove(s);
      for (const Tet& part : parts) m.add(part);
      ++done.splits;
      continue;
    }
    std::vector<int> inner;  // the vertices opposite the two boundary faces: the edge to split
    for (int k = 0; k < 4; ++k)
      if (m.boundary(opposite(t, k))) inner.push_back(t[k]);
    if (inner.size() != 2 || boundary_edges.count({std::min(inner[0], inner[1]), std::max(inner[0], inner[1])})) continue;
    const int c = inner[0], d = inner[1];
    double mid[3];
    for (int r = 0; r < 3; ++r) mid[r] = 0.5 * (vertices[c * 3 + r] + vertices[d * 3 + r]);
    if (!domain.inside(mid) || split_edge(m, vertices, c, d, mid, accept) < 0) continue;
    ++done.splits;
  }
  if (done.splits + done.flips > 0) take_simplices(m, proxy);
  return done;
}

}  // namespace codt::optimize

namespace codt::optimize {
namespace {

// A split that puts a new vertex on the boundary: the tetrahedra and boundary faces it removes, and
// those it adds.
struct BoundarySplit {
  std::vector<int> removed;
  std::vector<Tet> added;
  std::vector<size_t> removed_faces;
  std::vector<Face> added_faces;
  double angle = -1.0;  ///< least dihedral angle of the added tetrahedra; -1: refused
};

// The three faces that replace one vertex of `face` by v each.
std::vector<Face> parts_of(const Face& face, int v) {
  std::vector<Face> out(3, face);
  for (int k = 0; k < 3; ++k) out[k][k] = v;
  return out;
}

// Boundary faces as they are split: oriented as given, a split one emptied.
class BoundaryFaces {
 public:
  explicit BoundaryFaces(const mesh::RestrictedDelaunay& proxy) {
    for (size_t f = 0; f < proxy.face_simplex.size(); ++f)
      faces_.push_back({proxy.boundary_faces[f * 3], proxy.boundary_faces[f * 3 + 1], proxy.boundary_faces[f * 3 + 2]});
  }
  const Face& operator[](size_t f) const { return faces_[f]; }
  size_t size() const { return faces_.size(); }
  bool alive(size_t f) const { return faces_[f][0] != faces_[f][1]; }
  void apply(const BoundarySplit& split) {
    for (size_t f : split.removed_faces) faces_[f] = {0, 0, 0};
    faces_.insert(faces_.end(), split.added_faces.begin(), split.added_faces.end());
  }
  // The live faces holding both u and w.
  std::vector<size_t> along(int u, int w) const {
    std::vector<size_t> out;
    for (size_t f = 0; f < faces_.size(); ++f)
      if (alive(f) && std::count(faces_[f].begin(), faces_[f].end(), u) && std::count(faces_[f].begin(), faces_[f].end(), w)) out.push_back(f);
    return out;
  }
  void write(mesh::RestrictedDelaunay& proxy) const {
    proxy.boundary_faces.clear();
    for (size_t f = 0; f < faces_.size(); ++f)
      if (alive(f)) proxy.boundary_faces.insert(proxy.boundary_faces.end(), faces_[f].begin(), faces_[f].end());
    proxy.face_simplex.assign(proxy.boundary_faces.size() / 3, -1);
  }

 private:
  std::vector<Face> faces_;
};

// The 1-3 split of boundary face f and of the tetrahedron holding it at the new vertex v.
BoundarySplit face_split(const Tetrahedralization& m, const BoundaryFaces& faces, size_t f, int v) {
  BoundarySplit split;
  const Face& face = faces[f];
  const std::vector<int>& holders = m.holders(sorted_face(face[0], face[1], face[2]));
  if (holders.size() != 1) return split;
  split.removed = holders;
  for (int corner : face) {
    Tet part = m.tet(holders[0]);
    std::replace(part.begin(), part.end(), corner, v);
    split.added.push_back(part);
  }
  split.removed_faces = {f};
  split.added_faces = parts_of(face, v);
  return split;
}

// The split of boundary edge (u, w) at the new vertex v: each tetrahedron and boundary face around it in two.
BoundarySplit edge_split(const Tetrahedralization& m, const BoundaryFaces& faces, int u, int w, int v) {
  BoundarySplit split;
  split.removed = m.around_edge(u, w);
  for (int r : split.removed)
    for (int end : {u, w}) {
      Tet half = m.tet(r);
      std::replace(half.begin(), half.end(), end, v);
      split.added.push_back(half);
    }
  split.removed_faces = faces.along(u, w);
  for (size_t f : split.removed_faces)
    for (int end : {u, w}) {
      Face half = faces[f];
      std::replace(half.begin(), half.end(), end, v);
      split.added_faces.push_back(half);
    }
  return split;
}

// Barycentrics of p's projection on the plane of face (its normal component drops out).
std::array<double, 3> face_barycentrics(const std::vector<double>& x, const Face& face, const Eigen::Vector3d& p) {
  const auto corner = [&](int k) { return Eigen::Map<const Eigen::Vector3d>(&x[face[k] * 3]).eval(); };
  const Eigen::Vector3d a = corner(0), b = corner(1), c = corner(2), n = (b - a).cross(c - a);
  if (!(n.squaredNorm() > 0)) return {-INFINITY, -INFINITY, -INFINITY};
  return {n.dot((b - p).cross(c - p)) / n.squaredNorm(), n.dot((c - p).cross(a - p)) / n.squaredNorm(), n.dot((a - p).cross(b - p)) / n.squaredNorm()};
}

}  // namespace

int insert_boundary_points(const domain::Domain& domain, mesh::RestrictedDelaunay& proxy, std::vector<double>& vertices,
                           const std::vector<BoundaryInsertion>& places, double floor_deg) {
  if (proxy.dim != 3) return 0;
  constexpr double inside_face = 0.05;  // a face split: every barycentric at least this
  constexpr double off_corner = 0.2;    // an edge split: the third under this, down to beyond_edge past
  constexpr double beyond_edge = -0.2;  // the edge, and the edge's ends' at least off_corner
  Tetrahedralization m(proxy.simplices, static_cast<int>(vertices.size()) / 3);
  BoundaryFaces faces(proxy);
  std::set<Face> fresh;  // the new boundary faces of a split being weighed, which no tetrahedron of m holds yet
  const auto on_boundary = [&](const Face& f) { return m.boundary(f) || fresh.count(f) > 0; };
  // The split's least dihedral angle, or -1 when its tetrahedra do not keep the orientation of those they
  // replace, or are flatter than floor_deg and than those, or cannot be curved onto the domain.
  const auto weigh = [&](BoundarySplit& split) {
    if (split.removed.empty()) return;
    std::vector<Tet> replaced;
    for (int r : split.removed) replaced.push_back(m.tet(r));
    const double sign = signed_volume(vertices, replaced.front());  // the proxy's tetrahedra share one orientation
    for (const Tet& t : split.added)
      if (!(signed_volume(vertices, t) / sign > 1e-6)) return;
    const double angle = least_dihedral(vertices, split.added);
    if (angle < std::min(floor_deg, least_dihedral(vertices, replaced))) return;
    for (const Face& f : split.added_faces) fresh.insert(sorted_face(f[0], f[1], f[2]));
    const bool curves = curvable(domain, on_boundary, vertices, split.added);
    fresh.clear();
    if (curves) split.angle = angle;
  };
  // Moves boundary vertex c to p when p is within a quarter of c's shortest edge and its tetrahedra keep
  // their orientation, a least dihedral angle of floor_deg or what they had, and can be curved.
  const auto move_to = [&](int c, const Eigen::Vector3d& p) {
    const std::vector<int> star = m.star(c);
    std::vector<Tet> tets;
    double shortest = INFINITY;
    for (int s : star) {
      tets.push_back(m.tet(s));
      for (int w : m.tet(s))
        if (w != c) shortest = std::min(shortest, distance(vertices, c, w));
    }
    const Eigen::Vector3d old = Eigen::Map<const Eigen::Vector3d>(&vertices[c * 3]);
    if (tets.empty() || (p - old).norm() > 0.25 * shortest) return false;
    std::vector<double> signs;
    for (const Tet& t : tets) signs.push_back(signed_volume(vertices, t));
    const double before = least_dihedral(vertices, tets);
    std::copy_n(p.data(), 3, &vertices[c * 3]);
    bool kept = least_dihedral(vertices, tets) >= std::min(floor_deg, before) && curvable(domain, on_boundary, vertices, tets);
    for (size_t k = 0; k < tets.size() && kept; ++k) kept = signed_volume(vertices, tets[k]) / signs[k] > 1e-6;
    if (!kept) std::copy_n(old.data(), 3, &vertices[c * 3]);
    return kept;
  };
  int inserted = 0, moved = 0;
  for (const BoundaryInsertion& place : places) {
    if (!faces.alive(place.face)) continue;  // split already
    const Eigen::Vector3d p(place.point[0], place.point[1], place.point[2]);
    // The face p lies over most inside: the given one or one sharing a vertex with it.
    size_t best = place.face;
    std::array<double, 3> lambda = face_barycentrics(vertices, faces[best], p);
    for (int corner : faces[place.face])
      for (size_t f = 0; f < faces.size(); ++f) {
        if (!faces.alive(f) || !std::count(faces[f].begin(), faces[f].end(), corner)) continue;
        const std::array<double, 3> l = face_barycentrics(vertices, faces[f], p);
        if (*std::min_element(l.begin(), l.end()) > *std::min_element(lambda.begin(), lambda.end())) best = f, lambda = l;
      }
    const int nearest = static_cast<int>(std::min_element(lambda.begin(), lambda.end()) - lambda.begin());
    const int u = faces[best][(nearest + 1) % 3], w = faces[best][(nearest + 2) % 3];  // the edge opposite the nearest corner
    const bool near_edge = lambda[nearest] < off_corner && lambda[nearest] >= beyond_edge && std::min(lambda[(nearest + 1) % 3], lambda[(nearest + 2) % 3]) >= off_corner;
    // The splits at p; failing those, at the domain's closest point of the face's centroid or of the edge's middle.
    const int v = static_cast<int>(vertices.size()) / 3;
    std::vector<std::pair<Eigen::Vector3d, BoundarySplit>> at_point, snapped;
    if (lambda[nearest] >= inside_face) at_point.emplace_back(p, face_split(m, faces, best, v));
    if (near_edge) at_point.emplace_back(p, edge_split(m, faces, u, w, v));
    const auto on_domain = [&](const Eigen::Vector3d& q) {
      const domain::Point c = domain.closest_point(q.data());
      return Eigen::Vector3d(c[0], c[1], c[2]);
    };
    const auto point = [&](int k) { return Eigen::Map<const Eigen::Vector3d>(&vertices[k * 3]).eval(); };
    if (lambda[nearest] >= off_corner) snapped.emplace_back(on_domain((point(faces[best][0]) + point(faces[best][1]) + point(faces[best][2])) / 3), face_split(m, faces, best, v));
    else if (near_edge) snapped.emplace_back(on_domain((point(u) + point(w)) / 2), edge_split(m, faces, u, w, v));
    vertices.resize(vertices.size() + 3);
    std::pair<Eigen::Vector3d, BoundarySplit>* chosen = nullptr;
    for (auto* candidates : {&at_point, &snapped}) {
      for (auto& candidate : *candidates) {
        std::copy_n(candidate.first.data(), 3, &vertices[v * 3]);
        weigh(candidate.second);
        if (candidate.second.angle >= 0 && (!chosen || candidate.second.angle > chosen->second.angle)) chosen = &candidate;
      }
      if (chosen) break;
    }
    if (!chosen) {
      vertices.resize(vertices.size() - 3);
      if (std::max(lambda[(nearest + 1) % 3], lambda[(nearest + 2) % 3]) < 1.0 - off_corner) continue;
      // Over a corner: that vertex moves to p instead, when p is near it.
      const int c = faces[best][std::max_element(lambda.begin(), lambda.end()) - lambda.begin()];
      moved += move_to(c, p);
      continue;
    }
    std::copy_n(chosen->first.data(), 3, &vertices[v * 3]);
    m.add_vertex();
    for (int r : chosen->second.removed) m.remove(r);
    for (const Tet& t : chosen->second.added) m.add(t);
    faces.apply(chosen->second);
    ++inserted;
  }
  if (inserted > 0) {
    faces.write(proxy);
    take_simplices(m, proxy);
  }
  return inserted + moved;
}

}  // namespace codt::optimize
