#pragma once
// CGAL Mesh_3 Delaunay refinement (Rineau and Yvinec 2008) behind a plain interface: the one
// CGAL-heavy translation unit of the init module.
#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

#include "domain/domain.hpp"
#include "mesh/simplex_faces.hpp"

namespace codt::init {

/// The local size h(x) the refinement meets (edge length of the mesh it aims for).
using LocalSize = std::function<double(const double*)>;

/// How a surface is refined. Where a refinement stalls, the modes are tried in the order listed but
/// manifold_no_crease_protected; where the manifold mode fails (a CGAL error), that one is next.
enum class SurfaceRefinementMode {
  manifold,                      ///< creases shorter than min_crease_length · h left out; manifold criterion
  manifold_no_crease_protected,  ///< no crease protected; manifold criterion (where the manifold mode's protection failed)
  not_manifold,                  ///< the creases of `manifold`; no manifold criterion
  every_crease_protected,        ///< every crease protected; no manifold criterion
  no_crease_protected,           ///< no crease protected; no manifold criterion (where protecting them failed)
};

/// "manifold", "no crease protected, manifold", "not manifold", "every crease protected, not manifold",
/// "no crease protected, not manifold".
const char* to_string(SurfaceRefinementMode mode);

struct RefinementCriteria {
  LocalSize facet_distance;        ///< surface facets within this distance of the boundary (a function of x)
  double min_crease_length = 2.0; ///< creases shorter than this times h(x) are not protected: too short to be meshed
  unsigned seed = 1;
  int vertex_budget = 1000;        ///< sets the intersection count past which a surface refinement is taken as stalled
  SurfaceRefinementMode mode = SurfaceRefinementMode::manifold;  ///< the first mode tried
  /// A refinement that reaches this many vertices stops (0: never) and gives no points (Refinement::capped).
  /// Mesh_3's manifold refinement can grow for good (a CAD spool at 15x the budget: 93 singular
  /// vertices that its insertions did not repair).
  std::size_t max_vertices = 0;
  /// The cap is set over the count of a finer or equal scale that terminated: reaching it is a stall, and the next mode runs.
  bool cap_is_stall = false;
  std::atomic<bool>* stop = nullptr;  ///< set (by a signal): Mesh_3 stops at its next step, and Cancelled is thrown
  std::vector<bool> unprotected;   ///< per crease given: true leaves it out in every mode (empty: none left out)
  /// Surface inputs: points on the surface (3 coordinates each) and their outward normals, which start
  /// the refinement instead of Mesh_3's few points on random rays from the box's center; those can
  /// leave a part thinner than their spacing (a thin ring's tube) without a restricted facet, and then
  /// the refinement cannot start. Empty: Mesh_3's own.
  std::vector<double> surface_seeds, surface_seed_normals;
};

/// A refinement stopped by RefinementCriteria::stop.
struct Cancelled {};

struct Refinement {
  std::vector<double> points;  ///< the vertices of the mesh's cells, 3 coordinates each
  std::vector<signed char> dimensions;  ///< per point, of the complex's face it lies on: 0 a corner, 1 a protected crease, 2 the surface, 3 inside
  int feature_vertices = 0;    ///< of them, those on protected creases and corners
  std::vector<int> crease_vertices;  ///< per crease given: the vertices on it, corners aside (-1: not protected)
  mesh::SurfaceTopology boundary_topology;  ///< of the complex's boundary facets
  double volume = 0.0;         ///< of the complex's cells
  SurfaceRefinementMode mode = SurfaceRefinementMode::manifold;  ///< the mode that terminated
  bool capped = false;         ///< it reached RefinementCriteria::max_vertices (no points)
};

/// Refines the volume bounded by the closed, outward-oriented `surface` to edges of about h(x), with
/// the `creases` (polylines on the surface) that are long enough protected: mesh edges follow them and
/// their ends are vertices. From criteria.mode on, a mode whose refinement stalls or fails (a CGAL
/// error) gives way to the next (Refinement::mode says which one ended); InternalError when the last does too.
/// A capped refinement ends the modes unless criteria.cap_is_stall (then only in the last one).
Refinement refine_surface_domain(const domain::BoundaryMesh& surface, const std::vector<std::vector<domain::Point>>& creases,
                                 const LocalSize& h, const RefinementCriteria& criteria);

/// Refines the domain seen through its inside test alone (an implicit domain: smooth boundary).
Refinement refine_labeled_domain(const domain::Domain& domain, const LocalSize& h, const RefinementCriteria& criteria);

}  // namespace codt::init
