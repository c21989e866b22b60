#include "bezier/degree_elevation.hpp"

#include "core/verify.hpp"

namespace codt::bezier {
namespace {

std::vector<double> elevate_once(const MultiIndexSet& from, const std::vector<double>& coeffs, int width) {
  const int d = from.dim();
  const int n = from.order();
  const MultiIndexSet to(d, n + 1);
  std::vector<double> out(to.size() * width, 0.0);
  for (int a = 0; a < to.size(); ++a) {
    for (int k = 0; k <= d; ++k) {
      MultiIndex j = to[a];
      if (j[k] == 0) continue;
      const double factor = static_cast<double>(j[k]) / (n + 1);
      --j[k];
      const int b = from.index_of(j);
      for (int r = 0; r < width; ++r) out[a * width + r] += factor * coeffs[b * width + r];
    }
  }
  return out;
}

}  // namespace

std::vector<double> elevate_degree(const MultiIndexSet& from, const std::vector<double>& coeffs, int width,
                                   int steps) {
  CODT_VERIFY(static_cast<int>(coeffs.size()) == from.size() * width,
              "degree elevation needs " << from.size() * width << " coefficients, got " << coeffs.size());
  std::vector<double> current = coeffs;
  for (int s = 0; s < steps; ++s) current = elevate_once(MultiIndexSet(from.dim(), from.order() + s), current, width);
  return current;
}

}  // namespace codt::bezier
