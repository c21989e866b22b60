#include "optimize/interior_relaxation.hpp"

#include <numeric>

#include "optimize/lbfgs.hpp"

namespace codt::optimize {

int relax_interior(energy::MeshEnergy& energy, std::vector<double>& x, const std::vector<char>& fixed, const sizing::SizingField* sizing,
                   int threads, int iterations) {
  const int d = energy.basis().dim;
  auto gradient = [&](const std::vector<double>& p, std::vector<double>& g) {
    const double e = energy.energy_gradient(p, sizing, threads, g);
    for (size_t v = 0; v < fixed.size(); ++v)
      if (fixed[v])
        for (int r = 0; r < d; ++r) g[v * d + r] = 0.0;
    return e;
  };
  Lbfgs lbfgs(5);
  std::vector<double> g, g_new, trial(x.size()), s(x.size()), y(x.size());
  double e = gradient(x, g);
  int steps = 0;
  for (; steps < iterations; ++steps) {
    const std::vector<double> dir = lbfgs.descent_direction(g);
    const double slope = std::inner_product(g.begin(), g.end(), dir.begin(), 0.0);
    if (slope == 0.0) break;
    bool accepted = false;
    double alpha = 1.0;
    for (int halving = 0; halving < 20 && !accepted; ++halving, alpha *= 0.5) {
      for (size_t k = 0; k < x.size(); ++k) trial[k] = x[k] + alpha * dir[k];
      accepted = energy.energy(trial, sizing, threads) <= e + 1e-4 * alpha * slope;  // Armijo
    }
    if (!accepted) break;
    const double e_new = gradient(trial, g_new);
    for (size_t k = 0; k < x.size(); ++k) s[k] = trial[k] - x[k], y[k] = g_new[k] - g[k];
    lbfgs.update(s, y);
    x.swap(trial);
    g.swap(g_new);
    e = e_new;
  }
  return steps;
}

}  // namespace codt::optimize
