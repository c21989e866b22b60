#include "sizing/grid_sizing.hpp"

#include <algorithm>
#include <cmath>

namespace codt::sizing {

GridSizing::GridSizing(std::unique_ptr<SizingField> field, const domain::Domain& domain, int cells)
    : field_(std::move(field)), dim_(domain.dimension()) {
  const domain::BoundingBox box = domain.bounding_box();
  double longest = 0.0;
  for (int r = 0; r < dim_; ++r) longest = std::max(longest, box.max[r] - box.min[r]);
  h_ = longest / cells;
  inv_h_ = 1.0 / h_;
  for (int r = 0; r < dim_; ++r) {
    origin_[r] = box.min[r] - h_;
    n_[r] = static_cast<int>(std::ceil((box.max[r] - box.min[r]) / h_)) + 3;
  }
  const long total = static_cast<long>(n_[0]) * n_[1] * n_[2];
  values_.resize(total);
#pragma omp parallel for schedule(dynamic, 256)
  for (long id = 0; id < total; ++id) {
    const long i = id % n_[0], j = (id / n_[0]) % n_[1], k = id / (static_cast<long>(n_[0]) * n_[1]);
    const double x[3] = {origin_[0] + i * h_, origin_[1] + j * h_, origin_[2] + k * h_};
    double g[3];
    values_[id] = field_->value_and_gradient(x, g);
  }
}

double GridSizing::value_and_gradient(const double* x, double* grad) const {
  int cell[3] = {0, 0, 0};
  double t[3] = {0, 0, 0};
  for (int r = 0; r < dim_; ++r) {
    const double u = std::clamp((x[r] - origin_[r]) * inv_h_, 0.0, n_[r] - 1.000001);
    cell[r] = std::min(static_cast<int>(u), n_[r] - 2);
    t[r] = u - cell[r];
  }
  const long sy = n_[0], sz = static_cast<long>(n_[0]) * n_[1];
  const double* f = &values_[cell[0] + sy * cell[1] + sz * cell[2]];
  // Bilinear in (x, y) on the lower and upper z layers, then linear in z.
  auto layer = [&](const double* g, double* dx, double* dy) {
    const double f0 = g[0] + t[0] * (g[1] - g[0]), f1 = g[sy] + t[0] * (g[sy + 1] - g[sy]);
    *dx = (g[1] - g[0]) + t[1] * ((g[sy + 1] - g[sy]) - (g[1] - g[0]));
    *dy = f1 - f0;
    return f0 + t[1] * (f1 - f0);
  };
  double dx0, dy0;
  const double v0 = layer(f, &dx0, &dy0);
  if (dim_ == 2) {
    grad[0] = dx0 * inv_h_, grad[1] = dy0 * inv_h_;
    return v0;
  }
  double dx1, dy1;
  const double v1 = layer(f + sz, &dx1, &dy1);
  grad[0] = (dx0 + t[2] * (dx1 - dx0)) * inv_h_;
  grad[1] = (dy0 + t[2] * (dy1 - dy0)) * inv_h_;
  grad[2] = (v1 - v0) * inv_h_;
  return v0 + t[2] * (v1 - v0);
}

}  // namespace codt::sizing
