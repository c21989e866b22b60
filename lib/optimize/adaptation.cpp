#include "optimize/adaptation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "mesh/simplex_faces.hpp"
#include "report/quality.hpp"
#include "sizing/grid_sizing.hpp"
#include "sizing/sizing_factory.hpp"
#include "sizing/sizing_fields.hpp"

namespace codt::optimize {
namespace {

constexpr double refine_fraction = 0.5;  // faces farther than this fraction of the farthest get finer
constexpr double min_factor = 0.5;       // the finest a refinement makes the sizing, relative
constexpr double floor_deg = 10.0;       // a closer run is kept only if its least dihedral angle is at least this or the kept one's
constexpr int grid_cells = 64;           // the refined field is sampled on a grid (GridSizing), as the lfs field
constexpr double soft_drop_fraction = 0.05;  // a kept run whose compaction dropped more of the budget gets a softer-fitting run
constexpr double budget_tolerance = 0.1;     // a run whose vertex count is farther from the budget (relative) is not comparable

// The places to refine around: the faces over refine_fraction of the farthest.
std::vector<sizing::Refinement> refinements(const MeshResult& run, const std::vector<double>& distance) {
  const double farthest = distance.empty() ? 0.0 : *std::max_element(distance.begin(), distance.end());
  std::vector<sizing::Refinement> places;
  if (!(farthest > 0)) return places;
  const std::vector<double>& x = run.mesh.control_points;
  for (size_t f = 0; f < distance.size(); ++f) {
    if (distance[f] <= refine_fraction * farthest) continue;
    const int* v = &run.proxy.boundary_faces[f * 3];
    sizing::Refinement place;
    double longest = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double *p = &x[v[k] * 3], *q = &x[v[(k + 1) % 3] * 3];
      longest = std::max(longest, std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
      for (int r = 0; r < 3; ++r) place.center[r] += x[v[k] * 3 + r] / 3.0;
    }
    if (!(longest > 0)) continue;  // a degenerate face: no scale to refine at
    place.radius = 2.0 * longest;
    place.factor = std::max(min_factor, std::sqrt(refine_fraction * farthest / distance[f]));  // distance ~ h²
    places.push_back(place);
  }
  return places;
}

// Whether the run's boundary is a manifold with the domain's components and Euler characteristic.
bool keeps_topology(const domain::Domain& domain, const MeshResult& run) {
  const std::vector<int>& faces = run.proxy.boundary_faces;
  const mesh::NonManifold places = mesh::non_manifold_places(3, faces);
  return places.edges == 0 && places.vertices == 0 && mesh::surface_topology(3, faces) == mesh::surface_topology(3, domain.boundary_mesh().cells);
}

// A run's flags (its sizing: `m`) with its measures, as the adaptation compares them.
AdaptationRun measure(const domain::Domain& domain, const MeshResult& run, const report::Hausdorff& distances, const io::Schedule& schedule,
                      AdaptationRun m = {}) {
  const unsigned seed = schedule.seed;
  m.hausdorff = distances.two_sided();
  m.reported = report::reported_hausdorff(domain, run.mesh, run.proxy.boundary_faces, run.proxy.face_simplex, seed).two_sided();
  m.min_dihedral_deg = report::proxy_quality(run.dim, run.vertices, run.proxy.simplices).min_angle_deg;
  m.not_certified = uncertified_elements(run.mesh);
  m.feature_fitting = run.fitted_features;
  m.mended = run.mended;
  m.dropped_vertices = run.compaction.dropped;
  m.keeps_topology = keeps_topology(domain, run);
  m.vertices = static_cast<int>(run.vertices.size() / 3);
  m.budget_error = std::abs(static_cast<double>(m.vertices) / schedule.vertices - 1.0);
  return m;
}

// Whether the run is as good as the kept one by the adaptation's rule but for the distance: its least
// dihedral angle at least floor_deg or the kept one's (angle_as_sound), no more of its elements uncertified, and its
// vertex count within budget_tolerance of the budget or no farther from it (a run whose calibration
// missed the budget spends vertices the others did not have: spool's refined local-feature-size run,
// 1290 vertices of 1000).
bool near_budget(const AdaptationRun& run, const AdaptationRun& kept) { return run.budget_error <= std::max(budget_tolerance, kept.budget_error); }

// Where the kept run's least angle is under floor_deg already, a closer run may have a smaller one when
// it is smaller by no larger a fraction than the run's distance is (angle / distance no less than the
// kept run's): cheese's refined run, 2.83 % at 8.25°, against the kept 3.38 % at 8.75°.
bool angle_as_sound(const AdaptationRun& run, const AdaptationRun& kept) {
  if (run.min_dihedral_deg >= std::min(floor_deg, kept.min_dihedral_deg)) return true;
  return kept.min_dihedral_deg < floor_deg && run.min_dihedral_deg * kept.hausdorff >= kept.min_dihedral_deg * run.hausdorff;
}

bool as_sound(const AdaptationRun& run, const AdaptationRun& kept) {
  return angle_as_sound(run, kept) && run.not_certified <= kept.not_certified && near_budget(run, kept);
}

// Whether the run may be written in place of the kept one: as sound, and with the domain's topology
// where the kept one has it.
bool may_be_written(const AdaptationRun& run, const AdaptationRun& kept) { return as_sound(run, kept) && (run.keeps_topology || !kept.keeps_topology); }

// Whether a run not kept was closer than the kept one and as sound, and passed over for its topology
// alone: a part's thin tip pinched at an edge, which the same sizing mended may keep.
bool lost_to_topology(const AdaptationRun& run, const AdaptationRun& kept) {
  return run.hausdorff < kept.hausdorff && as_sound(run, kept) && !run.keeps_topology && kept.keeps_topology;
}

// The adaptation's rule: closer, and fit to be written in the kept one's place (a closer run that loses
// the topology the kept one has is not followed: its refinements would go on from a wrong surface).
bool replaces(const AdaptationRun& run, const AdaptationRun& kept) { return run.hausdorff < kept.hausdorff && may_be_written(run, kept); }

// Whether run a is at least as close as b by the report's measure and at least as good in every way
// may_be_written asks: b can never be written where a is at hand.
bool dominates(const AdaptationRun& a, const AdaptationRun& b) {
  return a.reported <= b.reported && a.min_dihedral_deg >= b.min_dihedral_deg && a.not_certified <= b.not_certified &&
         near_budget(a, b) && (a.keeps_topology || !b.keeps_topology);
}

// A run not kept (or no longer), held while it may still be the one written.
struct HeldRun {
  MeshResult result;
  const sizing::SizingField* shape = nullptr;
  int index = 0;  ///< in AdaptedRun::runs
};

// Holds the run unless the kept one or a held one dominates it; lets go of the held ones it dominates.
void hold(HeldRun run, const AdaptedRun& out, std::vector<HeldRun>& held) {
  const AdaptationRun& measures = out.runs[run.index];
  const auto dominated_by = [&](const HeldRun& h) { return dominates(out.runs[h.index], measures); };
  if (dominates(out.runs[out.kept], measures) || std::any_of(held.begin(), held.end(), dominated_by)) return;
  held.erase(std::remove_if(held.begin(), held.end(), [&](const HeldRun& h) { return dominates(measures, out.runs[h.index]); }), held.end());
  held.push_back(std::move(run));
}

// The run written: the closest held one by the report's measure that may be written in place of the
// kept one, when closer than it (the first of equals).
void write_closest(AdaptedRun& out, std::vector<HeldRun>& held) {
  out.written = out.kept;
  HeldRun* closest = nullptr;
  for (HeldRun& h : held) {
    const double best = closest ? out.runs[closest->index].reported : out.runs[out.kept].reported;
    if (may_be_written(out.runs[h.index], out.runs[out.kept]) && out.runs[h.index].reported < best) closest = &h;
  }
  if (!closest) return;
  out.result = std::move(closest->result);
  out.shape = closest->shape;
  out.written = closest->index;
}

// The schedule with a softer fit: the stages before the last ramp λ (Sec. 3.7) to at most `cap`, and
// the last starts from it. None where the cap is 0 or no stage goes over it (the run would be the same).
std::optional<io::Schedule> softened(const io::Schedule& schedule, double cap) {
  io::Schedule soft = schedule;
  bool changed = false;
  for (size_t s = 0; s < soft.stages.size() && cap > 0; ++s) {
    io::StageSettings& stage = soft.stages[s];
    const bool last = s + 1 == soft.stages.size();
    changed = changed || stage.lambda_start > cap || (!last && stage.lambda_end > cap);
    stage.lambda_start = std::min(stage.lambda_start, cap);
    if (!last) stage.lambda_end = std::min(stage.lambda_end, cap);
  }
  return changed ? std::optional(soft) : std::nullopt;
}

enum class Trial { kept, not_kept, cancelled };

// One more run with this sizing (owned by out.fields or the caller's) and schedule, measured and
// recorded in out.runs (with the sizing's flags), and kept in `out` when it replaces the kept run; the
// run not kept (the new one or the one it replaces) is held.
Trial try_run(const domain::Domain& domain, const sizing::SizingField* field, const io::Schedule& schedule, const AdaptationRun& flags,
              const std::function<void(const RoundRecord&)>& on_round, const std::atomic<bool>* cancel, AdaptedRun& out,
              report::Hausdorff& kept_distances, std::vector<HeldRun>& held) {
  MeshResult next = run_mesher(domain, field, schedule, on_round, cancel);
  if (next.termination == Termination::cancelled) {
    out.result = std::move(next);
    return Trial::cancelled;
  }
  report::Hausdorff distances = boundary_distances(domain, next.mesh, next.proxy, schedule.seed);
  out.runs.push_back(measure(domain, next, distances, schedule, flags));
  const int index = static_cast<int>(out.runs.size()) - 1;
  if (!replaces(out.runs.back(), out.runs[out.kept])) {
    hold({std::move(next), field, index}, out, held);
    return Trial::not_kept;
  }
  HeldRun replaced{std::move(out.result), out.shape, out.kept};
  out.result = std::move(next);
  kept_distances = std::move(distances);
  out.shape = field;
  out.kept = index;
  hold(std::move(replaced), out, held);
  return Trial::kept;
}

}  // namespace

AdaptedRun run_adapted_mesher(const domain::Domain& domain, const sizing::SizingField* shape, const io::Schedule& schedule,
                              const std::function<void(const RoundRecord&)>& on_round, const std::atomic<bool>* cancel) {
  const auto start = std::chrono::steady_clock::now();
  AdaptedRun out;
  out.shape = shape;
  out.result = run_mesher(domain, shape, schedule, on_round, cancel);
  const bool adapts = schedule.adapt_sizing && domain.dimension() == 3 && domain.boundary_mesh_is_exact() && !schedule.stages.empty() &&
                      schedule.stages.back().order > 1;
  if (!adapts || out.result.termination == Termination::cancelled) return out;
  report::Hausdorff kept_distances = boundary_distances(domain, out.result.mesh, out.result.proxy, schedule.seed);
  out.runs.push_back(measure(domain, out.result, kept_distances, schedule));
  std::vector<HeldRun> held;
  // Where the first run's compaction dropped many vertices, the fitting force tore a part thinner than
  // the elements off (its vertices left in no element inside the domain): one run on the same sizing
  // with a softer fit, which keeps such parts and fits closer there (and farther on models that keep
  // theirs). When it is kept, every later run fits as softly.
  const std::optional<io::Schedule> soft = softened(schedule, schedule.adapt_soft_lambda);
  if (soft && out.runs[0].dropped_vertices > soft_drop_fraction * schedule.vertices &&
      try_run(domain, shape, *soft, {.lambda_cap = schedule.adapt_soft_lambda}, on_round, cancel, out, kept_distances, held) == Trial::cancelled)
    return out;
  const double cap = out.runs[out.kept].lambda_cap;  // the fit of the runs from here on (0: the schedule's)
  io::Schedule fit = cap > 0 ? *soft : schedule;
  // Where the kept run's boundary is not the domain's (an edge on more than two faces, parts touching
  // at a vertex, a handle or a component too many or too few), one run on its sizing and fit with the
  // restriction mended: it keeps such models' topology and fits them closer, and fits others farther
  // (a fold on the elephant), so it is made only there, and measured. When it is kept, every later run mends.
  auto try_mended = [&](const sizing::SizingField* field, const AdaptationRun& flags) {  // when kept, every later run mends
    io::Schedule mended = fit;
    mended.mend_manifold = true;
    const Trial trial = try_run(domain, field, mended, flags, on_round, cancel, out, kept_distances, held);
    if (trial == Trial::kept) fit = mended;
    return trial;
  };
  if (schedule.adapt_mend && !schedule.mend_manifold && !out.runs[out.kept].keeps_topology &&
      try_mended(out.shape, {.lambda_cap = cap}) == Trial::cancelled)
    return out;
  // With uniform sizing the loop's first run tries the boundary-graded field (where a uniform mesh holds most
  // of its vertices inside, that puts them on the boundary, where the fit is), and when the refinements
  // end, one run tries the local-feature-size field (a part thinner than the uniform size, flat where
  // Mesh_3's facet distance does not see it, gets cells across it); the refinements go on from it when
  // it is kept.
  bool feature_size_tried = shape != nullptr;
  bool remended = false;  // a run lost to its topology was made again mended
  for (int run = 1; run < schedule.adapt_runs; ++run) {
    const bool graded = run == 1 && shape == nullptr;
    const bool refinements_ended = run > 1 && out.kept != static_cast<int>(out.runs.size()) - 1 && !out.runs.back().graded;  // the last refinement not kept
    std::vector<sizing::Refinement> places;
    if (!graded && !refinements_ended) places = refinements(out.result, kept_distances.face_distance);
    const bool feature_size = !graded && places.empty();  // the refinements ended, or nothing is left to refine
    if (feature_size && feature_size_tried) break;
    feature_size_tried = feature_size_tried || feature_size;
    if (graded) {
      out.fields.push_back(sizing::make_boundary_graded(schedule, domain));
    } else if (feature_size) {
      out.fields.push_back(sizing::make_feature_size(schedule, domain, true));
    } else {
      out.fields.push_back(std::make_unique<sizing::GridSizing>(std::make_unique<sizing::RefinedSizing>(3, out.shape, places), domain, grid_cells));
    }
    const AdaptationRun flags{.refined_faces = static_cast<int>(places.size()), .graded = graded, .feature_size = feature_size, .lambda_cap = cap};
    Trial trial = try_run(domain, out.fields.back().get(), fit, flags, on_round, cancel, out, kept_distances, held);
    if (trial == Trial::cancelled) return out;
    // A run lost to its topology alone is made again mended (once): a faceted triceratops's
    // local-feature-size run, 0.51 % with four edges pinched at its horns, mended 0.39 % and a sphere.
    if (trial == Trial::not_kept && schedule.adapt_mend && !fit.mend_manifold && !remended &&
        lost_to_topology(out.runs.back(), out.runs[out.kept])) {
      remended = true;
      trial = try_mended(out.fields.back().get(), flags);
      if (trial == Trial::cancelled) return out;
    }
    if (trial == Trial::not_kept && !graded && feature_size_tried) break;  // else the kept run is refined instead, or the local feature size is next
  }
  // Last, where the kept run's initial mesh protected creases, the same sizing and fit with their
  // fitting (Sec. 3.8): it fits some creased models much closer, and others farther, so it is measured too.
  if (schedule.adapt_features && !out.result.fitted_features && out.result.initial_protected_creases > 0) {
    io::Schedule fitting = fit;
    fitting.feature_fitting = true;
    if (try_run(domain, out.shape, fitting, {.lambda_cap = cap}, on_round, cancel, out, kept_distances, held) == Trial::cancelled) return out;
  }
  write_closest(out, held);
  out.extra_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - out.result.initial_s - out.result.optimize_s;
  return out;
}

}  // namespace codt::optimize
