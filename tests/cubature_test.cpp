// Cubature rules: exact on every monomial up to their degree, positive weights, interior points.
#include <gtest/gtest.h>

#include <cmath>

#include "bezier/multi_index.hpp"
#include "cubature/cubature_rule.hpp"

namespace codt::cubature {
namespace {

double factorial(int k) { return k <= 1 ? 1.0 : k * factorial(k - 1); }

// Mean of u_0^a_0 ... u_d^a_d over a d-simplex: d! Π a_k! / (d + |a|)! (Dirichlet integral).
double monomial_mean(int dim, const bezier::MultiIndex& a, int total) {
  double num = factorial(dim);
  for (int k = 0; k <= dim; ++k) num *= factorial(a[k]);
  return num / factorial(dim + total);
}

// Largest relative error over every monomial u^a with |a| ≤ degree.
double worst_monomial_error(const CubatureRule& rule, int degree) {
  double worst = 0.0;
  for (int total = 0; total <= degree; ++total) {
    const bezier::MultiIndexSet monomials(rule.dim, total);
    for (const bezier::MultiIndex& a : monomials.indices()) {
      double q = 0.0;
      for (int p = 0; p < rule.size(); ++p) {
        double v = rule.weights[p];
        for (int k = 0; k <= rule.dim; ++k) v *= std::pow(rule.points[p * (rule.dim + 1) + k], a[k]);
        q += v;
      }
      const double exact = monomial_mean(rule.dim, a, total);
      worst = std::max(worst, std::abs(q - exact) / exact);
    }
  }
  return worst;
}

void expect_positive_interior(const CubatureRule& rule) {
  double sum = 0.0;
  for (int p = 0; p < rule.size(); ++p) {
    EXPECT_GT(rule.weights[p], 0.0) << rule.family << " d=" << rule.dim << " p=" << rule.degree;
    sum += rule.weights[p];
    double bsum = 0.0;
    for (int k = 0; k <= rule.dim; ++k) {
      EXPECT_GT(rule.points[p * (rule.dim + 1) + k], 0.0) << rule.family << " d=" << rule.dim << " p=" << rule.degree;
      bsum += rule.points[p * (rule.dim + 1) + k];
    }
    EXPECT_NEAR(bsum, 1.0, 1e-15);
  }
  EXPECT_NEAR(sum, 1.0, 1e-14);
}

int max_degree(int dim) { return dim == 3 ? 20 : 20; }

TEST(Cubature, CollapsedGaussJacobiExactOnEveryMonomialUpToItsDegree) {
  for (int d = 1; d <= 3; ++d)
    for (int p = 0; p <= max_degree(d); ++p) {
      const CubatureRule rule = collapsed_gauss_jacobi_rule(d, p);
      EXPECT_EQ(rule.size(), static_cast<int>(std::pow((p + 2) / 2, d)));
      expect_positive_interior(rule);
      EXPECT_LE(worst_monomial_error(rule, p), 1e-13) << "d=" << d << " degree " << p;
    }
}

TEST(Cubature, SelectedRulesExactPositiveInteriorAndNoLargerThanProductRules) {
  for (int d = 1; d <= 3; ++d)
    for (int p = 0; p <= max_degree(d); ++p) {
      const CubatureRule& rule = cubature_rule(d, p);
      EXPECT_EQ(rule.dim, d);
      EXPECT_GE(rule.degree, p);
      EXPECT_LE(rule.size(), collapsed_gauss_jacobi_rule(d, p).size());
      expect_positive_interior(rule);
      EXPECT_LE(worst_monomial_error(rule, rule.degree), 1e-13) << rule.family << " d=" << d << " degree " << p;
    }
}

TEST(Cubature, SelectedRulesAreNotExactBeyondTheirDegreeByAccident) {
  // A sanity check on the test itself: a degree-p rule must miss some monomial of degree p + 1
  // (u_0^{p+1} or similar), or the exactness test above would be too weak to fail.
  for (int d = 1; d <= 3; ++d) {
    const CubatureRule& rule = cubature_rule(d, 4);
    EXPECT_GT(worst_monomial_error(rule, rule.degree + 2), 1e-10) << "d=" << d;
  }
}

}  // namespace
}  // namespace codt::cubature
