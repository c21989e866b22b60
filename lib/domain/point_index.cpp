#include "domain/point_index.hpp"

#include <CGAL/Orthogonal_incremental_neighbor_search.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>
#include <boost/tuple/tuple.hpp>

#include <cmath>

#include "core/verify.hpp"

namespace codt::domain {
namespace {

using K = CGAL::Simple_cartesian<double>;
using IndexedPoint = boost::tuple<K::Point_3, int>;
using Traits = CGAL::Search_traits_adapter<IndexedPoint, CGAL::Nth_of_tuple_property_map<0, IndexedPoint>, CGAL::Search_traits_3<K>>;
using NearestSearch = CGAL::Orthogonal_k_neighbor_search<Traits>;
using IncrementalSearch = CGAL::Orthogonal_incremental_neighbor_search<Traits>;
using Tree = NearestSearch::Tree;
static_assert(std::is_same_v<Tree, IncrementalSearch::Tree>);

K::Point_3 point(const double* x, int dim) { return K::Point_3(x[0], x[1], dim == 3 ? x[2] : 0.0); }

}  // namespace

struct PointIndex::Impl {
  std::unique_ptr<Tree> tree;
};

PointIndex::PointIndex(const std::vector<double>& points, int dim) : impl_(std::make_unique<Impl>()), dim_(dim) {
  CODT_VERIFY(!points.empty(), "a point index needs at least one point");
  std::vector<IndexedPoint> indexed;
  for (size_t i = 0; i < points.size() / dim; ++i) indexed.emplace_back(point(&points[i * dim], dim), static_cast<int>(i));
  impl_->tree = std::make_unique<Tree>(indexed.begin(), indexed.end());
  impl_->tree->build();
}

PointIndex::~PointIndex() = default;

int PointIndex::nearest(const double* x, double* distance) const {
  NearestSearch search(*impl_->tree, point(x, dim_), 1);
  const auto& hit = *search.begin();
  if (distance) *distance = std::sqrt(hit.second);
  return boost::get<1>(hit.first);
}

void PointIndex::by_distance(const double* x, const std::function<bool(int, double)>& visit) const {
  IncrementalSearch search(*impl_->tree, point(x, dim_));
  for (auto it = search.begin(); it != search.end(); ++it)
    if (!visit(boost::get<1>(it->first), std::sqrt(it->second))) return;
}

}  // namespace codt::domain
