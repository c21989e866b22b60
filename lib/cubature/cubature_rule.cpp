#include "cubature/cubature_rule.hpp"

#include <map>
#include <mutex>
#include <utility>

#include "core/verify.hpp"
#include "cubature/gauss_jacobi.hpp"
#include "cubature/symmetric_rules.hpp"

namespace codt::cubature {

CubatureRule collapsed_gauss_jacobi_rule(int dim, int degree) {
  CODT_VERIFY(dim >= 1 && dim <= 3, "cubature dimension must be 1, 2 or 3 (got " << dim << ")");
  CODT_VERIFY(degree >= 0, "cubature degree must be non-negative (got " << degree << ")");
  const int m = (degree + 2) / 2;  // ⌈(p+1)/2⌉
  std::vector<QuadratureRule1D> axes;
  for (int k = 1; k <= dim; ++k) axes.push_back(gauss_jacobi(m, dim - k));
  CubatureRule rule;
  rule.dim = dim;
  rule.degree = degree;
  rule.family = "collapsed Gauss-Jacobi";
  int total = 1;
  for (int k = 0; k < dim; ++k) total *= m;
  double sum = 0.0;
  for (int flat = 0; flat < total; ++flat) {
    double remaining = 1.0, weight = 1.0;
    std::vector<double> u(dim + 1);
    for (int k = 0, f = flat; k < dim; ++k, f /= m) {
      const int j = f % m;
      u[k + 1] = remaining * axes[k].points[j];
      remaining *= 1.0 - axes[k].points[j];
      weight *= axes[k].weights[j];
    }
    u[0] = remaining;
    rule.points.insert(rule.points.end(), u.begin(), u.end());
    rule.weights.push_back(weight);
    sum += weight;
  }
  for (double& w : rule.weights) w /= sum;
  return rule;
}

const CubatureRule& cubature_rule(int dim, int degree) {
  static std::mutex mutex;
  static std::map<std::pair<int, int>, CubatureRule> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find({dim, degree});
  if (it == cache.end()) {
    CubatureRule rule = collapsed_gauss_jacobi_rule(dim, degree);
    if (std::optional<CubatureRule> symmetric = symmetric_rule(dim, degree); symmetric && symmetric->size() < rule.size())
      rule = std::move(*symmetric);
    it = cache.emplace(std::make_pair(dim, degree), std::move(rule)).first;
  }
  return it->second;
}

}  // namespace codt::cubature
