#include "bezier/bernstein.hpp"

#include <vector>

namespace codt::bezier {
namespace {

// powers[k * (n + 1) + j] = u_k^j, j = 0..n.
std::vector<double> barycentric_powers(int dim, int order, const double* u) {
  std::vector<double> powers((dim + 1) * (order + 1));
  for (int k = 0; k <= dim; ++k) {
    double p = 1.0;
    for (int j = 0; j <= order; ++j) {
      powers[k * (order + 1) + j] = p;
      p *= u[k];
    }
  }
  return powers;
}

}  // namespace

void bernstein_values(const MultiIndexSet& set, const double* u, double* out) {
  const int dim = set.dim();
  const int order = set.order();
  const std::vector<double> powers = barycentric_powers(dim, order, u);
  for (int a = 0; a < set.size(); ++a) {
    double value = set.multinomials()[a];  // Eq. (6)
    for (int k = 0; k <= dim; ++k) value *= powers[k * (order + 1) + set[a][k]];
    out[a] = value;
  }
}

void bernstein_barycentric_derivatives(const MultiIndexSet& set, const double* u, double* out) {
  const int dim = set.dim();
  const int order = set.order();
  for (int a = 0; a < set.size() * (dim + 1); ++a) out[a] = 0.0;
  if (order == 0) return;
  const MultiIndexSet lower(dim, order - 1);
  std::vector<double> lower_values(lower.size());
  bernstein_values(lower, u, lower_values.data());
  for (int a = 0; a < set.size(); ++a) {
    for (int k = 0; k <= dim; ++k) {
      MultiIndex j = set[a];
      --j[k];
      const int b = lower.index_of(j);
      if (b >= 0) out[a * (dim + 1) + k] = order * lower_values[b];  // Eq. (7)
    }
  }
}

}  // namespace codt::bezier
