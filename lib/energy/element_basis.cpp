#include "energy/element_basis.hpp"

#include "bezier/bernstein.hpp"
#include "bezier/bezier_simplex.hpp"
#include "bezier/reference_simplex.hpp"
#include "core/verify.hpp"

namespace codt::energy {

int codt_integrand_degree(int dim, int order) { return (dim + 2) * (order - 1); }

ElementBasis make_element_basis(int dim, int order, const cubature::CubatureRule& rule) {
  CODT_VERIFY(dim == 2 || dim == 3, "the CODT energy is defined for triangles and tetrahedra (got dimension " << dim << ")");
  CODT_VERIFY(order >= 1, "element order must be at least 1 (got " << order << ")");
  CODT_VERIFY(rule.dim == dim, "cubature rule of dimension " << rule.dim << " for " << dim << "-simplices");
  const bezier::MultiIndexSet set(dim, order);
  ElementBasis basis;
  basis.dim = dim;
  basis.order = order;
  basis.nctrl = set.size();
  basis.npoints = rule.size();
  basis.value.resize(basis.npoints * basis.nctrl);
  basis.grad.resize(basis.npoints * basis.nctrl * dim);
  const double factor = bezier::reference_simplex(dim).volume / (2.0 * (dim + 2));  // Eq. (12)
  for (int q = 0; q < basis.npoints; ++q) {
    const double* u = &rule.points[q * (dim + 1)];
    basis.weight.push_back(factor * rule.weights[q]);
    bezier::bernstein_values(set, u, &basis.value[q * basis.nctrl]);
    bezier::bernstein_reference_gradients(set, u, &basis.grad[q * basis.nctrl * dim]);
  }
  return basis;
}

ElementBasis make_element_basis(int dim, int order, int extra_degree) {
  return make_element_basis(dim, order, cubature::cubature_rule(dim, codt_integrand_degree(dim, order) + extra_degree));
}

}  // namespace codt::energy
