#include "init/initial_mesh.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <string>

#include "core/verify.hpp"
#include "init/mesh_3_refinement.hpp"

namespace codt::init {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Dt2 = CGAL::Delaunay_triangulation_2<K>;

double shape_at(const sizing::SizingField* shape, const double* x) {
  double g[3];
  return shape ? shape->value_and_gradient(x, g) : 1.0;
}

// Uniform points of the box that are inside the domain (at most 200 tries per wanted point).
std::vector<double> interior_samples(const domain::Domain& domain, int wanted, std::mt19937_64& rng) {
  const int d = domain.dimension();
  const domain::BoundingBox box = domain.bounding_box();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> inside;
  for (long tries = 0; static_cast<int>(inside.size() / d) < wanted && tries < 200L * wanted; ++tries) {
    double x[3] = {0, 0, 0};
    for (int r = 0; r < d; ++r) x[r] = box.min[r] + unit(rng) * (box.max[r] - box.min[r]);
    if (domain.inside(x)) inside.insert(inside.end(), x, x + d);
  }
  CODT_VERIFY(!inside.empty(), "no point of the box is inside the domain: is it empty or too thin?");
  return inside;
}

// --- 2D: dart throwing with a coverage refinement ---------------------------------------------------

K::Point_2 point2(const double* x) { return K::Point_2(x[0], x[1]); }

// Keeps a candidate when no kept point lies within radius(x); the triangulation of the kept points
// answers the nearest-point queries.
void throw_darts(const std::vector<double>& candidates, const LocalSize& radius, int limit, Dt2& kept, std::vector<double>& out) {
  for (size_t c = 0; c < candidates.size() / 2 && static_cast<int>(out.size() / 2) < limit; ++c) {
    const double* x = &candidates[c * 2];
    const K::Point_2 p = point2(x);
    if (kept.number_of_vertices() > 0 && CGAL::squared_distance(kept.nearest_vertex(p)->point(), p) < std::pow(radius(x), 2)) continue;
    kept.insert(p);
    out.insert(out.end(), x, x + 2);
  }
}

// Points the restricted triangulation must cover: the interior candidates, and each boundary sample
// moved inward by the local radius (halved until inside where the domain is thinner).
std::vector<double> coverage_probes(const domain::Domain& domain, const std::vector<double>& inside, const std::vector<double>& boundary,
                                    const LocalSize& radius) {
  std::vector<double> probes = inside;
  for (size_t i = 0; i < boundary.size() / 2; ++i) {
    const double* p = &boundary[i * 2];
    const domain::BoundaryProjection b = domain.project(p);
    for (double depth = radius(p), halvings = 0; halvings < 6; depth *= 0.5, ++halvings) {
      const double q[3] = {p[0] - depth * b.normal[0], p[1] - depth * b.normal[1], 0.0};
      if (domain.inside(q)) {
        probes.insert(probes.end(), q, q + 2);
        break;
      }
    }
  }
  return probes;
}

// A probe is covered when the Delaunay triangle containing it is restricted (circumcenter inside), or
// when it lies within a quarter of the local radius of the boundary. The closest boundary points of
// the uncovered probes are thrown as darts with a radius shrunk by 0.6 per pass, until at most 0.2 %
// of the probes are uncovered (at most 6 passes).
void refine_coverage(const domain::Domain& domain, const std::vector<double>& probes, const LocalSize& radius, Dt2& kept,
                     std::vector<double>& out) {
  const size_t nprobes = probes.size() / 2;
  double shrink = 1.0;
  for (int pass = 0; pass < 6; ++pass) {
    std::map<Dt2::Face_handle, bool> active;
    std::vector<double> uncovered;
    for (size_t i = 0; i < nprobes; ++i) {
      const auto f = kept.locate(point2(&probes[i * 2]));
      if (kept.is_infinite(f)) continue;
      auto [it, fresh] = active.emplace(f, false);
      if (fresh) {
        const K::Point_2 c = CGAL::circumcenter(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
        const double x[3] = {c.x(), c.y(), 0.0};
        it->second = domain.inside(x);
      }
      if (it->second) continue;
      const domain::BoundaryProjection b = domain.project(&probes[i * 2]);
      if (b.distance > 0.25 * radius(&probes[i * 2])) uncovered.insert(uncovered.end(), b.point.begin(), b.point.begin() + 2);
    }
    if (uncovered.size() / 2 <= nprobes / 500) return;
    shrink *= 0.6;
    throw_darts(uncovered, [&](const double* x) { return shrink * radius(x); }, std::numeric_limits<int>::max(), kept, out);
  }
}

InitialMesh darts_2d(const domain::Domain& domain, const sizing::SizingField* shape, const InitialMeshOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int count = options.vertices;
  const std::vector<double> inside = interior_samples(domain, 12 * count, rng);
  const std::vector<double> boundary = domain.boundary_samples(8 * count, options.seed + 1);
  double h_min = INFINITY;
  for (size_t i = 0; i < inside.size() / 2; ++i) h_min = std::min(h_min, shape_at(shape, &inside[i * 2]));
  // Thin the interior candidates to density ∝ h^-2 (rejection against the smallest h).
  std::vector<double> thinned;
  for (size_t i = 0; i < inside.size() / 2; ++i)
    if (unit(rng) < std::pow(h_min / shape_at(shape, &inside[i * 2]), 2)) thinned.insert(thinned.end(), &inside[i * 2], &inside[i * 2 + 2]);
  // Darts at scale s, then the coverage refinement; s is corrected until the total is within 5 % of
  // the budget (the refinement adds vertices to thin parts, which coarsens the rest).
  InitialMesh out;
  double s = scale_for_budget(domain, shape, count, inside, boundary);
  for (int attempt = 0; attempt < 5; ++attempt) {
    Dt2 kept;
    out.points.clear();
    const LocalSize radius = [&](const double* x) { return 0.7 * s * shape_at(shape, x); };
    throw_darts(boundary, radius, count, kept, out.points);
    throw_darts(thinned, radius, count, kept, out.points);
    refine_coverage(domain, coverage_probes(domain, inside, boundary, radius), radius, kept, out.points);
    out.h_scale = s;
    out.refinements = attempt + 1;
    const double ratio = static_cast<double>(out.points.size() / 2) / count;
    if (std::abs(ratio - 1.0) < 0.05) break;
    s *= std::sqrt(ratio);
  }
  return out;
}

// --- 3D: Mesh_3 with the scale calibrated to the budget ---------------------------------------------

// A refinement keeps the domain when its cells fill at least 70 % of the domain's volume and, for a
// surface input, its cells' boundary has the surface's components and Euler characteristic. Past some
// scale Mesh_3 loses whole parts of a model (a hand at a third of the budget: 162 vertices left).
bool keeps_domain(const Refinement& r, const std::optional<mesh::SurfaceTopology>& topology, double volume) {
  return r.volume >= 0.7 * volume && (!topology || r.boundary_topology == *topology);
}

// The vertices a crease's length asks for at the local size: ∫ ds / h along its polyline.
double crease_length_in_h(const std::vector<domain::Point>& crease, const LocalSize& h) {
  double sum = 0.0;
  for (size_t k = 0; k + 1 < crease.size(); ++k) {
    double middle[3], length2 = 0.0;
    for (int r = 0; r < 3; ++r) {
      middle[r] = 0.5 * (crease[k][r] + crease[k + 1][r]);
      length2 += std::pow(crease[k + 1][r] - crease[k][r], 2);
    }
    sum += std::sqrt(length2) / h(middle);
  }
  return sum;
}

// Leaves out, from the next refinement on, each protected crease on which Mesh_3 put more than
// 16 ∫ds/h + 10 vertices: its protecting balls were shrunk by the geometry (a crease running close
// to another crease or to another part of the surface), not by the sizing, so the count does not fall
// with the scale there. True when one was left out.
bool unprotect_costly_creases(const std::vector<std::vector<domain::Point>>& creases, const Refinement& r, const LocalSize& h,
                              std::vector<bool>& unprotected) {
  bool changed = false;
  unprotected.resize(creases.size(), false);
  for (size_t c = 0; c < creases.size(); ++c)
    if (r.crease_vertices[c] > 16.0 * crease_length_in_h(creases[c], h) + 10.0) changed = unprotected[c] = true;
  return changed;
}

// Surface seeds for Mesh_3 (RefinementCriteria::surface_seeds): a quarter of the budget of the uniform
// boundary samples, which land on every side of a thin part.
void seed_surface(const domain::Domain& domain, const std::vector<double>& boundary, int count, RefinementCriteria& criteria) {
  const int seeds = std::min(static_cast<int>(boundary.size() / 3), std::max(8, count / 4));
  criteria.surface_seeds.assign(boundary.begin(), boundary.begin() + 3 * seeds);
  for (int i = 0; i < seeds; ++i) {
    const domain::BoundaryProjection p = domain.project(&boundary[3 * i]);
    criteria.surface_seed_normals.insert(criteria.surface_seed_normals.end(), p.normal.begin(), p.normal.begin() + 3);
  }
}

// Mesh_3's own initial points are the first crossings of rays shot from the bounding box's center.
// Where the center lies on the surface (a part with a face in its mid-plane), every ray crosses there,
// and the coincident points start a cascade of ever smaller facets that no scale stops (a CGAL part:
// 2302 of 2631 vertices within 1e-3 of the center, in every mode). Within a hundredth of the element
// size there at the budget's scale s0, the surface seeds start the refinement instead.
bool center_on_surface(const domain::Domain& domain, const sizing::SizingField* shape, double s0) {
  const domain::BoundingBox box = domain.bounding_box();
  const double center[3] = {0.5 * (box.min[0] + box.max[0]), 0.5 * (box.min[1] + box.max[1]), 0.5 * (box.min[2] + box.max[2])};
  return domain.project(center).distance < 0.01 * s0 * shape_at(shape, center);
}

constexpr double budget_tolerance = 0.1;  // a count farther from the budget (relative) is not near it

// Which refinement is kept: one near the budget that keeps the domain, else one near the budget, else
// one that keeps the domain within twice the budget, else any; the closest to the budget among equals.
// (A block with 133 tunnels kept them all at 11 000 vertices of 1000 asked, in the manifold mode
// without protected creases.)
int rank(bool keeps, double error) {
  if (error > 1.0) return 4;
  return (error > budget_tolerance ? 2 : 0) + (keeps ? 0 : 1);
}

struct ScaleCount {
  double s;
  int n;
  std::vector<bool> left_out = {};  ///< per crease, not protected by the refinement at s (empty: none given, or capped)
};

// A count that jumps across the budget between close scales (a log-log slope steeper than -10, where
// n ∝ s^-3 at most on a smooth model, and over 1.5x) while the finer end protects more creases: a
// gear's 62 equal creases turn too short to protect together (2425 vertices at s 0.479, 395 at 0.525,
// flat on either side), and no scale meets the budget with the protection following h.
bool jumps_with_protection(const ScaleCount& over, const ScaleCount& under) {
  if (over.n == 0 || under.n == 0 || over.left_out.empty() || under.left_out.empty() || over.n < 1.5 * under.n) return false;
  const double slope = std::log(static_cast<double>(over.n) / under.n) / std::log(under.s / over.s);
  return slope > 10.0 && std::count(over.left_out.begin(), over.left_out.end(), true) < std::count(under.left_out.begin(), under.left_out.end(), true);
}

// A count over the budget that a coarser scale does not bring down (the scale up 1.5x or more, the
// count down under 1.2x, where n ∝ s^-2 at least would give 2.25x) is held there by a term that no
// scale relaxes. The facet distance's local-feature-size term: a block with 133 tunnels, 1969 vertices
// of a budget of 1000 at every scale from 0.048 to 0.61, and its tunnels lost all the same; a faceted
// dinosaur, whose noise creases sharper than 60° pass for thin parts, 1323 at every scale from 12.7 to 409,
// its topology kept. Or the manifold criterion next to unprotected creases: an aircraft, about 8000 at
// every scale from 1.2 to 148 without its crease protection (which failed). `earlier`: the previous
// refinement, the one before it (a secant's steps of 1.48x: a faceted head held at 447 of 300 vertices), or
// the secant's first (the block, relaxed once, crept from 1152 to 1110 in steps of 5 %).
bool held_over_budget(double earlier_log_s, double earlier_log_n, double log_s, double log_n, int count) {
  return !std::isnan(earlier_log_s) && log_s - earlier_log_s >= std::log(1.5) && earlier_log_n - log_n < std::log(1.2) &&
         log_n > std::log(1.05 * count);
}

// The scale inside a bracket of the budget (the closest scales with counts over and under it) where
// the log-log interpolation between its ends gives the budget.
double within_bracket(const ScaleCount& over, const ScaleCount& under, int count) {
  const double t = std::log(static_cast<double>(count) / over.n) / std::log(static_cast<double>(under.n) / over.n);
  return std::exp(std::log(over.s) + t * std::log(under.s / over.s));
}

// The vertex cap of a refinement at scale s: a fifth over the count of the closest scale at or under s
// that terminated, plus 100 (counts fall as the scale grows or creases are left unprotected, so a run
// that reaches it stalls), else 10x the closed-form count at s, plus 2000 (from the budget's scale s0:
// n ∝ s^-3 finer; coarser, the budget itself, since a count bound by the local feature size need not
// fall with s: a CAD part's thin walls).
void cap_vertices(double s, double s0, int count, const std::vector<ScaleCount>& terminated, RefinementCriteria& criteria) {
  const ScaleCount* finer = nullptr;
  for (const ScaleCount& t : terminated)
    if (t.s <= s && (!finer || t.s >= finer->s)) finer = &t;
  criteria.cap_is_stall = finer != nullptr;
  const double estimate = s < s0 ? count * std::pow(s0 / s, 3.0) : count;
  criteria.max_vertices = static_cast<std::size_t>(finer ? 1.2 * finer->n + 100 : std::min(10.0 * estimate + 2000, 1e9));
}

// Secant steps on log(count) against log(s) from the closed-form estimate (inside the bracket of the
// scales over and under the budget once there is one), until the vertex count is within 5 % of the
// budget and the domain kept (at most 8 refinements, 12 while none keeps the domain within 10 % of the
// budget). Where the count jumps with the protected creases (jumps_with_protection), the creases the
// coarser end left out stay out, and the scale falls from that end (3 more refinements). Creases whose
// protection costs over 16x what their length asks for are left out (517 vertices on a faceted hand's
// crease that asks for 3: the count never fell to the budget), and the same scale is refined again
// without them. Where a coarser scale leaves the count over the budget (held_over_budget) without
// keeping the domain, or farther than budget_tolerance from it, the facet distance's
// local-feature-size term doubles (at most 4 times) and the same scale is refined again, with at least
// 3 refinements after it; a doubling that does not bring the count down 10 % is undone, and ends the
// doublings. Where the count is held so in the manifold mode without protected creases, the mode
// without the manifold criterion follows, at the same scale, and the calibration starts over there;
// where it is held at the vertex cap, before any doubling (a manifold refinement that grows for good
// next to creases: a CAD part's 12 000-vertex cap at 1x to 4x the budget's scale, then 1438 vertices
// of 1000 when the refinements ran out).
InitialMesh mesh_3(const domain::Domain& domain, const sizing::SizingField* shape, const InitialMeshOptions& options) {
  std::mt19937_64 rng(options.seed);
  const int count = options.vertices;
  const std::vector<double> inside = interior_samples(domain, std::max(2000, 4 * count), rng);
  const std::vector<double> boundary = domain.boundary_samples(std::max(2000, 4 * count), options.seed + 1);
  RefinementCriteria criteria{nullptr, 2.0, options.seed, count};
  criteria.stop = const_cast<std::atomic<bool>*>(options.cancel);  // Mesh_3 takes it non-const, and only reads it
  const bool surface = domain.boundary_mesh_is_exact();
  const std::vector<std::vector<domain::Point>> creases =
      surface && options.sharp_angle_deg > 0 ? domain::crease_polylines(domain.sharp_features(options.sharp_angle_deg))
                                             : std::vector<std::vector<domain::Point>>{};
  const std::optional<mesh::SurfaceTopology> topology =
      surface ? std::optional(mesh::surface_topology(3, domain.boundary_mesh().cells)) : std::nullopt;
  const double volume = domain.volume();
  InitialMesh best;
  double best_error = INFINITY;
  double s = scale_for_budget(domain, shape, count, inside, boundary);
  double previous_log_s = NAN, previous_log_n = NAN, slope = -2.5;  // n ∝ s^-3 inside, s^-2 on the boundary
  double first_log_s = NAN, first_log_n = NAN;  // the first refinement of the secant (a held count creeps down in small steps)
  double before_log_s = NAN, before_log_n = NAN;  // the refinement before the previous one (steps just under 1.5x in scale)
  ScaleCount over{0.0, 0}, under{INFINITY, 0};  // the bracket of the budget's scale: the closest scales with counts over and under it
  const double s0 = s;
  if (surface && center_on_surface(domain, shape, s0)) seed_surface(domain, boundary, count, criteria);
  int attempts_capped = 0;
  std::vector<ScaleCount> terminated;  // the scales whose refinement terminated with some vertices, and their counts
  constexpr int planned_attempts = 8, most_attempts = 12;
  int attempts = planned_attempts;
  bool jumped = false;  // the creases left out at a jump's coarser end stay out (once)
  double feature_distance = options.feature_distance;  // relaxed (at most 4 times 2x) where it alone holds the count over the budget
  constexpr int max_relaxations = 4;
  int relaxations = 0;
  int relaxed_at = 0;  // the count that the last relaxation was made at (0: the last refinement was not relaxed, or capped)
  auto restart_at_the_same_scale = [&] {  // a new secant and bracket
    previous_log_s = previous_log_n = first_log_s = first_log_n = before_log_s = before_log_n = NAN;
    over = {0.0, 0};
    under = {INFINITY, 0};
  };
  // A domain far thinner than the elements the budget gives cannot be meshed at it: under a hundredth,
  // Mesh_3 gives a few vertices (a 2 x 2 x 2e-4 sheet at 200: 15) or stalls in every mode (2e-6: over
  // 2.4 million intersections in each, 4 minutes), and under 1e-4 it is not tried. That is the input's
  // scale, not a fault of ours: bad input, as for a domain too thin to give any cell.
  const double thickness = 2.0 * volume / domain.boundary_measure();  // a slab's thickness, 2V/A
  auto verify_thick_enough = [&](double fraction, const std::string& verdict) {
    CODT_VERIFY(!(thickness < fraction * s0), "the domain is too thin for " << count << " vertices: its mean thickness (2 volume / area), "
                                                << thickness << ", is " << thickness / s0 << " of the element size they give (" << s0
                                                << ")" << verdict);
  };
  verify_thick_enough(1e-4, "");
  auto refine_at_the_budget = [&](const LocalSize& h) {
    try {
      return surface ? refine_surface_domain(domain.boundary_mesh(), creases, h, criteria) : refine_labeled_domain(domain, h, criteria);
    } catch (const InternalError& failure) {
      verify_thick_enough(1e-2, std::string(", and CGAL Mesh_3 could not mesh it (") + failure.what() + ")");
      throw;
    }
  };
  // Past the refinements planned, up to most_attempts while none is of the first rank (within 10 % of the
  // budget, keeping the domain): a CAD spool's count bounces between 539 and 1058 as its costly creases are
  // left out, and the ninth keeps it.
  int attempt_limit = most_attempts;
  for (int attempt = 0; attempt < attempts || (attempt < attempt_limit && rank(best.keeps_domain, best_error) > 0); ++attempt) {
    if (options.cancel && options.cancel->load()) throw Cancelled{};
    const LocalSize h = [&](const double* x) { return s * shape_at(shape, x); };
    criteria.facet_distance = [&](const double* x) {
      const double bound = options.facet_distance * h(x);
      return options.feature_size ? std::min(bound, feature_distance * shape_at(options.feature_size, x)) : bound;
    };
    const int unprotected = static_cast<int>(std::count(criteria.unprotected.begin(), criteria.unprotected.end(), true));
    cap_vertices(s, s0, count, terminated, criteria);
    Refinement r = refine_at_the_budget(h);
    criteria.mode = r.mode;  // a mode that stalled would stall again at the next scale
    const int n = r.capped ? static_cast<int>(criteria.max_vertices) : static_cast<int>(r.points.size() / 3);  // capped: at least that many
    if (!r.capped && n > 0) terminated.push_back({s, n});
    attempts_capped += r.capped;
    const double error = std::abs(static_cast<double>(n) / count - 1.0);
    const bool keeps = n > 0 && keeps_domain(r, topology, volume);
    if (!r.capped && (best.points.empty() || std::pair(rank(keeps, error), error) < std::pair(rank(best.keeps_domain, best_error), best_error))) {
      best_error = error;
      best.points = std::move(r.points);
      best.feature_dimensions = surface ? std::move(r.dimensions) : std::vector<signed char>{};
      best.h_scale = s;
      best.feature_vertices = r.feature_vertices;
      best.mode = r.mode;
      best.keeps_domain = keeps;
      best.unprotected_creases = unprotected;
      best.protected_creases.assign(creases.size(), false);
      for (size_t c = 0; c < creases.size() && c < r.crease_vertices.size(); ++c) best.protected_creases[c] = r.crease_vertices[c] >= 0;
    }
    best.refinements = attempt + 1;
    if (n == 0) {  // Mesh_3 found no restricted facet to start from (its random rays missed a torus, or a thin tube)
      criteria.seed = criteria.seed * 2654435761u + 1;
      if (surface && criteria.surface_seeds.empty()) seed_surface(domain, boundary, count, criteria);
      continue;
    }
    if (surface && !r.capped && unprotect_costly_creases(creases, r, h, criteria.unprotected)) {
      restart_at_the_same_scale();
      continue;
    }
    const bool relaxed = feature_distance > options.feature_distance;
    if ((keeps || relaxed) && error < 0.05) break;  // relaxed: the domain was not kept over the budget either
    if (relaxed_at > 0 && !r.capped && n > 0.9 * relaxed_at) {  // the relaxation did not bring the count down: the term did not hold it, and is restored
      feature_distance /= 2.0;
      relaxations = max_relaxations;
    }
    relaxed_at = 0;
    const double log_s = std::log(s), log_n = std::log(static_cast<double>(n));
    bool secant_kept = false;
    if (!std::isnan(previous_log_s) && std::abs(log_s - previous_log_s) > 1e-9) {
      const double secant = (log_n - previous_log_n) / (log_s - previous_log_s);
      secant_kept = secant < -0.5 && secant > -6.0;
      if (secant_kept) slope = secant;  // a noisy secant keeps the last slope
    }
    const bool held = held_over_budget(previous_log_s, previous_log_n, log_s, log_n, count) ||
                      held_over_budget(before_log_s, before_log_n, log_s, log_n, count) ||
                      held_over_budget(first_log_s, first_log_n, log_s, log_n, count);
    const bool none_protected = std::none_of(r.crease_vertices.begin(), r.crease_vertices.end(), [](int v) { return v >= 0; });
    const bool manifold_unprotected = criteria.mode == SurfaceRefinementMode::manifold_no_crease_protected ||
                                      (criteria.mode == SurfaceRefinementMode::manifold && none_protected);
    const bool held_at_cap_by_manifold = r.capped && manifold_unprotected;  // the mode switch comes first
    if (held && options.feature_size && (!keeps || error > budget_tolerance) && relaxations < max_relaxations && !held_at_cap_by_manifold) {
      ++relaxations;
      relaxed_at = r.capped ? 0 : n;  // a capped count is a lower bound
      feature_distance *= 2.0;
      attempts = std::max(attempts, attempt + 4);
      restart_at_the_same_scale();
      continue;
    }
    if (held && (!keeps || error > budget_tolerance) && manifold_unprotected) {  // the manifold criterion holds it
      criteria.mode = criteria.mode == SurfaceRefinementMode::manifold ? SurfaceRefinementMode::not_manifold : SurfaceRefinementMode::no_crease_protected;
      relaxations = 0;  // the term may hold the count in that mode
      attempts = attempt + 1 + planned_attempts;  // the calibration starts over in that mode (once)
      attempt_limit = attempt + 1 + most_attempts;
      restart_at_the_same_scale();
      continue;
    }
    before_log_s = previous_log_s;
    before_log_n = previous_log_n;
    previous_log_s = log_s;
    previous_log_n = log_n;
    if (std::isnan(first_log_s)) first_log_s = log_s, first_log_n = log_n;
    std::vector<bool> left_out;
    for (int v : r.crease_vertices) left_out.push_back(v < 0);
    if (n > count && s > over.s) over = {s, n, left_out};
    if (n < count && s < under.s) under = {s, n, left_out};
    if (surface && !jumped && jumps_with_protection(over, under)) {
      jumped = true;
      criteria.unprotected = under.left_out;
      attempts += 3;
      previous_log_s = previous_log_n = first_log_s = first_log_n = before_log_s = before_log_n = NAN;
      over = {0.0, 0};
      s = under.s * std::clamp(std::exp((std::log(static_cast<double>(count)) - std::log(static_cast<double>(under.n))) / slope), 0.5, 1.0);
      continue;
    }
    s *= std::clamp(std::exp((std::log(static_cast<double>(count)) - log_n) / slope), 0.5, 2.0);  // a flat secant overshoots
    // Where the count jumps across the budget (a part lost past some scale), the secant is noisy or steps
    // out of the bracket and bounces over the jump: the bracket's interpolation instead.
    if (over.n > 0 && under.n > 0 && (!secant_kept || s <= over.s || s >= under.s)) s = within_bracket(over, under, count);
  }
  CODT_INVARIANT(!best.points.empty() || attempts_capped == 0,
                 "CGAL Mesh_3's refinement reached its vertex cap at every scale tried");
  CODT_VERIFY(!best.points.empty(), "the Delaunay refinement of the domain produced no cell: is the domain empty or too thin for "
                                    << count << " vertices?");
  return best;
}

}  // namespace

double scale_for_budget(const domain::Domain& domain, const sizing::SizingField* shape, int count, const std::vector<double>& interior,
                        const std::vector<double>& boundary) {
  const int d = domain.dimension();
  double mean_interior = 0.0, mean_boundary = 0.0;
  for (size_t i = 0; i < interior.size() / d; ++i) mean_interior += std::pow(shape_at(shape, &interior[i * d]), -d) / (interior.size() / d);
  for (size_t i = 0; i < boundary.size() / d; ++i)
    mean_boundary += std::pow(shape_at(shape, &boundary[i * d]), 1 - d) / (boundary.size() / d);
  const double volume = domain.volume(), area = domain.boundary_measure();
  const double cv = d == 3 ? 1.4 : 1.155;
  auto estimate = [&](double s) { return cv * volume * mean_interior / std::pow(s, d) + area * mean_boundary / std::pow(s, d - 1); };
  double lo = 1e-9 * domain.bounding_box().diagonal(), hi = 10 * domain.bounding_box().diagonal();
  for (int it = 0; it < 200; ++it) {
    const double mid = std::sqrt(lo * hi);
    (estimate(mid) > count ? lo : hi) = mid;
  }
  return hi;
}

InitialMesh initial_mesh(const domain::Domain& domain, const sizing::SizingField* shape, const InitialMeshOptions& options) {
  return domain.dimension() == 3 ? mesh_3(domain, shape, options) : darts_2d(domain, shape, options);
}

}  // namespace codt::init
