// Curved Bézier meshes: elevation and carry-over keep the maps, the boundary interpolation puts every
// boundary node on the domain, and the Hausdorff figure has converged at the report's sampling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>

#include <Eigen/Dense>

#include "bezier/bernstein.hpp"
#include "bezier/lagrange.hpp"
#include "domain/open_domain.hpp"
#include "mesh/proxy_delaunay.hpp"
#include "mesh/bezier_mesh.hpp"
#include "mesh/simplex_faces.hpp"
#include "cubature/cubature_rule.hpp"
#include "domain/crease_curves.hpp"
#include "optimize/boundary_interpolation.hpp"
#include "optimize/feature_fitting.hpp"
#include "optimize/sliver_flips.hpp"
#include "optimize/validity_repair.hpp"
#include "report/quality.hpp"
#include "report/report.hpp"
#include "test_meshes.hpp"

namespace codt {
namespace {

// φ(u) of element e at barycentric u.
std::array<double, 3> map_at(const mesh::BezierMesh& m, int e, const double* u) {
  const bezier::MultiIndexSet set(m.dim, m.order);
  std::vector<double> b(set.size());
  bezier::bernstein_values(set, u, b.data());
  std::array<double, 3> x{0, 0, 0};
  for (int a = 0; a < set.size(); ++a)
    for (int r = 0; r < m.dim; ++r) x[r] += b[a] * m.control_points[m.elements[static_cast<size_t>(e) * set.size() + a] * m.dim + r];
  return x;
}

TEST(CurvedMesh, ElevationKeepsEveryMapAndTheSharing) {
  for (int dim : {2, 3}) {
    const mesh::BezierMesh m = testing::make_curved_box_mesh(dim, 2, 2, 0.2, 0.2, 7);
    const mesh::BezierMesh up = mesh::elevate_mesh(m, 4);
    ASSERT_EQ(up.num_elements(), m.num_elements());
    // As many control points as a straight order-4 mesh of the same simplices: shared ones stay shared.
    const std::vector<int> simplices = mesh::corner_simplices(m);
    const int nv = *std::max_element(simplices.begin(), simplices.end()) + 1;
    const std::vector<double> vertices(m.control_points.begin(), m.control_points.begin() + nv * dim);
    EXPECT_EQ(up.num_control_points(), mesh::make_straight_bezier_mesh(dim, 4, vertices, simplices).num_control_points());
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int e = 0; e < m.num_elements(); ++e) {
      double u[4] = {0, 0, 0, 0}, sum = 0.0;
      for (int k = 0; k <= dim; ++k) sum += u[k] = unit(rng);
      for (int k = 0; k <= dim; ++k) u[k] /= sum;
      const auto a = map_at(m, e, u), b = map_at(up, e, u);
      for (int r = 0; r < dim; ++r) EXPECT_NEAR(a[r], b[r], 1e-13);
    }
  }
}

TEST(CurvedMesh, CarryOverKeepsTheControlPointsOfPersistingSimplices) {
  const mesh::BezierMesh m = testing::make_curved_box_mesh(3, 3, 2, 0.2, 0.2, 5);
  std::vector<int> simplices = mesh::corner_simplices(m);
  const int nv = *std::max_element(simplices.begin(), simplices.end()) + 1;
  std::vector<double> vertices(m.control_points.begin(), m.control_points.begin() + nv * 3);
  simplices.erase(simplices.begin(), simplices.begin() + 4);  // one simplex gone: the others persist
  mesh::BezierMesh fresh = mesh::make_straight_bezier_mesh(3, 3, vertices, simplices);
  std::vector<int> identity(nv);
  std::iota(identity.begin(), identity.end(), 0);
  mesh::carry_control_points(m, identity, fresh);
  const double u[4] = {0.1, 0.2, 0.3, 0.4};
  for (int e = 0; e < fresh.num_elements(); ++e) {
    const auto a = map_at(m, e + 1, u), b = map_at(fresh, e, u);
    for (int r = 0; r < 3; ++r) EXPECT_EQ(a[r], b[r]);
  }
}

TEST(CurvedMesh, MovingVerticesAddsTheAffineMoveToEveryMap) {
  const mesh::BezierMesh m = testing::make_curved_box_mesh(3, 3, 2, 0.2, 0.2, 5);
  const std::vector<int> simplices = mesh::corner_simplices(m);
  const int nv = *std::max_element(simplices.begin(), simplices.end()) + 1;
  const std::vector<double> before(m.control_points.begin(), m.control_points.begin() + nv * 3);
  std::vector<double> after = before;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jolt(-0.05, 0.05);
  for (double& c : after) c += jolt(rng);
  mesh::BezierMesh moved = m;
  mesh::move_vertices(moved, before, after);
  const double u[4] = {0.1, 0.2, 0.3, 0.4};
  for (int e = 0; e < m.num_elements(); ++e) {
    const auto a = map_at(m, e, u), b = map_at(moved, e, u);
    for (int r = 0; r < 3; ++r) {
      double shift = 0.0;  // the corners' moves interpolated at u
      for (int k = 0; k < 4; ++k) shift += u[k] * (after[simplices[e * 4 + k] * 3 + r] - before[simplices[e * 4 + k] * 3 + r]);
      EXPECT_NEAR(b[r] - a[r], shift, 1e-12) << "element " << e;
    }
  }
  for (int v = 0; v < nv * 3; ++v) EXPECT_NEAR(moved.control_points[v], after[v], 1e-15);
}

// A cube of straight order-n tetrahedra inside the unit sphere, its boundary interpolated onto the sphere.
struct CubedBall {
  std::unique_ptr<domain::Domain> sphere = domain::open_domain({"", "x^2+y^2+z^2-1", {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
  mesh::BezierMesh mesh;
  mesh::MeshBoundary boundary;
  explicit CubedBall(int order, int fit_steps = 0) {
    testing::SimplexMesh box = testing::make_box_mesh(3, 3, 0.0, 1);
    for (double& c : box.vertices) c = 1.1 * (c - 0.5);
    mesh = mesh::make_straight_bezier_mesh(3, order, box.vertices, box.simplices);
    boundary = mesh::mesh_boundary(mesh);
    mesh::RestrictedDelaunay proxy;
    proxy.boundary_faces = boundary.faces;
    proxy.face_simplex = boundary.face_element;
    optimize::interpolate_boundary(*sphere, proxy, mesh, {});
    optimize::fit_boundary(*sphere, proxy, mesh, fit_steps, {});
  }
  double hausdorff(int density) const {
    return report::mesh_figures(mesh, boundary, sphere.get(), 7, density).report["hausdorff"]["two_sided_pct"].get<double>();
  }
};

TEST(CurvedMesh, InterpolatedBoundaryNodesLieOnTheDomain) {
  const CubedBall ball(3);
  const bezier::MultiIndexSet face_set(2, 3);
  double worst = 0.0;
  for (size_t f = 0; f < ball.boundary.face_element.size(); ++f) {
    const std::vector<int> ids = mesh::face_control_points(ball.mesh, ball.boundary.face_element[f], &ball.boundary.faces[f * 3]);
    std::vector<double> c(ids.size() * 3);
    for (size_t j = 0; j < ids.size(); ++j) std::copy_n(&ball.mesh.control_points[ids[j] * 3], 3, &c[j * 3]);
    const std::vector<double> nodes = bezier::bezier_to_lagrange(face_set, c, 3);
    for (size_t j = 0; j < ids.size(); ++j)
      worst = std::max(worst, std::abs(std::hypot(nodes[j * 3], nodes[j * 3 + 1], nodes[j * 3 + 2]) - 1.0));
  }
  EXPECT_LT(worst, 1e-10);  // the implicit projection's Newton tolerance, then a Lagrange-Bézier round trip
}

// The least-squares fit after the interpolation spreads its error: the largest gap falls, the vertices stay.
TEST(CurvedMesh, LeastSquaresFitLowersTheLargestGap) {
  for (int order : {2, 3}) {
    const CubedBall interpolated(order), fitted(order, 3);
    const double before = interpolated.hausdorff(1), after = fitted.hausdorff(1);
    EXPECT_LT(after, 0.9 * before) << "order " << order;  // 0.054 -> 0.034 % at order 2, 0.070 -> 0.060 % at 3
    for (int v = 0; v < 64; ++v)
      for (int r = 0; r < 3; ++r) EXPECT_EQ(fitted.mesh.control_points[v * 3 + r], interpolated.mesh.control_points[v * 3 + r]);
  }
}

TEST(CurvedMesh, HausdorffHasConvergedAtTheReportsSampling) {
  for (int order : {2, 3}) {
    const CubedBall ball(order);
    const double once = ball.hausdorff(1), twice = ball.hausdorff(2);
    EXPECT_LT(std::abs(twice - once), 0.02 * twice) << "order " << order << ": " << once << "% then " << twice << "%";
  }
}

// Per face, the distance met on it: at least that of its own corners (lattice points) on the straight
// cube inside the sphere, the largest of them the two-sided figure.
TEST(CurvedMesh, HausdorffPerFaceBoundsItsCornersAndPeaksAtTheTwoSidedFigure) {
  const auto sphere = domain::open_domain({"", "x^2+y^2+z^2-1", {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
  testing::SimplexMesh box = testing::make_box_mesh(3, 3, 0.0, 1);
  for (double& c : box.vertices) c = 1.1 * (c - 0.5);
  const mesh::BezierMesh straight = mesh::make_straight_bezier_mesh(3, 2, box.vertices, box.simplices);
  const mesh::MeshBoundary boundary = mesh::mesh_boundary(straight);
  const report::Hausdorff h = report::boundary_hausdorff(*sphere, straight, boundary.faces, boundary.face_element, 8, 20000, 1,
                                                             report::DomainSampling::random);
  ASSERT_EQ(h.face_distance.size(), boundary.face_element.size());
  for (size_t f = 0; f < h.face_distance.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const double* v = &straight.control_points[boundary.faces[f * 3 + k] * 3];
      EXPECT_GE(h.face_distance[f], 1.0 - std::hypot(v[0], v[1], v[2]) - 1e-9) << "face " << f;
    }
  EXPECT_EQ(*std::max_element(h.face_distance.begin(), h.face_distance.end()), h.two_sided());
}

TEST(CurvedMesh, InterpolationErrorFallsWithTheOrder) {
  const double h2 = CubedBall(2).hausdorff(1), h4 = CubedBall(4).hausdorff(1);
  EXPECT_LT(h4, h2 / 4) << h2 << "% at order 2, " << h4 << "% at order 4";
}

TEST(CurvedMesh, RepairCertifiesEveryElementEvenWhenAVertexFolds) {
  mesh::BezierMesh m = testing::make_curved_box_mesh(3, 3, 3, 0.1, 0.12, 11);
  const std::vector<double> reference = m.control_points;  // its straight proxies: the box's positive tetrahedra
  const int folded = 1 + 4 * 1 + 16 * 1;                   // the interior vertex at (1/3, 1/3, 1/3), pushed past its neighbors
  m.control_points[folded * 3] += 0.5;
  const report::Certificates before = report::certify(m);
  ASSERT_GT(before.invalid, 0);
  ASSERT_GT(before.valid, m.num_elements() / 2);
  const optimize::RepairStats stats = optimize::repair_invalid_elements(m, reference);
  const report::Certificates after = report::certify(m);
  EXPECT_EQ(after.invalid, 0);
  EXPECT_EQ(after.uncertain, 0);
  EXPECT_GE(stats.elements, before.invalid + before.uncertain);
  EXPECT_LT(stats.elements, m.num_elements());  // only the elements around the fold and the strongly curved ones
  EXPECT_LT(std::abs(m.control_points[folded * 3] - reference[folded * 3]), 0.5);  // the folded vertex moved back
}

// The number of vertices of m (its first control points) and its first non-vertex control point that
// three or more elements share (an inner edge node).
std::pair<int, int> vertices_and_inner_edge_node(const mesh::BezierMesh& m) {
  const std::vector<int> simplices = mesh::corner_simplices(m);
  const int nv = *std::max_element(simplices.begin(), simplices.end()) + 1;
  std::vector<int> holders(m.num_control_points(), 0);
  for (int id : m.elements) ++holders[id];
  return {nv, static_cast<int>(std::find_if(holders.begin() + nv, holders.end(), [](int n) { return n >= 3; }) - holders.begin())};
}

// Per vertex (the first nv control points), whether it is on a boundary face.
std::vector<char> vertices_on_boundary(const mesh::BezierMesh& m, int nv) {
  std::vector<char> on_boundary(nv, 0);
  for (int v : mesh::mesh_boundary(m).faces) on_boundary[v] = 1;
  return on_boundary;
}

TEST(CurvedMesh, RepairGivesUpTheLowestRankedPointsFirst) {
  mesh::BezierMesh m = testing::make_curved_box_mesh(3, 3, 3, 0.1, 0.05, 11);
  ASSERT_EQ(report::certify(m).valid, m.num_elements());
  const std::vector<double> reference = m.control_points;
  const auto [nv, folded] = vertices_and_inner_edge_node(m);
  ASSERT_LT(folded, m.num_control_points());
  m.control_points[folded * 3] += 0.5;  // a shared node far past its elements
  ASSERT_GT(report::certify(m).invalid, 0);
  std::vector<char> rank(m.num_control_points(), 1);  // every other node holds some fit, the vertices the most
  std::fill(rank.begin(), rank.begin() + nv, 3);
  rank[folded] = 0;
  const std::vector<double> before = m.control_points;
  optimize::repair_invalid_elements(m, reference, &rank);
  EXPECT_EQ(report::certify(m).valid, m.num_elements());
  for (int id = 0; id < m.num_control_points(); ++id)
    if (id != folded)
      for (int r = 0; r < 3; ++r) EXPECT_EQ(m.control_points[id * 3 + r], before[id * 3 + r]) << "control point " << id;
  EXPECT_LT(std::abs(m.control_points[folded * 3] - reference[folded * 3]), 0.05);  // back to straight, within the curving
}

// The same fold, untangled instead: the folded node (the only free one) moves until every element
// around it is certified again; nothing else moves.
TEST(CurvedMesh, UntanglingMovesOnlyTheFreePointsAndCertifies) {
  mesh::BezierMesh m = testing::make_curved_box_mesh(3, 3, 3, 0.1, 0.05, 11);
  const auto [nv, folded] = vertices_and_inner_edge_node(m);
  ASSERT_LT(folded, m.num_control_points());
  m.control_points[folded * 3] += 0.5;
  ASSERT_GT(report::certify(m).invalid, 0);
  std::vector<char> rank(m.num_control_points(), 1);
  std::fill(rank.begin(), rank.begin() + nv, 3);
  rank[folded] = 0;
  const std::vector<double> before = m.control_points;
  EXPECT_GT(optimize::untangle_free_points(m, rank), 0);
  EXPECT_EQ(report::certify(m).valid, m.num_elements());
  for (int id = 0; id < m.num_control_points(); ++id)
    if (id != folded)
      for (int r = 0; r < 3; ++r) EXPECT_EQ(m.control_points[id * 3 + r], before[id * 3 + r]) << "control point " << id;
}

// An inner vertex moved past its neighbors folds its elements; with every other point holding some fit
// (rank 1, the vertices 3), untangling moves the inner vertices of the folded elements until every
// element is certified again; the boundary vertices and the other nodes stay.
TEST(CurvedMesh, UntanglingMovesAnInnerVertexWhenNoFreePointIsLeft) {
  mesh::BezierMesh m = testing::make_curved_box_mesh(3, 3, 3, 0.1, 0.05, 11);
  const int nv = vertices_and_inner_edge_node(m).first;
  const std::vector<char> on_boundary = vertices_on_boundary(m, nv);
  const int inner = static_cast<int>(std::find(on_boundary.begin(), on_boundary.end(), 0) - on_boundary.begin());
  ASSERT_LT(inner, nv);
  m.control_points[inner * 3] += 0.3;
  ASSERT_GT(report::certify(m).invalid, 0);
  std::vector<char> rank(m.num_control_points(), 1);
  std::fill(rank.begin(), rank.begin() + nv, 3);
  const std::vector<double> before = m.control_points;
  EXPECT_GT(optimize::untangle_free_points(m, rank), 0);
  EXPECT_EQ(report::certify(m).valid, m.num_elements());
  for (int id = 0; id < m.num_control_points(); ++id)
    if (id >= nv || on_boundary[id])
      for (int r = 0; r < 3; ++r) EXPECT_EQ(m.control_points[id * 3 + r], before[id * 3 + r]) << "control point " << id;
  EXPECT_NE(m.control_points[inner * 3], before[inner * 3]);
}

// An edge node at an inner vertex pushed past its elements, every point but the vertices holding some
// fit (rank 1): the inner vertex's walk that raises det J there flattens its straight elements (least
// dihedral angle 36.8° → under 10°). With the 10° floor the walk is taken back: the vertex stays.
TEST(CurvedMesh, UntanglingTakesBackAnInnerVertexWalkThatFlattensItsElements) {
  for (const double floor : {0.0, 10.0}) {
    mesh::BezierMesh m = testing::make_curved_box_mesh(3, 3, 3, 0.1, 0.05, 11);
    const int nv = vertices_and_inner_edge_node(m).first;
    const std::vector<char> on_boundary = vertices_on_boundary(m, nv);
    const int inner = static_cast<int>(std::find(on_boundary.begin(), on_boundary.end(), 0) - on_boundary.begin());
    ASSERT_LT(inner, nv);
    const bezier::MultiIndexSet set(3, m.order);
    int node = -1;  // a node of an edge at `inner`: exponent n - 1 at its corner
    for (int e = 0; e < m.num_elements() && node < 0; ++e)
      for (int k = 0; k < 4; ++k)
        if (m.elements[e * set.size() + set.corner(k)] == inner)
          for (int a = 0; a < set.size() && node < 0; ++a)
            if (set[a][k] == m.order - 1) node = m.elements[e * set.size() + a];
    ASSERT_GE(node, nv);
    ASSERT_GT(report::proxy_quality(3, m.control_points, mesh::corner_simplices(m)).min_angle_deg, 30.0);
    m.control_points[node * 3] += 0.3;
    ASSERT_GT(report::certify(m).invalid, 0);
    std::vector<char> rank(m.num_control_points(), 1);
    std::fill(rank.begin(), rank.begin() + nv, 3);
    const std::vector<double> before = m.control_points;
    optimize::untangle_free_points(m, rank, nullptr, floor);
    const double least = report::proxy_quality(3, m.control_points, mesh::corner_simplices(m)).min_angle_deg;
    if (floor > 0) {
      EXPECT_GE(least, floor);
      for (int r = 0; r < 3; ++r) EXPECT_EQ(m.control_points[inner * 3 + r], before[inner * 3 + r]);
    } else {
      EXPECT_LT(least, 10.0) << "without the floor the walk flattens them (the case has teeth)";
    }
  }
}

// A change that folds the elements around one node and moves every other node a little: it is taken
// back on the folded elements (all their points) and kept everywhere else.
TEST(CurvedMesh, UndoWhereUncertifiedKeepsTheChangeOnCertifiedElements) {
  mesh::BezierMesh m = testing::make_curved_box_mesh(3, 3, 3, 0.1, 0.05, 11);
  const std::vector<bezier::JacobianSign> signs = report::certify(m).signs;
  const std::vector<double> before = m.control_points;
  const auto [nv, folded] = vertices_and_inner_edge_node(m);
  ASSERT_LT(folded, m.num_control_points());
  for (int id = nv; id < m.num_control_points(); ++id) m.control_points[id * 3 + 1] += 0.001;
  m.control_points[folded * 3] += 0.5;
  const std::vector<bezier::JacobianSign> folded_signs = report::certify(m).signs;
  const std::vector<double> changed = m.control_points;
  const int undone = optimize::undo_where_uncertified(m, before, signs);
  EXPECT_EQ(report::certify(m).valid, m.num_elements());
  const int nctrl = m.control_points_per_element();
  int uncertified = 0;
  std::vector<char> in_undone(m.num_control_points(), 0);  // the points of the elements the change left uncertified
  for (int e = 0; e < m.num_elements(); ++e)
    if (folded_signs[e] != bezier::JacobianSign::certified_valid) {
      ++uncertified;
      for (int a = 0; a < nctrl; ++a) in_undone[m.elements[e * nctrl + a]] = 1;
    }
  ASSERT_GT(uncertified, 0);
  EXPECT_GE(undone, uncertified);
  int kept = 0;
  for (int id = nv; id < m.num_control_points(); ++id) {
    if (in_undone[id]) EXPECT_EQ(m.control_points[id * 3 + 1], before[id * 3 + 1]) << "control point " << id;
    kept += m.control_points[id * 3 + 1] == changed[id * 3 + 1];
  }
  EXPECT_GT(kept, (m.num_control_points() - nv) / 2);  // most of the change stays
}

TEST(CurvedMesh, RaisingTheWorstJacobiansKeepsTheFixedControlPoints) {
  mesh::BezierMesh m = testing::make_curved_box_mesh(3, 3, 3, 0.1, 0.12, 11);
  const std::vector<int> simplices = mesh::corner_simplices(m);
  const int nv = *std::max_element(simplices.begin(), simplices.end()) + 1;
  std::vector<char> fixed(m.num_control_points(), 0);
  std::fill(fixed.begin(), fixed.begin() + nv, 1);
  for (int id = nv; id < m.num_control_points(); id += 7) fixed[id] = 1;  // some nodes held, as boundary nodes are
  const std::vector<double> before = m.control_points;
  const std::vector<double> sj_before = report::element_scaled_jacobians(m);
  const int moves = optimize::raise_worst_jacobians(m, fixed, 0.5);
  const std::vector<double> sj_after = report::element_scaled_jacobians(m);
  EXPECT_GT(moves, 0);
  const double worst_before = *std::min_element(sj_before.begin(), sj_before.end());
  const double worst_after = *std::min_element(sj_after.begin(), sj_after.end());
  EXPECT_GT(worst_after, worst_before + 0.05) << worst_before << " -> " << worst_after;
  for (int id = 0; id < m.num_control_points(); ++id)
    if (fixed[id])
      for (int r = 0; r < 3; ++r) EXPECT_EQ(m.control_points[id * 3 + r], before[id * 3 + r]);
}


// The unit cube as an OFF surface (12 outward triangles) in the test's temporary directory, named after
// the running test: ctest runs the tests of this file at once, each in its own process, and a shared
// name let one test truncate the file while another read it ("the file is empty"). With `spike`, its top
// face has a square hole 0.02 wide at its centre, closed by a pyramid whose apex is `spike` above the face.
std::string unit_cube_off(double spike = 0.0) {
  const std::string off = ::testing::TempDir() + "/unit_cube_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".off";
  std::ostringstream faces;
  int count = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      if (spike > 0 && axis == 2 && side == 1) continue;
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      int quad[4];
      for (int k = 0; k < 4; ++k) {
        const int bits[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        quad[k] = side << axis | bits[k][0] << u | bits[k][1] << w;
      }
      if (side == 0) std::swap(quad[1], quad[3]);  // (u, w, axis) is right-handed: counter-clockwise seen from +axis
      faces << "3 " << quad[0] << ' ' << quad[1] << ' ' << quad[2] << "\n3 " << quad[0] << ' ' << quad[2] << ' ' << quad[3] << '\n';
      count += 2;
    }
  std::ostringstream extra;
  if (spike > 0) {
    // the top's corners 4, 5, 7, 6 (counter-clockwise seen from +z), the hole's 8-11 and the apex 12
    extra << "0.49 0.49 1\n0.51 0.49 1\n0.51 0.51 1\n0.49 0.51 1\n0.5 0.5 " << 1.0 + spike << '\n';
    const int outer[4] = {4, 5, 7, 6};
    for (int k = 0; k < 4; ++k) {
      const int a = outer[k], b = outer[(k + 1) % 4], i = 8 + k, j = 8 + (k + 1) % 4;
      faces << "3 " << a << ' ' << b << ' ' << j << "\n3 " << a << ' ' << j << ' ' << i << "\n3 " << i << ' ' << j << " 12\n";
      count += 3;
    }
  }
  std::ofstream out(off);
  out << "OFF\n" << (spike > 0 ? 13 : 8) << ' ' << count << " 0\n";
  for (int v = 0; v < 8; ++v) out << (v & 1) << ' ' << (v >> 1 & 1) << ' ' << (v >> 2 & 1) << '\n';
  out << extra.str() << faces.str();
  return off;
}

// The unit cube cut into 2³ cells of Kuhn tetrahedra, at `order`, with the boundary as its proxy.
struct MeshedCube {
  std::unique_ptr<domain::Domain> domain = domain::open_domain({unit_cube_off(), "", {}, 0});
  domain::CreaseCurves creases{domain->sharp_features(60.0), 0.01};
  mesh::BezierMesh mesh;
  mesh::RestrictedDelaunay proxy;
  explicit MeshedCube(int order) {
    const testing::SimplexMesh box = testing::make_box_mesh(3, 2, 0.0, 1);
    mesh = mesh::make_straight_bezier_mesh(3, order, box.vertices, box.simplices);
    const mesh::MeshBoundary boundary = mesh::mesh_boundary(mesh);
    proxy.simplices = box.simplices;
    proxy.boundary_faces = boundary.faces;
    proxy.face_simplex = boundary.face_element;
  }
  std::vector<double> vertices() const { return {mesh.control_points.begin(), mesh.control_points.begin() + 27 * 3}; }
};

// How many of p's coordinates are 0 or 1: 2 on an edge of the unit cube, 3 at a corner.
int cube_boundary_coordinates(const double* p) {
  int n = 0;
  for (int r = 0; r < 3; ++r) n += std::abs(p[r]) < 1e-12 || std::abs(p[r] - 1.0) < 1e-12;
  return n;
}

// A spike too narrow for random samples to reach its apex (0.02 wide, 0.05 high, on the cube's top face):
// the domain's own vertices and the finer lattice near the farthest samples find the apex, whatever the
// seed, so the distance from the domain to the flat cube's mesh is the spike's height.
TEST(CurvedMesh, HausdorffFindsASpikeNarrowerThanTheSamplesSpacing) {
  const auto domain = domain::open_domain({unit_cube_off(0.05), "", {}, 0});
  const testing::SimplexMesh box = testing::make_box_mesh(3, 2, 0.0, 1);
  const mesh::BezierMesh cube = mesh::make_straight_bezier_mesh(3, 2, box.vertices, box.simplices);
  const mesh::MeshBoundary boundary = mesh::mesh_boundary(cube);
  for (unsigned seed : {1u, 2u, 3u}) {
    const report::Hausdorff h = report::boundary_hausdorff(*domain, cube, boundary.faces, boundary.face_element, 8, 20000, seed,
                                                             report::DomainSampling::facets);
    EXPECT_NEAR(h.domain_to_mesh, 0.05, 1e-12) << "seed " << seed;
    EXPECT_NEAR(h.domain_to_mesh_at[2], 1.05, 1e-12) << "seed " << seed;
    EXPECT_LT(h.mesh_to_domain, 0.02) << "seed " << seed;  // the hole under the spike is within its width of the mesh
  }
}

TEST(FeatureFitting, TheClosestCreasePointIsTheClosestPointOfEverySegment) {
  domain::SharpFeatures features;
  features.crease_edges = {{{{0, 0, 0}, {1, 0, 0}}}, {{{1, 0, 0}, {1, 0.3, 0.1}}}, {{{1, 0.3, 0.1}, {0.2, 0.9, 0.4}}}, {{{2, 2, 2}, {2.05, 2, 2}}}};
  const domain::CreaseCurves creases(features, 0.07);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coordinate(-0.5, 2.5);
  for (int trial = 0; trial < 500; ++trial) {
    const double x[3] = {coordinate(rng), coordinate(rng), coordinate(rng)};
    double best = INFINITY;
    for (const auto& [a, b] : features.crease_edges) best = std::min(best, domain::point_segment_distance(x, a.data(), b.data()));
    const domain::Point c = creases.closest_point(x);
    EXPECT_NEAR(std::hypot(x[0] - c[0], x[1] - c[1], x[2] - c[2]), best, 1e-12);
  }
}

TEST(FeatureFitting, AMeshedCubeHasItsTwelveEdgesAndEightCornersRestricted) {
  const MeshedCube cube(1);
  EXPECT_EQ(cube.creases.corners().size(), 8u);
  const optimize::RestrictedFeatures restricted = optimize::restrict_features(cube.creases, cube.proxy, cube.vertices());
  ASSERT_EQ(restricted.edges.size(), 24u);  // two mesh edges along each of the cube's 12 edges
  for (const auto& e : restricted.edges) {
    EXPECT_GE(cube_boundary_coordinates(&cube.mesh.control_points[e.a * 3]), 2);
    EXPECT_GE(cube_boundary_coordinates(&cube.mesh.control_points[e.b * 3]), 2);
    double middle[3];
    for (int r = 0; r < 3; ++r) middle[r] = 0.5 * (cube.mesh.control_points[e.a * 3 + r] + cube.mesh.control_points[e.b * 3 + r]);
    EXPECT_EQ(cube_boundary_coordinates(middle), 2) << "not along an edge of the cube: " << e.a << "-" << e.b;
  }
  ASSERT_EQ(restricted.corners.size(), 8u);
  for (const auto& c : restricted.corners) {
    EXPECT_EQ(cube_boundary_coordinates(&cube.mesh.control_points[c.vertex * 3]), 3);
    EXPECT_GT(c.spacing, 0.5);  // the mean of 3 cube edges (1/2) and of the face diagonals at the corner (√2/2)
    EXPECT_LT(c.spacing, std::sqrt(0.5));
  }
}

TEST(FeatureFitting, TheCreaseForceVanishesOnTheCreasesAndPullsAnEdgeBackOntoItsCrease) {
  MeshedCube cube(2);
  const optimize::RestrictedFeatures restricted = optimize::restrict_features(cube.creases, cube.proxy, cube.vertices());
  const optimize::FaceBasis edge = optimize::make_face_basis(2, 2, cubature::cubature_rule(1, 6));
  const double lambda = 10.0;
  std::vector<double> force(cube.mesh.control_points.size(), 0.0);
  optimize::add_feature_forces(cube.creases, restricted, cube.mesh, cube.mesh.control_points, edge, lambda, nullptr, force);
  EXPECT_LT(*std::max_element(force.begin(), force.end(), [](double a, double b) { return std::abs(a) < std::abs(b); }), 1e-12);
  // The middle control point of a crease edge (length e = 1/2) pushed off the cube's edge by δ along
  // the inward diagonal: the curve leaves the crease by B_1(t) |δ|, B_1 = 2t(1-t). The force on it,
  // against δ, is λ e² ∫ B_1 (B_1 |δ|) e dt = λ e³ (2/15) |δ| from the closest points (f_{τ→C}), as
  // much again from the crease samples (f_{C→τ}).
  const auto& e = restricted.edges.front();
  const int ends[2] = {e.a, e.b};
  const int middle = mesh::subsimplex_control_points(cube.mesh, e.element, ends, 2)[1];
  std::vector<double> x = cube.mesh.control_points;
  double push[3];
  for (int r = 0; r < 3; ++r) {
    const double c = x[middle * 3 + r];
    push[r] = std::abs(c) < 1e-12 ? 0.02 : std::abs(c - 1.0) < 1e-12 ? -0.02 : 0.0;
    x[middle * 3 + r] += push[r];
  }
  std::fill(force.begin(), force.end(), 0.0);
  optimize::add_feature_forces(cube.creases, restricted, cube.mesh, x, edge, lambda, nullptr, force);
  const double length = std::hypot(push[0], push[1], push[2]);
  const double back = -(force[middle * 3] * push[0] + force[middle * 3 + 1] * push[1] + force[middle * 3 + 2] * push[2]) / length;
  const double one_sided = lambda * std::pow(0.5, 3) * (2.0 / 15.0) * length;
  EXPECT_GT(back, 1.6 * one_sided);
  EXPECT_LT(back, 2.2 * one_sided);
  // The edge's ends get none of it (the corner at one end pulls nothing: the vertex is on it).
  for (int v : ends) EXPECT_EQ(std::hypot(force[v * 3], force[v * 3 + 1], force[v * 3 + 2]), 0.0) << "vertex " << v;
}

TEST(FeatureFitting, InterpolationPutsTheVerticesAndNodesOfCreaseEdgesOnTheCrease) {
  MeshedCube cube(3);
  const optimize::RestrictedFeatures restricted = optimize::restrict_features(cube.creases, cube.proxy, cube.vertices());
  const mesh::BezierMesh straight = cube.mesh;
  // Vertex 1, (1/2, 0, 0) in the middle of a cube edge, pushed inside, nearer the face z = 0.
  auto largest_crease_gap = [&](const optimize::FeatureTargets& targets) {
    cube.mesh = straight;
    cube.mesh.control_points[1 * 3 + 1] = 0.02;
    cube.mesh.control_points[1 * 3 + 2] = 0.01;
    optimize::interpolate_boundary(*cube.domain, cube.proxy, cube.mesh, targets);
    double gap = 0.0;
    for (const auto& e : restricted.edges) {
      if (e.a != 1 && e.b != 1) continue;
      const int ends[2] = {e.a, e.b};
      const std::vector<int> ids = mesh::subsimplex_control_points(cube.mesh, e.element, ends, 2);
      for (double t = 0.0; t <= 1.0; t += 0.125) {
        double p[3] = {0, 0, 0};
        const double b[4] = {std::pow(1 - t, 3), 3 * t * std::pow(1 - t, 2), 3 * t * t * (1 - t), std::pow(t, 3)};
        for (int j = 0; j < 4; ++j)
          for (int r = 0; r < 3; ++r) p[r] += b[j] * cube.mesh.control_points[ids[j] * 3 + r];
        const domain::Point c = cube.creases.closest_point(p);
        gap = std::max(gap, std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]));
      }
    }
    return gap;
  };
  EXPECT_NEAR(largest_crease_gap({}), 0.02, 1e-12);  // onto the closest point of the face z = 0
  EXPECT_LT(largest_crease_gap({&cube.creases, &restricted}), 1e-12);
}

TEST(FeatureFitting, InterpolationRefusesAVertexMoveOntoACreaseThatWouldFlattenAFace) {
  MeshedCube cube(3);
  optimize::RestrictedFeatures restricted = optimize::restrict_features(cube.creases, cube.proxy, cube.vertices());
  // A boundary face with two vertices p, q on the cube's edge y = z = 0 and its third, c, the centre of
  // the face z = 0; c moved to 0.03 above the middle of pq and made the end of a restricted edge: its
  // move onto the crease would leave the face pqc flat (its angles at p and q are 6.8° without it).
  auto on_edge = [&](int v) {
    const double* x = &cube.mesh.control_points[v * 3];
    return std::abs(x[1]) < 1e-12 && std::abs(x[2]) < 1e-12;
  };
  int face = -1, c = -1;
  for (size_t f = 0; f < cube.proxy.face_simplex.size() && face < 0; ++f) {
    const int* v = &cube.proxy.boundary_faces[f * 3];
    for (int k = 0; k < 3 && face < 0; ++k) {
      const double* x = &cube.mesh.control_points[v[k] * 3];
      if (std::abs(x[0] - 0.5) < 1e-12 && std::abs(x[1] - 0.5) < 1e-12 && std::abs(x[2]) < 1e-12 && on_edge(v[(k + 1) % 3]) && on_edge(v[(k + 2) % 3]))
        face = static_cast<int>(f), c = v[k];
    }
  }
  ASSERT_GE(face, 0);
  const int* v = &cube.proxy.boundary_faces[face * 3];
  const int p = v[0] == c ? v[1] : v[0], q = v[2] == c ? v[1] : v[2];
  const domain::Point moved = {0.5 * (cube.mesh.control_points[p * 3] + cube.mesh.control_points[q * 3]), 0.03, 0.0};
  cube.mesh = mesh::make_straight_bezier_mesh(3, 3, [&] {
    std::vector<double> x = cube.vertices();
    std::copy(moved.begin(), moved.end(), &x[c * 3]);
    return x;
  }(), cube.proxy.simplices);
  restricted.edges.push_back({c, p, cube.proxy.face_simplex[face]});  // reach: a fifth of |cp| = 0.05
  optimize::interpolate_boundary(*cube.domain, cube.proxy, cube.mesh, {&cube.creases, &restricted});
  for (int r = 0; r < 3; ++r) EXPECT_EQ(cube.mesh.control_points[c * 3 + r], moved[r]) << "coordinate " << r;
  // p and q stay where they are: on the crease.
  EXPECT_TRUE(on_edge(p));
  EXPECT_TRUE(on_edge(q));
}

TEST(SliverFlips, TwoFlatTetrahedraBecomeThreeAroundAnEdge) {
  std::vector<double> x = {0, 0, 0.1, 0, 0, -0.1};  // a, b: the edge
  for (int k = 0; k < 3; ++k) x.insert(x.end(), {std::cos(2 * M_PI * k / 3), std::sin(2 * M_PI * k / 3), 0.0});
  mesh::RestrictedDelaunay proxy;
  proxy.simplices = {2, 3, 4, 0, 2, 3, 4, 1};
  // A cap on each outer face, so that the flip's new tetrahedra do not have two boundary faces.
  for (int apex : {0, 1})
    for (int k = 0; k < 3; ++k) {
      const int u = 2 + k, v = 2 + (k + 1) % 3;
      const double mid[3] = {(x[u * 3] + x[v * 3]) / 2, (x[u * 3 + 1] + x[v * 3 + 1]) / 2, 0.0};
      const double side = apex == 0 ? 1.0 : -1.0;
      x.insert(x.end(), {mid[0] * 1.2, mid[1] * 1.2, side * 0.8});
      proxy.simplices.insert(proxy.simplices.end(), {u, v, apex, static_cast<int>(x.size()) / 3 - 1});
    }
  auto signed_volume = [&](const int* t) {
    double e[3][3];
    for (int k = 0; k < 3; ++k)
      for (int r = 0; r < 3; ++r) e[k][r] = x[t[k + 1] * 3 + r] - x[t[0] * 3 + r];
    return (e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
            e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0])) / 6;
  };
  auto volume = [&](const std::vector<int>& simplices) {  // every simplex positively oriented
    double total = 0.0;
    for (size_t s = 0; s < simplices.size(); s += 4) {
      EXPECT_GT(signed_volume(&simplices[s]), 0.0) << "simplex " << s / 4;
      total += signed_volume(&simplices[s]);
    }
    return total;
  };
  for (size_t s = 0; s < proxy.simplices.size(); s += 4)
    if (signed_volume(&proxy.simplices[s]) < 0) std::swap(proxy.simplices[s], proxy.simplices[s + 1]);
  const mesh::BezierMesh straight = mesh::make_straight_bezier_mesh(3, 1, x, proxy.simplices);
  const mesh::MeshBoundary boundary = mesh::mesh_boundary(straight);
  proxy.boundary_faces = boundary.faces;
  proxy.face_simplex = boundary.face_element;
  const double before = report::proxy_quality(3, x, proxy.simplices).min_angle_deg, volume_before = volume(proxy.simplices);
  const optimize::FlipStats stats = optimize::flip_slivers(proxy, x, 25.0);
  EXPECT_NEAR(before, std::atan(0.2) * 180 / M_PI, 1e-9);
  EXPECT_EQ(stats.slivers_before, 2);
  EXPECT_EQ(stats.flips, 1);
  EXPECT_EQ(stats.slivers_after, 3);  // 22.62° is still under the target
  ASSERT_EQ(proxy.simplices.size(), 4u * (6 + 3));
  EXPECT_NEAR(volume(proxy.simplices), volume_before, 1e-14);
  EXPECT_NEAR(report::proxy_quality(3, x, proxy.simplices).min_angle_deg, 22.62, 0.01);
  const mesh::MeshBoundary after = mesh::mesh_boundary(mesh::make_straight_bezier_mesh(3, 1, x, proxy.simplices));
  auto sorted_faces = [](const std::vector<int>& faces) {
    std::vector<std::array<int, 3>> out;
    for (size_t f = 0; f < faces.size(); f += 3) {
      std::array<int, 3> t{faces[f], faces[f + 1], faces[f + 2]};
      std::sort(t.begin(), t.end());
      out.push_back(t);
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  EXPECT_EQ(sorted_faces(after.faces), sorted_faces(boundary.faces));
  for (size_t f = 0; f < proxy.face_simplex.size(); ++f) {  // each boundary face names the simplex that holds it
    const int* t = &proxy.simplices[proxy.face_simplex[f] * 4];
    for (int k = 0; k < 3; ++k) EXPECT_NE(std::find(t, t + 4, proxy.boundary_faces[f * 3 + k]), t + 4);
  }
}

// Six times the signed volume of tetrahedron t of x.
double six_volume(const std::vector<double>& x, const int* t) {
  double e[3][3];
  for (int k = 0; k < 3; ++k)
    for (int r = 0; r < 3; ++r) e[k][r] = x[t[k + 1] * 3 + r] - x[t[0] * 3 + r];
  return e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
         e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
}

// The proxy of these tetrahedra of x, each made positive, with its boundary faces.
mesh::RestrictedDelaunay proxy_of(const std::vector<double>& x, std::vector<int> simplices) {
  mesh::RestrictedDelaunay proxy;
  proxy.simplices = std::move(simplices);
  for (size_t s = 0; s < proxy.simplices.size(); s += 4)
    if (six_volume(x, &proxy.simplices[s]) < 0) std::swap(proxy.simplices[s], proxy.simplices[s + 1]);
  const mesh::MeshBoundary boundary = mesh::mesh_boundary(mesh::make_straight_bezier_mesh(3, 1, x, proxy.simplices));
  proxy.boundary_faces = boundary.faces;
  proxy.face_simplex = boundary.face_element;
  return proxy;
}

// The octahedron |x| + |y| + |z| <= 1 as four tetrahedra around its z axis (vertices 0, 1), each with two
// boundary faces.
mesh::RestrictedDelaunay two_face_ring(const std::vector<double>& x) { return proxy_of(x, {0, 1, 2, 3, 0, 1, 3, 4, 0, 1, 4, 5, 0, 1, 5, 2}); }

const std::vector<double> octahedron_vertices = {0, 0, 1, 0, 0, -1, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};

// The octahedron inscribed in the unit ball, as four tetrahedra around its vertical axis: each has two
// boundary faces meeting at an equator edge (on the smooth sphere: no crease). One split at the axis's
// midpoint leaves eight tetrahedra of one boundary face each, the same volume and boundary, unless its
// halves are flatter than both the floor and the tetrahedra they replace.
TEST(SliverFlips, TetrahedraWithTwoBoundaryFacesAreSplitAtTheirInnerEdge) {
  const auto ball = domain::open_domain({"", "x^2+y^2+z^2-1", {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
  std::vector<double> x = octahedron_vertices;
  mesh::RestrictedDelaunay proxy = two_face_ring(x);
  // Squashed to half its height, the halves' least dihedral angle (35.3°) is under the tetrahedra's
  // (65.9°): a floor above it refuses the split, one below takes it.
  std::vector<double> squashed = x;
  for (size_t i = 2; i < squashed.size(); i += 3) squashed[i] *= 0.5;
  mesh::RestrictedDelaunay refused = proxy, taken = proxy;
  std::vector<double> squashed_refused = squashed;
  EXPECT_EQ(optimize::remove_two_face_tetrahedra(*ball, refused, squashed_refused, 60.0, 40.0, 10).splits, 0);
  EXPECT_EQ(squashed_refused.size(), x.size());
  EXPECT_EQ(refused.simplices, proxy.simplices);
  EXPECT_EQ(optimize::remove_two_face_tetrahedra(*ball, taken, squashed, 60.0, 30.0, 10).splits, 1);
  mesh::RestrictedDelaunay unchanged = proxy;
  std::vector<double> same = x;
  EXPECT_EQ(optimize::remove_two_face_tetrahedra(*ball, unchanged, same, 60.0, 10.0, 0).splits, 0);  // no allowance: no split
  EXPECT_EQ(same.size(), x.size());
  ASSERT_EQ(optimize::remove_two_face_tetrahedra(*ball, proxy, x, 60.0, 10.0, 10).splits, 1);
  ASSERT_EQ(x.size(), 7u * 3);
  for (int r = 0; r < 3; ++r) EXPECT_EQ(x[18 + r], 0.0);  // the axis's midpoint
  ASSERT_EQ(proxy.simplices.size(), 8u * 4);
  double volume = 0.0;
  std::vector<int> faces_of(8, 0);
  for (int s : proxy.face_simplex) ++faces_of[s];
  for (int s = 0; s < 8; ++s) {
    EXPECT_GT(six_volume(x, &proxy.simplices[s * 4]), 0.0);
    volume += six_volume(x, &proxy.simplices[s * 4]) / 6;
    EXPECT_EQ(faces_of[s], 1) << "simplex " << s;
  }
  EXPECT_NEAR(volume, 4.0 / 3.0, 1e-14);
  for (size_t f = 0; f < proxy.face_simplex.size(); ++f) {  // each boundary face names the simplex that holds it
    const int* t = &proxy.simplices[proxy.face_simplex[f] * 4];
    for (int k = 0; k < 3; ++k) EXPECT_NE(std::find(t, t + 4, proxy.boundary_faces[f * 3 + k]), t + 4);
  }
}

// The same ring of four two-face tetrahedra, on domains through its six vertices whose boundary is dented
// inward between them: |x| + |y| + |z| + c (|xy| + |yz| + |zx|) <= 1. A half stands 1 / sqrt(3) over its
// boundary face; with c = 0.25 the boundary lies at most 0.04 inward of the face, and the split is
// taken; with c = 16 it lies farther inward than half the half's height: curving the face onto it
// would fold the half, and the split is refused.
std::string dented_octahedron(double c) { return "abs(x)+abs(y)+abs(z)+" + std::to_string(c) + "*(abs(x*y)+abs(y*z)+abs(z*x))-1"; }

TEST(SliverFlips, ASplitWhoseHalvesCannotBeCurvedOntoTheDomainIsRefused) {
  const mesh::RestrictedDelaunay proxy = two_face_ring(octahedron_vertices);
  for (const auto& [c, splits] : {std::pair{16.0, 0}, std::pair{0.25, 1}}) {
    const auto octahedron = domain::open_domain({"", dented_octahedron(c), {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
    mesh::RestrictedDelaunay p = proxy;
    std::vector<double> v = octahedron_vertices;
    EXPECT_EQ(optimize::remove_two_face_tetrahedra(*octahedron, p, v, 60.0, 10.0, 10).splits, splits) << "c = " << c;
    EXPECT_EQ(v.size(), octahedron_vertices.size() + 3u * splits);
  }
}

// Two caps on one triangle (the half y >= 0 of the same octahedron, cut in two at z = 0), on the dented
// domains above. Split at its centroid (0, 1/4, ±1/4), a cap's parts stand 0.29 over its faces on the
// octahedron's boundary; with c = 4 the boundary lies up to 0.26 inward of them and the split is
// refused (the centroids are inside), and so is the flip of both caps together (three tetrahedra of two
// boundary faces each). With c = 0.25 (0.04 inward) the first cap is split, and the second flips with
// the first's inner part into three tetrahedra of one boundary face each, without a vertex.
TEST(SliverFlips, ACapWhosePartsCannotBeCurvedOntoTheDomainIsNotSplit) {
  const std::vector<double> x = {0, 0, 1, 0, 0, -1, 1, 0, 0, 0, 1, 0, -1, 0, 0};
  const mesh::RestrictedDelaunay proxy = proxy_of(x, {0, 2, 3, 4, 1, 2, 3, 4});
  for (const auto& [c, changes] : {std::pair{4.0, 0}, std::pair{0.25, 1}}) {
    const auto dented = domain::open_domain({"", dented_octahedron(c), {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
    mesh::RestrictedDelaunay p = proxy;
    std::vector<double> v = x;
    const optimize::TwoFaceRemoval removed = optimize::remove_two_face_tetrahedra(*dented, p, v, 60.0, 10.0, 10);
    EXPECT_EQ(removed.splits, changes) << "c = " << c;
    EXPECT_EQ(removed.flips, changes) << "c = " << c;
    ASSERT_EQ(p.simplices.size(), (2u + 3u * removed.splits + removed.flips) * 4);
    for (size_t s = 0; s < p.simplices.size(); s += 4) EXPECT_GT(six_volume(v, &p.simplices[s]), 0.0);
  }
}

// The tetrahedra of a restricted Delaunay mesh with two or three faces on its boundary.
int two_face_tetrahedra(const mesh::RestrictedDelaunay& proxy) {
  std::vector<int> faces_of(proxy.simplices.size() / 4, 0);
  for (int s : proxy.face_simplex) ++faces_of[s];
  return static_cast<int>(std::count_if(faces_of.begin(), faces_of.end(), [](int n) { return n > 1; }));
}

// `on_sphere` random points of the unit sphere, then `inside` random points of the cube [-half, half]³.
std::vector<double> ball_points(int on_sphere, int inside, double half, unsigned seed) {
  std::vector<double> x;
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss;
  for (int i = 0; i < on_sphere; ++i) {
    const double a = gauss(rng), b = gauss(rng), c = gauss(rng), r = std::sqrt(a * a + b * b + c * c);
    x.insert(x.end(), {a / r, b / r, c / r});
  }
  std::uniform_real_distribution<double> unit(-half, half);
  while (x.size() < static_cast<size_t>(on_sphere + inside) * 3) x.insert(x.end(), {unit(rng), unit(rng), unit(rng)});
  return x;
}

// The unpeeled restricted Delaunay mesh of the unit ball on 80 random points of its sphere and 40 inside
// has tetrahedra with two boundary faces. With no vertex to spend, flips take some apart: fewer of them
// (each flip at least one), the same vertices, boundary faces and volume, every tetrahedron positive.
TEST(SliverFlips, TetrahedraWithTwoBoundaryFacesAreFlippedApartWithoutAVertex) {
  const auto ball = domain::open_domain({"", "x^2+y^2+z^2-1", {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
  std::vector<double> x = ball_points(80, 40, 0.6, 3);
  mesh::RestrictionOptions options;
  options.peel_slivers = false;
  mesh::RestrictedDelaunay proxy = mesh::restricted_delaunay(3, x, *ball, options);
  auto volume = [&](const mesh::RestrictedDelaunay& p) {
    double v = 0;
    for (size_t s = 0; s < p.simplices.size(); s += 4) v += six_volume(x, &p.simplices[s]) / 6;
    return v;
  };
  const int before = two_face_tetrahedra(proxy);
  const double volume_before = volume(proxy);
  const std::vector<int> faces = proxy.boundary_faces;
  ASSERT_GT(before, 0);
  const optimize::TwoFaceRemoval removed = optimize::remove_two_face_tetrahedra(*ball, proxy, x, 60.0, 0.0, 0);
  EXPECT_EQ(removed.splits, 0);
  EXPECT_GT(removed.flips, 0);
  EXPECT_LE(two_face_tetrahedra(proxy), before - removed.flips);
  EXPECT_EQ(x.size(), 120u * 3);
  EXPECT_EQ(proxy.boundary_faces, faces);
  EXPECT_NEAR(volume(proxy), volume_before, 1e-12);
  for (size_t s = 0; s < proxy.simplices.size(); s += 4) EXPECT_GT(six_volume(x, &proxy.simplices[s]), 0.0);
}

// The boundary faces of a proxy, each rotated to start at its least vertex (the orientation kept), sorted.
std::vector<std::array<int, 3>> oriented_faces(const mesh::RestrictedDelaunay& proxy) {
  std::vector<std::array<int, 3>> out;
  for (size_t f = 0; f < proxy.boundary_faces.size(); f += 3) {
    std::array<int, 3> face{proxy.boundary_faces[f], proxy.boundary_faces[f + 1], proxy.boundary_faces[f + 2]};
    std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());
    out.push_back(face);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Each boundary face of the proxy names a simplex that holds it.
void expect_faces_held(const mesh::RestrictedDelaunay& proxy) {
  for (size_t g = 0; g < proxy.face_simplex.size(); ++g) {
    const int* t = &proxy.simplices[proxy.face_simplex[g] * 4];
    for (int k = 0; k < 3; ++k) EXPECT_NE(std::find(t, t + 4, proxy.boundary_faces[g * 3 + k]), t + 4);
  }
}

// A restricted Delaunay mesh of the unit ball (60 points on its sphere, 30 inside) with a cap put on a
// boundary face whose tetrahedron has no other: its apex on the sphere over the face's centroid (a flat
// cap on the smooth boundary) is removed with the cap, which leaves the mesh as it was, the fourth face
// on the boundary and oriented outward. With the apex set out to a spike, or off to the side of the
// face, the cap stays.
TEST(SliverFlips, AFlatCapWhoseApexIsInNoOtherTetrahedronIsRemovedWithIt) {
  const auto ball = domain::open_domain({"", "x^2+y^2+z^2-1", {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
  const std::vector<double> x = ball_points(60, 30, 0.5, 5);
  const mesh::RestrictedDelaunay proxy = mesh::restricted_delaunay(3, x, *ball, {});
  std::vector<int> faces_of(proxy.simplices.size() / 4, 0);
  for (int s : proxy.face_simplex) ++faces_of[s];
  size_t f = 0;
  while (f < proxy.face_simplex.size() && faces_of[proxy.face_simplex[f]] != 1) ++f;
  ASSERT_LT(f, proxy.face_simplex.size());
  const int* face = &proxy.boundary_faces[f * 3];
  double centroid[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (int r = 0; r < 3; ++r) centroid[r] += x[face[k] * 3 + r] / 3;
  const double norm = std::hypot(centroid[0], centroid[1], centroid[2]);
  const double size = std::hypot(x[face[0] * 3] - x[face[1] * 3], x[face[0] * 3 + 1] - x[face[1] * 3 + 1], x[face[0] * 3 + 2] - x[face[1] * 3 + 2]);
  std::vector<int> with_cap = proxy.simplices;
  with_cap.insert(with_cap.end(), {face[0], face[1], face[2], 90});
  const mesh::RestrictedDelaunay straight = proxy_of(x, proxy.simplices);
  // Off to the side: from the middle of the face's edge (0, 1), in the face's plane and away from its
  // third corner, as far as the face's longest edge (then onto the sphere).
  double side[3], middle[3], e[3], w[3], longest = 0.0;
  for (int k = 0; k < 3; ++k)
    longest = std::max(longest, std::hypot(x[face[k] * 3] - x[face[(k + 1) % 3] * 3], x[face[k] * 3 + 1] - x[face[(k + 1) % 3] * 3 + 1],
                                           x[face[k] * 3 + 2] - x[face[(k + 1) % 3] * 3 + 2]));
  for (int r = 0; r < 3; ++r)
    middle[r] = 0.5 * (x[face[0] * 3 + r] + x[face[1] * 3 + r]), e[r] = x[face[1] * 3 + r] - x[face[0] * 3 + r], w[r] = x[face[2] * 3 + r] - x[face[0] * 3 + r];
  const double along = (w[0] * e[0] + w[1] * e[1] + w[2] * e[2]) / (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  for (int r = 0; r < 3; ++r) side[r] = along * e[r] - w[r];  // from the third corner's foot on the edge, away from it
  const double side_norm = std::hypot(side[0], side[1], side[2]);
  // The apex: on the sphere over the centroid (removed); a spike, the face's size out (kept); off to
  // the side (kept).
  for (const int where : {0, 1, 2}) {
    const bool removed = where == 0;
    std::vector<double> v = x;
    double apex[3];
    for (int r = 0; r < 3; ++r)
      apex[r] = where == 1 ? centroid[r] * (1.0 + size / norm) : where == 2 ? middle[r] + longest * side[r] / side_norm : centroid[r];
    const double r_apex = where == 1 ? 1.0 : std::hypot(apex[0], apex[1], apex[2]);
    for (int r = 0; r < 3; ++r) v.push_back(apex[r] / r_apex);
    const mesh::RestrictedDelaunay before = proxy_of(v, with_cap);
    mesh::RestrictedDelaunay capped = before;
    const std::vector<int> new_id = optimize::remove_flat_caps(*ball, capped, v, 60.0);
    ASSERT_EQ(new_id.size(), 91u);
    for (int i = 0; i < 90; ++i) EXPECT_EQ(new_id[i], i);
    if (!removed) {
      EXPECT_EQ(new_id[90], 90) << "a spike or an apex off to the side may be the domain's tip or rim: kept (case " << where << ")";
      EXPECT_EQ(capped.simplices, before.simplices);
      EXPECT_EQ(capped.boundary_faces, before.boundary_faces);
      continue;
    }
    EXPECT_EQ(new_id[90], -1);
    EXPECT_EQ(v, x);
    EXPECT_EQ(capped.simplices, straight.simplices);
    EXPECT_EQ(oriented_faces(capped), oriented_faces(straight));
    expect_faces_held(capped);
  }
}

// The ball's mesh again with a flat cap on one boundary face (its apex on the sphere over the face's
// centroid) and a spike from the same apex to a face sharing no vertex with it: the apex's boundary is
// pinched there. The flat cap goes, its fourth face back on the boundary; the apex and the spike stay.
TEST(SliverFlips, AFlatCapWhoseApexIsInAnotherTetrahedronGoesAndItsApexStays) {
  const auto ball = domain::open_domain({"", "x^2+y^2+z^2-1", {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
  std::vector<double> x = ball_points(60, 30, 0.5, 5);
  const mesh::RestrictedDelaunay proxy = mesh::restricted_delaunay(3, x, *ball, {});
  std::vector<int> faces_of(proxy.simplices.size() / 4, 0);
  for (int s : proxy.face_simplex) ++faces_of[s];
  const auto face = [&](size_t f) { return std::vector<int>(&proxy.boundary_faces[f * 3], &proxy.boundary_faces[f * 3] + 3); };
  const auto lone = [&](size_t f) { return faces_of[proxy.face_simplex[f]] == 1; };
  size_t capped_face = 0;
  while (capped_face < proxy.face_simplex.size() && !lone(capped_face)) ++capped_face;
  ASSERT_LT(capped_face, proxy.face_simplex.size());
  const std::vector<int> a = face(capped_face);
  size_t spiked_face = 0;
  const auto disjoint = [&](const std::vector<int>& b) { return std::none_of(b.begin(), b.end(), [&](int v) { return std::count(a.begin(), a.end(), v); }); };
  while (spiked_face < proxy.face_simplex.size() && !(lone(spiked_face) && disjoint(face(spiked_face)))) ++spiked_face;
  ASSERT_LT(spiked_face, proxy.face_simplex.size());
  const std::vector<int> b = face(spiked_face);
  double apex[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (int r = 0; r < 3; ++r) apex[r] += x[a[k] * 3 + r] / 3;
  const double norm = std::hypot(apex[0], apex[1], apex[2]);
  for (double& c : apex) x.push_back(c / norm);
  std::vector<int> spiked = proxy.simplices;
  spiked.insert(spiked.end(), {b[0], b[1], b[2], 90});
  std::vector<int> with_cap = spiked;
  with_cap.insert(with_cap.end(), {a[0], a[1], a[2], 90});
  mesh::RestrictedDelaunay capped = proxy_of(x, with_cap);
  const mesh::RestrictedDelaunay expected = proxy_of(x, spiked);
  std::vector<double> v = x;
  const std::vector<int> new_id = optimize::remove_flat_caps(*ball, capped, v, 60.0);
  ASSERT_EQ(new_id.size(), 91u);
  for (int i = 0; i < 91; ++i) EXPECT_EQ(new_id[i], i);
  EXPECT_EQ(v, x);
  EXPECT_EQ(capped.simplices, expected.simplices);
  EXPECT_EQ(oriented_faces(capped), oriented_faces(expected));
  expect_faces_held(capped);
}

// The restricted Delaunay mesh of the unit ball on x, less the flat slivers with two boundary faces that
// the removal takes away (random points leave some), again until none is left: the mesh it leaves as it is.
mesh::RestrictedDelaunay ball_without_flat_slivers(const domain::Domain& ball, const std::vector<double>& x) {
  mesh::RestrictedDelaunay proxy = mesh::restricted_delaunay(3, x, ball, {});
  for (int pass = 0; pass < 10; ++pass)  // a sliver whose neighbor got a face in one pass may go in the next
    if (optimize::remove_flat_two_face_slivers(ball, proxy, x, 60.0, 90.0) == 0) return proxy_of(x, proxy.simplices);
  ADD_FAILURE() << "the flat sliver removal on the ball does not end";
  return proxy;
}

// The ball's mesh with a sliver put on two boundary faces (a, b, c) and (a, b, d) that meet at an edge:
// the tetrahedron (a, b, c, d). Where the two faces are within 30° of a plane and make a convex
// quadrilateral (the sliver flat, its boundary edge (c, d) crossing (a, b) just above it) and both
// tetrahedra under them have no other boundary face, it is removed and the mesh is as it was; where one
// of them has another, it would get two, and the sliver stays; so does any whose least dihedral angle
// is not under the bound. (Where a tetrahedron beside those has two boundary faces, the sliver's cover
// may let that one go first: not a case here.)
TEST(SliverFlips, AFlatSliverWithTwoBoundaryFacesIsRemovedWhereItsNeighborsKeepOneEach) {
  const auto ball = domain::open_domain({"", "x^2+y^2+z^2-1", {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
  const std::vector<double> x = ball_points(60, 30, 0.5, 5);
  const mesh::RestrictedDelaunay proxy = ball_without_flat_slivers(*ball, x);
  std::vector<int> faces_of(proxy.simplices.size() / 4, 0);
  for (int s : proxy.face_simplex) ++faces_of[s];
  std::map<std::pair<int, int>, std::vector<int>> faces_at_edge;
  for (int f = 0; f < static_cast<int>(proxy.face_simplex.size()); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = proxy.boundary_faces[f * 3 + k], b = proxy.boundary_faces[f * 3 + (k + 1) % 3];
      faces_at_edge[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  auto point = [&](int v) { return Eigen::Vector3d(x[v * 3], x[v * 3 + 1], x[v * 3 + 2]); };
  std::map<std::array<int, 3>, std::vector<int>> holders;
  for (int t = 0; t < static_cast<int>(faces_of.size()); ++t)
    for (int k = 0; k < 4; ++k) {
      std::array<int, 3> face{proxy.simplices[t * 4 + (k + 1) % 4], proxy.simplices[t * 4 + (k + 2) % 4], proxy.simplices[t * 4 + (k + 3) % 4]};
      std::sort(face.begin(), face.end());
      holders[face].push_back(t);
    }
  // Whether a tetrahedron beside t has two boundary faces: with t's face covered, it may go first.
  auto beside_two_face = [&](int t) {
    for (const auto& [face, held] : holders)
      if (std::count(held.begin(), held.end(), t))
        for (int u : held)
          if (u != t && faces_of[u] == 2) return true;
    return false;
  };
  int removed_cases = 0, kept_cases = 0;
  for (const auto& [edge, faces] : faces_at_edge) {
    ASSERT_EQ(faces.size(), 2u);
    const int f = faces[0], g = faces[1];
    const int lone = (faces_of[proxy.face_simplex[f]] == 1) + (faces_of[proxy.face_simplex[g]] == 1);
    if (proxy.face_simplex[f] == proxy.face_simplex[g] || lone == 0) continue;
    auto third = [&](int h) {
      for (int k = 0; k < 3; ++k)
        if (proxy.boundary_faces[h * 3 + k] != edge.first && proxy.boundary_faces[h * 3 + k] != edge.second) return proxy.boundary_faces[h * 3 + k];
      return -1;
    };
    const int c = third(f), d = third(g);
    if (faces_at_edge.count({std::min(c, d), std::max(c, d)})) continue;  // (c, d) on the boundary already
    // Seen along the faces' mean normal, (c, d) crosses (a, b) where the quadrilateral (a, c, b, d) is
    // convex; where it is not, the faces (a, c, d) and (b, c, d) would overlap there.
    const Eigen::Vector3d pa = point(edge.first), pb = point(edge.second), pc = point(c), pd = point(d);
    const Eigen::Vector3d n = ((pb - pa).cross(pc - pa).normalized() + (pd - pa).cross(pb - pa).normalized()).normalized();
    auto side = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) { return n.dot((q - p).cross(r - p)); };
    const bool convex = side(pa, pb, pc) * side(pa, pb, pd) < 0 && side(pc, pd, pa) * side(pc, pd, pb) < 0;
    // the faces' normals within 30° of each other: (c, d) nearer (a, b) than sin 15° / 2 of the longer
    const bool flat = (pb - pa).cross(pc - pa).normalized().dot((pd - pa).cross(pb - pa).normalized()) > std::cos(M_PI / 6);
    if (lone == 2 && !(convex && flat && !beside_two_face(proxy.face_simplex[f]) && !beside_two_face(proxy.face_simplex[g]))) continue;
    std::vector<int> with_sliver = proxy.simplices;
    with_sliver.insert(with_sliver.end(), {edge.first, edge.second, c, d});
    mesh::RestrictedDelaunay slivered = proxy_of(x, with_sliver);
    // at its own least dihedral angle it is not under the bound, and stays
    const double least = report::proxy_quality(3, x, {edge.first, edge.second, c, d}).min_angle_deg;
    EXPECT_EQ(optimize::remove_flat_two_face_slivers(*ball, slivered, x, 60.0, least), 0);
    const int removed = optimize::remove_flat_two_face_slivers(*ball, slivered, x, 60.0, 90.0);
    expect_faces_held(slivered);
    if (lone == 2) {
      EXPECT_EQ(removed, 1) << "the sliver on edge (" << edge.first << ", " << edge.second << ") is flat there and goes";
      EXPECT_EQ(slivered.simplices, proxy.simplices);
      EXPECT_EQ(oriented_faces(slivered), oriented_faces(proxy));
      ++removed_cases;
    } else {
      EXPECT_EQ(removed, 0) << "a tetrahedron under the sliver would get two boundary faces";
      EXPECT_EQ(slivered.simplices.size(), with_sliver.size());
      ++kept_cases;
    }
  }
  EXPECT_GT(removed_cases, 50);
  EXPECT_GT(kept_cases, 0);
}

// A restricted Delaunay mesh of the unit ball (60 points on its sphere, 30 inside). The sphere point over
// a boundary face's centroid goes in by a 1-3 split of the face and of its tetrahedron; the sphere point
// over the middle of another face's edge by a split of that edge (its tetrahedra and both its faces in
// two); a point near a third face's corner, and a second point for the first face, are left. After it
// every tetrahedron is positive and fills more than before (the pyramids over the split faces), the
// boundary faces are those of the tetrahedra, oriented outward, closed (Euler characteristic 2), and
// each names the tetrahedron that holds it.
TEST(SliverFlips, BoundaryPointsGoInByAFaceOrAnEdgeSplit) {
  const auto ball = domain::open_domain({"", "x^2+y^2+z^2-1", {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
  std::vector<double> x = ball_points(60, 30, 0.5, 5);
  mesh::RestrictedDelaunay proxy = mesh::restricted_delaunay(3, x, *ball, {});
  const int nfaces = static_cast<int>(proxy.face_simplex.size()), ntets = static_cast<int>(proxy.simplices.size()) / 4;
  auto corner = [&](int f, int k) { return &x[proxy.boundary_faces[f * 3 + k] * 3]; };
  auto shares_vertex = [&](int f, int g) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (proxy.boundary_faces[f * 3 + i] == proxy.boundary_faces[g * 3 + j]) return true;
    return false;
  };
  // On the sphere, over the point of face f with these barycentrics.
  auto over = [&](int f, double a, double b, double c) {
    domain::Point p;
    for (int r = 0; r < 3; ++r) p[r] = a * corner(f, 0)[r] + b * corner(f, 1)[r] + c * corner(f, 2)[r];
    const double norm = std::hypot(p[0], p[1], p[2]);
    for (double& coordinate : p) coordinate /= norm;
    return p;
  };
  // Three faces, each sharing no vertex with the ones before nor with their neighbours.
  std::vector<int> chosen;
  for (int f = 0; f < nfaces && chosen.size() < 3; ++f) {
    bool apart = true;
    for (int g : chosen)
      for (int h = 0; h < nfaces; ++h) apart = apart && !(shares_vertex(g, h) && shares_vertex(h, f));
    if (apart) chosen.push_back(f);
  }
  ASSERT_EQ(chosen.size(), 3u);
  const int a = proxy.boundary_faces[chosen[1] * 3], b = proxy.boundary_faces[chosen[1] * 3 + 1];
  int around_edge = 0;
  for (int s = 0; s < ntets; ++s) {
    const int* t = &proxy.simplices[s * 4];
    around_edge += std::count(t, t + 4, a) && std::count(t, t + 4, b);
  }
  const std::vector<optimize::BoundaryInsertion> places = {{chosen[0], over(chosen[0], 1.0 / 3, 1.0 / 3, 1.0 / 3)},
                                                           {chosen[1], over(chosen[1], 0.5, 0.5, 0.0)},
                                                           {chosen[2], over(chosen[2], 0.9, 0.05, 0.05)},
                                                           {chosen[0], over(chosen[0], 0.5, 0.25, 0.25)}};
  auto volume = [](const std::vector<double>& v, const mesh::RestrictedDelaunay& p) {
    double total = 0;
    for (size_t s = 0; s < p.simplices.size(); s += 4) total += six_volume(v, &p.simplices[s]) / 6;
    return total;
  };
  const double volume_before = volume(x, proxy);
  ASSERT_EQ(optimize::insert_boundary_points(*ball, proxy, x, places, 0.0), 2);
  ASSERT_EQ(x.size(), 92u * 3);
  for (int v : {90, 91}) EXPECT_NEAR(std::hypot(x[v * 3], x[v * 3 + 1], x[v * 3 + 2]), 1.0, 1e-12);  // on the sphere
  EXPECT_EQ(proxy.simplices.size(), 4u * (ntets + 2 + around_edge));
  EXPECT_EQ(proxy.face_simplex.size(), nfaces + 4u);
  for (size_t s = 0; s < proxy.simplices.size(); s += 4) EXPECT_GT(six_volume(x, &proxy.simplices[s]), 0.0);
  EXPECT_GT(volume(x, proxy), volume_before);
  EXPECT_EQ(oriented_faces(proxy), oriented_faces(proxy_of(x, proxy.simplices)));
  EXPECT_EQ(mesh::surface_topology(3, proxy.boundary_faces).euler, 2);
  for (size_t g = 0; g < proxy.face_simplex.size(); ++g) {  // each boundary face names the simplex that holds it
    const int* t = &proxy.simplices[proxy.face_simplex[g] * 4];
    for (int k = 0; k < 3; ++k) EXPECT_NE(std::find(t, t + 4, proxy.boundary_faces[g * 3 + k]), t + 4);
  }
}

// A restricted Delaunay mesh of the unit ball (60 points on its sphere, 30 inside) with two more points,
// each a hundredth of the spacing from one of the others: one inside, one on the sphere. Their short
// edges make needles and wedges that no flip mends; each collapses (as do some of the random points' own
// short edges), one end merged into the other (which stays put), and the mesh is still a ball: every
// tetrahedron positive, the boundary closed (Euler characteristic 2), oriented outward and naming its
// tetrahedra, and the least dihedral angle higher. Without the link condition the boundary comes out
// with Euler characteristic 3.
TEST(SliverFlips, ShortEdgesCollapseKeepingTheBallAndRaisingTheLeastAngle) {
  const auto ball = domain::open_domain({"", "x^2+y^2+z^2-1", {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
  std::vector<double> x = ball_points(60, 30, 0.5, 5);
  const double inner[3] = {x[60 * 3] + 0.003, x[60 * 3 + 1], x[60 * 3 + 2]};
  double outer[3] = {x[0], x[1] + 0.003, x[2]};
  const double norm = std::hypot(outer[0], outer[1], outer[2]);
  for (double& c : outer) c /= norm;
  x.insert(x.end(), inner, inner + 3);
  x.insert(x.end(), outer, outer + 3);
  mesh::RestrictedDelaunay proxy = mesh::restricted_delaunay(3, x, *ball, {});
  const double before = report::proxy_quality(3, x, proxy.simplices).min_angle_deg;
  ASSERT_LT(before, 5.0);
  std::vector<double> v = x;
  const std::vector<int> new_id = optimize::collapse_short_edges(*ball, proxy, v, 60.0, 20.0);
  ASSERT_EQ(new_id.size(), 92u);
  const auto removed = std::count(new_id.begin(), new_id.end(), -1);  // with these two, random points' own needles
  EXPECT_GE(removed, 2);
  EXPECT_TRUE(new_id[60] < 0 || new_id[90] < 0) << "the inner pair";
  EXPECT_TRUE(new_id[0] < 0 || new_id[91] < 0) << "the sphere pair";
  ASSERT_EQ(v.size(), (92u - removed) * 3);
  for (size_t old = 0; old < new_id.size(); ++old)  // the kept ends stay where they were
    if (new_id[old] >= 0)
      for (int r = 0; r < 3; ++r) EXPECT_EQ(v[new_id[old] * 3 + r], x[old * 3 + r]);
  for (size_t s = 0; s < proxy.simplices.size(); s += 4) EXPECT_GT(six_volume(v, &proxy.simplices[s]), 0.0);
  EXPECT_EQ(oriented_faces(proxy), oriented_faces(proxy_of(v, proxy.simplices)));
  EXPECT_EQ(mesh::surface_topology(3, proxy.boundary_faces).euler, 2);
  for (size_t g = 0; g < proxy.face_simplex.size(); ++g) {
    const int* t = &proxy.simplices[proxy.face_simplex[g] * 4];
    for (int k = 0; k < 3; ++k) EXPECT_NE(std::find(t, t + 4, proxy.boundary_faces[g * 3 + k]), t + 4);
  }
  EXPECT_GT(report::proxy_quality(3, v, proxy.simplices).min_angle_deg, before + 5.0);

  // A thin hexagonal slab (0.2 across, 0.02 thick) whose two centres, on its bottom and top faces, make
  // a short inner edge: both ends on the boundary but on no common boundary face, so merging them would
  // pinch the slab. Both centres stay (the rim, no crease of the smooth ball domain, may collapse onto
  // its short vertical edges) and the slab stays a ball.
  std::vector<double> slab = {0, 0, 0, 0, 0, 0.02};  // c, then c'
  for (double z : {0.0, 0.02})
    for (int i = 0; i < 6; ++i) slab.insert(slab.end(), {0.1 * std::cos(i * M_PI / 3), 0.1 * std::sin(i * M_PI / 3), z});
  std::vector<int> tets;  // each sector's prism in three: p_i = 2 + i below, q_i = 8 + i above
  for (int i = 0; i < 6; ++i) {
    const int p = 2 + i, p1 = 2 + (i + 1) % 6, q = 8 + i, q1 = 8 + (i + 1) % 6;
    tets.insert(tets.end(), {0, 1, q, q1, 0, p, q, q1, 0, p, p1, q1});
  }
  mesh::RestrictedDelaunay pinch = proxy_of(slab, tets);
  const mesh::MeshBoundary faces = mesh::mesh_boundary(mesh::make_straight_bezier_mesh(3, 1, slab, pinch.simplices));
  ASSERT_EQ(faces.face_element.size(), 24u);
  pinch.boundary_faces = faces.faces;
  pinch.face_simplex = faces.face_element;
  std::vector<double> w = slab;
  const std::vector<int> kept = optimize::collapse_short_edges(*ball, pinch, w, 60.0, 20.0);
  EXPECT_GE(kept[0], 0);
  EXPECT_GE(kept[1], 0);
  EXPECT_EQ(mesh::surface_topology(3, pinch.boundary_faces).euler, 2);
  for (size_t s = 0; s < pinch.simplices.size(); s += 4) EXPECT_GT(six_volume(w, &pinch.simplices[s]), 0.0);
}

TEST(SliverFlips, SmoothingMovesAnInnerVertexOffAFace) {
  const auto octahedron = domain::open_domain({"", "abs(x)+abs(y)+abs(z)-1", {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
  std::vector<double> x = {0.3, 0.3, 0.3};  // the inner vertex, 0.058 from the face x + y + z = 1
  for (int k = 0; k < 3; ++k)
    for (double side : {1.0, -1.0}) {
      double p[3] = {0, 0, 0};
      p[k] = side;
      x.insert(x.end(), p, p + 3);
    }
  mesh::RestrictedDelaunay proxy;
  for (int a : {1, 2})  // the eight faces: one corner on each axis
    for (int b : {3, 4})
      for (int c : {5, 6}) {
        std::array<int, 4> t{0, a, b, c};
        const bool positive = ((a == 1) == (b == 3)) == (c == 5);  // det diag(±1, ±1, ±1) > 0
        if (!positive) std::swap(t[1], t[2]);
        proxy.simplices.insert(proxy.simplices.end(), t.begin(), t.end());
      }
  const mesh::BezierMesh straight = mesh::make_straight_bezier_mesh(3, 1, x, proxy.simplices);
  ASSERT_EQ(report::certify(straight).invalid, 0);
  const mesh::MeshBoundary boundary = mesh::mesh_boundary(straight);
  proxy.boundary_faces = boundary.faces;
  proxy.face_simplex = boundary.face_element;
  const double before = report::proxy_quality(3, x, proxy.simplices).min_angle_deg;
  const std::vector<double> start = x;
  optimize::SmoothingSettings settings;
  settings.smooth_deg = 60.0;
  const int moves = optimize::smooth_slivers(*octahedron, proxy, x, settings);
  const double after = report::proxy_quality(3, x, proxy.simplices).min_angle_deg;
  EXPECT_GT(moves, 0);
  EXPECT_GT(after, before + 10) << before << " -> " << after;
  EXPECT_EQ(report::certify(mesh::make_straight_bezier_mesh(3, 1, x, proxy.simplices)).invalid, 0);
  for (size_t c = 3; c < x.size(); ++c) EXPECT_EQ(x[c], start[c]);  // the corners stay
}

// A boundary vertex v on an input crease (the octahedron's edge x + y = 1, z = 0, normals 70.5° apart)
// whose mesh faces are coplanar (the square base, in the plane x + y = 1, of a pyramid of four
// tetrahedra with an inner apex): by the mesh's normals v is smooth, and off the square's centre
// (a move along z would raise the angles); the input's crease holds it.
TEST(SliverFlips, SmoothingKeepsAVertexOnAnInputCreaseWhereTheMeshIsFlat) {
  const std::string off = ::testing::TempDir() + "/octahedron.off";
  {
    std::ofstream out(off);
    out << "OFF\n6 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n";
    for (int a : {0, 1})
      for (int b : {2, 3})
        for (int c : {4, 5}) {
          const bool outward = ((a == 0) == (b == 2)) == (c == 4);  // det of the three corners > 0
          out << "3 " << a << ' ' << (outward ? b : c) << ' ' << (outward ? c : b) << '\n';
        }
  }
  const Eigen::Vector3d v(0.5, 0.5, 0.0), along(std::sqrt(0.5), -std::sqrt(0.5), 0.0), inward(-std::sqrt(0.5), -std::sqrt(0.5), 0.0);
  const std::vector<Eigen::Vector3d> points = {v, v + 0.2 * along, v + Eigen::Vector3d(0, 0, 0.3), v - 0.2 * along, v - Eigen::Vector3d(0, 0, 0.1),
                                               v + 0.3 * inward};
  std::vector<double> x;
  for (const auto& p : points) x.insert(x.end(), p.data(), p.data() + 3);
  mesh::RestrictedDelaunay proxy;
  for (int k = 1; k <= 4; ++k) {
    std::array<int, 4> t{0, k, k % 4 + 1, 5};
    if ((points[t[1]] - points[0]).cross(points[t[2]] - points[0]).dot(points[5] - points[0]) < 0) std::swap(t[1], t[2]);
    proxy.simplices.insert(proxy.simplices.end(), t.begin(), t.end());
  }
  const mesh::MeshBoundary boundary = mesh::mesh_boundary(mesh::make_straight_bezier_mesh(3, 1, x, proxy.simplices));
  proxy.boundary_faces = boundary.faces;
  proxy.face_simplex = boundary.face_element;
  optimize::SmoothingSettings settings;
  settings.smooth_deg = 60.0;
  settings.target_deg = 60.0;  // every tetrahedron is smoothed
  const auto surface = domain::open_domain({off, "", {}, 0});
  std::vector<double> on_surface = x;
  EXPECT_EQ(optimize::smooth_slivers(*surface, proxy, on_surface, settings), 0);
  EXPECT_EQ(on_surface, x);
  // The same octahedron as an expression has no features detected: there v moves.
  const auto implicit = domain::open_domain({"", "abs(x)+abs(y)+abs(z)-1", {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2}, 0});
  std::vector<double> moved = x;
  EXPECT_GT(optimize::smooth_slivers(*implicit, proxy, moved, settings), 0);
  EXPECT_NE(std::vector<double>(moved.begin(), moved.begin() + 3), std::vector<double>(x.begin(), x.begin() + 3));
  EXPECT_TRUE(std::equal(moved.begin() + 3, moved.end(), x.begin() + 3));  // the others are on the mesh's creases
}

}  // namespace
}  // namespace codt
