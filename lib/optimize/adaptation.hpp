#pragma once
// A posteriori adaptation of the sizing (3D surface inputs, curved last stage): the mesher runs again
// with its sizing made finer where the first run's curved boundary ended farthest from the domain, and
// the run whose boundary is closer is kept.
#include <atomic>
#include <functional>
#include <memory>

#include "domain/domain.hpp"
#include "io/schedule.hpp"
#include "optimize/mesher.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::optimize {

struct AdaptedRun {
  MeshResult result;
  std::unique_ptr<sizing::SizingField> shape;  ///< the refined shape of the kept run; null when the first run was kept
  int refined_faces = 0;                       ///< boundary faces of the first run around which the sizing was made finer
  double first_hausdorff = 0.0;                ///< the first run's two-sided Hausdorff distance
  double second_hausdorff = 0.0;               ///< the second's (0: no second run)
  double first_dihedral_deg = 0.0;             ///< the least proxy dihedral angle of the first run (measured with a second run)
  double second_dihedral_deg = 0.0;            ///< and of the second (0: no second run)
  double extra_s = 0.0;                        ///< time of the run not kept and of the measures (0: no second run)
};

/// The boundary faces farther from the domain than half the farthest (both sides of the report's
/// Hausdorff distance, per face) get, around them (twice their longest edge), a sizing finer by
/// (half the farthest / their distance)^(1/2), at least 1/2: the distance taken to scale as h², as
/// an under-resolved feature's does. The second run is calibrated to the same vertex budget; it is kept
/// when its boundary is closer and its least proxy dihedral angle at least 10° or the first's.
AdaptedRun run_adapted_mesher(const domain::Domain& domain, const sizing::SizingField* shape, const io::Schedule& schedule,
                              const std::function<void(const RoundRecord&)>& on_round, const std::atomic<bool>* cancel);

}  // namespace codt::optimize
