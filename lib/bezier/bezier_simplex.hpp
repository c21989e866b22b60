#pragma once
// The geometric map of a Bézier simplex and its Jacobian (Feng et al. 2018, Sec. 3.1).
#include "bezier/multi_index.hpp"

namespace codt::bezier {

/// x = φ(u) = Σ_i c_i B_i^n(u) — Eq. (9). ctrl: set.size() points of `width` coordinates
/// (width = d for a d-simplex in R^d, 3 for a triangle in space); x: width values.
void bezier_map(const MultiIndexSet& set, const double* ctrl, int width, const double* u, double* x);

/// J = (Σ_i c_i 𝓑_i^n(u)) Ū — Eq. (10): the d×d Jacobian (row-major) of a d-simplex in R^d with
/// respect to the regular unit reference simplex.
void bezier_jacobian(const MultiIndexSet& set, const double* ctrl, const double* u, double* J);

/// ∇B_i^n = 𝓑_i^n(u) Ū for every i: set.size() rows of d entries (the factor of c_i in Eq. 10–11).
void bernstein_reference_gradients(const MultiIndexSet& set, const double* u, double* out);

}  // namespace codt::bezier
