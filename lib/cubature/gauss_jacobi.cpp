#include "cubature/gauss_jacobi.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/verify.hpp"

namespace codt::cubature {

QuadratureRule1D gauss_jacobi(int m, int alpha) {
  CODT_VERIFY(m >= 1 && alpha >= 0, "Gauss-Jacobi needs m >= 1 and alpha >= 0");
  using Real = long double;
  // Monic Jacobi recurrence on [-1, 1] for the weight (1-t)^alpha (1+t)^beta, beta = 0.
  const Real a = alpha, b = 0;
  Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic> T = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>::Zero(m, m);
  for (int k = 0; k < m; ++k) {
    const Real s = 2 * k + a + b;
    T(k, k) = (k == 0) ? (b - a) / (a + b + 2) : (b * b - a * a) / (s * (s + 2));
    if (k + 1 < m) {
      const Real j = k + 1, t = 2 * j + a + b;
      const Real off = std::sqrt(4 * j * (j + a) * (j + b) * (j + a + b) / (t * t * (t + 1) * (t - 1)));
      T(k, k + 1) = T(k + 1, k) = off;
    }
  }
  Eigen::SelfAdjointEigenSolver<decltype(T)> solver(T);
  // ∫_{-1}^{1} (1-t)^alpha dt = 2^{alpha+1} / (alpha + 1); mapped to [0, 1] it is 1 / (alpha + 1).
  const Real mass = 1.0L / (alpha + 1);
  QuadratureRule1D rule;
  for (int k = 0; k < m; ++k) {
    const Real v0 = solver.eigenvectors()(0, k);
    rule.points.push_back(static_cast<double>((1 + solver.eigenvalues()(k)) / 2));
    rule.weights.push_back(static_cast<double>(mass * v0 * v0));
  }
  return rule;
}

}  // namespace codt::cubature
