#pragma once
// Forces on the boundary of a Bézier mesh of any order: the non-shrinking traction (Feng et al. 2018,
// Eq. 5, Sec. 3.4, with the per-simplex average of Sec. 3.4 on curved simplices) and the two-sided
// fitting force (Eq. 14-15, Sec. 3.5), reaching the control points through Bernstein weights (Sec. 3.7).
#include <vector>

#include "cubature/cubature_rule.hpp"
#include "domain/domain.hpp"
#include "energy/element_basis.hpp"
#include "mesh/bezier_mesh.hpp"
#include "mesh/proxy_delaunay.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::optimize {

/// Bernstein values and barycentric derivatives of an order-n boundary face (a (d-1)-simplex) at
/// the points of a face rule, evaluated once per (d, n, rule).
struct FaceBasis {
  int dim = 3;      ///< of the mesh: faces are (dim-1)-simplices with dim corners
  int order = 1;
  int nctrl = 0;    ///< control points per face
  const cubature::CubatureRule* rule = nullptr;
  std::vector<double> value;  ///< npoints × nctrl
  std::vector<double> deriv;  ///< npoints × nctrl × dim: ∂B_j/∂v_m for the face's barycentrics v_0..v_{dim-1}
};
FaceBasis make_face_basis(int dim, int order, const cubature::CubatureRule& rule);

struct BoundaryForceSettings {
  double lambda = 1.0;  ///< fitting strength λ (dimensionless, Sec. 3.5)
  /// The sizing field (null: uniform). Forces are modulated by h^-(d+2) at each face sample, as the
  /// energy density is (Sec. 3.6), so that traction and energy stay in balance.
  const sizing::SizingField* sizing = nullptr;
  const FaceBasis* face = nullptr;                 ///< on the boundary faces
  const energy::ElementBasis* element = nullptr;   ///< on the elements: |τ| and ⟨‖J‖²⟩
};

/// The sizing weight h(x)^-(d+2) of the forces at x (1 when `sizing` is null: uniform).
double sizing_weight(int d, const double* x, const sizing::SizingField* sizing);

struct BoundaryForceStats {
  double mean_gap = 0.0;  ///< mean |Π(x) - x| over the face samples
  double max_gap = 0.0;
};

/// Adds to `force` (one d-vector per control point of `mesh`, at positions `x`) the traction
/// (1/2d)⟨‖J‖²⟩ n on every boundary face (Eq. 5 with the simplex average of Sec. 3.4), and the fitting
/// force λ |τ|^{1/d} (f_{τ→Ω} + f_{Ω→τ}) at the face's cubature samples (Eq. 14), with
/// f_{τ→Ω} = Π(x) - x and f_{Ω→τ} the normal part of (centroid of the domain samples whose nearest
/// face sample is x) - x (Eq. 15). Face integrals are weighted by the curved area element and reach
/// the face's control points through their Bernstein values. Boundary faces and their elements come
/// from `proxy` (element k of `mesh` is proxy simplex k).
void add_boundary_forces(const domain::Domain& domain, const mesh::BezierMesh& mesh, const std::vector<double>& x,
                         const mesh::RestrictedDelaunay& proxy, const std::vector<double>& domain_samples,
                         const BoundaryForceSettings& settings, std::vector<double>& force, BoundaryForceStats* stats);

/// The traction alone, for the equilibrium test (a simplex under its own traction).
void add_traction(const mesh::BezierMesh& mesh, const std::vector<double>& x, const mesh::RestrictedDelaunay& proxy,
                  const BoundaryForceSettings& settings, std::vector<double>& force);

}  // namespace codt::optimize
