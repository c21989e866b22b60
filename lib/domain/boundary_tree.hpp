#pragma once
// Closest-point queries on a straight boundary mesh (CGAL AABB tree of triangles or segments).
#include <memory>

#include "domain/domain.hpp"

namespace codt::domain {

class BoundaryTree {
 public:
  /// Builds the tree once; queries are then safe from several threads.
  explicit BoundaryTree(const BoundaryMesh& mesh);
  ~BoundaryTree();
  BoundaryTree(const BoundaryTree&) = delete;
  BoundaryTree& operator=(const BoundaryTree&) = delete;

  struct Closest {
    Point point{0, 0, 0};
    int cell = -1;
    double distance = 0.0;
  };
  /// The closest point of the boundary to x (mesh.dim coordinates) and the cell it lies on.
  Closest closest(const double* x) const;
  /// Outward unit normal of a cell (from its orientation).
  Point cell_normal(int cell) const;
  /// The projection of x on this boundary: the closest point, the distance, and the outward normal:
  /// along x - closest (flipped when x is inside) away from the boundary, the cell's normal on it.
  BoundaryProjection project(const double* x, bool x_inside, double on_boundary_tolerance) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const BoundaryMesh& mesh_;
};

}  // namespace codt::domain
