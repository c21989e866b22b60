// Domain oracles: projection, inside tests, boundary samples, measures, against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "domain/boundary_tree.hpp"
#include "domain/domain_check.hpp"
#include "domain/implicit_domain.hpp"
#include "domain/open_domain.hpp"
#include "domain/polygon_domain.hpp"
#include "domain/surface_domain.hpp"

#ifndef CODT_DATA_DIR
#error "CODT_DATA_DIR must name the data/ folder"
#endif

namespace codt::domain {
namespace {

const std::string kData = CODT_DATA_DIR;
constexpr double kR = 1.0, kTube = 0.35;  // data/torus.off and the implicit torus
const char* kTorusExpression = "(sqrt(x^2+y^2)-1)^2+z^2-0.35^2";

std::unique_ptr<Domain> implicit(const std::string& expression, const std::vector<double>& box) {
  return open_domain({"", expression, box, 0});
}

double norm3(const double* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// Closest point of the torus (R, r) to x, away from the z axis.
Point torus_closest(const double* x) {
  const double rho = std::hypot(x[0], x[1]);
  const double q[3] = {kR * x[0] / rho, kR * x[1] / rho, 0.0};
  const double v[3] = {x[0] - q[0], x[1] - q[1], x[2]};
  const double l = norm3(v);
  return {q[0] + kTube * v[0] / l, q[1] + kTube * v[1] / l, kTube * v[2] / l};
}

double torus_value(const double* x) { return std::pow(std::hypot(x[0], x[1]) - kR, 2) + x[2] * x[2] - kTube * kTube; }

TEST(ImplicitDomain, ProjectionOnTheUnitSphereMatchesTheAnalyticAnswer) {
  const auto sphere = implicit("x^2+y^2+z^2-1", {-1.5, -1.5, -1.5, 1.5, 1.5, 1.5});
  const double diagonal = sphere->bounding_box().diagonal();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> c(-1.5, 1.5);
  for (int t = 0; t < 300; ++t) {
    const double x[3] = {c(rng), c(rng), c(rng)};
    const double r = norm3(x);
    if (r < 0.05) continue;
    const BoundaryProjection p = sphere->project(x);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(p.point[k], x[k] / r, 1e-9 * diagonal);
      EXPECT_NEAR(p.normal[k], x[k] / r, 1e-7);
    }
    EXPECT_NEAR(p.distance, std::abs(r - 1), 1e-9 * diagonal);
  }
}

TEST(ImplicitDomain, ProjectionOnATorusMatchesTheAnalyticAnswer) {
  const auto torus = implicit(kTorusExpression, {-2, -2, -1, 2, 2, 1});
  const double diagonal = torus->bounding_box().diagonal();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> c(-1.6, 1.6), z(-0.6, 0.6);
  int tested = 0;
  for (int t = 0; t < 400; ++t) {
    const double x[3] = {c(rng), c(rng), z(rng)};
    const double rho = std::hypot(x[0], x[1]);
    const double to_core = std::hypot(rho - kR, x[2]);
    if (rho < 0.3 || std::abs(to_core - kTube) > 0.5 * kTube) continue;  // within half a tube radius: well posed
    const Point expected = torus_closest(x);
    const BoundaryProjection p = torus->project(x);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.point[k], expected[k], 1e-9 * diagonal) << "at " << x[0] << " " << x[1] << " " << x[2];
    EXPECT_NEAR(p.distance, std::abs(to_core - kTube), 1e-9 * diagonal);
    ++tested;
  }
  EXPECT_GT(tested, 100);
}

// Brute-force distance from x to triangle (a, b, c): minimum over the plane foot (if inside) and edges.
double point_triangle_distance(const double* x, const double* a, const double* b, const double* c) {
  auto sub = [](const double* p, const double* q, double* r) { for (int k = 0; k < 3; ++k) r[k] = p[k] - q[k]; };
  auto dot = [](const double* p, const double* q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; };
  auto segment = [&](const double* p, const double* q) {
    double d[3], w[3];
    sub(q, p, d);
    sub(x, p, w);
    const double t = std::clamp(dot(w, d) / dot(d, d), 0.0, 1.0);
    double e[3];
    for (int k = 0; k < 3; ++k) e[k] = x[k] - (p[k] + t * d[k]);
    return norm3(e);
  };
  double u[3], v[3], w[3], n[3];
  sub(b, a, u);
  sub(c, a, v);
  sub(x, a, w);
  n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
  // Barycentric coordinates of the foot of x on the plane.
  const double uu = dot(u, u), uv = dot(u, v), vv = dot(v, v), wu = dot(w, u), wv = dot(w, v), den = uv * uv - uu * vv;
  const double s = (uv * wv - vv * wu) / den, t = (uv * wu - uu * wv) / den;
  double best = std::min({segment(a, b), segment(b, c), segment(c, a)});
  if (s >= 0 && t >= 0 && s + t <= 1) best = std::min(best, std::abs(dot(w, n)) / norm3(n));
  return best;
}

TEST(SurfaceDomain, ProjectionMatchesBruteForcePointTriangleDistances) {
  const SurfaceDomain torus(kData + "/torus.off");
  const BoundaryMesh& m = torus.boundary_mesh();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> c(-1.6, 1.6), z(-0.6, 0.6);
  for (int t = 0; t < 100; ++t) {
    const double x[3] = {c(rng), c(rng), z(rng)};
    double brute = INFINITY;
    for (size_t f = 0; f < m.cells.size(); f += 3)
      brute = std::min(brute, point_triangle_distance(x, &m.vertices[3 * m.cells[f]], &m.vertices[3 * m.cells[f + 1]],
                                                      &m.vertices[3 * m.cells[f + 2]]));
    const BoundaryProjection p = torus.project(x);
    EXPECT_NEAR(p.distance, brute, 1e-12);
    double back[3];
    for (int k = 0; k < 3; ++k) back[k] = x[k] - p.point[k];
    EXPECT_NEAR(norm3(back), p.distance, 1e-12);
    EXPECT_EQ(torus.closest_point(x), p.point);  // the same point without the inside test
    EXPECT_NEAR(torus.distance_to_boundary(x), brute, 1e-12);
  }
}

TEST(SurfaceDomain, OrientedOutwardWithTheTorusVolumeAndArea) {
  const SurfaceDomain torus(kData + "/torus.off");
  // A 64 × 32 polyhedral torus is within 1% of 2π²Rr² and 4π²Rr.
  EXPECT_NEAR(torus.volume(), 2 * M_PI * M_PI * kR * kTube * kTube, 0.01 * 2 * M_PI * M_PI * kR * kTube * kTube);
  EXPECT_NEAR(torus.boundary_measure(), 4 * M_PI * M_PI * kR * kTube, 0.01 * 4 * M_PI * M_PI * kR * kTube);
  EXPECT_EQ(torus.boundary_components(), 1);
  const double outside[3] = {0, 0, 0}, inside[3] = {1, 0, 0};
  EXPECT_FALSE(torus.inside(outside));
  EXPECT_TRUE(torus.inside(inside));
  const BoundaryProjection p = torus.project(inside);
  EXPECT_GT(p.normal[0] * (p.point[0] - 1) + p.normal[2] * p.point[2], 0.0);  // points away from the core
}

// Inside tests at random points, skipping those within `margin` of the boundary (f's chords).
template <class Truth>
void expect_inside_matches(const Domain& d, Truth truth, double lo, double hi, double margin, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> c(lo, hi);
  int tested = 0;
  for (int t = 0; t < 2000; ++t) {
    const double x[3] = {c(rng), c(rng), d.dimension() == 3 ? c(rng) : 0.0};
    const double signed_distance = truth(x);
    if (std::abs(signed_distance) < margin) continue;
    EXPECT_EQ(d.inside(x), signed_distance < 0) << x[0] << " " << x[1] << " " << x[2];
    ++tested;
  }
  EXPECT_GT(tested, 1000);
}

// An OFF whose spare vertices no face names (CGAL's prim.off): they are left out of the surface, its
// box and its volume, where they made CGAL's orientation of the volume crash.
TEST(SurfaceDomain, VerticesNoFaceNamesAreLeftOut) {
  const std::string path = ::testing::TempDir() + "/cube_with_spare_vertices.off";
  std::ofstream out(path);
  out << "OFF\n11 6 0\n-1 -1 1\n-1 1 1\n1 1 1\n1 -1 1\n-1 -1 -1\n-1 1 -1\n1 1 -1\n1 -1 -1\n2 2 2\n3 2 2\n30 3 3\n"
      << "4 3 2 1 0\n4 0 1 5 4\n4 6 5 1 2\n4 3 7 6 2\n4 4 7 3 0\n4 4 5 6 7\n";
  out.close();
  const SurfaceDomain cube(path);
  ASSERT_TRUE(cube.valid()) << cube.diagnosis().first_problem;
  EXPECT_EQ(cube.diagnosis().unused_vertices, 3);
  EXPECT_EQ(cube.diagnosis().vertices, 8);
  EXPECT_NEAR(cube.volume(), 8.0, 1e-12);
  EXPECT_NEAR(cube.bounding_box().diagonal(), std::sqrt(12.0), 1e-12);
  const double centre[3] = {0.0, 0.0, 0.0}, spare[3] = {2.5, 2.0, 2.0};
  EXPECT_TRUE(cube.inside(centre));
  EXPECT_FALSE(cube.inside(spare));
}

TEST(Domains, InsideTestsMatchTheAnalyticAnswer) {
  const auto sphere = implicit("x^2+y^2+z^2-1", {-1.5, -1.5, -1.5, 1.5, 1.5, 1.5});
  expect_inside_matches(*sphere, [](const double* x) { return norm3(x) - 1; }, -1.4, 1.4, 1e-9, 4);
  const auto torus = implicit(kTorusExpression, {-2, -2, -1, 2, 2, 1});
  auto torus_sd = [](const double* x) { return std::hypot(std::hypot(x[0], x[1]) - kR, x[2]) - kTube; };
  expect_inside_matches(*torus, torus_sd, -1.5, 1.5, 1e-9, 5);
  const SurfaceDomain polyhedral(kData + "/torus.off");
  expect_inside_matches(polyhedral, torus_sd, -1.5, 1.5, 0.01, 6);  // chord error of the 64 × 32 facets
  // 2D: the disk with a hole, as an expression and as a boundary file (96-gon with a 48-gon hole).
  auto annulus_sd = [](const double* x) { return std::max(std::hypot(x[0], x[1]) - 1, 0.4 - std::hypot(x[0], x[1])); };
  const auto disk = implicit("max(x^2+y^2-1, 0.16-x^2-y^2)", {-1.5, -1.5, 1.5, 1.5});
  EXPECT_EQ(disk->dimension(), 2);
  expect_inside_matches(*disk, annulus_sd, -1.4, 1.4, 1e-9, 7);
  const PolygonDomain loops(kData + "/two_loops.xy");
  expect_inside_matches(loops, annulus_sd, -1.4, 1.4, 0.01, 8);
  EXPECT_EQ(loops.boundary_components(), 2);
  EXPECT_NEAR(disk->volume(), M_PI * (1 - 0.16), 2e-3 * M_PI);
}

TEST(Domains, ImplicitVolumesAndAreasMatchClosedForms) {
  const auto sphere = implicit("x^2+y^2+z^2-1", {-1.5, -1.5, -1.5, 1.5, 1.5, 1.5});
  EXPECT_NEAR(sphere->volume(), 4 * M_PI / 3, 0.005 * 4 * M_PI / 3);
  EXPECT_NEAR(sphere->boundary_measure(), 4 * M_PI, 0.005 * 4 * M_PI);
  const auto torus = implicit(kTorusExpression, {-2, -2, -1, 2, 2, 1});
  EXPECT_NEAR(torus->volume(), 2 * M_PI * M_PI * kR * kTube * kTube, 0.01 * 2 * M_PI * M_PI * kR * kTube * kTube);
  EXPECT_EQ(torus->boundary_components(), 1);
  const auto two = implicit("min(x^2+y^2+z^2-0.25, (x-1.2)^2+y^2+z^2-0.25)", {-1, -1, -1, 2, 1, 1});
  EXPECT_EQ(two->boundary_components(), 2);
}

// Samples uniform by area on the unit sphere have z uniform in [-1, 1] (Archimedes): chi-square over
// ten equal-area zones, with a fixed seed.
TEST(Domains, BoundarySamplesAreUniformByArea) {
  const auto sphere = implicit("x^2+y^2+z^2-1", {-1.5, -1.5, -1.5, 1.5, 1.5, 1.5});
  const int n = 20000, bins = 10;
  const std::vector<double> s = sphere->boundary_samples(n, 42);
  std::vector<int> count(bins, 0);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(norm3(&s[3 * i]), 1.0, 1e-9);
    ++count[std::min(bins - 1, static_cast<int>((s[3 * i + 2] + 1) / 2 * bins))];
  }
  double chi2 = 0.0;
  for (int c : count) chi2 += std::pow(c - n / bins, 2) / (n / bins);
  EXPECT_LT(chi2, 27.88);  // chi-square, 9 degrees of freedom, p = 0.001
  // 2D: the share of samples on each loop of the annulus follows its length.
  const PolygonDomain loops(kData + "/two_loops.xy");
  const std::vector<double> t = loops.boundary_samples(n, 43);
  int inner = 0;
  for (int i = 0; i < n; ++i) inner += std::hypot(t[2 * i], t[2 * i + 1]) < 0.7;
  const double expected = 0.4 / 1.4;  // perimeters are proportional to the radii (96- and 48-gon: within 0.1%)
  EXPECT_NEAR(static_cast<double>(inner) / n, expected, 4 * std::sqrt(expected * (1 - expected) / n));
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// `codt check` figures relative to the diagonal must not depend on the unit.
void expect_same_relative_summary(const nlohmann::json& a, const nlohmann::json& b) {
  const double da = a["diagonal"], db = b["diagonal"];
  EXPECT_NEAR(b["volume"].get<double>() / std::pow(db, 3), a["volume"].get<double>() / std::pow(da, 3), 1e-9);
  EXPECT_NEAR(b["boundary_measure"].get<double>() / (db * db), a["boundary_measure"].get<double>() / (da * da), 1e-9);
  EXPECT_NEAR(b["lfs"]["min"].get<double>() / db, a["lfs"]["min"].get<double>() / da, 1e-9);
  EXPECT_NEAR(b["lfs"]["max"].get<double>() / db, a["lfs"]["max"].get<double>() / da, 1e-9);
  EXPECT_EQ(b["components"], a["components"]);
  EXPECT_EQ(b["sharp_edges"], a["sharp_edges"]);
}

TEST(Domains, CheckSummaryIsScaleInvariant) {
  const CheckOptions options;
  const nlohmann::json unit_sphere = check_domain({"", "x^2+y^2+z^2-1", {-1.5, -1.5, -1.5, 1.5, 1.5, 1.5}, 0}, options);
  const nlohmann::json unit_torus = check_domain({kData + "/torus.off", "", {}, 0}, options);
  const SurfaceDomain torus(kData + "/torus.off");
  for (double scale : {1e-6, 1e6}) {
    const double b = 1.5 * scale;
    expect_same_relative_summary(unit_sphere, check_domain({"", "x^2+y^2+z^2-" + number(scale * scale), {-b, -b, -b, b, b, b}, 0}, options));
    // The same torus surface in other units.
    const std::string path = ::testing::TempDir() + "/torus_" + number(scale) + ".off";
    std::ofstream out(path);
    out.precision(17);
    const BoundaryMesh& m = torus.boundary_mesh();
    out << "OFF\n" << m.vertices.size() / 3 << " " << m.cells.size() / 3 << " 0\n";
    for (size_t v = 0; v < m.vertices.size(); v += 3) out << m.vertices[v] * scale << " " << m.vertices[v + 1] * scale << " " << m.vertices[v + 2] * scale << "\n";
    for (size_t f = 0; f < m.cells.size(); f += 3) out << "3 " << m.cells[f] << " " << m.cells[f + 1] << " " << m.cells[f + 2] << "\n";
    out.close();
    expect_same_relative_summary(unit_torus, check_domain({path, "", {}, 0}, options));
  }
}

}  // namespace
}  // namespace codt::domain
