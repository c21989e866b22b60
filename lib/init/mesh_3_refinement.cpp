// CGAL Mesh_3 on codt's domains: a polyhedral domain with protected creases for surface inputs, a
// labeled domain over the inside test for implicit ones. No perturbation or exudation: the CODT
// optimization that follows moves every vertex anyway.
//
// Mesh_3's manifold refinement need not terminate next to a sharp crease that is not protected (seen on
// a CAD part whose short closed creases around holes were left unprotected: the facet refinement spun
// on the same facets for good). A surface refinement therefore counts its surface intersections and
// stops far above what a terminating run needs; it is then run again without the manifold criterion,
// and last with every crease protected too (whose small protecting balls can cost many vertices). A
// manifold refinement that grows for good instead (the same CAD part at a coarser scale: 93 singular
// vertices that 15 000 insertions did not repair) is stopped at the vertex cap the caller sets: a
// stall too where a finer scale ended under it.
//
// This file is built with CGAL's assertions on (lib/CMakeLists.txt): Mesh_3's protection of the
// creases can end with balls that leave a crease uncovered (CGAL 5.5, on an aircraft model: a corner
// ball and the next ball 0.09 apart with radii 0.044 and 0.005), and it then goes on to remove
// vertices from a broken triangulation and crash; or it inserts a protecting ball at an existing
// ball's center (a faceted dinosaur's 29 short noise creases at the lfs sizing). Its assertions throw
// instead, and the surface is refined again without protected creases: with the manifold criterion
// where the manifold mode failed so (a mode without it leaves edges on more than two facets), else
// in the last mode.
#include "init/mesh_3_refinement.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_error_code.h>
#include <CGAL/Mesh_polyhedron_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/Random.h>
#include <CGAL/make_mesh_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <map>
#include <set>
#include <type_traits>

#include "core/verify.hpp"

namespace codt::init {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polyhedron = CGAL::Mesh_polyhedron_3<K>::type;
using SurfaceMeshDomain = CGAL::Polyhedral_mesh_domain_with_features_3<K>;
using LabeledDomain = CGAL::Labeled_mesh_domain_3<K>;

struct StalledRefinement {};

// The polyhedral domain whose intersection constructions (a few dozen per vertex inserted, 40 to 260
// per budget vertex measured on terminating runs) throw StalledRefinement past `limit`, or when the
// same point comes out 1000 times in a row: Mesh_3 retrying for good a facet whose refinement point is
// outside the facet's conflict zone (a CAD spool: 13 000 retries a second at 1894 vertices).
// Its initial points are the criteria's surface seeds when there are some.
class GuardedSurfaceDomain : public SurfaceMeshDomain {
 public:
  GuardedSurfaceDomain(const Polyhedron& polyhedron, CGAL::Random* rng, std::int64_t limit, const RefinementCriteria& criteria)
      : SurfaceMeshDomain(polyhedron, rng), left_(limit), criteria_(criteria) {}
  struct Construct_intersection {
    const GuardedSurfaceDomain* domain;
    template <class Query>
    auto operator()(const Query& query) const {
      const auto crossing = domain->SurfaceMeshDomain::construct_intersection_object()(query);
      domain->count(std::get<0>(crossing));
      return crossing;
    }
  };
  Construct_intersection construct_intersection_object() const { return {this}; }
  // Each seed with the surface index Mesh_3 gives it: where a short segment along its normal crosses.
  struct Construct_initial_points {
    const GuardedSurfaceDomain* domain;
    template <class OutputIterator>
    OutputIterator operator()(OutputIterator points, int n = 8) const {
      const std::vector<double>& seeds = domain->criteria_.surface_seeds;
      if (seeds.empty()) return domain->SurfaceMeshDomain::construct_initial_points_object()(points, n);
      const std::vector<double>& normals = domain->criteria_.surface_seed_normals;
      const CGAL::Bbox_3 box = domain->bbox();
      const double reach = 1e-6 * std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) + CGAL::square(box.zmax() - box.zmin()));
      const auto intersect = domain->SurfaceMeshDomain::construct_intersection_object();
      for (size_t i = 0; i < seeds.size() / 3; ++i) {
        const K::Point_3 p(seeds[3 * i], seeds[3 * i + 1], seeds[3 * i + 2]);
        const K::Vector_3 along(reach * normals[3 * i], reach * normals[3 * i + 1], reach * normals[3 * i + 2]);
        const auto crossing = intersect(K::Segment_3(p - along, p + along));
        if (std::get<2>(crossing) != 0) *points++ = std::make_pair(std::get<0>(crossing), std::get<1>(crossing));
      }
      return points;
    }
  };
  Construct_initial_points construct_initial_points_object() const { return {this}; }

 private:
  void count(const K::Point_3& crossing) const {
    const std::array<double, 3> point{crossing.x(), crossing.y(), crossing.z()};
    repeats_ = point == last_ ? repeats_ + 1 : 0;
    last_ = point;
    if (--left_ < 0 || repeats_ >= 1000) throw StalledRefinement{};
  }
  mutable std::int64_t left_;
  mutable std::array<double, 3> last_{NAN, NAN, NAN};
  mutable int repeats_ = 0;
  const RefinementCriteria& criteria_;
};
template <class MeshDomain>
using Triangulation = typename CGAL::Mesh_triangulation_3<MeshDomain, CGAL::Default, CGAL::Sequential_tag>::type;
using SurfaceComplex = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation<SurfaceMeshDomain>, SurfaceMeshDomain::Corner_index,
                                                               SurfaceMeshDomain::Curve_index>;
using LabeledComplex = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation<LabeledDomain>>;

// Mesh_3 sizing fields from h: `factor` converts the edge length to the radius the criterion bounds.
template <class Index>
struct ScaledField {
  using FT = double;
  using Point_3 = K::Point_3;
  const LocalSize* h;
  double factor;
  FT operator()(const Point_3& p, int, const Index&) const {
    const double x[3] = {p.x(), p.y(), p.z()};
    return factor * (*h)(x);
  }
};

// Silences CGAL's warnings on stderr while it lives: "The mesh refinement process can't start" (no
// restricted facet) is seen by the caller in the empty complex, which starts the next refinement
// otherwise (a new seed; on a surface, its own seed points).
class QuietCgalWarnings {
 public:
  QuietCgalWarnings() : previous_(CGAL::set_warning_handler([](const char*, const char*, const char*, int, const char*) {})) {}
  ~QuietCgalWarnings() { CGAL::set_warning_handler(previous_); }
  QuietCgalWarnings(const QuietCgalWarnings&) = delete;
  QuietCgalWarnings& operator=(const QuietCgalWarnings&) = delete;

 private:
  CGAL::Failure_function previous_;
};

// Regular tetrahedra of edge h: circumradius 0.61 h; equilateral facets: circumradius 0.58 h.
// `protected_creases`: how many curves the domain holds (their vertices are counted).
template <class C3t3, class MeshDomain>
Refinement refine(const MeshDomain& mesh_domain, const LocalSize& h, const RefinementCriteria& c, bool manifold, int protected_creases) {
  using Tr = typename C3t3::Triangulation;
  using Criteria = CGAL::Mesh_criteria_3<Tr>;
  using Field = ScaledField<typename MeshDomain::Index>;
  namespace params = CGAL::parameters;
  const Criteria criteria(params::edge_size = Field{&h, 1.0}, params::facet_angle = 25.0, params::facet_size = Field{&h, 0.6},
                          params::facet_distance = Field{&c.facet_distance, 1.0}, params::cell_radius_edge_ratio = 3.0,
                          params::cell_size = Field{&h, 0.62});
  CGAL::get_default_random() = CGAL::Random(c.seed);  // Mesh_3's own random choices: seeded, not timed
  const QuietCgalWarnings quiet;
  CGAL::Mesh_error_code code = CGAL::CGAL_MESH_3_NO_ERROR;
  const auto options = params::mesh_3_options(params::maximal_number_of_vertices = c.max_vertices, params::pointer_to_error_code = &code,
                                               params::pointer_to_stop_atomic_boolean = c.stop);
  const C3t3 c3t3 = manifold ? CGAL::make_mesh_3<C3t3>(mesh_domain, criteria, params::no_perturb(), params::no_exude(), params::manifold(), options)
                             : CGAL::make_mesh_3<C3t3>(mesh_domain, criteria, params::no_perturb(), params::no_exude(), options);
  if (code == CGAL::CGAL_MESH_3_STOPPED) throw Cancelled{};
  Refinement out;
  if (code == CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED) {
    out.capped = true;
    return out;
  }
  out.crease_vertices.assign(protected_creases, 0);
  std::map<typename Tr::Vertex_handle, int> used;
  for (auto cell = c3t3.cells_in_complex_begin(); cell != c3t3.cells_in_complex_end(); ++cell) {
    for (int k = 0; k < 4; ++k) used.emplace(cell->vertex(k), 0);
    out.volume += std::abs(CGAL::volume(cell->vertex(0)->point().point(), cell->vertex(1)->point().point(),
                                        cell->vertex(2)->point().point(), cell->vertex(3)->point().point()));
  }
  // In the triangulation's order (deterministic), not the handles' addresses.
  for (auto v : c3t3.triangulation().finite_vertex_handles()) {
    const auto it = used.find(v);
    if (it == used.end()) continue;
    it->second = static_cast<int>(out.points.size() / 3);
    const K::Point_3 p = v->point().point();
    for (int r = 0; r < 3; ++r) out.points.push_back(p[r]);
    out.dimensions.push_back(static_cast<signed char>(c3t3.in_dimension(v)));
    if (c3t3.in_dimension(v) <= 1) ++out.feature_vertices;
    if constexpr (std::is_same_v<MeshDomain, GuardedSurfaceDomain>)
      if (c3t3.in_dimension(v) == 1) ++out.crease_vertices.at(mesh_domain.curve_index(c3t3.index(v)) - 1);
  }
  std::vector<int> facets;  // of the cells' boundary: facets between a cell of the complex and one outside it
  for (auto cell = c3t3.cells_in_complex_begin(); cell != c3t3.cells_in_complex_end(); ++cell)
    for (int i = 0; i < 4; ++i)
      if (!c3t3.is_in_complex(cell->neighbor(i)))
        for (int k = 1; k < 4; ++k) facets.push_back(used.at(cell->vertex((i + k) % 4)));
  out.boundary_topology = mesh::surface_topology(3, facets);
  return out;
}

// Around one Mesh_3 run: before it reports some failures (Refine_facets_3: a point "already inserted
// on surface"), Mesh_3 writes "dump-bug" files into the working directory and a line to std::clog, and
// its validity checks write what they found to std::cerr. The lines are silenced, and remove_new()
// removes the files the run made, so a run leaves nothing behind.
class Mesh3FailureDumps {
 public:
  Mesh3FailureDumps() : clog_(std::clog.rdbuf(nullptr)), cerr_(std::cerr.rdbuf(nullptr)) {
    for (const char* name : names) existed_.push_back(std::filesystem::exists(name));
  }
  ~Mesh3FailureDumps() {
    std::clog.rdbuf(clog_);
    std::cerr.rdbuf(cerr_);
  }
  Mesh3FailureDumps(const Mesh3FailureDumps&) = delete;
  Mesh3FailureDumps& operator=(const Mesh3FailureDumps&) = delete;
  void remove_new() const {
    std::error_code ignored;
    for (size_t k = 0; k < std::size(names); ++k)
      if (!existed_[k]) std::filesystem::remove(names[k], ignored);
  }

 private:
  static constexpr const char* names[] = {"dump-bug.mesh", "dump-bug.binary.cgal"};
  std::streambuf* clog_;
  std::streambuf* cerr_;
  std::vector<bool> existed_;
};

bool protects_creases(SurfaceRefinementMode mode) {
  return mode != SurfaceRefinementMode::manifold_no_crease_protected && mode != SurfaceRefinementMode::no_crease_protected;
}

bool is_manifold(SurfaceRefinementMode mode) {
  return mode == SurfaceRefinementMode::manifold || mode == SurfaceRefinementMode::manifold_no_crease_protected;
}

// The mode tried after one whose refinement stalled, or failed (a CGAL error): the manifold mode's
// failure, in its protection of the creases, drops the protection and keeps the manifold criterion;
// a stall drops the manifold criterion first (the manifold refinement can grow for good on a CAD part).
SurfaceRefinementMode next_mode(SurfaceRefinementMode mode, bool failed) {
  using M = SurfaceRefinementMode;
  switch (mode) {
    case M::manifold: return failed ? M::manifold_no_crease_protected : M::not_manifold;
    case M::manifold_no_crease_protected: return M::no_crease_protected;
    case M::not_manifold: return M::every_crease_protected;
    default: return M::no_crease_protected;
  }
}

}  // namespace

const char* to_string(SurfaceRefinementMode mode) {
  switch (mode) {
    case SurfaceRefinementMode::manifold: return "manifold";
    case SurfaceRefinementMode::not_manifold: return "not manifold";
    case SurfaceRefinementMode::every_crease_protected: return "every crease protected, not manifold";
    case SurfaceRefinementMode::manifold_no_crease_protected: return "no crease protected, manifold";
    case SurfaceRefinementMode::no_crease_protected: return "no crease protected, not manifold";
  }
  return "";
}

namespace {
// Which creases a refinement in `mode` (one that protects creases) protects: those not left out
// (criteria.unprotected) and, but in every_crease_protected, at least min_crease_length · h long, or
// shorter and open with both ends on longer ones protected (a box's short edges: their ends are corners
// of the longer edges, mesh vertices already, and the crease between them costs no more; left out, the
// curved faces beside it rounded it off, where the linear mesh was exact).
std::vector<bool> creases_protected(const std::vector<std::vector<domain::Point>>& creases, const LocalSize& h,
                                    const RefinementCriteria& criteria, SurfaceRefinementMode mode) {
  std::vector<bool> protect(creases.size(), false), short_crease(creases.size(), false);
  std::set<domain::Point> ends;  // of the longer creases protected
  for (size_t c = 0; c < creases.size(); ++c) {
    if (c < criteria.unprotected.size() && criteria.unprotected[c]) continue;
    const domain::Point& middle = creases[c][creases[c].size() / 2];
    short_crease[c] = mode != SurfaceRefinementMode::every_crease_protected &&
                      domain::polyline_length(creases[c]) < criteria.min_crease_length * h(middle.data());
    protect[c] = !short_crease[c];
    if (protect[c]) ends.insert({creases[c].front(), creases[c].back()});
  }
  for (size_t c = 0; c < creases.size(); ++c)
    if (short_crease[c] && creases[c].front() != creases[c].back() && ends.count(creases[c].front()) && ends.count(creases[c].back()))
      protect[c] = true;
  return protect;
}
}  // namespace

Refinement refine_surface_domain(const domain::BoundaryMesh& surface, const std::vector<std::vector<domain::Point>>& creases,
                                 const LocalSize& h, const RefinementCriteria& criteria) {
  std::vector<K::Point_3> points;
  for (size_t i = 0; i < surface.vertices.size() / 3; ++i)
    points.emplace_back(surface.vertices[3 * i], surface.vertices[3 * i + 1], surface.vertices[3 * i + 2]);
  std::vector<std::vector<std::size_t>> faces;
  for (size_t f = 0; f < surface.cells.size() / 3; ++f)
    faces.push_back({static_cast<std::size_t>(surface.cells[3 * f]), static_cast<std::size_t>(surface.cells[3 * f + 1]),
                     static_cast<std::size_t>(surface.cells[3 * f + 2])});
  Polyhedron polyhedron;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, faces, polyhedron);
  const std::int64_t limit = 2000LL * criteria.vertex_budget + 2'000'000;  // ~10x what terminating runs use
  constexpr SurfaceRefinementMode last_mode = SurfaceRefinementMode::no_crease_protected;
  SurfaceRefinementMode mode = criteria.mode;
  bool failed = false;  // the last mode's refinement ended in a CGAL error, not a stall
  for (;; mode = next_mode(mode, failed)) {
    CGAL::Random rng(criteria.seed);
    GuardedSurfaceDomain mesh_domain(polyhedron, &rng, limit, criteria);
    std::vector<std::vector<K::Point_3>> features;
    std::vector<int> feature_crease;  // the crease of each feature (Mesh_3's curve index - 1)
    const std::vector<bool> protect = protects_creases(mode) ? creases_protected(creases, h, criteria, mode) : std::vector<bool>(creases.size(), false);
    for (size_t c = 0; c < creases.size(); ++c) {
      if (!protect[c]) continue;
      features.emplace_back();
      feature_crease.push_back(static_cast<int>(c));
      for (const domain::Point& p : creases[c]) features.back().emplace_back(p[0], p[1], p[2]);
    }
    mesh_domain.add_features(features.begin(), features.end());
    const Mesh3FailureDumps dumps;
    try {
      Refinement out = refine<SurfaceComplex>(mesh_domain, h, criteria, is_manifold(mode), static_cast<int>(features.size()));
      out.mode = mode;
      failed = false;
      if (out.capped && criteria.cap_is_stall && mode != last_mode) continue;
      if (out.capped) return out;
      std::vector<int> per_crease(creases.size(), -1);
      for (size_t f = 0; f < features.size(); ++f) per_crease[feature_crease[f]] = out.crease_vertices[f];
      out.crease_vertices = std::move(per_crease);
      return out;
    } catch (const StalledRefinement&) {
      failed = false;
      CODT_INVARIANT(mode != last_mode, "CGAL Mesh_3's refinement of the surface did not terminate (over "
                                            << limit << " intersections, or one point 1000 times in a row) in any mode");
    } catch (const CGAL::Failure_exception& failure) {  // e.g. a facet's surface center on a vertex, or protecting balls that leave a crease uncovered
      dumps.remove_new();
      failed = true;
      CODT_INVARIANT(mode != last_mode,
                     "CGAL Mesh_3's refinement of the surface failed in every mode: " << failure.what());
    }
  }
}

Refinement refine_labeled_domain(const domain::Domain& domain, const LocalSize& h, const RefinementCriteria& criteria) {
  const domain::BoundingBox box = domain.bounding_box();
  const double pad = 0.01 * box.diagonal();
  const K::Iso_cuboid_3 bounds(box.min[0] - pad, box.min[1] - pad, box.min[2] - pad, box.max[0] + pad, box.max[1] + pad,
                               box.max[2] + pad);
  CGAL::Random rng(criteria.seed);
  const LabeledDomain mesh_domain(
      [&domain](const K::Point_3& p) {
        const double x[3] = {p.x(), p.y(), p.z()};
        return domain.inside(x) ? 1 : 0;
      },
      bounds, CGAL::parameters::relative_error_bound = 1e-7, CGAL::parameters::p_rng = &rng);
  return refine<LabeledComplex>(mesh_domain, h, criteria, true, 0);
}

}  // namespace codt::init
