#pragma once
// Sizing fields h(x) with ∇h (Feng et al. 2018, Sec. 3.6; Alliez et al. 2005 for the lfs field).
#include <array>
#include <memory>
#include <string>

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

}  // namespace codt::sizing
