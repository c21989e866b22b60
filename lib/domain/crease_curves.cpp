#include "domain/crease_curves.hpp"

#include <cmath>
#include <utility>

namespace codt::domain {

CreaseCurves::CreaseCurves(const std::vector<std::vector<Point>>& polylines, std::vector<Point> corners, double spacing)
    : corners_(std::move(corners)), spacing_(spacing) {
  for (size_t l = 0; l < polylines.size(); ++l) {
    const std::vector<Point>& line = polylines[l];
    for (size_t k = 0; k + 1 < line.size(); ++k) {
      const double length = distance(line[k].data(), line[k + 1].data(), 3);
      const int pieces = std::max(1, static_cast<int>(std::ceil(length / spacing)));
      const bool last = k + 2 == line.size();
      for (int i = 0; i < pieces + (last ? 1 : 0); ++i) {
        const double t = static_cast<double>(i) / pieces;
        for (int r = 0; r < 3; ++r) samples_.push_back((1 - t) * line[k][r] + t * line[k + 1][r]);
        polyline_.push_back(static_cast<int>(l));
        segment_.push_back(static_cast<int>(segments_.size()));
      }
      segments_.push_back({line[k], line[k + 1]});
    }
  }
  if (!segments_.empty()) index_ = std::make_unique<PointIndex>(samples_, 3);
}

Point CreaseCurves::closest_point(const double* x) const {
  Point best{x[0], x[1], x[2]};
  double best_distance = INFINITY;
  if (!index_) return best;
  // Every point of a segment lies within spacing/2 of one of its samples: once the samples are farther
  // than the best distance plus that, no segment left can be closer.
  index_->by_distance(x, [&](int k, double sample_distance) {
    if (sample_distance > best_distance + 0.5 * spacing_) return false;
    const auto& [a, b] = segments_[segment_[k]];
    const Point c = closest_point_on_segment(x, a.data(), b.data());
    const double d = distance(x, c.data(), 3);
    if (d < best_distance) best_distance = d, best = c;
    return true;
  });
  return best;
}

}  // namespace codt::domain
