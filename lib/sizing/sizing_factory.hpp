#pragma once
// The sizing field a schedule asks for.
#include <memory>

#include "domain/domain.hpp"
#include "io/schedule.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::sizing {

/// The K-Lipschitz field over the local feature size of a 3D surface input (null for other domains):
/// the initial mesh's facets stay within a fraction of it, whatever the sizing. With `thin_parts` (a
/// sizing that spends the budget on them: the adaptation's local-feature-size run), parts and gaps
/// thinner than the λ-medial axis's λ count too (estimate_local_feature_size); as every run's facet
/// bound they pull the budget onto parts it cannot hold (elephant at 1000 v: 0.2677 -> 0.2968 %).
std::unique_ptr<SizingField> make_feature_size(const io::Schedule& schedule, const domain::Domain& domain, bool thin_parts);

/// h = 1 + K d(x, ∂Ω) / ℓ (sizing.kind "graded"; K = sizing.lipschitz, ℓ the spacing of the budget's
/// vertices through the volume), sampled on a grid.
std::unique_ptr<SizingField> make_boundary_graded(const io::Schedule& schedule, const domain::Domain& domain);

/// The shape of h(x) (its scale comes from the vertex budget): null for uniform sizing.
std::unique_ptr<SizingField> make_sizing_shape(const io::Schedule& schedule, const domain::Domain& domain);

}  // namespace codt::sizing
