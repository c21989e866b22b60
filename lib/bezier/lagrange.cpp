#include "bezier/lagrange.hpp"

#include <Eigen/Dense>
#include <map>
#include <mutex>
#include <utility>

#include "bezier/bernstein.hpp"
#include "core/verify.hpp"

namespace codt::bezier {
namespace {

// V_ji = B_i^n(j/n) and its inverse, per (dim, order).
struct LatticeMatrices {
  Eigen::MatrixXd vandermonde;
  Eigen::MatrixXd inverse;
};

const LatticeMatrices& lattice_matrices(const MultiIndexSet& set) {
  static std::mutex mutex;
  static std::map<std::pair<int, int>, LatticeMatrices> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto [it, inserted] = cache.try_emplace({set.dim(), set.order()});
  if (inserted) {
    const int n = set.size();
    const std::vector<double> nodes = lattice_nodes(set);
    Eigen::MatrixXd V(n, n);
    std::vector<double> row(n);
    for (int j = 0; j < n; ++j) {
      bernstein_values(set, &nodes[j * (set.dim() + 1)], row.data());
      for (int i = 0; i < n; ++i) V(j, i) = row[i];
    }
    it->second.vandermonde = V;
    it->second.inverse = V.fullPivLu().inverse();
  }
  return it->second;
}

std::vector<double> apply(const Eigen::MatrixXd& M, const std::vector<double>& in, int width) {
  const int n = static_cast<int>(M.rows());
  CODT_VERIFY(static_cast<int>(in.size()) == n * width,
              "expected " << n * width << " coordinates (" << n << " nodes), got " << in.size());
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> X(in.data(), n,
                                                                                                    width);
  std::vector<double> out(in.size());
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Y(out.data(), n, width);
  Y = M * X;
  return out;
}

}  // namespace

std::vector<double> lattice_nodes(const MultiIndexSet& set) {
  const int d = set.dim();
  std::vector<double> nodes(set.size() * (d + 1));
  for (int a = 0; a < set.size(); ++a)
    for (int k = 0; k <= d; ++k)
      nodes[a * (d + 1) + k] = set.order() == 0 ? 1.0 / (d + 1) : static_cast<double>(set[a][k]) / set.order();
  return nodes;
}

std::vector<double> bezier_to_lagrange(const MultiIndexSet& set, const std::vector<double>& ctrl, int width) {
  return apply(lattice_matrices(set).vandermonde, ctrl, width);
}

std::vector<double> lagrange_to_bezier(const MultiIndexSet& set, const std::vector<double>& nodes, int width) {
  return apply(lattice_matrices(set).inverse, nodes, width);
}

}  // namespace codt::bezier
