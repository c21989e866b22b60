#include "bezier/multi_index.hpp"

#include "core/verify.hpp"

namespace codt::bezier {
namespace {

double factorial(int k) {
  double f = 1.0;
  for (int j = 2; j <= k; ++j) f *= j;
  return f;
}

void enumerate(int dim, int component, int remaining, MultiIndex& current, std::vector<MultiIndex>& out) {
  if (component == dim) {
    current[dim] = remaining;
    out.push_back(current);
    return;
  }
  for (int v = remaining; v >= 0; --v) {
    current[component] = v;
    enumerate(dim, component + 1, remaining - v, current, out);
  }
}

}  // namespace

int simplex_point_count(int dim, int order) {
  long count = 1;
  for (int k = 1; k <= dim; ++k) count = count * (order + k) / k;
  return static_cast<int>(count);
}

MultiIndexSet::MultiIndexSet(int dim, int order) : dim_(dim), order_(order) {
  CODT_VERIFY(dim >= 1 && dim <= 3, "simplex dimension must be 1, 2 or 3 (got " << dim << ")");
  CODT_VERIFY(order >= 0, "Bézier order must be non-negative (got " << order << ")");
  MultiIndex current{0, 0, 0, 0};
  enumerate(dim, 0, order, current, indices_);
  int table_size = 1;
  for (int k = 0; k < dim; ++k) table_size *= order + 1;
  lookup_.assign(table_size, -1);
  for (int k = 0; k < size(); ++k) {
    const MultiIndex& i = indices_[k];
    int key = 0;
    double denominator = 1.0;
    for (int c = 1; c <= dim; ++c) key = key * (order + 1) + i[c];
    for (int c = 0; c <= dim; ++c) denominator *= factorial(i[c]);
    lookup_[key] = k;
    multinomials_.push_back(factorial(order) / denominator);
  }
}

int MultiIndexSet::index_of(const MultiIndex& i) const {
  int sum = 0;
  int key = 0;
  for (int c = 0; c <= dim_; ++c) {
    if (i[c] < 0) return -1;
    sum += i[c];
  }
  if (sum != order_) return -1;
  for (int c = 1; c <= dim_; ++c) key = key * (order_ + 1) + i[c];
  return lookup_[key];
}

int MultiIndexSet::corner(int k) const {
  MultiIndex i{0, 0, 0, 0};
  i[k] = order_;
  return index_of(i);
}

}  // namespace codt::bezier
