// E_CODT of one element (Eq. 12) and its gradient (Eq. 13, 24), with sizing and the negative-det
// penalty (Sec. 3.7).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bezier/degree_elevation.hpp"
#include "codt_point.h"
#include "energy/codt_energy.hpp"
#include "test_meshes.hpp"

namespace codt::energy {
namespace {

using testing::random_curved_element;

std::vector<double> rotate_and_translate(int d, const std::vector<double>& ctrl, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(0.0, 2 * M_PI), shift(-5, 5);
  double R[9];
  if (d == 2) {
    const double t = angle(rng);
    R[0] = std::cos(t), R[1] = -std::sin(t), R[2] = std::sin(t), R[3] = std::cos(t);
  } else {  // rotation from a random unit quaternion
    std::normal_distribution<double> g;
    double q[4], n = 0;
    for (double& x : q) n += (x = g(rng)) * x;
    for (double& x : q) x /= std::sqrt(n);
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double M[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                         2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                         2 * (x * z - y * w),     2 * (y * z + x * w), 1 - 2 * (x * x + y * y)};
    std::copy(M, M + 9, R);
  }
  double t[3] = {shift(rng), shift(rng), shift(rng)};
  std::vector<double> out(ctrl.size());
  for (size_t p = 0; p < ctrl.size() / d; ++p)
    for (int r = 0; r < d; ++r) {
      double y = t[r];
      for (int s = 0; s < d; ++s) y += R[r * d + s] * ctrl[p * d + s];
      out[p * d + r] = y;
    }
  return out;
}

// Smallest and largest det J over the basis's own cubature points.
std::pair<double, double> det_range_at_cubature(const ElementBasis& basis, const std::vector<double>& ctrl) {
  double lo = INFINITY, hi = -INFINITY;
  for (int q = 0; q < basis.npoints; ++q) {
    double J[9];
    codt_jacobian(basis.dim, basis.nctrl, ctrl.data(), &basis.grad[q * basis.nctrl * basis.dim], J);
    lo = std::min(lo, codt_det(basis.dim, J));
    hi = std::max(hi, codt_det(basis.dim, J));
  }
  return {lo, hi};
}

TEST(CodtEnergy, OrderOneEqualsTheClosedFormOfEq3) {
  std::mt19937 rng(11);
  for (int d = 2; d <= 3; ++d) {
    const ElementBasis basis = make_element_basis(d, 1);
    for (int t = 0; t < 100; ++t) {
      const std::vector<double> v = testing::random_simplex(d, rng);
      const double e3 = odt_energy_closed_form(d, v.data());
      EXPECT_NEAR(codt_energy(basis, v.data(), nullptr), e3, 1e-12 * e3);
    }
  }
}

TEST(CodtEnergy, StraightElementsOfAnyOrderEqualTheClosedFormOfEq3) {
  std::mt19937 rng(12);
  for (int d = 2; d <= 3; ++d)
    for (int n = 2; n <= 4; ++n) {
      const ElementBasis basis = make_element_basis(d, n);
      const std::vector<double> v = testing::random_simplex(d, rng);
      const std::vector<double> ctrl = bezier::elevate_degree(bezier::MultiIndexSet(d, 1), v, d, n - 1);
      const double e3 = odt_energy_closed_form(d, v.data());
      EXPECT_NEAR(codt_energy(basis, ctrl.data(), nullptr), e3, 1e-12 * e3) << "d=" << d << " n=" << n;
    }
}

TEST(CodtEnergy, InvariantUnderRigidMotions) {
  std::mt19937 rng(13);
  for (int d = 2; d <= 3; ++d)
    for (int n = 1; n <= 4; ++n) {
      const ElementBasis basis = make_element_basis(d, n);
      const std::vector<double> ctrl = random_curved_element(d, n, 0.1, rng);
      const double e = codt_energy(basis, ctrl.data(), nullptr);
      const std::vector<double> moved = rotate_and_translate(d, ctrl, rng);
      EXPECT_NEAR(codt_energy(basis, moved.data(), nullptr), e, 1e-12 * std::abs(e)) << "d=" << d << " n=" << n;
    }
}

TEST(CodtEnergy, ScalesAsTheDPlus2PowerOfLength) {
  std::mt19937 rng(14);
  for (int d = 2; d <= 3; ++d)
    for (int n = 1; n <= 4; ++n) {
      const ElementBasis basis = make_element_basis(d, n);
      const std::vector<double> ctrl = random_curved_element(d, n, 0.1, rng);
      const double e = codt_energy(basis, ctrl.data(), nullptr);
      for (double s : {0.37, 2.5, 1e3}) {
        std::vector<double> scaled = ctrl;
        for (double& x : scaled) x *= s;
        const double expected = std::pow(s, d + 2) * e;
        EXPECT_NEAR(codt_energy(basis, scaled.data(), nullptr), expected, 1e-12 * std::abs(expected));
      }
    }
}

TEST(CodtEnergy, NegativeDeterminantIsPenalizedHundredfold) {
  std::mt19937 rng(15);
  for (int d = 2; d <= 3; ++d) {
    const ElementBasis basis = make_element_basis(d, 1);
    std::vector<double> v = testing::random_simplex(d, rng);
    const double e = codt_energy(basis, v.data(), nullptr);
    for (int r = 0; r < d; ++r) std::swap(v[d + r], v[2 * d + r]);  // inverted: det J < 0
    EXPECT_NEAR(codt_energy(basis, v.data(), nullptr), 100.0 * e, 1e-12 * 100.0 * e);
  }
}

TEST(CodtEnergy, SizingFieldDividesByHToTheDPlus2) {
  // A constant h scales the energy by h^{-(d+2)} (Eq. 20).
  struct Constant : sizing::SizingField {
    double value_and_gradient(const double*, double* g) const override {
      g[0] = g[1] = g[2] = 0.0;
      return 0.5;
    }
  } half;
  std::mt19937 rng(16);
  for (int d = 2; d <= 3; ++d) {
    const ElementBasis basis = make_element_basis(d, 3);
    const std::vector<double> ctrl = random_curved_element(d, 3, 0.1, rng);
    const double e = codt_energy(basis, ctrl.data(), nullptr);
    EXPECT_NEAR(codt_energy(basis, ctrl.data(), &half), std::pow(2.0, d + 2) * e, 1e-12 * std::pow(2.0, d + 2) * e);
  }
}

// Central differences of the energy against the analytic gradient, relative to ‖gradient‖.
void expect_gradient_matches_fd(const ElementBasis& basis, const std::vector<double>& ctrl,
                                const sizing::SizingField* sizing, const std::string& what) {
  std::vector<double> grad(ctrl.size());
  codt_energy_gradient(basis, ctrl.data(), sizing, grad.data());
  std::vector<double> fd(ctrl.size());
  const double h = 1e-6;
  for (size_t k = 0; k < ctrl.size(); ++k) {
    std::vector<double> p = ctrl, m = ctrl;
    p[k] += h;
    m[k] -= h;
    fd[k] = (codt_energy(basis, p.data(), sizing) - codt_energy(basis, m.data(), sizing)) / (2 * h);
  }
  double diff = 0.0, norm = 0.0;
  for (size_t k = 0; k < ctrl.size(); ++k) {
    diff += (grad[k] - fd[k]) * (grad[k] - fd[k]);
    norm += grad[k] * grad[k];
  }
  EXPECT_LE(std::sqrt(diff / norm), 1e-6) << what;
}

TEST(CodtEnergyGradient, MatchesCentralFiniteDifferences) {
  std::mt19937 rng(17);
  for (int d = 2; d <= 3; ++d) {
    const testing::WavySizing wavy(d);
    for (int n = 1; n <= 4; ++n) {
      const ElementBasis uniform_basis = make_element_basis(d, n);
      const ElementBasis graded_basis = make_element_basis(d, n, 4);
      for (int t = 0; t < 3; ++t) {
        const std::vector<double> ctrl = random_curved_element(d, n, 0.15, rng);
        const std::string what = "d=" + std::to_string(d) + " n=" + std::to_string(n);
        expect_gradient_matches_fd(uniform_basis, ctrl, nullptr, what + " uniform");
        expect_gradient_matches_fd(graded_basis, ctrl, &wavy, what + " graded");
      }
    }
  }
}

TEST(CodtEnergyGradient, MatchesFiniteDifferencesWhereDetJIsLocallyNegative) {
  std::mt19937 rng(18);
  for (int d = 2; d <= 3; ++d) {
    const testing::WavySizing wavy(d);
    for (int n = 2; n <= 4; ++n) {
      const ElementBasis uniform_basis = make_element_basis(d, n);
      const ElementBasis graded_basis = make_element_basis(d, n, 4);
      std::vector<double> ctrl;
      for (;;) {  // strongly curved until det J < 0 at some cubature points and > 0 at others
        ctrl = random_curved_element(d, n, 0.9, rng);
        const auto [lo, hi] = det_range_at_cubature(uniform_basis, ctrl);
        if (lo < -1e-2 && hi > 1e-2) break;
      }
      const std::string what = "folded d=" + std::to_string(d) + " n=" + std::to_string(n);
      expect_gradient_matches_fd(uniform_basis, ctrl, nullptr, what + " uniform");
      expect_gradient_matches_fd(graded_basis, ctrl, &wavy, what + " graded");
    }
  }
}

}  // namespace
}  // namespace codt::energy
