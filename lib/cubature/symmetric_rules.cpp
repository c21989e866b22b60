#include "cubature/symmetric_rules.hpp"

#include <algorithm>
#include <iterator>
#include <vector>

#include "core/verify.hpp"

namespace codt::cubature {
namespace {

/// One symmetry orbit of a stored rule. Triangle types: 0 S3 (1/3,1/3,1/3), 1 S21 (a,a,1-2a),
/// 2 S111 (a,b,1-a-b). Tetrahedron types: 0 S4 (1/4,...), 1 S31 (a,a,a,1-3a), 2 S22 (a,a,1/2-a,1/2-a),
/// 3 S211 (a,a,b,1-2a-b), 4 S1111 (a,b,c,1-a-b-c). `weight` is that of each point of the orbit.
struct SymmetricOrbit {
  int type;
  double params[3];
  double weight;
};

struct StoredSymmetricRule {
  int dim;
  int degree;
  const SymmetricOrbit* orbits;
  size_t count;
};

#include "cubature/symmetric_rule_data.inc"

std::vector<double> orbit_base(int dim, const SymmetricOrbit& o) {
  const double a = o.params[0], b = o.params[1], c = o.params[2];
  if (dim == 2) {
    switch (o.type) {
      case 0: return {1.0 / 3, 1.0 / 3, 1.0 / 3};
      case 1: return {a, a, 1 - 2 * a};
      default: return {a, b, 1 - a - b};
    }
  }
  switch (o.type) {
    case 0: return {0.25, 0.25, 0.25, 0.25};
    case 1: return {a, a, a, 1 - 3 * a};
    case 2: return {a, a, 0.5 - a, 0.5 - a};
    case 3: return {a, a, b, 1 - 2 * a - b};
    default: return {a, b, c, 1 - a - b - c};
  }
}

int orbit_size(int dim, int type) {
  static const int triangle[] = {1, 3, 6}, tetrahedron[] = {1, 4, 6, 12, 24};
  return dim == 2 ? triangle[type] : tetrahedron[type];
}

int point_count(const StoredSymmetricRule& stored) {
  int n = 0;
  for (size_t k = 0; k < stored.count; ++k) n += orbit_size(stored.dim, stored.orbits[k].type);
  return n;
}

CubatureRule expand(const StoredSymmetricRule& stored) {
  CubatureRule rule;
  rule.dim = stored.dim;
  rule.degree = stored.degree;
  rule.family = "symmetric";
  for (size_t k = 0; k < stored.count; ++k) {
    const SymmetricOrbit& orbit = stored.orbits[k];
    std::vector<double> u = orbit_base(stored.dim, orbit);
    std::sort(u.begin(), u.end());
    int size = 0;
    do {  // the distinct permutations of the orbit's base point
      rule.points.insert(rule.points.end(), u.begin(), u.end());
      rule.weights.push_back(orbit.weight);
      ++size;
    } while (std::next_permutation(u.begin(), u.end()));
    CODT_VERIFY(size == orbit_size(stored.dim, orbit.type),
                "stored symmetric rule (dim " << stored.dim << ", degree " << stored.degree << ") has a degenerate orbit");
  }
  return rule;
}

}  // namespace

std::optional<CubatureRule> symmetric_rule(int dim, int degree) {
  const StoredSymmetricRule* best = nullptr;
  for (const StoredSymmetricRule& stored : kSymmetricRules)
    if (stored.dim == dim && stored.degree >= degree && (!best || point_count(stored) < point_count(*best)))
      best = &stored;
  if (!best) return std::nullopt;
  return expand(*best);
}

}  // namespace codt::cubature
