// The initial mesh: budget, topology of the restricted boundary, protected creases; the compaction
// of the restriction; crease polylines and surface topology.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "core/verify.hpp"
#include "domain/open_domain.hpp"
#include "init/initial_mesh.hpp"
#include "io/schedule.hpp"
#include "mesh/proxy_delaunay.hpp"
#include "mesh/simplex_faces.hpp"
#include "sizing/sizing_factory.hpp"
#include "test_meshes.hpp"

#ifndef CODT_DATA_DIR
#error "CODT_DATA_DIR must name the data/ folder"
#endif

namespace codt {
namespace {

const std::string kData = CODT_DATA_DIR;

std::unique_ptr<domain::Domain> open_surface_at(const std::string& path) {
  domain::DomainSource source;
  source.path = path;
  return domain::open_domain(source);
}

std::unique_ptr<domain::Domain> open_surface(const std::string& name) { return open_surface_at(kData + "/" + name); }

struct Initial {
  init::InitialMesh mesh;
  mesh::RestrictedDelaunay proxy;
};

// The initial mesh of the default schedule's sizing for `vertices`, and its restriction. With
// `thin_lfs`, of the local-feature-size sizing with thin parts (sizing.kind lfs), which bounds the
// facet distance itself, as in the mesher.
Initial initial_of(const domain::Domain& domain, int vertices, unsigned seed = 1, bool thin_lfs = false) {
  const io::Schedule schedule = io::schedule_from_json(io::resolve_schedule(nlohmann::json::object()));
  const auto shape = thin_lfs ? sizing::make_feature_size(schedule, domain, true) : sizing::make_sizing_shape(schedule, domain);
  const auto feature_size = thin_lfs ? nullptr : sizing::make_feature_size(schedule, domain, false);
  Initial out;
  init::InitialMeshOptions options{vertices, seed, schedule.sharp_angle_deg};
  options.feature_size = thin_lfs ? shape.get() : feature_size.get();
  out.mesh = init::initial_mesh(domain, shape.get(), options);
  std::vector<double> points = out.mesh.points;
  std::vector<int> renumbering;
  mesh::CompactionCounts counts;
  mesh::RestrictionOptions circumcenters;  // the refinement's own complex: no centroid rescue
  circumcenters.rescue_ratio = 2.0;
  out.proxy = mesh::restrict_and_compact(domain, points, circumcenters, renumbering, counts);
  return out;
}

TEST(SurfaceTopology, EulerCharacteristicOfATetrahedronAndOfTheTorus) {
  const mesh::SurfaceTopology tet = mesh::surface_topology(3, {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2});
  EXPECT_EQ(tet.components, 1);
  EXPECT_EQ(tet.euler, 2);
  const auto torus = open_surface("torus.off");
  const mesh::SurfaceTopology t = mesh::surface_topology(3, torus->boundary_mesh().cells);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.euler, 0);
  const mesh::SurfaceTopology loops = mesh::surface_topology(2, {0, 1, 1, 2, 2, 0, 3, 4, 4, 5, 5, 3});
  EXPECT_EQ(loops.components, 2);
  EXPECT_EQ(loops.euler, 0);
}

TEST(CreasePolylines, TheCubesTwelveEdgesEndAtItsEightCorners) {
  domain::SharpFeatures cube;
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b) {
      const int diff = a ^ b;
      if (diff != 1 && diff != 2 && diff != 4) continue;
      cube.crease_edges.push_back({domain::Point{double(a & 1), double(a >> 1 & 1), double(a >> 2)},
                                   domain::Point{double(b & 1), double(b >> 1 & 1), double(b >> 2)}});
    }
  const auto lines = domain::crease_polylines(cube);
  ASSERT_EQ(lines.size(), 12u);
  for (const auto& line : lines) EXPECT_DOUBLE_EQ(domain::polyline_length(line), 1.0);
  // A square loop of four edges without a corner is one closed polyline.
  domain::SharpFeatures loop;
  const domain::Point p[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (int k = 0; k < 4; ++k) loop.crease_edges.push_back({p[k], p[(k + 1) % 4]});
  const auto closed = domain::crease_polylines(loop);
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_EQ(closed[0].size(), 5u);
  EXPECT_EQ(closed[0].front(), closed[0].back());
  EXPECT_DOUBLE_EQ(domain::polyline_length(closed[0]), 4.0);
}

// Random points of the box, most of them outside the torus: the compaction must leave a proxy that
// names only kept vertices, and uses every one of them.
TEST(RestrictAndCompact, TheProxyIsThatOfTheKeptPointsAndUsesEveryOne) {
  const auto torus = open_surface("torus.off");
  const domain::BoundingBox box = torus->bounding_box();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<double> x;
  for (int i = 0; i < 600; ++i)
    for (int r = 0; r < 3; ++r) x.push_back(box.min[r] + unit(rng) * (box.max[r] - box.min[r]));
  std::vector<int> renumbering;
  mesh::CompactionCounts counts;
  const mesh::RestrictedDelaunay proxy = mesh::restrict_and_compact(*torus, x, {}, renumbering, counts);
  const int nv = static_cast<int>(x.size()) / 3;
  EXPECT_GT(counts.relocated + counts.dropped, 0);
  EXPECT_EQ(nv, 600 - counts.dropped);
  std::vector<int> used(nv, 0);
  for (int v : proxy.simplices) {
    ASSERT_GE(v, 0);
    ASSERT_LT(v, nv);
    used[v] = 1;
  }
  for (int v = 0; v < nv; ++v) EXPECT_TRUE(used[v]) << "vertex " << v;
  std::vector<int> named(nv, 0);
  for (int r : renumbering)
    if (r >= 0) {
      ASSERT_LT(r, nv);
      EXPECT_EQ(++named[r], 1);
    }
}

int non_manifold_places(const mesh::RestrictedDelaunay& proxy) {
  const mesh::NonManifold places = mesh::non_manifold_places(proxy.dim, proxy.boundary_faces);
  return places.edges + places.vertices;
}

// Random points of the box around two balls 0.06 apart and of the torus's box (far sparser than the
// gap and the tube): restricted as they are, most seeds pinch the boundary at edges or vertices; mended, it
// is a manifold, of even Euler characteristic, and still bounds most of the volume. In 2D, random points
// around two disks 0.06 apart: no vertex on more than two boundary segments once mended. Mending
// changes nothing where the boundary is a manifold already.
TEST(RestrictedDelaunay, TheBoundaryIsMendedIntoAManifold) {
  domain::DomainSource balls;
  balls.expression = "min((x-1.03)^2+y^2+z^2-1, (x+1.03)^2+y^2+z^2-1)";
  balls.box = {-2.2, -1.2, -1.2, 2.2, 1.2, 1.2};
  domain::DomainSource disks;
  disks.expression = "min((x-1.03)^2+y^2-1, (x+1.03)^2+y^2-1)";
  disks.box = {-2.2, -1.2, 2.2, 1.2};
  const std::vector<std::unique_ptr<domain::Domain>> domains = [&] {
    std::vector<std::unique_ptr<domain::Domain>> out;
    out.push_back(domain::open_domain(balls));
    out.push_back(open_surface("torus.off"));
    out.push_back(domain::open_domain(disks));
    return out;
  }();
  for (const auto& domain : domains) {
    const int d = domain->dimension();
    const domain::BoundingBox box = domain->bounding_box();
    int pinched = 0;  // of the seeds, those whose raw restriction is not a manifold
    for (unsigned seed = 1; seed <= 8; ++seed) {
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> unit(0, 1);
      std::vector<double> x;
      for (int i = 0; i < (d == 3 ? 1500 : 300); ++i)
        for (int r = 0; r < d; ++r) x.push_back(box.min[r] + unit(rng) * (box.max[r] - box.min[r]));
      mesh::RestrictionOptions mending;
      mending.manifold = true;
      const mesh::RestrictedDelaunay raw = mesh::restricted_delaunay(d, x, *domain, {});
      const mesh::RestrictedDelaunay mended = mesh::restricted_delaunay(d, x, *domain, mending);
      SCOPED_TRACE("domain " + std::to_string(&domain - &domains[0]) + ", seed " + std::to_string(seed));
      pinched += non_manifold_places(raw) > 0;
      EXPECT_EQ(mended.mended > 0, non_manifold_places(raw) > 0);
      EXPECT_EQ(non_manifold_places(mended), 0);
      if (d == 3) EXPECT_EQ(mesh::surface_topology(3, mended.boundary_faces).euler % 2, 0);
      EXPECT_GT(mended.simplices.size(), 0.9 * raw.simplices.size());
    }
    EXPECT_GE(pinched, 2) << "domain " << &domain - &domains[0];
  }
}

// A disk thinner than the spacing of the vertices on its two faces: circumcenters alone lose much
// of it; the centroid rescue of well-shaped simplices keeps it.
TEST(RestrictedDelaunay, TheRescueKeepsAPartThinnerThanTheElements) {
  domain::DomainSource source;
  source.expression = "max(abs(z)-0.05, x^2+y^2-1)";
  source.box = {-1.2, -1.2, -0.2, 1.2, 1.2, 0.2};
  const auto disk = domain::open_domain(source);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<double> x;
  while (x.size() < 3 * 600) {
    const double a = unit(rng), b = unit(rng);
    if (a * a + b * b < 0.95) x.insert(x.end(), {a, b, x.size() % 2 ? 0.05 : -0.05});
  }
  auto volume = [&](double rescue) {
    mesh::RestrictionOptions options;
    options.peel_slivers = false;
    options.rescue_ratio = rescue;
    const mesh::RestrictedDelaunay r = mesh::restricted_delaunay(3, x, *disk, options);
    double v = 0;
    for (size_t s = 0; s < r.simplices.size() / 4; ++s) {
      const double* p[4];
      for (int k = 0; k < 4; ++k) p[k] = &x[3 * r.simplices[4 * s + k]];
      const double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]}, w[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]},
                   t[3] = {p[3][0] - p[0][0], p[3][1] - p[0][1], p[3][2] - p[0][2]};
      v += std::abs(u[0] * (w[1] * t[2] - w[2] * t[1]) - u[1] * (w[0] * t[2] - w[2] * t[0]) + u[2] * (w[0] * t[1] - w[1] * t[0])) / 6;
    }
    return v / (M_PI * 0.95 * 0.1);  // of the disk spanned by the points
  };
  const double circumcenters = volume(2.0), rescued = volume(0.3);
  EXPECT_GT(rescued - circumcenters, 0.1) << "circumcenters alone: " << circumcenters << ", rescued: " << rescued;
  EXPECT_GT(rescued, 0.88);
}

TEST(InitialMesh, VertexCountWithinFivePercentOfTheBudget) {
  const auto torus = open_surface("torus.off");
  for (int budget : {300, 1000, 3000}) {
    const init::InitialMesh m = initial_of(*torus, budget).mesh;
    EXPECT_NEAR(static_cast<double>(m.points.size() / 3) / budget, 1.0, 0.05) << budget << " vertices";
    EXPECT_GT(m.h_scale, 0.0);
  }
}

TEST(InitialMesh, EverySeedMeshesTheTorus) {  // seed 7 once found no starting point through the hole
  const auto torus = open_surface("torus.off");
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const init::InitialMesh m = initial_of(*torus, 1000, seed).mesh;
    EXPECT_NEAR(static_cast<double>(m.points.size() / 3) / 1000, 1.0, 0.05) << "seed " << seed;
  }
}

// A ring whose tube (radius 0.03) is thinner than the spacing of Mesh_3's few initial points on random
// rays: none of its facets was restricted, so the refinement could not start at any seed ("produced no
// cell", exit 2). Seeded with boundary samples, it keeps the torus's topology within the budget.
TEST(InitialMesh, AThinRingStartsFromSurfaceSeedsAndKeepsItsTopology) {
  const std::string path = ::testing::TempDir() + "/codt_thin_ring.off";
  testing::write_torus_off(path, 1.0, 0.03, 128, 12);
  const auto ring = open_surface_at(path);
  const Initial m = initial_of(*ring, 1000);
  EXPECT_NEAR(static_cast<double>(m.mesh.points.size() / 3) / 1000, 1.0, 0.05);
  EXPECT_TRUE(m.mesh.keeps_domain);
  EXPECT_EQ(mesh::surface_topology(3, m.proxy.boundary_faces), mesh::surface_topology(3, ring->boundary_mesh().cells));
  std::remove(path.c_str());
}

TEST(InitialMesh, AnImplicitDomainIsRefinedThroughItsInsideTest) {
  domain::DomainSource source;
  source.expression = "x^2+y^2+z^2-1";
  source.box = {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2};
  const auto ball = domain::open_domain(source);
  const Initial m = initial_of(*ball, 500);
  EXPECT_NEAR(static_cast<double>(m.mesh.points.size() / 3) / 500, 1.0, 0.05);
  const mesh::SurfaceTopology t = mesh::surface_topology(3, m.proxy.boundary_faces);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.euler, 2);
}

TEST(InitialMesh, CreaseCornersOfFandiskAreVertices) {
  const auto fandisk = open_surface("cgal/fandisk.off");
  const Initial m = initial_of(*fandisk, 1000);
  EXPECT_GT(m.mesh.feature_vertices, 100);
  const domain::SharpFeatures features = fandisk->sharp_features(60.0);
  int hit = 0;
  for (const domain::Point& c : features.corners) {
    double best = INFINITY;
    for (size_t v = 0; v < m.mesh.points.size() / 3; ++v)
      best = std::min(best, std::hypot(m.mesh.points[3 * v] - c[0], m.mesh.points[3 * v + 1] - c[1], m.mesh.points[3 * v + 2] - c[2]));
    hit += best < 1e-9;
  }
  EXPECT_EQ(hit, static_cast<int>(features.corners.size()));
}

// rotor_small.off at 300 vertices: the count jumps from 553 to 165 between two scales (blades thinner than
// the elements lost past some scale), and the secant steps bounced over the jump, ending 45 % under the
// budget (165 vertices); interpolated inside the bracket of the scales over and under it, they end at 260,
// and at 295 since the creases that the bracket's coarser end left out stay out.
TEST(InitialMesh, ACountThatJumpsAcrossTheBudgetIsBracketed) {
  const auto rotor = open_surface("cgal/rotor_small.off");
  const Initial m = initial_of(*rotor, 300);
  EXPECT_NEAR(static_cast<double>(m.mesh.points.size() / 3) / 300, 1.0, 0.15);
}

// spool.off (a CAD part) at 1000 vertices hung for good in Mesh_3. At the budget's scale, its costly
// creases left out, the manifold refinement grew past 15 000 vertices (93 singular vertices that it did
// not repair); at a coarser scale it retried one facet whose refinement point is outside the facet's
// conflict zone 13 000 times a second. Stopped at a fifth over the count of the same scale with the
// creases protected, and at the same intersection 1000 times in a row, each gives way to the next mode.
// Its counts then bounce between 539 and 1058 as costly creases are left out, and none of the first 8
// refinements kept the domain near the budget (the kept one, 1058 vertices, had Euler characteristic 1):
// the ninth does (976 vertices).
TEST(InitialMesh, ARefinementThatDoesNotTerminateGivesWayToTheNextMode) {
  const auto spool = open_surface("cgal/spool.off");
  const Initial m = initial_of(*spool, 1000);
  EXPECT_NEAR(static_cast<double>(m.mesh.points.size() / 3) / 1000, 1.0, 0.1);
  EXPECT_NE(m.mesh.mode, init::SurfaceRefinementMode::manifold);
  EXPECT_TRUE(m.mesh.keeps_domain);
}

// pinion.off (a gear) at 1000 vertices: its 62 creases turn too short to protect (under twice h) at about
// the same scale, and the count jumps from 2425 to 395 there, flat on either side: the calibration ended
// 60 % under the budget. Those the coarser end left out now stay out, and the scale falls from there.
TEST(InitialMesh, ACountThatJumpsWithTheProtectedCreasesMeetsTheBudget) {
  const auto pinion = open_surface("cgal/pinion.off");
  const Initial m = initial_of(*pinion, 1000);
  EXPECT_NEAR(static_cast<double>(m.mesh.points.size() / 3) / 1000, 1.0, 0.1);
  EXPECT_TRUE(m.mesh.keeps_domain);
  EXPECT_GT(m.mesh.unprotected_creases, 30);
}

// boeing.off (an aircraft, 1243 sharp edges) at 1000 vertices: Mesh_3's protection of its creases at
// the lfs sizing ends with balls that leave a crease uncovered (its validity check fails), and the
// protection then crashed removing vertices from the broken triangulation. The failed check throws (CGAL's
// assertions are on in that file), and the surface is refined without protected creases.
TEST(InitialMesh, ACreaseProtectionThatFailsGivesWayToARefinementWithoutIt) {
  const auto boeing = open_surface("cgal/boeing.off");
  const Initial m = initial_of(*boeing, 1000);
  EXPECT_NEAR(static_cast<double>(m.mesh.points.size() / 3) / 1000, 1.0, 0.1);
  EXPECT_EQ(m.mesh.mode, init::SurfaceRefinementMode::no_crease_protected);
}

// dino.off (a faceted dinosaur, 350 sharp edges at 60°) at its thin-part lfs sizing and 1000 vertices:
// Mesh_3's protection of its 29 long enough noise creases fails an assertion (a protecting ball at
// another's center) in every mode that protects them, and the calibration ran without the manifold
// criterion from then on: the mesh had edges on more than two faces. Its noise creases, sharper than
// 60°, pass for thin parts, and the facet distance's lfs term then held the count at 1323 at every
// scale from 12.7 to 409, the domain kept: the term is relaxed there too.
TEST(InitialMesh, AFailedCreaseProtectionKeepsTheManifoldCriterion) {
  const auto dino = open_surface("cgal/dino.off");
  const Initial m = initial_of(*dino, 1000, 1, true);
  EXPECT_EQ(m.mesh.mode, init::SurfaceRefinementMode::manifold_no_crease_protected);
  EXPECT_NEAR(static_cast<double>(m.mesh.points.size() / 3) / 1000, 1.0, 0.05);
  EXPECT_TRUE(m.mesh.keeps_domain);
  EXPECT_EQ(non_manifold_places(m.proxy), 0);
}

// cheese.off (a block with 133 tunnels) at 1000 vertices: the facet distance's local-feature-size term
// held the count at 1969 at every scale from 0.048 to 0.61 (94 % over the budget, its tunnels lost all
// the same). A coarser scale that does not bring the count down relaxes that term instead.
TEST(InitialMesh, ACountHeldOverTheBudgetByTheFeatureDistanceMeetsTheBudget) {
  const auto cheese = open_surface("cgal/cheese.off");
  const Initial m = initial_of(*cheese, 1000);
  EXPECT_NEAR(static_cast<double>(m.mesh.points.size() / 3) / 1000, 1.0, 0.1);
}

// hand.off (a faceted organic model) has a 60° crease on which Mesh_3 puts over 500 protecting
// vertices where its length asks for 3; protected, it held the count near 1900 whatever the scale.
TEST(InitialMesh, ACreaseSampledFarBelowTheSizeIsLeftUnprotected) {
  const auto hand = open_surface("cgal/hand.off");
  const Initial m = initial_of(*hand, 1000);
  EXPECT_NEAR(static_cast<double>(m.mesh.points.size() / 3) / 1000, 1.0, 0.05);
  EXPECT_GE(m.mesh.unprotected_creases, 1);
  EXPECT_LT(m.mesh.feature_vertices, 200);
  EXPECT_TRUE(m.mesh.keeps_domain);
  EXPECT_EQ(mesh::surface_topology(3, m.proxy.boundary_faces), mesh::surface_topology(3, hand->boundary_mesh().cells));
}

// The restricted boundary of the initial mesh (circumcenters inside: Mesh_3's complex) has the
// domain's topology (components and Euler characteristic of the boundary surface), from coarse to
// fine budgets.
class InitialTopology : public ::testing::TestWithParam<std::string> {};

TEST_P(InitialTopology, RestrictedBoundaryHasTheDomainsTopology) {
  const auto surface = open_surface(GetParam());
  const mesh::SurfaceTopology expected = mesh::surface_topology(3, surface->boundary_mesh().cells);
  for (int budget : {300, 1000, 3000}) {
    const Initial m = initial_of(*surface, budget);
    const mesh::SurfaceTopology t = mesh::surface_topology(3, m.proxy.boundary_faces);
    EXPECT_EQ(t.components, expected.components) << budget << " vertices";
    EXPECT_EQ(t.euler, expected.euler) << budget << " vertices";
  }
}

INSTANTIATE_TEST_SUITE_P(Models, InitialTopology,
                         ::testing::Values("torus.off", "cgal/elephant.off", "cgal/bunny00.off", "cgal/fandisk.off", "cgal/blobby.off",
                                         "cgal/hand.off"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param.substr(info.param.rfind('/') + 1);
                           return name.substr(0, name.find('.'));
                         });

}  // namespace
}  // namespace codt
