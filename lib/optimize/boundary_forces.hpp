#pragma once
// Forces on the boundary of a straight (order-1) proxy mesh: the non-shrinking traction
// (Feng et al. 2018, Eq. 5, Sec. 3.4) and the two-sided fitting force (Eq. 14-15).
#include <vector>

#include "cubature/cubature_rule.hpp"
#include "domain/domain.hpp"
#include "mesh/proxy_delaunay.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::optimize {

struct BoundaryForceSettings {
  double lambda = 1.0;  ///< fitting strength λ (dimensionless, Sec. 3.5)
  /// The sizing field (null: uniform). Forces are modulated by h^-(d+2) at the face, as the energy
  /// density is (Sec. 3.6), so that traction and energy stay in balance.
  const sizing::SizingField* sizing = nullptr;
  const cubature::CubatureRule* face_rule = nullptr;  ///< rule on a boundary face (dimension d-1)
};

struct BoundaryForceStats {
  double mean_gap = 0.0;  ///< mean |Π(x) - x| over the face samples
  double max_gap = 0.0;
};

/// Adds to `force` (one d-vector per vertex) the traction (1/2d)‖J‖² n on every boundary face of
/// every active simplex (Eq. 5; for straight simplices the average ⟨‖J‖²⟩ of Sec. 3.4 is ‖J‖²), and
/// the fitting force λ |τ|^{1/d} (f_{τ→Ω} + f_{Ω→τ}) at the face's cubature samples (Eq. 14), with
/// f_{τ→Ω} = Π(x) - x and f_{Ω→τ} the normal part of (centroid of the domain samples whose nearest
/// face sample is x) - x (Eq. 15). Face integrals are weighted by area and reach the vertices
/// through the linear Bernstein weights.
void add_boundary_forces(const domain::Domain& domain, const std::vector<double>& vertices, const mesh::RestrictedDelaunay& proxy,
                         const std::vector<double>& domain_samples, const BoundaryForceSettings& settings, std::vector<double>& force,
                         BoundaryForceStats* stats);

/// The traction of Eq. (5) alone, for the equilibrium test (a simplex under its own traction).
void add_traction(const std::vector<double>& vertices, const mesh::RestrictedDelaunay& proxy, const sizing::SizingField* sizing,
                  std::vector<double>& force);

}  // namespace codt::optimize
