#pragma once
// Positive, interior cubature rules on the segment, triangle and tetrahedron.
#include <string>
#include <vector>

namespace codt::cubature {

struct CubatureRule {
  int dim = 0;     ///< 1 segment, 2 triangle, 3 tetrahedron
  int degree = 0;  ///< exact for every polynomial of total degree ≤ degree
  std::string family;
  std::vector<double> points;   ///< barycentric coordinates, dim + 1 per point, all > 0
  std::vector<double> weights;  ///< all > 0, summing to 1: ∫_τ g ≈ |τ| Σ_j w_j g(u_j) (Sec. 3.1)
  int size() const { return static_cast<int>(weights.size()); }
};

/// Collapsed (Duffy / Stroud conical product) Gauss–Jacobi rule: ⌈(p+1)/2⌉^d points, exact to degree p.
/// Coordinate k (1..d) uses the weight (1-x_k)^{d-k}; u_k = x_k Π_{l<k} (1-x_l).
CubatureRule collapsed_gauss_jacobi_rule(int dim, int degree);

/// The rule with the fewest points exact to at least `degree`: a generated symmetric rule where
/// one exists (cubature/symmetric_rules.cpp), the collapsed Gauss–Jacobi rule otherwise. Built once,
/// kept for the life of the process; safe to call from several threads.
const CubatureRule& cubature_rule(int dim, int degree);

}  // namespace codt::cubature
