#include "optimize/mesher.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <numeric>
#include <set>

#include "core/verify.hpp"
#include "cubature/cubature_rule.hpp"
#include "energy/mesh_energy.hpp"
#include "init/initial_mesh.hpp"
#include "mesh/bezier_mesh.hpp"
#include "optimize/boundary_forces.hpp"
#include "optimize/boundary_interpolation.hpp"
#include "optimize/feature_fitting.hpp"
#include "optimize/interior_relaxation.hpp"
#include "optimize/lbfgs.hpp"
#include "optimize/sliver_flips.hpp"
#include "optimize/sliver_perturbation.hpp"
#include "optimize/validity_repair.hpp"
#include "report/quality.hpp"
#include "sizing/sizing_factory.hpp"

namespace codt::optimize {
namespace {

using Clock = std::chrono::steady_clock;

// How far over the vertex budget the final splits of tetrahedra with two boundary faces may go.
constexpr double split_allowance = 0.08;
constexpr double split_floor_deg = 10.0;  // the least dihedral angle a final split or an inner vertex's untangling may leave; a tetrahedron under it may lose a short edge
// With them, how far over the budget the vertices inserted where the boundary ends farthest may go.
constexpr double insertion_allowance = 0.09;
constexpr double insertion_fraction = 0.7;  // faces farther than this fraction of the farthest get a vertex
constexpr unsigned insertion_seed = 1013;   // their domain samples are not the report's

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double dot(const std::vector<double>& a, const std::vector<double>& b) { return std::inner_product(a.begin(), a.end(), b.begin(), 0.0); }

// h_scale · shape(x): the sizing the energy and the forces see.
class ScaledSizing : public sizing::SizingField {
 public:
  ScaledSizing(const sizing::SizingField* shape, double scale, int dim) : shape_(shape), scale_(scale), dim_(dim) {}
  double value_and_gradient(const double* x, double* grad) const override {
    const double h = shape_->value_and_gradient(x, grad);
    for (int r = 0; r < dim_; ++r) grad[r] *= scale_;
    return scale_ * h;
  }

 private:
  const sizing::SizingField* shape_;
  double scale_;
  int dim_;
};

mesh::RestrictionOptions restriction_options(const io::Schedule& schedule) {
  return {schedule.peel_slivers, schedule.sharp_angle_deg, schedule.rescue_ratio, schedule.mend_manifold};
}

// The input's creases and corners at the sharp angle (null when it is 0 or there are none), sampled a
// thousandth of the diagonal apart (at most 200 000 samples): the targets of the feature fitting and
// the curves the drifted feature vertices go back onto. Where the initial mesh protected creases (3D surfaces),
// those alone and the corners at their ends: a crease it left out (shorter than the size, or sampled
// far below it: a faceted organic model's) has no vertices on it, and the edges its Voronoi faces
// restrict zigzag across it.
std::unique_ptr<domain::CreaseCurves> sharp_feature_curves(const domain::Domain& domain, double sharp_angle_deg,
                                                           const std::vector<bool>& protected_creases) {
  if (sharp_angle_deg <= 0) return nullptr;
  const domain::SharpFeatures features = domain.sharp_features(sharp_angle_deg);
  std::vector<std::vector<domain::Point>> polylines = domain::crease_polylines(features);
  std::vector<domain::Point> corners = features.corners;
  if (domain.dimension() == 3) {
    std::vector<std::vector<domain::Point>> kept;
    std::set<domain::Point> ends;
    for (size_t c = 0; c < polylines.size(); ++c)
      if (c < protected_creases.size() && protected_creases[c]) {
        ends.insert(polylines[c].front()), ends.insert(polylines[c].back());
        kept.push_back(std::move(polylines[c]));
      }
    polylines = std::move(kept);
    corners.erase(std::remove_if(corners.begin(), corners.end(), [&](const domain::Point& p) { return !ends.count(p); }), corners.end());
  }
  if (polylines.empty() && corners.empty()) return nullptr;
  double length = 0.0;
  for (const auto& line : polylines) length += domain::polyline_length(line);
  const double spacing = std::max(1e-3 * domain.bounding_box().diagonal(), length / 200000.0);
  return std::make_unique<domain::CreaseCurves>(polylines, std::move(corners), spacing);
}

// Everything that depends on the connectivity and the order: rebuilt at each topology update and
// each degree elevation.
struct Topology {
  int vertices = 0;
  mesh::RestrictedDelaunay proxy;
  mesh::BezierMesh mesh;  ///< connectivity (its control points are those of the last rebuild)
  std::unique_ptr<energy::MeshEnergy> energy;
  FaceBasis face_basis;
  FaceBasis edge_basis;  ///< on the restricted edges (with feature fitting only)
  std::vector<double> domain_samples;
  const domain::CreaseCurves* creases = nullptr;  ///< null: no feature fitting
  RestrictedFeatures features;                    ///< of the proxy
  const domain::CreaseCurves* feature_curves = nullptr;  ///< the protected creases (boundary.return_to_features; null: none)
  std::vector<signed char> feature_kind;                 ///< per vertex (with feature_curves): 1 the initial mesh put it on a crease, 2 on a corner, else 0
  std::vector<double> corner_at;                         ///< per vertex, 3 coordinates: a corner vertex's place
  double feature_tolerance = 0.0;                        ///< how far off its feature a feature vertex may be and count as on it
  FeatureTargets feature_targets() const { return {creases, &features}; }
  mesh::CompactionCounts compaction;  ///< over every rebuild
};

// The feature vertices' flags carried to the fresh ids (previous_to_fresh), the corners' places with them.
void carry_feature_vertices(Topology& t, const std::vector<double>& vertices, const std::vector<int>& previous_to_fresh) {
  if (!t.feature_curves) return;
  std::vector<signed char> kind(vertices.size() / 3, 0);
  std::vector<double> corner_at(vertices.size(), 0.0);
  for (size_t v = 0; v < previous_to_fresh.size() && v < t.feature_kind.size(); ++v) {
    const int fresh = previous_to_fresh[v];
    if (fresh < 0 || !t.feature_kind[v]) continue;
    kind[fresh] = t.feature_kind[v];
    std::copy_n(&t.corner_at[v * 3], 3, &corner_at[static_cast<size_t>(fresh) * 3]);
  }
  t.feature_kind = std::move(kind);
  t.corner_at = std::move(corner_at);
}

// The feature vertices, drifted off their creases and corners in the updates, put back on them,
// one at a time, where that leaves their tetrahedra positive with a least dihedral angle of at least
// floor_deg (a star flatter than that, a cap the steps after remove, is left to them): the mesh edges
// along the creases end on them again. Returns the vertices moved.
int return_to_features(const Topology& t, std::vector<double>& vertices, double floor_deg) {
  if (t.feature_kind.empty()) return 0;
  const std::vector<int>& simplices = t.proxy.simplices;
  std::vector<std::vector<int>> star(vertices.size() / 3);
  for (size_t s = 0; s < simplices.size(); s += 4)
    for (int k = 0; k < 4; ++k) star[simplices[s + k]].push_back(static_cast<int>(s));
  int moved = 0;
  for (size_t v = 0; v < t.feature_kind.size() && v < star.size(); ++v) {
    if (t.feature_kind[v] == 0) continue;
    double* p = &vertices[v * 3];
    // a crease vertex's place is its closest crease point, a corner vertex's the corner
    const domain::Point place = t.feature_kind[v] == 2 ? domain::Point{t.corner_at[v * 3], t.corner_at[v * 3 + 1], t.corner_at[v * 3 + 2]}
                                               : t.feature_curves->closest_point(p);
    if (domain::distance(place.data(), p, 3) <= t.feature_tolerance) continue;
    std::vector<int> tets;
    for (int s : star[v]) tets.insert(tets.end(), simplices.begin() + s, simplices.begin() + s + 4);
    const double kept[3] = {p[0], p[1], p[2]};
    std::copy_n(place.data(), 3, p);
    const report::ProxyQuality after = report::proxy_quality(3, vertices, tets);
    if (after.min_scaled_jacobian > 0 && after.min_angle_deg >= floor_deg) ++moved;
    else std::copy_n(kept, 3, p);
  }
  return moved;
}

// The initial vertices (`points`) that Mesh_3 put on the protected creases (kind 1) and corners (kind 2),
// found on `curves` (3D surfaces; null: none marked).
void mark_feature_vertices(Topology& t, const domain::CreaseCurves* curves, const std::vector<double>& points,
                           const std::vector<signed char>& dimensions, double diagonal) {
  if (!curves || dimensions.empty()) return;
  t.feature_curves = curves;
  t.feature_tolerance = 1e-9 * diagonal;
  t.feature_kind.assign(dimensions.size(), 0);
  t.corner_at = points;
  for (size_t v = 0; v < t.feature_kind.size(); ++v)
    if (dimensions[v] <= 1 && domain::distance(&points[v * 3], curves->closest_point(&points[v * 3]).data(), 3) <= t.feature_tolerance)
      t.feature_kind[v] = dimensions[v] == 0 ? 2 : 1;
}

constexpr double max_stage_vertex_loss = 0.05;  // a stage whose updates drop more of its vertices ends there

int energy_extra_degree(const io::Schedule& schedule, const sizing::SizingField* sizing) { return sizing ? schedule.extra_degree : 0; }

void set_order_bases(Topology& t, const io::Schedule& schedule, const sizing::SizingField* sizing) {
  const int d = t.mesh.dim, n = t.mesh.order;
  t.energy = std::make_unique<energy::MeshEnergy>(t.mesh, energy::make_element_basis(d, n, energy_extra_degree(schedule, sizing)));
  // The face samples see the face's degree-n map: the rule's degree grows with the order.
  t.face_basis = make_face_basis(d, n, cubature::cubature_rule(d - 1, schedule.boundary_degree + 2 * (n - 1)));
  if (t.creases) t.edge_basis = make_face_basis(2, n, cubature::cubature_rule(1, schedule.boundary_degree + 2 * (n - 1)));
}

// The mesh of t.proxy's simplices at the given order: x (the previous mesh's control points) becomes its
// control points, carried where edges and faces persist (previous_to_fresh: vertex ids, -1 dropped).
void connect(Topology& t, std::vector<double>& x, const std::vector<double>& vertices, const std::vector<int>& previous_to_fresh, int order,
             const io::Schedule& schedule, const sizing::SizingField* sizing) {
  mesh::BezierMesh fresh = mesh::make_straight_bezier_mesh(t.proxy.dim, order, vertices, t.proxy.simplices);
  if (order > 1 && t.mesh.order == order && !t.mesh.elements.empty()) {
    t.mesh.control_points = x;
    mesh::carry_control_points(t.mesh, previous_to_fresh, fresh);
  }
  t.mesh = std::move(fresh);
  x = t.mesh.control_points;
  set_order_bases(t, schedule, sizing);
  t.features = t.creases ? restrict_features(*t.creases, t.proxy, vertices) : RestrictedFeatures{};
  carry_feature_vertices(t, vertices, previous_to_fresh);
}

// New connectivity from the vertices (the first control points of x); x becomes the new mesh's
// control points, carried over from the previous mesh where edges and faces persist (Sec. 3.7).
void rebuild(Topology& t, const domain::Domain& domain, std::vector<double>& x, int order, const io::Schedule& schedule,
             const sizing::SizingField* sizing) {
  const int d = domain.dimension();
  std::vector<double> vertices(x.begin(), x.begin() + static_cast<size_t>(t.vertices) * d);
  std::vector<int> renumbering;
  t.proxy = mesh::restrict_and_compact(domain, vertices, restriction_options(schedule), renumbering, t.compaction);
  t.vertices = static_cast<int>(vertices.size()) / d;
  connect(t, x, vertices, renumbering, order, schedule, sizing);
  if (t.domain_samples.empty()) {  // drawn once: fresh samples at each update would jolt the fitting force
    const int nfaces = static_cast<int>(t.proxy.face_simplex.size());
    const int nsamples = std::max(16, static_cast<int>(schedule.domain_samples_per_face * nfaces));
    t.domain_samples = domain.boundary_samples(nsamples, schedule.seed + 1000);
  }
}

// Exact degree elevation of the mesh to the next stage's order (Sec. 3.7).
void elevate(Topology& t, std::vector<double>& x, int order, const io::Schedule& schedule, const sizing::SizingField* sizing) {
  t.mesh.control_points = x;
  t.mesh = mesh::elevate_mesh(t.mesh, order);
  x = t.mesh.control_points;
  set_order_bases(t, schedule, sizing);
}

// Per control point, how much of the boundary fit rests on it: d for the vertices, then, on a boundary
// face, d - m for a node inside a sub-face of dimension m (in 3D: 2 on an edge, 1 inside the face),
// 0 elsewhere.
std::vector<char> boundary_fit_ranks(const Topology& t) {
  const int d = t.mesh.dim;
  std::vector<char> rank(t.mesh.num_control_points(), 0);
  std::fill(rank.begin(), rank.begin() + t.vertices, static_cast<char>(d));
  const bezier::MultiIndexSet face_set(d - 1, t.mesh.order);
  for (int f = 0; f < static_cast<int>(t.proxy.face_simplex.size()); ++f) {
    const std::vector<int> ids = mesh::face_control_points(t.mesh, t.proxy.face_simplex[f], &t.proxy.boundary_faces[f * d]);
    for (size_t j = 0; j < ids.size(); ++j) {
      const int nonzero = static_cast<int>(std::count_if(face_set[j].begin(), face_set[j].begin() + d, [](int a) { return a > 0; }));
      rank[ids[j]] = std::max<char>(rank[ids[j]], static_cast<char>(d + 1 - nonzero));
    }
  }
  return rank;
}

// The end of a curved run: the boundary faces interpolate the domain (then fit it, with fit_steps), then
// the control points that are neither vertices nor on the boundary relax under E_CODT, then the elements
// left uncertified are untangled (their free points moved, their boundary nodes slid along the domain),
// then those of the elements with the worst scaled Jacobians move toward straight where that helps (the
// proxies stay as the last topology update made them).
void interpolate_and_relax(Topology& t, const domain::Domain& domain, const sizing::SizingField* sizing, int threads,
                           const io::Schedule& schedule, const std::vector<char>& ranks, int fit_steps) {
  interpolate_boundary(domain, t.proxy, t.mesh, t.feature_targets());
  fit_boundary(domain, t.proxy, t.mesh, fit_steps, t.feature_targets());
  std::vector<char> fixed(ranks.size());
  for (size_t k = 0; k < ranks.size(); ++k) fixed[k] = ranks[k] > 0;
  const std::vector<double> interpolated = t.mesh.control_points;
  const int uncertified_before = uncertified_elements(t.mesh);
  relax_interior(*t.energy, t.mesh.control_points, fixed, sizing, threads, schedule.interior_relaxation);
  if (uncertified_elements(t.mesh) > uncertified_before) t.mesh.control_points = interpolated;  // E_CODT is no barrier to folds
  untangle_free_points(t.mesh, ranks, &domain, split_floor_deg);  // an inner vertex's move keeps the proxies' least angle
  raise_worst_jacobians(t.mesh, fixed, schedule.raise_jacobian_below);
}

// The least-squares fit of the boundary on the certified mesh, taken back on the elements it would
// leave uncertified: where the repair had to straighten, the interpolation stays as repaired.
void fit_certified_boundary(Topology& t, const domain::Domain& domain, int steps) {
  if (steps <= 0) return;
  const std::vector<double> certified = t.mesh.control_points;
  const std::vector<bezier::JacobianSign> signs = report::certify(t.mesh).signs;
  fit_boundary(domain, t.proxy, t.mesh, steps, t.feature_targets());
  undo_where_uncertified(t.mesh, certified, signs);
}

// The end of the last curved stage, two ways, keeping the one whose boundary ends closer to the domain:
// the least-squares fit before the relaxation and the repair (best where nothing needs repair), or after
// them on the certified mesh (where the repair straightens a thin part's rim, the fit would make it
// straighten more). Returns the elements the kept way repaired.
int finish_curved_run(Topology& t, const domain::Domain& domain, const sizing::SizingField* sizing, int threads, const io::Schedule& schedule,
                      const std::vector<char>& ranks, const std::vector<double>& reference) {
  const std::vector<double> start = t.mesh.control_points;
  interpolate_and_relax(t, domain, sizing, threads, schedule, ranks, schedule.boundary_fit_steps);
  const int fitted_first = repair_invalid_elements(t.mesh, reference, &ranks).elements;
  if (schedule.boundary_fit_steps <= 0) return fitted_first;
  const std::vector<double> first = t.mesh.control_points;
  const double first_gap = boundary_gap(domain, t.proxy, t.mesh);
  t.mesh.control_points = start;
  interpolate_and_relax(t, domain, sizing, threads, schedule, ranks, 0);
  const int fitted_last = repair_invalid_elements(t.mesh, reference, &ranks).elements;
  fit_certified_boundary(t, domain, schedule.boundary_fit_steps);
  if (boundary_gap(domain, t.proxy, t.mesh) < first_gap) return fitted_last;
  t.mesh.control_points = first;
  return fitted_first;
}

// The places of the insertions: the faces farther from the domain than insertion_fraction of the
// farthest, farthest first, none sharing a vertex with one before, at most `limit`; each gets the
// domain's closest point of its farthest point.
std::vector<BoundaryInsertion> farthest_places(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy, const report::Hausdorff& h,
                                               int limit) {
  std::vector<int> order(h.face_distance.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return h.face_distance[a] > h.face_distance[b]; });
  std::vector<BoundaryInsertion> places;
  std::set<int> taken;
  for (int f : order) {
    if (static_cast<int>(places.size()) >= limit || !(h.face_distance[f] > insertion_fraction * h.face_distance[order[0]])) break;
    const int* v = &proxy.boundary_faces[f * 3];
    if (taken.count(v[0]) || taken.count(v[1]) || taken.count(v[2])) continue;
    taken.insert(v, v + 3);
    places.push_back({f, domain.closest_point(h.face_farthest_at[f].data())});
  }
  return places;
}

// Whether boundary distances a end closer to the domain than b: the larger side, on a tie the smaller one.
bool closer(const report::Hausdorff& a, const report::Hausdorff& b) {
  const auto sides = [](const report::Hausdorff& h) { return std::make_pair(h.two_sided(), std::min(h.mesh_to_domain, h.domain_to_mesh)); };
  return sides(a) < sides(b);
}

// The vertices within two tetrahedra of those an insertion round added (ids from `before`'s count on)
// or moved (coordinates other than in `before`).
std::vector<char> near_insertions(const mesh::RestrictedDelaunay& proxy, const std::vector<double>& before, const std::vector<double>& after) {
  const int d = proxy.dim, count = static_cast<int>(after.size()) / d;
  std::vector<char> near(count);
  for (int v = 0; v < count; ++v)
    near[v] = static_cast<size_t>(v * d) >= before.size() || !std::equal(&after[v * d], &after[v * d] + d, &before[v * d]);
  for (int ring = 0; ring < 2; ++ring) {
    const std::vector<char> inner = near;
    for (size_t s = 0; s < proxy.simplices.size(); s += d + 1) {
      const auto first = proxy.simplices.begin() + static_cast<std::ptrdiff_t>(s), last = first + d + 1;
      if (std::any_of(first, last, [&](int v) { return inner[v]; }))
        for (auto v = first; v != last; ++v) near[*v] = 1;
    }
  }
  return near;
}

// The control points of `mesh`, but those whose names hold no `near` vertex (their element's corners
// with a non-zero exponent) as in `carried`: an end made again only around the insertions.
std::vector<double> ended_only_near(const mesh::BezierMesh& mesh, const std::vector<double>& carried, const std::vector<char>& near) {
  std::vector<double> out = mesh.control_points;
  const bezier::MultiIndexSet set(mesh.dim, mesh.order);
  const int n = set.size(), d = mesh.dim;
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const int* row = &mesh.elements[static_cast<size_t>(e) * n];
    for (int k = 0; k < n; ++k) {
      bool named = false;
      for (int c = 0; c <= d; ++c) named = named || (set[k][c] > 0 && near[row[set.corner(c)]]);
      if (!named) std::copy_n(&carried[static_cast<size_t>(row[k]) * d], d, &out[static_cast<size_t>(row[k]) * d]);
    }
  }
  return out;
}

// After an insertion round's end made everywhere (an end made again can undo a good fit far from the
// insertions): that end kept only near them, the rest as the round began (`carried`), repaired where
// the two meet, when that leaves no more elements uncertified and the boundary closer to the domain.
// `measured` follows the kept end. Returns the elements the repair moved, 0 when the end stays everywhere.
int keep_end_near_insertions(Topology& t, const domain::Domain& domain, const std::vector<double>& carried, const std::vector<char>& near,
                             const std::vector<char>& ranks, unsigned seed, report::Hausdorff& measured) {
  const std::vector<double> everywhere = t.mesh.control_points;
  const int uncertified = uncertified_elements(t.mesh);
  t.mesh.control_points = ended_only_near(t.mesh, carried, near);
  const int repaired = repair_invalid_elements(t.mesh, carried, &ranks).elements;
  if (uncertified_elements(t.mesh) <= uncertified) {
    report::Hausdorff local = boundary_distances(domain, t.mesh, t.proxy, seed);
    if (closer(local, measured)) {
      measured = std::move(local);
      return repaired;
    }
  }
  t.mesh.control_points = everywhere;
  return 0;
}

// The end of a curved run on a surface, again and again: the faces where the boundary ends farthest from
// the domain get a vertex at their farthest point (insert_boundary_points), and the end is made again on
// the new connectivity from the ended mesh, its control points carried over (finish_curved_run), and
// kept only near the insertions where that ends closer (keep_end_near_insertions); a round is kept
// when the boundary ends closer (`closer`). One that does not is taken back; after one of several places
// the farthest place is tried alone, after one of one place the rounds end. `repaired` becomes the kept
// end's repaired elements. Returns the vertices inserted or moved.
int insert_where_farthest(Topology& t, const domain::Domain& domain, const sizing::SizingField* sizing, int threads, const io::Schedule& schedule,
                          int& repaired) {
  const unsigned seed = schedule.seed + insertion_seed;
  report::Hausdorff kept = boundary_distances(domain, t.mesh, t.proxy, seed);
  const int most = static_cast<int>(std::floor((1.0 + insertion_allowance) * schedule.vertices));
  int inserted = 0;
  bool one = false;  // after a round that did not get closer: the farthest place alone
  for (int round = 0; round < schedule.insertion_rounds; ++round) {
    const std::vector<BoundaryInsertion> places = farthest_places(domain, t.proxy, kept, most - t.vertices);
    const mesh::RestrictedDelaunay proxy_before = t.proxy;
    const RestrictedFeatures features_before = t.features;
    const mesh::BezierMesh mesh_before = t.mesh;
    const int vertices_before = t.vertices;
    const size_t old_vertices = static_cast<size_t>(t.vertices) * 3;
    std::vector<double> vertices(t.mesh.control_points.begin(), t.mesh.control_points.begin() + old_vertices);
    const std::vector<double> before = vertices;
    // An insertion leaves no tetrahedron flatter than the mesh's least dihedral angle (nor than 10°).
    const double floor = std::max(split_floor_deg, report::proxy_quality(3, vertices, t.proxy.simplices).min_angle_deg);
    int added = 0;
    if (one)
      for (size_t k = 0; k < places.size() && added == 0; ++k) added = insert_boundary_points(domain, t.proxy, vertices, {places[k]}, floor);
    else
      added = insert_boundary_points(domain, t.proxy, vertices, places, floor);
    if (added == 0) break;
    mesh::move_vertices(t.mesh, before, {vertices.begin(), vertices.begin() + old_vertices});  // the others follow a moved vertex
    std::vector<double> x = t.mesh.control_points;
    std::vector<int> same(t.vertices);
    std::iota(same.begin(), same.end(), 0);
    t.vertices = static_cast<int>(vertices.size()) / 3;
    connect(t, x, vertices, same, t.mesh.order, schedule, sizing);
    const std::vector<char> ranks = boundary_fit_ranks(t);
    int round_repaired = finish_curved_run(t, domain, sizing, threads, schedule, ranks, x);
    report::Hausdorff measured = boundary_distances(domain, t.mesh, t.proxy, seed);
    round_repaired += keep_end_near_insertions(t, domain, x, near_insertions(t.proxy, before, vertices), ranks, seed, measured);
    if (closer(measured, kept)) {
      kept = std::move(measured);
      inserted += added;
      repaired = round_repaired;
      one = false;
      continue;
    }
    t.proxy = proxy_before;
    t.features = features_before;
    t.mesh = mesh_before;
    t.vertices = vertices_before;
    set_order_bases(t, schedule, sizing);
    if (added == 1) break;
    one = true;
  }
  return inserted;
}

// Sliver perturbation at the end of a 3D stage (Tournois et al. 2009), on the vertices of the proxy.
// The other control points follow their corners affinely, then the connectivity is rebuilt, carrying
// the control points of the simplices that persist: a curved stage ends with the proxies as good as
// those of a linear one before its boundary is interpolated.
void perturb_stage_slivers(Topology& t, const domain::Domain& domain, std::vector<double>& x, const std::function<double(const double*)>& h,
                           const PerturbationSettings& settings, const io::Schedule& schedule, const sizing::SizingField* sizing,
                           MeshResult& result) {
  const int d = t.mesh.dim;
  const std::vector<double> before(x.begin(), x.begin() + static_cast<size_t>(t.vertices) * d);
  std::vector<double> vertices = before;
  const PerturbationStats p = perturb_slivers(domain, vertices, t.proxy, h, settings);
  if (result.perturbation_moves == 0) result.slivers_before_perturbation = p.slivers_before;
  result.perturbation_moves += p.moves;
  result.slivers_after_perturbation = p.slivers_after;
  if (p.moves == 0) return;
  t.mesh.control_points = x;
  mesh::move_vertices(t.mesh, before, vertices);
  x = t.mesh.control_points;
  rebuild(t, domain, x, t.mesh.order, schedule, sizing);
}

// The boundary vertices whose move onto the domain (from `before` to `vertices`) turned a tetrahedron
// over go back where they were, until every tetrahedron is positive: the end's repair takes these
// straight tetrahedra as its reference, and cannot make valid an element whose reference is turned (a
// thin tip's small cluster, dino's claw with the local-feature-size sizing: 4 turned, 6 elements left
// invalid). Returns the vertices sent back.
int keep_tetrahedra_positive(const std::vector<int>& simplices, const std::vector<double>& before, std::vector<double>& vertices) {
  int sent_back = 0;
  for (bool again = true; again;) {
    again = false;
    const std::vector<double> jacobian = report::proxy_quality(3, vertices, simplices).scaled_jacobian;
    for (size_t s = 0; s < jacobian.size(); ++s) {
      if (jacobian[s] > 0) continue;
      for (int k = 0; k < 4; ++k) {
        const double* was = &before[static_cast<size_t>(simplices[s * 4 + k]) * 3];
        double* p = &vertices[static_cast<size_t>(simplices[s * 4 + k]) * 3];
        if (std::equal(was, was + 3, p)) continue;
        std::copy_n(was, 3, p);
        ++sent_back;
        again = true;
      }
    }
  }
  return sent_back;
}

// With `split` (a curved last stage), the tetrahedra with two or three boundary faces split first; then
// the slivers left after the last stage's perturbation flipped away, then their vertices smoothed
// (sliver_flips.hpp); the other control points follow the vertices affinely, and those of the edges and
// faces that persist carry over to the new connectivity.
void flip_final_slivers(Topology& t, const domain::Domain& domain, std::vector<double>& x, bool split, const io::Schedule& schedule,
                        const sizing::SizingField* sizing, MeshResult& result) {
  const std::vector<double> before(x.begin(), x.begin() + static_cast<size_t>(t.vertices) * 3);
  std::vector<double> vertices = before;
  // The end's boundary interpolation puts the boundary vertices on the domain: every step below judges
  // the tetrahedra where they will be.
  if (split) {
    for (int v : t.proxy.boundary_faces) {
      const domain::Point q = domain.closest_point(&before[v * 3]);
      std::copy_n(q.data(), 3, &vertices[v * 3]);
    }
    result.kept_off_domain = keep_tetrahedra_positive(t.proxy.simplices, before, vertices);
    result.returned_to_features = return_to_features(t, vertices, split_floor_deg);
  }
  std::vector<int> new_id(t.vertices);
  const size_t tetrahedra = t.proxy.simplices.size() / 4;
  if (split) new_id = remove_flat_caps(domain, t.proxy, vertices, schedule.sharp_angle_deg);
  else std::iota(new_id.begin(), new_id.end(), 0);
  const int caps_removed = static_cast<int>(tetrahedra - t.proxy.simplices.size() / 4);
  // The splits may take the vertex count up to split_allowance over the budget.
  const int allowance = static_cast<int>(std::floor((1.0 + split_allowance) * schedule.vertices)) - static_cast<int>(vertices.size()) / 3;
  const TwoFaceRemoval removed = split ? remove_two_face_tetrahedra(domain, t.proxy, vertices, schedule.sharp_angle_deg, split_floor_deg, allowance)
                                      : TwoFaceRemoval{};
  const int flat_slivers_removed = split ? remove_flat_two_face_slivers(domain, t.proxy, vertices, schedule.sharp_angle_deg, split_floor_deg) : 0;
  const FlipStats flips = flip_slivers(t.proxy, vertices, schedule.perturb_below_deg);
  const int before_collapses = static_cast<int>(vertices.size()) / 3;
  const std::vector<int> collapsed_id = collapse_short_edges(domain, t.proxy, vertices, schedule.sharp_angle_deg, split_floor_deg, split);
  const int collapses = before_collapses - static_cast<int>(vertices.size()) / 3;
  for (int& id : new_id)
    if (id >= 0) id = collapsed_id[id];
  SmoothingSettings smoothing;
  smoothing.target_deg = schedule.perturb_below_deg;
  smoothing.smooth_deg = schedule.sharp_angle_deg;
  smoothing.seed = schedule.seed + 31;
  const int moves = smooth_slivers(domain, t.proxy, vertices, smoothing);
  result.sliver_flips = flips.flips;
  result.sliver_smoothing_moves = moves;
  result.two_face_splits = removed.splits;
  result.two_face_flips = removed.flips;
  result.flat_caps_removed = caps_removed;
  result.flat_two_face_removed = flat_slivers_removed;
  result.short_edge_collapses = collapses;
  if (!split && flips.flips == 0 && collapses == 0 && moves == 0) return;  // nothing changed the connectivity or moved a vertex
  t.mesh.control_points = x;
  // on the connectivity before the removals, splits and flips: it carries to the new one
  std::vector<double> moved = before;  // a removed apex stays where it was
  for (int v = 0; v < t.vertices; ++v)
    if (new_id[v] >= 0) std::copy_n(&vertices[new_id[v] * 3], 3, &moved[v * 3]);
  mesh::move_vertices(t.mesh, before, moved);
  x = t.mesh.control_points;
  t.vertices = static_cast<int>(vertices.size()) / 3;
  connect(t, x, vertices, new_id, t.mesh.order, schedule, sizing);
}

}  // namespace

int uncertified_elements(const mesh::BezierMesh& mesh) {
  const report::Certificates c = report::certify(mesh);
  return c.invalid + c.uncertain;
}

report::Hausdorff boundary_distances(const domain::Domain& domain, const mesh::BezierMesh& mesh, const mesh::RestrictedDelaunay& proxy, unsigned seed) {
  const int faces = static_cast<int>(proxy.face_simplex.size());
  return report::boundary_hausdorff(domain, mesh, proxy.boundary_faces, proxy.face_simplex, report::hausdorff_lattice(mesh.order),
                                    report::hausdorff_samples(faces, mesh.order), seed, report::DomainSampling::random);
}

std::string to_string(Termination t) {
  switch (t) {
    case Termination::converged: return "converged";
    case Termination::max_rounds: return "max rounds";
    case Termination::vertices_lost: return "vertices lost";
    default: return "cancelled";
  }
}

MeshResult run_mesher(const domain::Domain& domain, const sizing::SizingField* shape, const io::Schedule& schedule,
                      const std::function<void(const RoundRecord&)>& on_round, const std::atomic<bool>* cancel) {
  const int d = domain.dimension();
  const int threads = schedule.threads > 0 ? schedule.threads : omp_get_max_threads();
  omp_set_num_threads(threads);
  const Clock::time_point start = Clock::now();
  MeshResult result;
  result.dim = d;
  result.threads = threads;
  init::InitialMeshOptions init_options{schedule.vertices, schedule.seed, schedule.sharp_angle_deg};
  const bool shape_bounds_lfs = shape && shape->bounds_feature_size();  // lfs sizing: reuse it
  const std::unique_ptr<sizing::SizingField> feature_size = shape_bounds_lfs ? nullptr : sizing::make_feature_size(schedule, domain, false);
  init_options.feature_size = shape_bounds_lfs ? shape : feature_size.get();
  init_options.cancel = cancel;
  init::InitialMesh initial;
  try {
    initial = init::initial_mesh(domain, shape, init_options);
  } catch (const init::Cancelled&) {
    result.termination = Termination::cancelled;
    return result;
  }
  std::vector<double> x = std::move(initial.points);
  result.h_scale = initial.h_scale;
  result.initial_vertices = static_cast<int>(x.size()) / d;
  result.initial_refinements = initial.refinements;
  result.initial_feature_vertices = initial.feature_vertices;
  result.initial_unprotected_creases = initial.unprotected_creases;
  result.initial_protected_creases = static_cast<int>(std::count(initial.protected_creases.begin(), initial.protected_creases.end(), true));
  result.initial_keeps_domain = initial.keeps_domain;
  if (d == 3 && domain.boundary_mesh_is_exact()) result.initial_surface_refinement = init::to_string(initial.mode);
  const ScaledSizing scaled(shape, result.h_scale, d);
  const sizing::SizingField* sizing = shape ? &scaled : nullptr;
  auto local_size = [&](const double* p) {
    double g[3];
    return sizing ? sizing->value_and_gradient(p, g) : result.h_scale;
  };
  // With the feature fitting, its own interpolation puts the crease edges' ends on the creases.
  const bool returns = schedule.return_to_features && !schedule.feature_fitting && !initial.feature_dimensions.empty();
  const std::unique_ptr<domain::CreaseCurves> creases =
      schedule.feature_fitting || returns ? sharp_feature_curves(domain, schedule.sharp_angle_deg, initial.protected_creases) : nullptr;
  Topology topology;
  topology.creases = schedule.feature_fitting ? creases.get() : nullptr;
  result.fitted_features = topology.creases != nullptr;
  mark_feature_vertices(topology, returns ? creases.get() : nullptr, x, initial.feature_dimensions, domain.bounding_box().diagonal());
  result.mended = schedule.mend_manifold;
  topology.vertices = static_cast<int>(x.size()) / d;
  rebuild(topology, domain, x, 1, schedule, sizing);
  result.initial_s = seconds_since(start);
  Lbfgs lbfgs(schedule.lbfgs_history);
  const Clock::time_point optimize_start = Clock::now();
  long iterations = 0;
  double iteration_time = 0.0;

  // Energy gradient minus the boundary forces at x: the "gradient" of the geometry update (Sec. 3.7).
  BoundaryForceStats stats;
  auto total_gradient = [&](const std::vector<double>& p, double lambda, double* energy_value, std::vector<double>& force) {
    std::vector<double> g;
    *energy_value = topology.energy->energy_gradient(p, sizing, threads, g);
    force.assign(p.size(), 0.0);
    const BoundaryForceSettings settings{lambda, sizing, &topology.face_basis, &topology.energy->basis()};
    add_boundary_forces(domain, topology.mesh, p, topology.proxy, topology.domain_samples, settings, force, &stats);
    if (!topology.features.empty())
      add_feature_forces(*topology.creases, topology.features, topology.mesh, p, topology.edge_basis, lambda, sizing, force);
    for (size_t k = 0; k < g.size(); ++k) g[k] -= force[k];
    return g;
  };

  // The last stage curved in 3D: its end splits the tetrahedra with two boundary faces (flip_final_slivers).
  const bool curved_end = d == 3 && schedule.perturb_below_deg > 0 && !schedule.stages.empty() && schedule.stages.back().order > 1;
  int round_index = 0;
  for (size_t stage_index = 0; stage_index < schedule.stages.size() && result.termination != Termination::cancelled; ++stage_index) {
    const io::StageSettings& stage = schedule.stages[stage_index];
    if (stage.order != topology.mesh.order) {
      elevate(topology, x, stage.order, schedule, sizing);
      lbfgs.reset();
    }
    int per_round = stage.iterations_per_round;
    const long stage_first_iteration = iterations;
    const double stage_time_before = iteration_time;
    double previous_energy = NAN;
    const int stage_vertices = topology.vertices;
    result.termination = Termination::max_rounds;
    for (int round = 0; round < stage.max_rounds; ++round, ++round_index) {
      const double lambda = stage.lambda_at(round);
      const std::vector<double> round_start = x;
      double e = 0.0;
      std::vector<double> force;
      std::vector<double> g = total_gradient(x, lambda, &e, force);
      for (int it = 0; it < per_round; ++it) {
        if (cancel && cancel->load()) {
          result.termination = Termination::cancelled;
          break;
        }
        const Clock::time_point t0 = Clock::now();
        std::vector<double> dir = lbfgs.descent_direction(g);
        // Cap the largest control point move at max_move · h.
        double factor = 1.0;
        for (size_t v = 0; v < x.size() / d; ++v) {
          double m = 0.0;
          for (int r = 0; r < d; ++r) m += dir[v * d + r] * dir[v * d + r];
          m = std::sqrt(m);
          const double cap = schedule.max_move * local_size(&x[v * d]);
          if (m * factor > cap) factor = cap / m;
        }
        for (double& v : dir) v *= factor;
        // Backtracking on the merit E(x) - F·(x - x_k), the forces lagged at x_k: its gradient at x_k is g.
        const double slope = dot(g, dir);
        double alpha = 1.0;
        std::vector<double> trial(x.size());
        bool accepted = false;
        for (int halving = 0; halving < 12 && !accepted; ++halving, alpha *= 0.5) {
          for (size_t k = 0; k < x.size(); ++k) trial[k] = x[k] + alpha * dir[k];
          const double merit = topology.energy->energy(trial, sizing, threads) - alpha * dot(force, dir);
          accepted = merit <= e + 1e-4 * alpha * slope;
        }
        if (!accepted) {
          lbfgs.reset();
          continue;
        }
        double e_new = 0.0;
        std::vector<double> force_new;
        std::vector<double> g_new = total_gradient(trial, lambda, &e_new, force_new);
        std::vector<double> s(x.size()), y(x.size());
        for (size_t k = 0; k < x.size(); ++k) s[k] = trial[k] - x[k], y[k] = g_new[k] - g[k];
        lbfgs.update(s, y);
        x.swap(trial);
        g.swap(g_new);
        force.swap(force_new);
        e = e_new;
        ++iterations;
        iteration_time += seconds_since(t0);
      }
      // Largest move of the round relative to the local size.
      double max_move = 0.0;
      for (size_t v = 0; v < x.size() / d; ++v) {
        double m = 0.0;
        for (int r = 0; r < d; ++r) m += std::pow(x[v * d + r] - round_start[v * d + r], 2);
        max_move = std::max(max_move, std::sqrt(m) / local_size(&x[v * d]));
      }
      // Topology: is every proxy still Delaunay?
      const std::vector<double> vertices(x.begin(), x.begin() + static_cast<size_t>(topology.vertices) * d);
      const bool changed = mesh::delaunay_signature(d, vertices) != topology.proxy.delaunay;
      if (changed) {
        rebuild(topology, domain, x, stage.order, schedule, sizing);
        lbfgs.reset();
        ++result.topology_updates;
      }
      RoundRecord record;
      record.stage = static_cast<int>(stage_index);
      record.order = stage.order;
      record.round = round;
      record.lambda = lambda;
      record.energy = e;
      record.max_move = max_move;
      record.topology_changes = changed ? 1 : 0;
      record.vertices = topology.vertices;
      record.elements = static_cast<int>(topology.proxy.simplices.size()) / (d + 1);
      record.boundary_faces = static_cast<int>(topology.proxy.face_simplex.size());
      record.mean_gap = stats.mean_gap / result.h_scale;
      record.elapsed = seconds_since(start);
      result.rounds.push_back(record);
      result.energy_history.push_back(e);
      result.lambda_history.push_back(lambda);
      if (on_round) on_round(record);
      if (result.termination == Termination::cancelled) break;
      const double relative_change = std::isnan(previous_energy) ? INFINITY : std::abs(e - previous_energy) / std::abs(e);
      previous_energy = e;
      if (relative_change < stage.energy_tolerance) per_round = stage.late_iterations_per_round;  // near convergence
      if (!changed && max_move < stage.move_tolerance && round + 1 >= stage.ramp_rounds) {
        result.termination = Termination::converged;
        break;
      }
      // A part thinner than the elements that the fitting force tears off loses its vertices round
      // after round (each update drops those left in no element inside the domain), and the stage
      // would not converge: it ends here, with what it still holds.
      if (topology.vertices < (1.0 - max_stage_vertex_loss) * stage_vertices) {
        result.termination = Termination::vertices_lost;
        ++result.stages_ended_by_vertex_loss;
        break;
      }
    }
    const long stage_iterations = iterations - stage_first_iteration;
    result.stage_iteration_s.push_back(stage_iterations > 0 ? (iteration_time - stage_time_before) / stage_iterations : 0.0);
    if (d == 3 && schedule.perturb_below_deg > 0 && result.termination != Termination::cancelled) {
      PerturbationSettings settings;
      settings.target_deg = schedule.perturb_below_deg;
      settings.seed = schedule.seed + 17 * static_cast<unsigned>(stage_index);
      settings.restriction = restriction_options(schedule);
      perturb_stage_slivers(topology, domain, x, local_size, settings, schedule, sizing, result);
      if (stage_index + 1 == schedule.stages.size()) flip_final_slivers(topology, domain, x, curved_end, schedule, sizing, result);
    }
    if (stage.order > 1 && result.termination != Termination::cancelled) {  // every curved stage ends certified valid
      const bool last = schedule.interpolate_boundary && stage_index + 1 == schedule.stages.size();
      topology.mesh.control_points = x;
      const std::vector<char> ranks = boundary_fit_ranks(topology);
      // x: the stage's proxy is Delaunay there, the repair's straight reference
      int repaired = last ? finish_curved_run(topology, domain, sizing, threads, schedule, ranks, x)
                          : repair_invalid_elements(topology.mesh, x, &ranks).elements;
      if (last && curved_end && domain.boundary_mesh_is_exact())
        result.boundary_insertions = insert_where_farthest(topology, domain, sizing, threads, schedule, repaired);
      result.repaired_elements += repaired;
      x = topology.mesh.control_points;
    }
  }
  topology.mesh.control_points = x;
  result.vertices.assign(x.begin(), x.begin() + static_cast<size_t>(topology.vertices) * d);
  result.mesh = std::move(topology.mesh);
  result.compaction = topology.compaction;
  result.proxy = std::move(topology.proxy);
  result.optimize_s = seconds_since(optimize_start);
  result.iteration_s = iterations > 0 ? iteration_time / iterations : 0.0;
  return result;
}

}  // namespace codt::optimize
