#pragma once
// The initial mesh (Feng et al. 2018, Sec. 3.7: "Delaunay refinement/deletion [Rineau and Yvinec 2008]"):
// the vertices of a Delaunay refinement of the domain to the sizing field, with a facet-distance
// criterion tied to the local size, so that every part of the domain (thin ones included) and every
// sharp feature is in the mesh before the first geometry update. 3D: CGAL Mesh_3 on the boundary
// surface with its creases protected, or on the labeled inside test of an implicit domain. 2D: dart
// throwing with a coverage refinement. The size scale is calibrated to the vertex budget.
#include <atomic>
#include <vector>

#include "domain/domain.hpp"
#include "init/mesh_3_refinement.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::init {

struct InitialMeshOptions {
  int vertices = 1000;             ///< the budget: the initial mesh has this many vertices, within 5 %
  unsigned seed = 1;               ///< seeds every random choice of the refinement
  double sharp_angle_deg = 60.0;   ///< creases (angle between face normals) protected as 1D features
  double facet_distance = 0.08;    ///< surface facets within this times h(x) of the boundary
  double feature_distance = 0.3;   ///< and within this times feature_size(x), however small the budget: thin
                                   ///< parts and handles are kept
  const sizing::SizingField* feature_size = nullptr;  ///< a length bounding the local feature size (null: none)
  const std::atomic<bool>* cancel = nullptr;  ///< set: initial_mesh throws Cancelled (3D: within a Mesh_3 step)
};

struct InitialMesh {
  std::vector<double> points;  ///< dim coordinates each
  std::vector<signed char> feature_dimensions;  ///< 3D surfaces, per point: 0 on a corner, 1 on a protected crease, more elsewhere (else empty)
  double h_scale = 0.0;        ///< h(x) = h_scale · shape(x) gives the budget
  int refinements = 0;         ///< refinement runs made to calibrate the scale
  int feature_vertices = 0;    ///< vertices on creases and corners (3D surfaces)
  SurfaceRefinementMode mode = SurfaceRefinementMode::manifold;  ///< how the kept refinement ran (3D surfaces)
  bool keeps_domain = true;    ///< 3D: its cells fill the domain's volume and bound the surface's topology
  int unprotected_creases = 0; ///< 3D surfaces: creases left out in every mode (Mesh_3 had sampled them far below h, or the count jumped with them)
  std::vector<bool> protected_creases;  ///< 3D surfaces: per crease polyline (crease_polylines' order), protected or not
};

/// The initial vertices for `options.vertices`: `shape` is the sizing field's shape (null: uniform).
InitialMesh initial_mesh(const domain::Domain& domain, const sizing::SizingField* shape, const InitialMeshOptions& options);

/// The size scale s for which about `count` vertices of regular simplices of edge s · shape(x) fill the
/// domain: count = 1.4 ∫Ω h^-3 + ∫∂Ω h^-2 in 3D (1.155 ∫Ω h^-2 + ∫∂Ω h^-1 in 2D), by Monte Carlo on
/// the given interior and boundary samples.
double scale_for_budget(const domain::Domain& domain, const sizing::SizingField* shape, int count, const std::vector<double>& interior,
                        const std::vector<double>& boundary);

}  // namespace codt::init
