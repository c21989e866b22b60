#pragma once
// Sizing fields h(x) with ∇h (Feng et al. 2018, Sec. 3.6; Alliez et al. 2005 for the lfs field).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "domain/domain.hpp"
#include "domain/expression.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::sizing {

/// h(x) = h0.
class UniformSizing : public SizingField {
 public:
  UniformSizing(int dim, double h0);
  double value_and_gradient(const double* x, double* grad) const override;

 private:
  int dim_;
  double h0_;
};

/// h(x) = h0 + slope · |x - center|: linear in the distance to a center (Fig. 10, right).
class RadialSizing : public SizingField {
 public:
  RadialSizing(int dim, const std::array<double, 3>& center, double h0, double slope);
  double value_and_gradient(const double* x, double* grad) const override;

 private:
  int dim_;
  std::array<double, 3> center_;
  double h0_, slope_;
};

/// h(x) = 1 + slope · d(x, ∂Ω): finest on the boundary, coarser with the distance into (or out of) the
/// domain, so that a vertex budget goes to the boundary, where the fit is.
class BoundaryGradedSizing : public SizingField {
 public:
  BoundaryGradedSizing(const domain::Domain& domain, double slope);
  double value_and_gradient(const double* x, double* grad) const override;

 private:
  const domain::Domain& domain_;
  double slope_;
};

/// h(x) given by an expression in x, y[, z]; ∇h by central differences. Checked positive and finite
/// on a grid over the domain's box when built.
class ExpressionSizing : public SizingField {
 public:
  ExpressionSizing(const std::string& expression, const domain::Domain& domain);
  double value_and_gradient(const double* x, double* grad) const override;

 private:
  std::unique_ptr<domain::Expression> h_;
  double step_;
};

/// A field made finer around given places: h(x) = base(x) · min(1, min_i c_i(x)), where around each
/// place (center p_i, radius r_i, factor f_i in (0, 1]) c_i(x) = f_i + (1 - f_i) · |x - p_i| / r_i, rising
/// linearly back to 1 at r_i. A null base is h = 1.
struct Refinement {
  std::array<double, 3> center{0, 0, 0};
  double radius = 1.0;
  double factor = 1.0;
};
class RefinedSizing : public SizingField {
 public:
  RefinedSizing(int dim, const SizingField* base, std::vector<Refinement> places);
  double value_and_gradient(const double* x, double* grad) const override;
  bool bounds_feature_size() const override { return base_ && base_->bounds_feature_size(); }

 private:
  int dim_;
  const SizingField* base_;
  std::vector<Refinement> places_;
};

}  // namespace codt::sizing
