// Bézier simplex math: multi-indices, Bernstein polynomials (Eq. 6–8), the map and its Jacobian
// (Eq. 9–10, App. B), degree elevation, Bézier <-> Lagrange, and det J with its sign certificate.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bezier/bernstein.hpp"
#include "bezier/bezier_simplex.hpp"
#include "bezier/degree_elevation.hpp"
#include "bezier/jacobian_determinant.hpp"
#include "bezier/lagrange.hpp"
#include "bezier/reference_simplex.hpp"
#include "test_meshes.hpp"

namespace codt::bezier {
namespace {

std::vector<double> random_barycentric(int dim, std::mt19937& rng) {
  std::exponential_distribution<double> e(1.0);  // uniform on the simplex after normalization
  std::vector<double> u(dim + 1);
  double s = 0.0;
  for (double& x : u) s += (x = e(rng));
  for (double& x : u) x /= s;
  return u;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m;
}

std::vector<double> map_at(const MultiIndexSet& set, const std::vector<double>& ctrl, int width, const std::vector<double>& u) {
  std::vector<double> x(width);
  bezier_map(set, ctrl.data(), width, u.data(), x.data());
  return x;
}

TEST(MultiIndex, EnumeratesEveryIndexOnceForOrdersUpToSix) {
  for (int d = 1; d <= 3; ++d)
    for (int n = 0; n <= 6; ++n) {
      const MultiIndexSet set(d, n);
      ASSERT_EQ(set.size(), simplex_point_count(d, n));
      for (int a = 0; a < set.size(); ++a) {
        int sum = 0;
        for (int k = 0; k <= d; ++k) sum += set[a][k];
        EXPECT_EQ(sum, n);
        EXPECT_EQ(set.index_of(set[a]), a);
      }
      for (int k = 0; k <= d; ++k) EXPECT_EQ(set[set.corner(k)][k], n);
    }
  EXPECT_EQ(simplex_point_count(3, 3), 20);
  EXPECT_EQ(simplex_point_count(2, 6), 28);
  EXPECT_EQ(MultiIndexSet(3, 2).index_of({1, 1, 1, 0}), -1);
}

TEST(ReferenceSimplex, RegularWithUnitEdgesAndBarycentricGradientOfAppendixB) {
  for (int d = 1; d <= 3; ++d) {
    const ReferenceSimplex& s = reference_simplex(d);
    for (int a = 0; a <= d; ++a)
      for (int b = a + 1; b <= d; ++b) {
        double l2 = 0.0;
        for (int r = 0; r < 3; ++r) l2 += std::pow(s.vertices[a][r] - s.vertices[b][r], 2);
        EXPECT_NEAR(l2, 1.0, 1e-15);
      }
    const double expected_volume[] = {1.0, std::sqrt(3.0) / 4, 1.0 / (6 * std::sqrt(2.0))};
    EXPECT_NEAR(s.volume, expected_volume[d - 1], 1e-15);
    // Ū (v̄_j - v̄_0) = e_j - e_0: Ū is the differential of u(x̄) (Eq. 25–27).
    for (int j = 1; j <= d; ++j)
      for (int k = 0; k <= d; ++k) {
        double du = 0.0;
        for (int r = 0; r < d; ++r) du += s.barycentric_gradient[k][r] * (s.vertices[j][r] - s.vertices[0][r]);
        EXPECT_NEAR(du, (k == j) - (k == 0), 1e-14) << "d=" << d << " j=" << j << " k=" << k;
      }
  }
}

TEST(Bernstein, PartitionOfUnityAndDerivativesOfEq7) {
  std::mt19937 rng(1);
  for (int d = 1; d <= 3; ++d)
    for (int n = 1; n <= 6; ++n) {
      const MultiIndexSet set(d, n);
      const std::vector<double> u = random_barycentric(d, rng);
      std::vector<double> b(set.size()), db(set.size() * (d + 1));
      bernstein_values(set, u.data(), b.data());
      bernstein_barycentric_derivatives(set, u.data(), db.data());
      double sum = 0.0;
      for (double x : b) sum += x;
      EXPECT_NEAR(sum, 1.0, 1e-14);
      const double h = 1e-6;
      for (int k = 0; k <= d; ++k) {  // partial derivatives of the homogeneous form in u_k
        std::vector<double> up = u, um = u, bp(set.size()), bm(set.size());
        up[k] += h;
        um[k] -= h;
        bernstein_values(set, up.data(), bp.data());
        bernstein_values(set, um.data(), bm.data());
        for (int a = 0; a < set.size(); ++a) EXPECT_NEAR(db[a * (d + 1) + k], (bp[a] - bm[a]) / (2 * h), 1e-7);
      }
    }
}

TEST(BezierMap, JacobianOfEq10MatchesFiniteDifferencesOfEq9) {
  std::mt19937 rng(2);
  for (int d = 2; d <= 3; ++d)
    for (int n = 1; n <= 6; ++n) {
      const MultiIndexSet set(d, n);
      const std::vector<double> ctrl = testing::random_curved_element(d, n, 0.2, rng);
      const std::vector<double> u = random_barycentric(d, rng);
      std::vector<double> J(d * d);
      bezier_jacobian(set, ctrl.data(), u.data(), J.data());
      const auto& U = reference_simplex(d).barycentric_gradient;
      const double h = 1e-6;
      for (int s = 0; s < d; ++s) {
        std::vector<double> up = u, um = u;
        for (int k = 0; k <= d; ++k) {
          up[k] += h * U[k][s];
          um[k] -= h * U[k][s];
        }
        const std::vector<double> xp = map_at(set, ctrl, d, up), xm = map_at(set, ctrl, d, um);
        for (int r = 0; r < d; ++r) EXPECT_NEAR(J[r * d + s], (xp[r] - xm[r]) / (2 * h), 1e-7);
      }
    }
}

TEST(BezierMap, InterpolatesCornersAndIsAffineAtOrderOne) {
  std::mt19937 rng(3);
  for (int d = 2; d <= 3; ++d) {
    const MultiIndexSet set(d, 1);
    const std::vector<double> v = testing::random_simplex(d, rng);
    const auto& ref = reference_simplex(d);
    std::vector<double> J(d * d);
    const std::vector<double> u = random_barycentric(d, rng);
    bezier_jacobian(set, v.data(), u.data(), J.data());
    for (int j = 1; j <= d; ++j)  // J (v̄_j - v̄_0) = x_j - x_0
      for (int r = 0; r < d; ++r) {
        double y = 0.0;
        for (int s = 0; s < d; ++s) y += J[r * d + s] * (ref.vertices[j][s] - ref.vertices[0][s]);
        EXPECT_NEAR(y, v[j * d + r] - v[r], 1e-14);
      }
    for (int k = 0; k <= d; ++k) {
      std::vector<double> corner(d + 1, 0.0);
      corner[k] = 1.0;
      const std::vector<double> x = map_at(set, v, d, corner);
      for (int r = 0; r < d; ++r) EXPECT_DOUBLE_EQ(x[r], v[k * d + r]);
    }
  }
}

TEST(DegreeElevation, ReproducesTheMapAtRandomPoints) {
  std::mt19937 rng(4);
  for (int d = 2; d <= 3; ++d)
    for (int n = 1; n <= 5; ++n)
      for (int steps = 1; steps <= 2; ++steps) {
        const MultiIndexSet from(d, n), to(d, n + steps);
        const std::vector<double> ctrl = testing::random_curved_element(d, n, 0.3, rng);
        const std::vector<double> elevated = elevate_degree(from, ctrl, d, steps);
        ASSERT_EQ(static_cast<int>(elevated.size()), to.size() * d);
        for (int t = 0; t < 20; ++t) {
          const std::vector<double> u = random_barycentric(d, rng);
          EXPECT_LE(max_abs_diff(map_at(from, ctrl, d, u), map_at(to, elevated, d, u)), 1e-12)
              << "d=" << d << " n=" << n << " +" << steps;
        }
      }
}

TEST(Lagrange, RoundTripsReproduceTheMap) {
  std::mt19937 rng(5);
  for (int d = 2; d <= 3; ++d)
    for (int n = 1; n <= 6; ++n) {
      const MultiIndexSet set(d, n);
      const std::vector<double> ctrl = testing::random_curved_element(d, n, 0.3, rng);
      const std::vector<double> nodes = bezier_to_lagrange(set, ctrl, d);
      const std::vector<double> lattice = lattice_nodes(set);
      for (int a = 0; a < set.size(); ++a) {  // Lagrange nodes are the map at the lattice
        const std::vector<double> u(lattice.begin() + a * (d + 1), lattice.begin() + (a + 1) * (d + 1));
        const std::vector<double> x = map_at(set, ctrl, d, u);
        for (int r = 0; r < d; ++r) EXPECT_NEAR(nodes[a * d + r], x[r], 1e-14);
      }
      const std::vector<double> back = lagrange_to_bezier(set, nodes, d);
      EXPECT_LE(max_abs_diff(back, ctrl), 1e-12) << "d=" << d << " n=" << n;
      for (int t = 0; t < 20; ++t) {
        const std::vector<double> u = random_barycentric(d, rng);
        EXPECT_LE(max_abs_diff(map_at(set, back, d, u), map_at(set, ctrl, d, u)), 1e-12);
      }
    }
}

TEST(JacobianDeterminant, BernsteinCoefficientsReproduceDetJAtRandomPoints) {
  std::mt19937 rng(6);
  for (int d = 2; d <= 3; ++d)
    for (int n = 1; n <= 6; ++n) {
      const MultiIndexSet set(d, n), det_set(d, d * (n - 1));
      const std::vector<double> ctrl = testing::random_curved_element(d, n, 0.4, rng);
      const std::vector<double> coeffs = jacobian_determinant_coefficients(set, ctrl.data());
      ASSERT_EQ(static_cast<int>(coeffs.size()), det_set.size());
      for (int t = 0; t < 20; ++t) {
        const std::vector<double> u = random_barycentric(d, rng);
        std::vector<double> J(d * d);
        bezier_jacobian(set, ctrl.data(), u.data(), J.data());
        const double det = d == 2 ? J[0] * J[3] - J[1] * J[2]
                                  : J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) +
                                        J[2] * (J[3] * J[7] - J[4] * J[6]);
        double value = 0.0;
        bezier_map(det_set, coeffs.data(), 1, u.data(), &value);
        EXPECT_NEAR(value, det, 1e-12 * (1.0 + std::abs(det))) << "d=" << d << " n=" << n;
      }
    }
}

TEST(JacobianDeterminant, CertifiesAValidCurvedElement) {
  for (int d = 2; d <= 3; ++d)
    for (int n = 1; n <= 5; ++n) {
      const MultiIndexSet set(d, n);
      std::mt19937 rng(7 + n);
      const std::vector<double> ctrl = testing::random_curved_element(d, n, 0.02, rng);
      EXPECT_EQ(classify_jacobian(set, ctrl.data()), JacobianSign::certified_valid) << "d=" << d << " n=" << n;
    }
}

TEST(JacobianDeterminant, FlagsAFoldedElement) {
  for (int d = 2; d <= 3; ++d)
    for (int n = 2; n <= 5; ++n) {
      // Unit right simplex; the control point next to vertex 1 on edge (0,1) pulled far past vertex 0,
      // which folds the element near vertex 0.
      const MultiIndexSet set(d, n);
      std::vector<double> ctrl;
      for (int a = 0; a < set.size(); ++a)
        for (int r = 0; r < d; ++r) ctrl.push_back(static_cast<double>(set[a][r + 1]) / n);
      MultiIndex i{};
      i[0] = 1;
      i[1] = n - 1;
      ctrl[set.index_of(i) * d + 0] = -3.0;
      EXPECT_EQ(classify_jacobian(set, ctrl.data()), JacobianSign::invalid) << "d=" << d << " n=" << n;
    }
}

TEST(JacobianDeterminant, SubdivisionResolvesWhatTheCoefficientsCannot) {
  // p(t) = (1-t)² - t(1-t) + t² = 3t² - 3t + 1 > 0 on [0, 1], with a negative middle coefficient.
  const MultiIndexSet segment(1, 2);
  const std::vector<double> positive = {1.0, -0.5, 1.0};
  EXPECT_EQ(classify_sign(segment, positive, 0), JacobianSign::uncertain);
  EXPECT_EQ(classify_sign(segment, positive, 4), JacobianSign::certified_valid);
  // 5t² - 5t + 1 is negative at t = 1/2.
  EXPECT_EQ(classify_sign(segment, {1.0, -1.5, 1.0}, 4), JacobianSign::invalid);
  // A double root (t - 1/2)² touches zero: never certified.
  EXPECT_NE(classify_sign(segment, {0.25, -0.25, 0.25}, 8), JacobianSign::certified_valid);
}

}  // namespace
}  // namespace codt::bezier
