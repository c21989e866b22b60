#include "sizing/sizing_fields.hpp"

#include <algorithm>
#include <cmath>

#include "core/verify.hpp"

namespace codt::sizing {

UniformSizing::UniformSizing(int dim, double h0) : dim_(dim), h0_(h0) {
  CODT_VERIFY(std::isfinite(h0) && h0 > 0, "uniform sizing: h must be positive (got " << h0 << ")");
}

double UniformSizing::value_and_gradient(const double*, double* grad) const {
  for (int k = 0; k < dim_; ++k) grad[k] = 0.0;
  return h0_;
}

RadialSizing::RadialSizing(int dim, const std::array<double, 3>& center, double h0, double slope)
    : dim_(dim), center_(center), h0_(h0), slope_(slope) {
  CODT_VERIFY(std::isfinite(h0) && h0 > 0, "radial sizing: h at the center must be positive (got " << h0 << ")");
  CODT_VERIFY(std::isfinite(slope) && slope >= 0, "radial sizing: the slope must be >= 0 (got " << slope << ")");
}

double RadialSizing::value_and_gradient(const double* x, double* grad) const {
  double r2 = 0.0;
  for (int k = 0; k < dim_; ++k) r2 += (x[k] - center_[k]) * (x[k] - center_[k]);
  const double r = std::sqrt(r2);
  for (int k = 0; k < dim_; ++k) grad[k] = r > 0 ? slope_ * (x[k] - center_[k]) / r : 0.0;
  return h0_ + slope_ * r;
}

BoundaryGradedSizing::BoundaryGradedSizing(const domain::Domain& domain, double slope) : domain_(domain), slope_(slope) {
  CODT_VERIFY(std::isfinite(slope) && slope >= 0, "graded sizing: the slope must be >= 0 (got " << slope << ")");
}

double BoundaryGradedSizing::value_and_gradient(const double* x, double* grad) const {
  const int d = domain_.dimension();
  const domain::BoundaryProjection p = domain_.project(x);
  double r2 = 0.0;
  for (int k = 0; k < d; ++k) r2 += (x[k] - p.point[k]) * (x[k] - p.point[k]);
  const double r = std::sqrt(r2);
  for (int k = 0; k < d; ++k) grad[k] = r > 0 ? slope_ * (x[k] - p.point[k]) / r : 0.0;
  return 1.0 + slope_ * r;
}

ExpressionSizing::ExpressionSizing(const std::string& expression, const domain::Domain& domain)
    : h_(std::make_unique<domain::Expression>(expression, domain.dimension(), "sizing expression")),
      step_(1e-6 * domain.bounding_box().diagonal()) {
  const domain::BoundingBox box = domain.bounding_box();
  const int d = domain.dimension(), n = 16;
  const int total = d == 3 ? (n + 1) * (n + 1) * (n + 1) : (n + 1) * (n + 1);
  for (int id = 0; id < total; ++id) {
    double x[3] = {0, 0, 0};
    for (int k = 0, rest = id; k < d; ++k, rest /= n + 1) x[k] = box.min[k] + (box.max[k] - box.min[k]) * (rest % (n + 1)) / n;
    const double h = (*h_)(x);
    CODT_VERIFY(std::isfinite(h) && h > 0, "sizing expression \"" << expression << "\" must be positive and finite over the domain's box, but is "
                                                                   << h << " at (" << x[0] << ", " << x[1] << (d == 3 ? ", " + std::to_string(x[2]) : "") << ")");
  }
}

double ExpressionSizing::value_and_gradient(const double* x, double* grad) const {
  h_->gradient(x, step_, grad);
  return std::max((*h_)(x), 1e-300);
}

RefinedSizing::RefinedSizing(int dim, const SizingField* base, std::vector<Refinement> places)
    : dim_(dim), base_(base), places_(std::move(places)) {
  for (const Refinement& p : places_)
    CODT_VERIFY(p.radius > 0 && p.factor > 0 && p.factor <= 1, "refined sizing: radius > 0 and factor in (0, 1] (got " << p.radius << ", " << p.factor << ")");
}

double RefinedSizing::value_and_gradient(const double* x, double* grad) const {
  double base_grad[3] = {0, 0, 0};
  const double h = base_ ? base_->value_and_gradient(x, base_grad) : 1.0;
  double c = 1.0, c_grad[3] = {0, 0, 0};
  for (const Refinement& p : places_) {
    double r2 = 0.0;
    for (int k = 0; k < dim_; ++k) r2 += (x[k] - p.center[k]) * (x[k] - p.center[k]);
    const double r = std::sqrt(r2);
    const double ci = p.factor + (1.0 - p.factor) * r / p.radius;
    if (ci >= c) continue;
    c = ci;
    for (int k = 0; k < dim_; ++k) c_grad[k] = r > 0 ? (1.0 - p.factor) * (x[k] - p.center[k]) / (r * p.radius) : 0.0;
  }
  for (int k = 0; k < dim_; ++k) grad[k] = base_grad[k] * c + h * c_grad[k];  // ∇(h c)
  return h * c;
}

}  // namespace codt::sizing
