#pragma once
// Bernstein values and reference gradients pre-evaluated at the points of one cubature rule.
#include <vector>

#include "cubature/cubature_rule.hpp"

namespace codt::energy {

/// Polynomial degree of the CODT integrand det(J)‖J‖² on an order-n d-simplex: (d+2)(n-1) (Sec. 3.2).
int codt_integrand_degree(int dim, int order);

/// Everything the energy needs per cubature point, independent of the element: evaluated once per
/// (dimension, order, rule) and shared by all elements.
struct ElementBasis {
  int dim = 0;
  int order = 0;
  int nctrl = 0;    ///< control points per element, C(n+d, d)
  int npoints = 0;  ///< cubature points
  std::vector<double> weight;  ///< w_q |τ̄| / (2(d+2)): Eq. (12)'s factor and the cubature weight
  std::vector<double> value;   ///< B_i(u_q), npoints × nctrl (Eq. 6)
  std::vector<double> grad;    ///< 𝓑_i(u_q) Ū, npoints × nctrl × dim (Eq. 8, 11)
};

/// The basis of order-n d-simplices on the given rule.
ElementBasis make_element_basis(int dim, int order, const cubature::CubatureRule& rule);

/// The basis on the cheapest rule exact for the constant-sizing integrand, of degree (d+2)(n-1)
/// raised by `extra_degree` (for non-polynomial sizing fields).
ElementBasis make_element_basis(int dim, int order, int extra_degree = 0);

}  // namespace codt::energy
