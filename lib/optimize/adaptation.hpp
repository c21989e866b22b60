#pragma once
// A posteriori adaptation of the sizing (3D surface inputs, curved last stage): the mesher runs again,
// each time with the last run's sizing made finer where its curved boundary ended farthest from the
// domain (a uniform sizing also tries the boundary-graded and the local-feature-size fields; a creased
// model, the feature fitting), and the run whose boundary is closest is kept.
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "domain/domain.hpp"
#include "io/schedule.hpp"
#include "optimize/mesher.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::optimize {

/// One run of the adaptation, as measured.
struct AdaptationRun {
  int refined_faces = 0;       ///< boundary faces of the run before around which this run's sizing is finer (0: the first run)
  double hausdorff = 0.0;      ///< its two-sided Hausdorff distance (boundary_distances: random domain samples)
  double reported = 0.0;       ///< the same by the report's measure (report::reported_hausdorff: every facet sampled)
  double min_dihedral_deg = 0.0;  ///< its least proxy dihedral angle
  int not_certified = 0;       ///< its elements not certified valid (invalid or uncertain)
  bool graded = false;         ///< its sizing is the boundary-graded field, not a refinement
  bool feature_size = false;   ///< its sizing is the local-feature-size field, not a refinement
  bool feature_fitting = false;  ///< it fitted the sharp features (boundary.feature_fitting; the last run of boundary.adapt_features)
  double lambda_cap = 0.0;     ///< the λ its stages before the last ramped to at most, and its last started from (boundary.adapt_soft_lambda; 0: the schedule's)
  int dropped_vertices = 0;    ///< vertices its compaction dropped
  bool mended = false;         ///< its restriction was mended where not a manifold (boundary.mend_manifold; the run of boundary.adapt_mend)
  bool keeps_topology = false;  ///< its boundary is a manifold with the domain's components and Euler characteristic
  int vertices = 0;            ///< its vertex count
  double budget_error = 0.0;   ///< |vertices / budget - 1| (schedule.vertices)
};

struct AdaptedRun {
  MeshResult result;                                   ///< the run written (while the runs are made: the kept one)
  std::vector<std::unique_ptr<sizing::SizingField>> fields;  ///< the sizings of the runs after the first: graded, lfs, or refining the kept one before
  const sizing::SizingField* shape = nullptr;          ///< result's sizing shape: the one given when it is the first run
  std::vector<AdaptationRun> runs;                     ///< every run made (empty: no adaptation)
  int kept = 0;                                        ///< the run the rule kept (the last but one when the last did not replace it)
  int written = 0;                                     ///< which of the runs is result: the kept one, or one closer by the report's measure
  double extra_s = 0.0;                                ///< time of the runs not written and of the measures (0: no adaptation)
};

/// Up to schedule.adapt_runs runs, while each one replaces the one before. After a run, the boundary
/// faces farther from the domain than half the farthest (both sides of the report's Hausdorff distance,
/// per face) get, around them (twice their longest edge), the run's sizing finer by (half the farthest /
/// their distance)^(1/2), at least 1/2: the distance taken to scale as h², as an under-resolved
/// feature's does; the next run is calibrated to the same vertex budget, and a spot that stays farthest
/// is refined again. A run replaces the kept one when its boundary is closer, its least proxy
/// dihedral angle at least 10° or the kept one's (where the kept one's is under 10°, smaller by no larger
/// a fraction than the distance is), no more of its elements fail the certificate of
/// validity, its vertex count is within 10 % of the budget or no farther from it than the kept one's,
/// and its boundary has the domain's topology where the kept one's has it; the first run that does not
/// ends the adaptation.
/// Second (boundary.adapt_soft_lambda, not counted in adapt_runs), when the first run's compaction dropped
/// more than 5 % of the budget (a part thinner than the elements torn off by the fitting force): one run
/// on its sizing with the stages before the last ramping λ to at most adapt_soft_lambda and the last
/// starting from it, kept by the same rule; when it is kept, every later run fits as softly.
/// Then (boundary.adapt_mend, not counted in adapt_runs), when the schedule does not mend and the kept
/// run's boundary is not a manifold or has not the domain's topology: one run on its sizing and fit with
/// boundary.mend_manifold, kept by the same rule; when it is kept, every later run mends too.
/// With uniform sizing (a null shape) the next run is made with the boundary-graded field
/// (sizing::make_boundary_graded) instead, kept by the same rule, the runs after it refining the kept
/// one; and where those end (a refinement not kept, or nothing to refine), one run is made with the
/// local-feature-size field (sizing::make_feature_size), kept by the same rule and refined in turn.
/// The first of these runs (graded, refined or local-feature-size) that is not kept but closer than the
/// kept one and as sound, passed over for its topology alone, is made again on its sizing with
/// boundary.mend_manifold (boundary.adapt_mend, when the fit does not mend yet; not counted in
/// adapt_runs), kept by the same rule; when it is kept, every later run mends too.
/// Last (boundary.adapt_features, not counted in adapt_runs), when the kept run did not fit the sharp
/// features and its initial mesh protected creases: one run on its sizing, λ and mending with
/// boundary.feature_fitting, kept by the same rule.
/// The run written is, of all the runs made, the closest by the report's measure (every facet of the
/// input sampled: the random samples that steer the runs miss a corner that one run loses) among those
/// whose least dihedral angle is at least 10° or the kept one's (or, under 10°, as above), with no more elements uncertified, a
/// vertex count within 10 % of the budget or no farther from it, and with the domain's topology where
/// the kept one has it; the kept one where none is closer.
AdaptedRun run_adapted_mesher(const domain::Domain& domain, const sizing::SizingField* shape, const io::Schedule& schedule,
                              const std::function<void(const RoundRecord&)>& on_round, const std::atomic<bool>* cancel);

}  // namespace codt::optimize
