#pragma once
// The sizing field h(x) seen by the energy (Feng et al. 2018, Sec. 3.6).

namespace codt::sizing {

/// A positive target edge length h(x) over R^d with its gradient. The energy integrand is
/// det(J)‖J‖² h^{-(d+2)} (Eq. 20); its gradient needs ∇h (Eq. 23–24).
class SizingField {
 public:
  virtual ~SizingField() = default;
  /// h(x) > 0 at x (d coordinates); writes ∇h(x) (d entries) into grad.
  virtual double value_and_gradient(const double* x, double* grad) const = 0;
  /// True when h(x) is a length that bounds the local feature size (κ·lfs on the boundary), not
  /// only a shape to be scaled: the initial mesh then ties its facet distance to it.
  virtual bool bounds_feature_size() const { return false; }
};

}  // namespace codt::sizing
