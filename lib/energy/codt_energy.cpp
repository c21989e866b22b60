#include "energy/codt_energy.hpp"

#include <cmath>

#include "codt_point.h"

namespace codt::energy {
namespace {

// One loop for the value and the value + gradient, so the two can never disagree. D and N (control
// points per element) are compile-time constants for the common element types, so the point functions
// of codt_point.h are unrolled; N = 0 takes the count from the basis.
template <bool with_gradient, int D, int N>
double accumulate(const ElementBasis& basis, const double* ctrl, const sizing::SizingField* sizing, double* grad) {
  constexpr int d = D;
  const int n = N > 0 ? N : basis.nctrl;
  if constexpr (with_gradient)
    for (int a = 0; a < n * d; ++a) grad[a] = 0.0;
  double energy = 0.0;
  for (int q = 0; q < basis.npoints; ++q) {
    const double* g = &basis.grad[q * n * d];
    const double* b = &basis.value[q * n];
    double J[9], P[9], x[3], grad_h[3] = {0, 0, 0};
    double k = basis.weight[q];
    double h = 1.0;
    if (sizing) {
      codt_position(d, n, ctrl, b, x);
      h = sizing->value_and_gradient(x, grad_h);
      k *= codt_sizing_weight(d, h);  // h^{-(d+2)}, Eq. (20)
    }
    codt_jacobian(d, n, ctrl, g, J);
    const double e = codt_point_energy(d, J, k, with_gradient ? P : nullptr);
    energy += e;
    if constexpr (with_gradient) {
      codt_add_jacobian_gradient(d, n, g, P, grad);
      if (sizing) codt_add_sizing_gradient(d, n, b, -(d + 2) * e / h, grad_h, grad);  // Eq. (24)
    }
  }
  return energy;
}

// The specialization whose control-point count is among Ns, or the generic loop.
template <bool with_gradient, int D, int... Ns>
double dispatch_count(const ElementBasis& basis, const double* ctrl, const sizing::SizingField* sizing, double* grad) {
  double energy = 0.0;
  const bool specialized =
      ((basis.nctrl == Ns && (energy = accumulate<with_gradient, D, Ns>(basis, ctrl, sizing, grad), true)) || ...);
  return specialized ? energy : accumulate<with_gradient, D, 0>(basis, ctrl, sizing, grad);
}

// Orders 1-5: C(n+2, 2) control points per triangle, C(n+3, 3) per tetrahedron.
template <bool with_gradient>
double dispatch(const ElementBasis& basis, const double* ctrl, const sizing::SizingField* sizing, double* grad) {
  return basis.dim == 2 ? dispatch_count<with_gradient, 2, 3, 6, 10, 15, 21>(basis, ctrl, sizing, grad)
                        : dispatch_count<with_gradient, 3, 4, 10, 20, 35, 56>(basis, ctrl, sizing, grad);
}

}  // namespace

double codt_energy(const ElementBasis& basis, const double* ctrl, const sizing::SizingField* sizing) {
  return dispatch<false>(basis, ctrl, sizing, nullptr);
}

double codt_energy_gradient(const ElementBasis& basis, const double* ctrl, const sizing::SizingField* sizing,
                            double* grad) {
  return dispatch<true>(basis, ctrl, sizing, grad);
}

double odt_energy_closed_form(int dim, const double* v) {
  double volume = 0.0;
  if (dim == 2) {
    volume = 0.5 * std::abs((v[2] - v[0]) * (v[5] - v[1]) - (v[4] - v[0]) * (v[3] - v[1]));
  } else {
    double e[3][3];
    for (int k = 0; k < 3; ++k)
      for (int r = 0; r < 3; ++r) e[k][r] = v[(k + 1) * 3 + r] - v[r];
    volume = std::abs(e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                      e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0])) /
             6.0;
  }
  double edges = 0.0;
  for (int i = 0; i <= dim; ++i)
    for (int j = i + 1; j <= dim; ++j)
      for (int r = 0; r < dim; ++r) edges += (v[i * dim + r] - v[j * dim + r]) * (v[i * dim + r] - v[j * dim + r]);
  return volume * edges / ((dim + 1) * (dim + 2));  // Eq. (3)
}

}  // namespace codt::energy
