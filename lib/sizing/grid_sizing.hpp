#pragma once
// A sizing field sampled once on a regular grid over the domain's box and interpolated (bi/trilinear),
// with the gradient of the interpolant: constant-time queries for fields that are costly to evaluate
// (the lfs-based K-Lipschitz field searches a kd-tree per query).
#include <memory>
#include <vector>

#include "domain/domain.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::sizing {

class GridSizing : public SizingField {
 public:
  /// Samples `field` at the nodes of a grid with `cells` cells along the box's longest side (the box
  /// grown by one cell on each side), in parallel.
  GridSizing(std::unique_ptr<SizingField> field, const domain::Domain& domain, int cells);
  double value_and_gradient(const double* x, double* grad) const override;
  bool bounds_feature_size() const override { return field_->bounds_feature_size(); }

 private:
  std::unique_ptr<SizingField> field_;
  int dim_;
  std::array<int, 3> n_{1, 1, 1};  // nodes per axis
  std::array<double, 3> origin_{0, 0, 0};
  double h_ = 1.0;
  double inv_h_ = 1.0;
  std::vector<double> values_;
};

}  // namespace codt::sizing
