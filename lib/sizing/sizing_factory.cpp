#include "sizing/sizing_factory.hpp"

#include <cmath>

#include "core/verify.hpp"
#include "sizing/grid_sizing.hpp"
#include "sizing/lfs.hpp"
#include "sizing/sizing_fields.hpp"

namespace codt::sizing {

namespace {
// Sampled on a grid: a kd-tree search or a projection per cubature point is too slow.
std::unique_ptr<SizingField> on_grid(std::unique_ptr<SizingField> field, const domain::Domain& domain) {
  return std::make_unique<GridSizing>(std::move(field), domain, domain.dimension() == 3 ? 64 : 256);
}

std::unique_ptr<SizingField> lfs_field(const io::Schedule& s, const domain::Domain& domain, bool thin_parts) {
  return on_grid(std::make_unique<LipschitzSizing>(estimate_local_feature_size(domain, s.lfs_samples, s.seed, thin_parts), s.kappa, s.lipschitz),
                 domain);
}
}  // namespace

std::unique_ptr<SizingField> make_feature_size(const io::Schedule& s, const domain::Domain& domain, bool thin_parts) {
  return domain.dimension() == 3 && domain.boundary_mesh_is_exact() ? lfs_field(s, domain, thin_parts) : nullptr;
}

std::unique_ptr<SizingField> make_boundary_graded(const io::Schedule& s, const domain::Domain& domain) {
  // h = s (1 + K d / ℓ): the slope is about K whatever the budget (s, calibrated to it, is near ℓ).
  const double spacing = std::pow(domain.volume() / s.vertices, 1.0 / domain.dimension());
  return on_grid(std::make_unique<BoundaryGradedSizing>(domain, s.lipschitz / spacing), domain);
}

std::unique_ptr<SizingField> make_sizing_shape(const io::Schedule& s, const domain::Domain& domain) {
  const int d = domain.dimension();
  const std::string& kind = s.sizing_kind;
  if (kind == "uniform") return nullptr;
  if (kind == "lfs") return lfs_field(s, domain, true);
  if (kind == "graded") return make_boundary_graded(s, domain);
  if (kind == "radial") {
    std::array<double, 3> center{0, 0, 0};
    const domain::BoundingBox box = domain.bounding_box();
    if (s.radial_center.empty())
      for (int r = 0; r < d; ++r) center[r] = 0.5 * (box.min[r] + box.max[r]);
    else {
      CODT_VERIFY(static_cast<int>(s.radial_center.size()) == d, "schedule key 'sizing.center': expected " << d << " numbers");
      for (int r = 0; r < d; ++r) center[r] = s.radial_center[r];
    }
    return std::make_unique<RadialSizing>(d, center, 1.0, s.radial_slope / (0.25 * box.diagonal()));
  }
  return std::make_unique<ExpressionSizing>(s.sizing_expression, domain);
}

}  // namespace codt::sizing
