#include "bezier/bezier_simplex.hpp"

#include <vector>

#include "bezier/bernstein.hpp"
#include "bezier/reference_simplex.hpp"

namespace codt::bezier {

void bezier_map(const MultiIndexSet& set, const double* ctrl, int width, const double* u, double* x) {
  std::vector<double> values(set.size());
  bernstein_values(set, u, values.data());
  for (int r = 0; r < width; ++r) x[r] = 0.0;
  for (int a = 0; a < set.size(); ++a)
    for (int r = 0; r < width; ++r) x[r] += values[a] * ctrl[a * width + r];  // Eq. (9)
}

void bernstein_reference_gradients(const MultiIndexSet& set, const double* u, double* out) {
  const int d = set.dim();
  const auto& U = reference_simplex(d).barycentric_gradient;
  std::vector<double> db(set.size() * (d + 1));
  bernstein_barycentric_derivatives(set, u, db.data());
  for (int a = 0; a < set.size(); ++a)
    for (int s = 0; s < d; ++s) {
      double g = 0.0;
      for (int k = 0; k <= d; ++k) g += db[a * (d + 1) + k] * U[k][s];  // 𝓑_i Ū, Eq. (11)
      out[a * d + s] = g;
    }
}

void bezier_jacobian(const MultiIndexSet& set, const double* ctrl, const double* u, double* J) {
  const int d = set.dim();
  std::vector<double> g(set.size() * d);
  bernstein_reference_gradients(set, u, g.data());
  for (int e = 0; e < d * d; ++e) J[e] = 0.0;
  for (int a = 0; a < set.size(); ++a)
    for (int r = 0; r < d; ++r)
      for (int s = 0; s < d; ++s) J[r * d + s] += ctrl[a * d + r] * g[a * d + s];  // Eq. (10)
}

}  // namespace codt::bezier
