#pragma once
// Bernstein coefficients of det J and certified sign classification (Johnen, Remacle, Geuzaine,
// "Geometrical validity of curvilinear finite elements", J. Comput. Phys. 2013).
#include <vector>

#include "bezier/multi_index.hpp"

namespace codt::bezier {

/// det J of an order-n d-simplex (d = 2, 3) is a polynomial of degree d(n-1) in u. Returns its
/// Bernstein coefficients, in MultiIndexSet(d, d(n-1)) order, with J as in Eq. (10). Exact: each
/// column of J is a degree-(n-1) Bernstein polynomial and det J their product, formed with
/// B_α^a B_β^b = (Π_k C(α_k+β_k, α_k) / C(a+b, a)) B_{α+β}^{a+b}.
std::vector<double> jacobian_determinant_coefficients(const MultiIndexSet& set, const double* ctrl);

/// Product of two scalar Bernstein polynomials of orders a and b: coefficients at order a + b.
std::vector<double> bernstein_product(const MultiIndexSet& a_set, const double* a, const MultiIndexSet& b_set,
                                      const double* b);

enum class JacobianSign {
  certified_valid,  ///< det J > 0 everywhere: every Bernstein coefficient of some subdivision is > 0
  invalid,          ///< det J < 0 somewhere: an exact value (a corner coefficient or a sample) is < 0
  uncertain,        ///< neither could be decided before the subdivision depth limit
};

/// Sign of a Bernstein polynomial over its simplex: if every coefficient is > 0 it is certified
/// positive; if a value at a sub-simplex corner or centroid is ≤ 0 it is not valid; otherwise the
/// simplex is bisected along its longest edge (de Casteljau at t = 1/2) and both halves are checked,
/// up to max_depth bisections. A zero value counts as invalid (a singular map).
JacobianSign classify_sign(const MultiIndexSet& set, const std::vector<double>& coeffs, int max_depth = 12);

/// classify_sign(jacobian_determinant_coefficients(set, ctrl)).
JacobianSign classify_jacobian(const MultiIndexSet& set, const double* ctrl, int max_depth = 12);

}  // namespace codt::bezier
