#pragma once
// A 3D domain bounded by a closed triangulated surface (STL, OFF, OBJ, PLY).
#include <memory>
#include <string>
#include <vector>

#include "domain/domain.hpp"

namespace codt::domain {

/// What a check of a surface found: every count 0 (and faces > 0) means the surface bounds a volume.
struct SurfaceDiagnosis {
  int vertices = 0;
  int faces = 0;
  int unused_vertices = 0;     ///< vertices no face names: left out of the surface
  int boundary_edges = 0;      ///< edges with one incident face: the surface is open
  int nonmanifold_edges = 0;   ///< edges with three or more incident faces
  int nonmanifold_vertices = 0;  ///< vertices where separate fans of faces meet: parts of the surface touch at a point
  int degenerate_faces = 0;    ///< faces with a repeated vertex or zero area
  int self_intersections = 0;  ///< pairs of faces that intersect away from shared vertices and edges
  std::string first_problem;   ///< one line saying what is wrong and where; empty when all is well
};

/// Reads a surface file and checks it. Throws codt::Error (one line: what, where, what to do) on a
/// missing, empty, unreadable or truncated file, an unknown extension, non-finite coordinates, or
/// faces naming missing vertices. Problems of the surface itself are reported in `diagnosis`.
class SurfaceDomain : public Domain {
 public:
  /// Loads and checks `path`; throws codt::Error if the surface does not bound a volume, unless
  /// `allow_invalid` (for `codt check`, which reports the diagnosis instead).
  explicit SurfaceDomain(const std::string& path, bool allow_invalid = false);
  ~SurfaceDomain() override;

  const SurfaceDiagnosis& diagnosis() const { return diagnosis_; }
  bool valid() const { return diagnosis_.first_problem.empty(); }

  int dimension() const override { return 3; }
  BoundingBox bounding_box() const override { return box_; }
  bool inside(const double* x) const override;
  BoundaryProjection project(const double* x) const override;
  Point closest_point(const double* x) const override;
  std::vector<double> boundary_samples(int n, unsigned seed) const override;
  double volume() const override;
  double boundary_measure() const override;
  SharpFeatures sharp_features(double angle_deg) const override;
  int boundary_components() const override;
  std::string description() const override { return path_; }
  const BoundaryMesh& boundary_mesh() const override { return boundary_; }
  bool boundary_mesh_is_exact() const override { return true; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  SurfaceDiagnosis diagnosis_;
  BoundingBox box_;
  BoundaryMesh boundary_;
};

}  // namespace codt::domain
