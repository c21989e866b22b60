#pragma once
// A domain given by an expression: inside where f < 0, within a box (4 numbers: 2D, 6 numbers: 3D).
#include <memory>
#include <string>
#include <vector>

#include "domain/boundary_tree.hpp"
#include "domain/domain.hpp"
#include "domain/expression.hpp"

namespace codt::domain {

class ImplicitDomain : public Domain {
 public:
  /// box: x0,y0,x1,y1 (2D) or x0,y0,z0,x1,y1,z1 (3D). The domain must lie strictly inside the box.
  /// `cells`: grid cells along the box's longest side for the polygonization (0: 64 in 3D, 400 in 2D).
  /// Throws codt::Error on an expression that does not parse, a bad box, an empty domain, or one that
  /// reaches the box.
  ImplicitDomain(const std::string& expression, const std::vector<double>& box, int cells = 0);

  int dimension() const override { return dim_; }
  BoundingBox bounding_box() const override { return box_; }
  bool inside(const double* x) const override;
  /// Safeguarded Newton on f from the closest point of the polygonization, then tangential steps to the
  /// closest point (x - p parallel to ∇f), verified to |f| / |∇f| ≤ 1e-12 × diagonal; bisection along
  /// the normal as a fallback.
  BoundaryProjection project(const double* x) const override;
  std::vector<double> boundary_samples(int n, unsigned seed) const override;
  double volume() const override { return volume_; }
  double boundary_measure() const override { return boundary_measure_; }
  SharpFeatures sharp_features(double) const override { return {}; }  // not detected on implicit domains
  int boundary_components() const override { return components_; }
  std::string description() const override;

  double value(const double* x) const { return (*f_)(x); }
  const BoundaryMesh& boundary_mesh() const override { return boundary_; }

 private:
  /// Newton along ∇f from p to f = 0; false if it does not converge.
  bool newton_to_surface(double* p) const;
  void gradient(const double* x, double* g) const;

  int dim_;
  std::unique_ptr<Expression> f_;
  BoundingBox box_;
  double grid_h_ = 0.0;
  BoundaryMesh boundary_;
  std::unique_ptr<BoundaryTree> tree_;
  double volume_ = 0.0;
  double boundary_measure_ = 0.0;
  int components_ = 0;
};

}  // namespace codt::domain
