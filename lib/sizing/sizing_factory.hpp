#pragma once
// The sizing field a schedule asks for.
#include <memory>
#include <string>

#include "domain/domain.hpp"
#include "io/schedule.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::sizing {

/// The schedule's sizing kind, "auto" resolved: lfs for a 3D surface input, uniform otherwise.
std::string resolved_sizing_kind(const io::Schedule& schedule, const domain::Domain& domain);

/// The shape of h(x) (its scale comes from the vertex budget): null for uniform sizing.
std::unique_ptr<SizingField> make_sizing_shape(const io::Schedule& schedule, const domain::Domain& domain);

}  // namespace codt::sizing
