#pragma once
// A 2D domain bounded by closed polylines read from a text file (.xy):
//
//   # comment lines start with '#'
//   x y            one vertex per line; the loop closes by itself (last vertex joins the first)
//   ...
//                  a blank line ends a loop; the next one starts after it
//
// Loops must be simple and must not cross each other; a loop inside another one bounds a hole
// (nesting decides, the order of the vertices does not: loops are reoriented, outer ones
// counter-clockwise).
#include <memory>
#include <string>

#include "domain/boundary_tree.hpp"
#include "domain/domain.hpp"

namespace codt::domain {

using Loop = std::vector<std::array<double, 2>>;

class PolygonDomain : public Domain {
 public:
  explicit PolygonDomain(const std::string& path);

  int dimension() const override { return 2; }
  BoundingBox bounding_box() const override { return box_; }
  bool inside(const double* x) const override;
  BoundaryProjection project(const double* x) const override;
  Point closest_point(const double* x) const override;
  std::vector<double> boundary_samples(int n, unsigned seed) const override;
  double volume() const override { return boundary_mesh_enclosed_volume(boundary_); }
  double boundary_measure() const override { return boundary_mesh_measure(boundary_); }
  /// Corners: vertices where the boundary turns by more than angle_deg.
  SharpFeatures sharp_features(double angle_deg) const override;
  int boundary_components() const override { return static_cast<int>(loops_.size()); }
  std::string description() const override { return path_; }
  const BoundaryMesh& boundary_mesh() const override { return boundary_; }
  bool boundary_mesh_is_exact() const override { return true; }

 private:
  std::string path_;
  BoundingBox box_;
  BoundaryMesh boundary_;
  std::vector<Loop> loops_;
  std::unique_ptr<BoundaryTree> tree_;
};

}  // namespace codt::domain
