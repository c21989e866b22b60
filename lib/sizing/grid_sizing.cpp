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
    const double u = std::clamp((x[r] - origin_[r]) / h_, 0.0, n_[r] - 1.000001);
    cell[r] = std::min(static_cast<int>(u), n_[r] - 2);
    t[r] = u - cell[r];
  }
  auto at = [&](int a, int b, int c) {
    return values_[(cell[0] + a) + static_cast<long>(n_[0]) * ((cell[1] + b) + static_cast<long>(n_[1]) * (cell[2] + c))];
  };
  const int corners_z = dim_ == 3 ? 2 : 1;
  double value = 0.0;
  for (int r = 0; r < dim_; ++r) grad[r] = 0.0;
  for (int c = 0; c < corners_z; ++c)
    for (int b = 0; b < 2; ++b)
      for (int a = 0; a < 2; ++a) {
        const double f = at(a, b, c);
        const double wx = a ? t[0] : 1 - t[0], wy = b ? t[1] : 1 - t[1], wz = dim_ == 3 ? (c ? t[2] : 1 - t[2]) : 1.0;
        value += f * wx * wy * wz;
        grad[0] += f * (a ? 1 : -1) * wy * wz / h_;
        grad[1] += f * wx * (b ? 1 : -1) * wz / h_;
        if (dim_ == 3) grad[2] += f * wx * wy * (c ? 1 : -1) / h_;
      }
  return value;
}

}  // namespace codt::sizing
