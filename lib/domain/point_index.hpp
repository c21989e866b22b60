#pragma once
// Nearest-point queries on a fixed set of points (CGAL kd-tree); 2D points are handled at z = 0.
#include <functional>
#include <memory>
#include <vector>

namespace codt::domain {

class PointIndex {
 public:
  /// Indexes points (dim coordinates each). Queries are then safe from several threads.
  PointIndex(const std::vector<double>& points, int dim);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  /// Index of the point nearest to x, and its distance.
  int nearest(const double* x, double* distance = nullptr) const;
  /// Visits points by increasing distance to x, calling visit(index, distance) until it returns false.
  void by_distance(const double* x, const std::function<bool(int, double)>& visit) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int dim_;
};

}  // namespace codt::domain
