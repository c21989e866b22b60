#pragma once
// Barycentric multi-indices of Bézier simplices (Feng et al. 2018, Sec. 3.1).
#include <array>
#include <vector>

namespace codt::bezier {

/// A barycentric index i = (i_0, ..., i_d) with |i| = n; entries past d are zero.
using MultiIndex = std::array<int, 4>;

/// Number of control points of an order-n Bézier d-simplex: C(n + d, d).
int simplex_point_count(int dim, int order);

/// All multi-indices of order n in dimension d (d = 1, 2, 3), in a fixed order: i_0 from n down
/// to 0, then i_1 from n - i_0 down to 0, and so on. The first index is the corner n·e_0.
class MultiIndexSet {
 public:
  MultiIndexSet(int dim, int order);

  int dim() const { return dim_; }
  int order() const { return order_; }
  int size() const { return static_cast<int>(indices_.size()); }
  const MultiIndex& operator[](int k) const { return indices_[k]; }
  const std::vector<MultiIndex>& indices() const { return indices_; }

  /// Position of i in this set, or -1 when i has a negative entry or |i| != order.
  int index_of(const MultiIndex& i) const;
  /// Position of the corner n·e_k (the control point interpolated at vertex k).
  int corner(int k) const;
  /// n! / (i_0! ... i_d!), the multinomial factor of B_i^n (Eq. 6), per index.
  const std::vector<double>& multinomials() const { return multinomials_; }

 private:
  int dim_;
  int order_;
  std::vector<MultiIndex> indices_;
  std::vector<double> multinomials_;
  std::vector<int> lookup_;  // dense table over (i_1, ..., i_d), each in [0, n]
};

}  // namespace codt::bezier
