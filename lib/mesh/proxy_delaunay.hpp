#pragma once
// The proxy Delaunay triangulation of the mesh vertices restricted to the domain (Feng et al. 2018,
// Sec. 3.3).
#include <array>
#include <unordered_map>
#include <vector>

#include "domain/domain.hpp"

namespace codt::mesh {

struct RestrictedDelaunay {
  int dim = 3;
  std::vector<int> simplices;       ///< active simplices, dim+1 vertex ids each, positively oriented
  std::vector<int> boundary_faces;  ///< dim vertex ids each, oriented with the outward normal
  std::vector<int> face_simplex;    ///< per boundary face, the active simplex it bounds
  std::vector<std::array<int, 4>> delaunay;  ///< every finite Delaunay simplex (sorted ids): the topology signature
  int peeled = 0;                   ///< boundary simplices deactivated by peeling
  int mended = 0;                   ///< simplices (de)activated to make the boundary a manifold
};

struct RestrictionOptions {
  bool peel_slivers = true;       ///< deactivate simplices with >= 2 boundary faces that do not meet at a crease
  double sharp_angle_deg = 60.0;  ///< two boundary faces whose normals differ by more meet at a crease
  double rescue_ratio = 0.3;      ///< also active: simplices of at least this radius ratio whose centroid is inside (> 1: none)
  bool manifold = false;          ///< the active simplices mended where their boundary is not a manifold (make_manifold)
};

/// The inside tests of circumcenters already made, keyed by their exact coordinates: restrictions of
/// triangulations that differ only locally (the trials of the sliver perturbation) test only the new ones.
class CircumcenterCache {
 public:
  /// The cached test of c, or -1 when c was not tested yet.
  int find(const std::array<double, 3>& c) const;
  void insert(const std::array<double, 3>& c, bool inside) { tested_.emplace(c, inside); }

 private:
  struct Hash {
    size_t operator()(const std::array<double, 3>& c) const;
  };
  std::unordered_map<std::array<double, 3>, bool, Hash> tested_;
};

/// Delaunay of `points` (dim coordinates each); a simplex is active when its circumcenter is inside the
/// domain, or its centroid is and its radius ratio is at least options.rescue_ratio; a face of an active simplex is a boundary face when the simplex across it is not active
/// (its dual Voronoi edge crosses the boundary). With options.manifold, the active simplices are then
/// mended where their boundary is not a manifold (an edge on more than two boundary faces, a vertex
/// where two parts touch; in 2D a vertex on more than two boundary edges). With a cache, known
/// circumcenters and centroids are not tested again.
RestrictedDelaunay restricted_delaunay(int dim, const std::vector<double>& points, const domain::Domain& domain,
                                       const RestrictionOptions& options, CircumcenterCache* cache = nullptr);

/// The sorted finite Delaunay simplices of `points`: equal to a RestrictedDelaunay's `delaunay` when
/// the connectivity is still Delaunay.
std::vector<std::array<int, 4>> delaunay_signature(int dim, const std::vector<double>& points);

/// Vertices that the restriction left in no active simplex: moved onto the boundary, or dropped.
struct CompactionCounts {
  int relocated = 0;
  int dropped = 0;
};

/// The restriction of the Delaunay triangulation of `x`, with every vertex in an active simplex: a
/// vertex of none is moved onto the boundary (its closest point) once, then dropped if still unused.
/// `x` becomes the kept points and the proxy is always theirs; `renumbering` maps the input vertex ids
/// to the output ones (-1: dropped or moved); `counts` adds what was moved and dropped.
RestrictedDelaunay restrict_and_compact(const domain::Domain& domain, std::vector<double>& x, const RestrictionOptions& options,
                                       std::vector<int>& renumbering, CompactionCounts& counts);

}  // namespace codt::mesh
