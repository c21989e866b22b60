#pragma once
// The creases and corners of a domain as the targets of the feature fitting (Feng et al. 2018,
// Sec. 3.8): the crease polylines sampled in order along their length, and the closest crease point of
// any point.
#include <memory>
#include <vector>

#include "domain/domain.hpp"
#include "domain/point_index.hpp"

namespace codt::domain {

class CreaseCurves {
 public:
  /// The polylines of `features` (crease_polylines) sampled at most `spacing` apart, their ends
  /// included, and the corners.
  CreaseCurves(const SharpFeatures& features, double spacing) : CreaseCurves(crease_polylines(features), features.corners, spacing) {}
  CreaseCurves(const std::vector<std::vector<Point>>& polylines, std::vector<Point> corners, double spacing);
  bool empty() const { return segments_.empty() && corners_.empty(); }
  /// The samples, 3 coordinates each, in order along each polyline, the polylines one after another.
  const std::vector<double>& samples() const { return samples_; }
  int sample_count() const { return static_cast<int>(polyline_.size()); }
  /// Which polyline sample k lies on.
  int polyline_of(int k) const { return polyline_[k]; }
  const std::vector<Point>& corners() const { return corners_; }
  /// The closest point of the creases to x (exact: the nearest samples name the segments to try).
  Point closest_point(const double* x) const;

 private:
  std::vector<std::array<Point, 2>> segments_;
  std::vector<double> samples_;
  std::vector<int> polyline_, segment_;  ///< per sample
  std::vector<Point> corners_;
  double spacing_;
  std::unique_ptr<PointIndex> index_;
};

}  // namespace codt::domain
