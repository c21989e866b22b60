#pragma once
// Bernstein polynomials over a simplex in barycentric coordinates (Feng et al. 2018, Sec. 3.1).
#include "bezier/multi_index.hpp"

namespace codt::bezier {

/// B_i^n(u) = n! / (i_0! ... i_d!) · Π_k u_k^{i_k} for every i of the set — Eq. (6).
/// u: d+1 barycentric coordinates; out: set.size() values, in set order.
void bernstein_values(const MultiIndexSet& set, const double* u, double* out);

/// 𝓑_i^n(u) = n · [B_{i-e_0}^{n-1}(u), ..., B_{i-e_d}^{n-1}(u)] for every i — Eq. (7–8).
/// out: set.size() rows of d+1 partial derivatives with respect to u_0..u_d.
void bernstein_barycentric_derivatives(const MultiIndexSet& set, const double* u, double* out);

}  // namespace codt::bezier
