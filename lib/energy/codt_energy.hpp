#pragma once
// E_CODT of one Bézier element and its gradient (Feng et al. 2018, Sec. 3.2, App. A).
#include "energy/element_basis.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::energy {

/// E_CODT = 1/(2(d+2)) ∫_τ̄ f(det J) ‖J‖² h^{-(d+2)} dx̄ — Eq. (12), (20), with f(t) = t for t ≥ 0 and
/// -100 t for t < 0 (Sec. 3.7), by cubature. ctrl: basis.nctrl points of basis.dim coordinates.
/// sizing: null for h ≡ 1.
double codt_energy(const ElementBasis& basis, const double* ctrl, const sizing::SizingField* sizing);

/// Same energy, and its gradient with respect to every control point written to grad
/// (basis.nctrl × basis.dim) — Eq. (13) for h ≡ 1, Eq. (24) with a sizing field.
double codt_energy_gradient(const ElementBasis& basis, const double* ctrl, const sizing::SizingField* sizing,
                            double* grad);

/// Classic ODT energy of a straight simplex (d+1 vertices of d coordinates):
/// |τ| / ((d+1)(d+2)) Σ_{i<j} ‖x_i - x_j‖² — Eq. (3), Chen and Holst 2011.
double odt_energy_closed_form(int dim, const double* vertices);

}  // namespace codt::energy
