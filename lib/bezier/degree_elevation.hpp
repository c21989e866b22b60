#pragma once
// Exact degree elevation of Bernstein–Bézier coefficients on a simplex.
#include <vector>

#include "bezier/multi_index.hpp"

namespace codt::bezier {

/// Coefficients of the same polynomial at order n + steps: one elevation step is
/// c'_j = Σ_k (j_k / (n+1)) c_{j-e_k} (Farin, "Triangular Bernstein–Bézier patches", 1986).
/// coeffs: from.size() entries of `width` doubles (width = 3 for points in R^3, 1 for scalars).
std::vector<double> elevate_degree(const MultiIndexSet& from, const std::vector<double>& coeffs, int width,
                                   int steps = 1);

}  // namespace codt::bezier
