#include "optimize/lbfgs.hpp"

#include <cstddef>
#include <numeric>

namespace codt::optimize {
namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) { return std::inner_product(a.begin(), a.end(), b.begin(), 0.0); }

}  // namespace

std::vector<double> Lbfgs::direction(const std::vector<double>& g) const {
  std::vector<double> q = g;
  std::vector<double> alpha(pairs_.size());
  for (std::size_t k = pairs_.size(); k-- > 0;) {
    alpha[k] = pairs_[k].rho * dot(pairs_[k].s, q);
    for (std::size_t i = 0; i < q.size(); ++i) q[i] -= alpha[k] * pairs_[k].y[i];
  }
  if (!pairs_.empty()) {
    const Pair& last = pairs_.back();
    const double gamma = dot(last.s, last.y) / dot(last.y, last.y);
    for (double& v : q) v *= gamma;
  }
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const double beta = pairs_[k].rho * dot(pairs_[k].y, q);
    for (std::size_t i = 0; i < q.size(); ++i) q[i] += (alpha[k] - beta) * pairs_[k].s[i];
  }
  for (double& v : q) v = -v;
  return q;
}

std::vector<double> Lbfgs::descent_direction(const std::vector<double>& g) {
  std::vector<double> d = direction(g);
  if (dot(d, g) < 0) return d;
  reset();
  for (std::size_t i = 0; i < g.size(); ++i) d[i] = -g[i];
  return d;
}

void Lbfgs::update(const std::vector<double>& s, const std::vector<double>& y) {
  const double sy = dot(s, y);
  if (!(sy > 1e-300)) return;
  pairs_.push_back({s, y, 1.0 / sy});
  if (static_cast<int>(pairs_.size()) > history_) pairs_.pop_front();
}

}  // namespace codt::optimize
