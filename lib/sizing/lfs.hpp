#pragma once
// Local feature size from the poles of the Voronoi diagram of dense boundary samples (Amenta and
// Bern 1999), and the K-Lipschitz sizing field built on it (Alliez, Cohen-Steiner, Yvinec, Desbrun 2005).
#include <memory>
#include <vector>

#include "domain/domain.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::sizing {

/// lfs at boundary samples: the distance from each sample to the nearest pole, where the poles of a
/// sample are the farthest Voronoi vertices of its cell on the inner and outer side of the boundary
/// (sides told by the domain's normal) — an approximation of the medial axis. Only Voronoi vertices of
/// the λ-medial axis count (their empty ball touches samples at least λ = 3 sample spacings apart), so
/// the facets of a polyhedral input do not shrink the lfs to their creases.
struct FeatureSizeSamples {
  int dim = 3;
  std::vector<double> points;  ///< samples, dim coordinates each
  std::vector<double> lfs;     ///< one value per sample
  double min() const;
  double max() const;
};

/// Estimates lfs at the vertices of the domain's boundary mesh, with seeded uniform samples added when
/// there are fewer than `count`.
/// With `thin_parts`, Voronoi vertices between samples facing across (normals over 120° apart) count
/// too: parts and gaps thinner than λ get their lfs.
FeatureSizeSamples estimate_local_feature_size(const domain::Domain& domain, int count, unsigned seed, bool thin_parts);

/// h(x) = min_s (κ lfs(s) + K |x - s|) over the samples s: the largest K-Lipschitz field below κ·lfs
/// on the boundary. ∇h = K (x - s*) / |x - s*| at the minimizing sample s*. Queries use a kd-tree with
/// a search that stops once K·distance + κ·min lfs exceeds the best value found.
class LipschitzSizing : public SizingField {
 public:
  LipschitzSizing(FeatureSizeSamples samples, double kappa, double lipschitz);
  ~LipschitzSizing() override;
  double value_and_gradient(const double* x, double* grad) const override;
  bool bounds_feature_size() const override { return true; }
  const FeatureSizeSamples& samples() const { return samples_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  FeatureSizeSamples samples_;
  double kappa_, lipschitz_, min_lfs_;
};

}  // namespace codt::sizing
