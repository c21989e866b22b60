// Sizing fields: lfs against closed forms, the K-Lipschitz property, gradients against finite differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/verify.hpp"
#include "domain/open_domain.hpp"
#include "sizing/grid_sizing.hpp"
#include "sizing/lfs.hpp"
#include "sizing/sizing_fields.hpp"

namespace codt::sizing {
namespace {

std::unique_ptr<domain::Domain> implicit(const std::string& expression, const std::vector<double>& box) {
  return domain::open_domain({"", expression, box, 0});
}

TEST(LocalFeatureSize, SphereOfRadiusRHasLfsR) {
  for (double r : {0.5, 1.0}) {
    const double b = 1.5 * r;
    const auto sphere = implicit("x^2+y^2+z^2-" + std::to_string(r * r), {-b, -b, -b, b, b, b});
    const FeatureSizeSamples lfs = estimate_local_feature_size(*sphere, 500, 1, true);
    EXPECT_GE(lfs.min(), 0.9 * r);
    EXPECT_LE(lfs.max(), 1.1 * r);
  }
}

TEST(LocalFeatureSize, TorusHasLfsOfItsTubeRadius) {
  const double tube = 0.35;  // R = 1: the core circle (distance r) is nearer than the axis (R - r)
  const auto torus = implicit("(sqrt(x^2+y^2)-1)^2+z^2-0.35^2", {-2, -2, -1, 2, 2, 1});
  const FeatureSizeSamples lfs = estimate_local_feature_size(*torus, 500, 1, true);
  EXPECT_GE(lfs.min(), 0.9 * tube);
  EXPECT_LE(lfs.max(), 1.1 * tube);
}

// Parts thinner than the λ-medial axis's λ (three sample spacings) are seen through the normals of
// the samples on their two sides: the λ test alone gave this tube lfs up to 0.19 (3.8x its radius),
// and this slab no pole at all.
TEST(LocalFeatureSize, ATubeThinnerThanLambdaHasLfsOfItsRadius) {
  const double tube = 0.05;  // λ ≈ 0.10 at the 1716 vertices of its polygonized surface
  const auto torus = implicit("(sqrt(x^2+y^2)-1)^2+z^2-0.05^2", {-2, -2, -1, 2, 2, 1});
  const FeatureSizeSamples lfs = estimate_local_feature_size(*torus, 500, 1, true);
  EXPECT_GE(lfs.min(), 0.9 * tube);
  EXPECT_LE(lfs.max(), 1.1 * tube);
  EXPECT_GT(estimate_local_feature_size(*torus, 500, 1, false).max(), 3 * tube);  // the λ-medial axis alone
}

TEST(LocalFeatureSize, ASlabThinnerThanLambdaHasLfsOfHalfItsThickness) {
  const double half = 0.01;
  const auto slab = implicit("max(max(abs(x)-0.5,abs(y)-0.5),abs(z)-0.01)", {-0.6, -0.6, -0.1, 0.6, 0.6, 0.1});
  const FeatureSizeSamples lfs = estimate_local_feature_size(*slab, 500, 1, true);
  std::vector<double> faces;  // off the rim, where lfs falls to 0 at the edges
  for (size_t i = 0; i < lfs.lfs.size(); ++i)
    if (std::abs(lfs.points[3 * i]) < 0.4 && std::abs(lfs.points[3 * i + 1]) < 0.4) faces.push_back(lfs.lfs[i]);
  ASSERT_GT(faces.size(), 1000u);
  std::sort(faces.begin(), faces.end());
  // The two faces' samples stand on one grid, and the poles (the farthest Voronoi vertices of their
  // cells) on the middle plane beside them, not over them: lfs up to 1.45 half the thickness (0.0105 to
  // 0.0145 measured, median 0.0128).
  EXPECT_GE(faces.front(), 0.9 * half);
  EXPECT_LE(faces[faces.size() / 2], 1.35 * half);
  EXPECT_LE(faces.back(), 1.5 * half);
  EXPECT_THROW(estimate_local_feature_size(*slab, 500, 1, false), Error);  // the λ-medial axis alone: no pole
}

TEST(LocalFeatureSize, AnnulusHasLfsOfHalfItsWidth) {
  const auto annulus = implicit("max(x^2+y^2-1, 0.16-x^2-y^2)", {-1.5, -1.5, 1.5, 1.5});
  const FeatureSizeSamples lfs = estimate_local_feature_size(*annulus, 500, 1, true);
  EXPECT_GE(lfs.min(), 0.9 * 0.3);
  EXPECT_LE(lfs.max(), 1.1 * 0.3);
}

// Central differences of h against ∇h at random points, where h is smooth along the difference line.
void expect_gradient_matches_fd(const SizingField& h, int dim, double lo, double hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> c(lo, hi);
  int tested = 0;
  for (int t = 0; t < 200; ++t) {
    double x[3] = {c(rng), c(rng), dim == 3 ? c(rng) : 0.0}, g[3], scratch[3];
    const double hx = h.value_and_gradient(x, g);
    for (int k = 0; k < dim; ++k) {
      const double e = 1e-6;
      double p[3] = {x[0], x[1], x[2]}, m[3] = {x[0], x[1], x[2]};
      p[k] += e;
      m[k] -= e;
      const double hp = h.value_and_gradient(p, scratch), hm = h.value_and_gradient(m, scratch);
      if (std::abs(hp + hm - 2 * hx) > 1e-9) continue;  // a kink of the min: not differentiable there
      EXPECT_NEAR(g[k], (hp - hm) / (2 * e), 1e-6) << "at " << x[0] << " " << x[1] << " " << x[2];
      ++tested;
    }
  }
  EXPECT_GT(tested, 100 * dim);
}

TEST(LipschitzSizing, IsKLipschitzBelowKappaLfsAndHasTheRightGradient) {
  for (int dim : {2, 3}) {
    const auto torus = dim == 3 ? implicit("(sqrt(x^2+y^2)-1)^2+z^2-0.35^2", {-2, -2, -1, 2, 2, 1})
                                : implicit("max(x^2+y^2-1, 0.16-x^2-y^2)", {-1.5, -1.5, 1.5, 1.5});
    const double kappa = 0.5, K = 0.3;
    const LipschitzSizing h(estimate_local_feature_size(*torus, 500, 2, true), kappa, K);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> c(-1.5, 1.5);
    double g[3];
    for (int t = 0; t < 500; ++t) {
      const double x[3] = {c(rng), c(rng), dim == 3 ? c(rng) : 0.0}, y[3] = {c(rng), c(rng), dim == 3 ? c(rng) : 0.0};
      const double distance = std::sqrt(std::pow(x[0] - y[0], 2) + std::pow(x[1] - y[1], 2) + std::pow(x[2] - y[2], 2));
      EXPECT_LE(std::abs(h.value_and_gradient(x, g) - h.value_and_gradient(y, g)), K * distance * (1 + 1e-12));
    }
    const FeatureSizeSamples& s = h.samples();
    for (size_t i = 0; i < s.lfs.size(); i += 7) EXPECT_LE(h.value_and_gradient(&s.points[i * dim], g), kappa * s.lfs[i] * (1 + 1e-12));
    expect_gradient_matches_fd(h, dim, -1.5, 1.5, 4);
  }
}

TEST(SizingFields, RadialAndExpressionGradientsMatchFiniteDifferences) {
  const RadialSizing radial(3, {0.1, -0.2, 0.3}, 0.05, 0.4);
  expect_gradient_matches_fd(radial, 3, -1, 1, 5);
  double g[3];
  const double at[3] = {0.1, -0.2, 1.3};
  EXPECT_DOUBLE_EQ(radial.value_and_gradient(at, g), 0.05 + 0.4 * 1.0);
  const auto sphere = implicit("x^2+y^2+z^2-1", {-1.5, -1.5, -1.5, 1.5, 1.5, 1.5});
  const ExpressionSizing expression("0.1 + 0.05*x^2 + 0.02*sin(3*y)*z", *sphere);
  expect_gradient_matches_fd(expression, 3, -1, 1, 6);
  const UniformSizing uniform(2, 0.2);
  EXPECT_EQ(uniform.value_and_gradient(at, g), 0.2);
  EXPECT_EQ(g[0], 0.0);
}

// 1 + slope · (distance to the unit sphere), inside and out; its gradient, away from the center's kink.
TEST(SizingFields, BoundaryGradedSizingGrowsWithTheDistanceToTheBoundary) {
  const auto sphere = implicit("x^2+y^2+z^2-1", {-1.5, -1.5, -1.5, 1.5, 1.5, 1.5});
  const BoundaryGradedSizing graded(*sphere, 0.5);
  double g[3];
  const double on[3] = {0.6, 0.0, 0.8}, center[3] = {0.0, 0.0, 0.0}, inside[3] = {0.0, -0.3, 0.0}, outside[3] = {0.9, 1.2, 0.0};
  EXPECT_NEAR(graded.value_and_gradient(on, g), 1.0, 1e-9);
  EXPECT_NEAR(graded.value_and_gradient(center, g), 1.5, 1e-9);
  EXPECT_NEAR(graded.value_and_gradient(inside, g), 1.0 + 0.5 * 0.7, 1e-9);
  EXPECT_NEAR(g[1], 0.5, 1e-6);  // toward the center, away from the boundary: h grows
  EXPECT_NEAR(graded.value_and_gradient(outside, g), 1.0 + 0.5 * 0.5, 1e-9);
  EXPECT_NEAR(g[0], 0.5 * 0.6, 1e-6);
  expect_gradient_matches_fd(graded, 3, -1, 1, 11);
  EXPECT_THROW(BoundaryGradedSizing(*sphere, -0.1), codt::Error);
}

// Two places made finer on a radial base: base · factor at a center, the base itself a radius away,
// linear in between, the finer of the two where they overlap; the gradient of the product.
TEST(SizingFields, RefinedSizingIsFinerAroundItsPlacesOnly) {
  const RadialSizing base(3, {0, 0, 0}, 0.2, 0.5);
  const RefinedSizing refined(3, &base, {{{0.5, 0, 0}, 0.4, 0.5}, {{0.2, 0.3, 0}, 0.5, 0.8}});
  expect_gradient_matches_fd(refined, 3, -1, 1, 9);
  double g[3], gb[3];
  const double center[3] = {0.5, 0, 0}, between[3] = {0.5, 0.2, 0}, far[3] = {-0.8, 0, 0.1};
  EXPECT_DOUBLE_EQ(refined.value_and_gradient(center, g), 0.5 * base.value_and_gradient(center, gb));
  // 0.2 from the first center (0.5 + 0.5 · 0.2 / 0.4 = 0.75), 0.32 from the second (0.8 + 0.2 · 0.32 / 0.5 = 0.928)
  EXPECT_NEAR(refined.value_and_gradient(between, g), 0.75 * base.value_and_gradient(between, gb), 1e-15);
  EXPECT_DOUBLE_EQ(refined.value_and_gradient(far, g), base.value_and_gradient(far, gb));
  for (int r = 0; r < 3; ++r) EXPECT_DOUBLE_EQ(g[r], gb[r]);
  const RefinedSizing alone(3, nullptr, {{{0, 0, 0}, 1.0, 0.25}});  // no base: h = 1 but near the place
  EXPECT_DOUBLE_EQ(alone.value_and_gradient(center, g), 0.25 + 0.75 * 0.5);
  EXPECT_DOUBLE_EQ(g[0], 0.75);
  EXPECT_THROW(RefinedSizing(3, &base, {{{0, 0, 0}, 1.0, 0.0}}), codt::Error);
}

TEST(GridSizing, ReproducesLinearFieldsAndApproximatesTheLipschitzField) {
  const auto sphere = implicit("x^2+y^2+z^2-1", {-1.5, -1.5, -1.5, 1.5, 1.5, 1.5});
  const GridSizing linear(std::make_unique<ExpressionSizing>("0.5 + 0.05*x + 0.02*y - 0.03*z", *sphere), *sphere, 16);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> c(-1.4, 1.4);
  for (int t = 0; t < 100; ++t) {  // trilinear interpolation is exact on linear fields, and so is its gradient
    const double x[3] = {c(rng), c(rng), c(rng)};
    double g[3];
    EXPECT_NEAR(linear.value_and_gradient(x, g), 0.5 + 0.05 * x[0] + 0.02 * x[1] - 0.03 * x[2], 1e-12);
    EXPECT_NEAR(g[0], 0.05, 1e-9);
    EXPECT_NEAR(g[1], 0.02, 1e-9);
    EXPECT_NEAR(g[2], -0.03, 1e-9);
  }
  // A K-Lipschitz field is within K * (cell diagonal) of its samples' interpolant.
  auto exact = std::make_unique<LipschitzSizing>(estimate_local_feature_size(*sphere, 500, 2, true), 0.5, 0.3);
  const LipschitzSizing* reference = exact.get();
  const GridSizing grid(std::move(exact), *sphere, 32);
  const double cell = 3.0 / 32 * std::sqrt(3.0);
  for (int t = 0; t < 200; ++t) {
    const double x[3] = {c(rng), c(rng), c(rng)};
    double g[3];
    EXPECT_NEAR(grid.value_and_gradient(x, g), reference->value_and_gradient(x, g), 0.3 * cell);
  }
}

TEST(SizingFields, RejectsNonPositiveSizing) {
  const auto sphere = implicit("x^2+y^2+z^2-1", {-1.5, -1.5, -1.5, 1.5, 1.5, 1.5});
  EXPECT_THROW(ExpressionSizing("x", *sphere), codt::Error);
  EXPECT_THROW(UniformSizing(3, 0.0), codt::Error);
  EXPECT_THROW(RadialSizing(3, {0, 0, 0}, -1.0, 0.1), codt::Error);
}

}  // namespace
}  // namespace codt::sizing
