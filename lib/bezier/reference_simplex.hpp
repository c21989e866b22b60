#pragma once
// The regular unit reference simplex τ̄ of every element (Feng et al. 2018, Sec. 2.2 and App. B).
#include <array>

namespace codt::bezier {

struct ReferenceSimplex {
  int dim = 0;
  /// |τ̄| = (d+1)^{1/2} / (2^{d/2} d!), the volume of the regular simplex with unit edges (Lemma 2.1).
  double volume = 0.0;
  /// Vertices v̄_1..v̄_{d+1} (App. B: any embedding with unit edges).
  std::array<std::array<double, 3>, 4> vertices{};
  /// Ū = ∂u/∂x̄, (d+1) rows of d entries — Eq. (26) in 2D, Eq. (27) in 3D, -1/+1 in 1D.
  std::array<std::array<double, 3>, 4> barycentric_gradient{};
};

/// The reference simplex of dimension 1, 2 or 3 (computed once).
const ReferenceSimplex& reference_simplex(int dim);

}  // namespace codt::bezier
