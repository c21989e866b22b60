#pragma once
// Gauss–Jacobi quadrature on [0, 1], the building block of collapsed simplex rules.
#include <vector>

namespace codt::cubature {

struct QuadratureRule1D {
  std::vector<double> points;   ///< in (0, 1)
  std::vector<double> weights;  ///< positive; they sum to ∫_0^1 (1-x)^alpha dx = 1 / (alpha + 1)
};

/// The m-point Gauss rule for ∫_0^1 (1-x)^alpha f(x) dx, exact for deg f ≤ 2m - 1. Built by
/// Golub–Welsch (eigen-decomposition of the Jacobi matrix) in long double.
QuadratureRule1D gauss_jacobi(int m, int alpha);

}  // namespace codt::cubature
