#include "bezier/jacobian_determinant.hpp"

#include <algorithm>
#include <array>
#include <map>

#include "bezier/bernstein.hpp"
#include "bezier/reference_simplex.hpp"
#include "core/verify.hpp"

namespace codt::bezier {
namespace {

// MultiIndexSet(d, n), built once per thread.
const MultiIndexSet& cached_set(int d, int n) {
  thread_local std::map<std::pair<int, int>, MultiIndexSet> cache;
  auto it = cache.find({d, n});
  if (it == cache.end()) it = cache.emplace(std::make_pair(d, n), MultiIndexSet(d, n)).first;
  return it->second;
}

double binomial(int n, int k) {
  double c = 1.0;
  for (int j = 1; j <= k; ++j) c = c * (n - k + j) / j;
  return c;
}

// Column s of J as a degree-(n-1) vector polynomial: D_{s,j} = n Σ_k Ū_{ks} c_{j+e_k} (Eq. 7, 10).
// Returns, per column s and coordinate r, the scalar coefficients over MultiIndexSet(d, n-1).
std::vector<std::vector<double>> jacobian_columns(const MultiIndexSet& set, const double* ctrl) {
  const int d = set.dim();
  const int n = set.order();
  const auto& U = reference_simplex(d).barycentric_gradient;
  const MultiIndexSet& lower = cached_set(d, n - 1);
  std::vector<std::vector<double>> columns(d * d, std::vector<double>(lower.size(), 0.0));
  for (int j = 0; j < lower.size(); ++j)
    for (int k = 0; k <= d; ++k) {
      MultiIndex i = lower[j];
      ++i[k];
      const double* c = ctrl + set.index_of(i) * d;
      for (int s = 0; s < d; ++s)
        for (int r = 0; r < d; ++r) columns[s * d + r][j] += n * U[k][s] * c[r];
    }
  return columns;
}

void axpy(double alpha, const std::vector<double>& x, std::vector<double>& y) {
  for (size_t k = 0; k < y.size(); ++k) y[k] += alpha * x[k];
}

// Split along edge (a, b) at its midpoint: `near_a` gets the half that keeps vertex a, `near_b` the
// other. For every fixed rest of the index, the coefficients along (a, b) form a univariate Bernstein
// polynomial, which de Casteljau at t = 1/2 splits exactly.
void bisect(const MultiIndexSet& set, const std::vector<double>& c, int a, int b, std::vector<double>& near_a,
            std::vector<double>& near_b) {
  near_a.assign(c.size(), 0.0);
  near_b.assign(c.size(), 0.0);
  std::vector<double> row;
  for (int p = 0; p < set.size(); ++p) {
    const MultiIndex& i = set[p];
    if (i[b] != 0) continue;  // visit each line (rest fixed) once, from its i_b = 0 end
    const int s = i[a];
    row.resize(s + 1);
    for (int k = 0; k <= s; ++k) {
      MultiIndex j = i;
      j[a] = s - k;
      j[b] = k;
      row[k] = c[set.index_of(j)];
    }
    for (int level = 0; level <= s; ++level) {
      // After `level` averaging passes, row[0] is the level-th coefficient of the half near a
      // (vertex a kept, b moved to the midpoint) and row[s-level] that of the half near b.
      MultiIndex ja = i, jb = i;
      ja[a] = s - level;
      ja[b] = level;
      jb[a] = level;
      jb[b] = s - level;
      near_a[set.index_of(ja)] = row[0];
      near_b[set.index_of(jb)] = row[s - level];
      for (int k = 0; k < s - level; ++k) row[k] = 0.5 * (row[k] + row[k + 1]);
    }
  }
}

struct SubSimplex {
  std::vector<double> coeffs;
  std::array<std::array<double, 4>, 4> vertices;  // barycentric coordinates in the original simplex
  int depth;
};

double squared_distance(const std::array<double, 4>& p, const std::array<double, 4>& q) {
  double s = 0.0;
  for (int k = 0; k < 4; ++k) s += (p[k] - q[k]) * (p[k] - q[k]);
  return s;
}

// B_α^a B_β^b = (Π_k C(α_k+β_k, α_k) / C(a+b, a)) B_{α+β}^{a+b}: per pair (α, β), the index of α + β
// at order a + b and that factor. Built once per thread and (dimension, a, b): products run in the
// hot loops of certification and untangling.
struct ProductTable {
  int out_size = 0;
  std::vector<int> out_index;  ///< a_set.size() × b_set.size()
  std::vector<double> factor;
};

const ProductTable& product_table(int d, int a, int b) {
  thread_local std::map<std::array<int, 3>, ProductTable> cache;
  const auto [it, fresh] = cache.try_emplace({d, a, b});
  ProductTable& table = it->second;
  if (!fresh) return table;
  const MultiIndexSet &a_set = cached_set(d, a), &b_set = cached_set(d, b), &out_set = cached_set(d, a + b);
  const double normalization = binomial(a + b, a);
  table.out_size = out_set.size();
  for (int p = 0; p < a_set.size(); ++p)
    for (int q = 0; q < b_set.size(); ++q) {
      MultiIndex sum{};
      double factor = 1.0;
      for (int k = 0; k <= d; ++k) {
        sum[k] = a_set[p][k] + b_set[q][k];
        factor *= binomial(sum[k], a_set[p][k]);
      }
      table.out_index.push_back(out_set.index_of(sum));
      table.factor.push_back(factor / normalization);
    }
  return table;
}

}  // namespace

std::vector<double> bernstein_product(const MultiIndexSet& a_set, const double* a, const MultiIndexSet& b_set,
                                      const double* b) {
  const ProductTable& table = product_table(a_set.dim(), a_set.order(), b_set.order());
  const int nb = b_set.size();
  std::vector<double> out(table.out_size, 0.0);
  for (int p = 0; p < a_set.size(); ++p) {
    if (a[p] == 0.0) continue;
    const int* index = &table.out_index[p * nb];
    const double* factor = &table.factor[p * nb];
    for (int q = 0; q < nb; ++q) out[index[q]] += factor[q] * a[p] * b[q];
  }
  return out;
}

std::vector<double> jacobian_determinant_coefficients(const MultiIndexSet& set, const double* ctrl) {
  const int d = set.dim();
  const int n = set.order();
  CODT_VERIFY(d == 2 || d == 3, "det J is defined for triangles and tetrahedra (got dimension " << d << ")");
  CODT_VERIFY(n >= 1, "det J needs an order of at least 1");
  const MultiIndexSet& lower = cached_set(d, n - 1);
  const auto col = jacobian_columns(set, ctrl);  // col[s * d + r]: J_rs
  auto mul = [&](const MultiIndexSet& sa, const std::vector<double>& x, const MultiIndexSet& sb,
                 const std::vector<double>& y) { return bernstein_product(sa, x.data(), sb, y.data()); };
  if (d == 2) {
    // det J = J_00 J_11 - J_10 J_01
    std::vector<double> det = mul(lower, col[0], lower, col[3]);
    axpy(-1.0, mul(lower, col[1], lower, col[2]), det);
    return det;
  }
  // det J = J_0 · (J_1 × J_2) with J_s the columns: first the cross product (order 2(n-1)), then the dot.
  const MultiIndexSet& twice = cached_set(d, 2 * (n - 1));
  std::vector<double> det(cached_set(d, 3 * (n - 1)).size(), 0.0);
  for (int r = 0; r < 3; ++r) {
    const int r1 = (r + 1) % 3, r2 = (r + 2) % 3;
    std::vector<double> cross_r = mul(lower, col[1 * 3 + r1], lower, col[2 * 3 + r2]);
    axpy(-1.0, mul(lower, col[1 * 3 + r2], lower, col[2 * 3 + r1]), cross_r);
    axpy(1.0, mul(lower, col[0 * 3 + r], twice, cross_r), det);
  }
  return det;
}

JacobianSign classify_sign(const MultiIndexSet& set, const std::vector<double>& coeffs, int max_depth) {
  const int d = set.dim();
  SubSimplex root{coeffs, {}, 0};
  for (int k = 0; k <= d; ++k) root.vertices[k][k] = 1.0;
  std::vector<SubSimplex> stack{root};
  std::vector<double> centroid_u(d + 1, 1.0 / (d + 1)), centroid_b(set.size());
  bernstein_values(set, centroid_u.data(), centroid_b.data());
  bool undecided = false;
  while (!stack.empty()) {
    SubSimplex sub = std::move(stack.back());
    stack.pop_back();
    if (*std::min_element(sub.coeffs.begin(), sub.coeffs.end()) > 0.0) continue;  // certified here
    double centroid_value = 0.0;
    for (int p = 0; p < set.size(); ++p) centroid_value += centroid_b[p] * sub.coeffs[p];
    bool nonpositive_value = centroid_value <= 0.0;
    for (int k = 0; k <= d; ++k) nonpositive_value |= sub.coeffs[set.corner(k)] <= 0.0;  // exact values
    if (nonpositive_value) return JacobianSign::invalid;
    if (sub.depth >= max_depth) {
      undecided = true;
      continue;
    }
    int ea = 0, eb = 1;
    double longest = -1.0;
    for (int a = 0; a <= d; ++a)
      for (int b = a + 1; b <= d; ++b)
        if (double l = squared_distance(sub.vertices[a], sub.vertices[b]); l > longest) {
          longest = l;
          ea = a;
          eb = b;
        }
    SubSimplex half_a{{}, sub.vertices, sub.depth + 1}, half_b{{}, sub.vertices, sub.depth + 1};
    bisect(set, sub.coeffs, ea, eb, half_a.coeffs, half_b.coeffs);
    for (int k = 0; k < 4; ++k) {
      const double mid = 0.5 * (sub.vertices[ea][k] + sub.vertices[eb][k]);
      half_a.vertices[eb][k] = mid;
      half_b.vertices[ea][k] = mid;
    }
    stack.push_back(std::move(half_a));
    stack.push_back(std::move(half_b));
  }
  return undecided ? JacobianSign::uncertain : JacobianSign::certified_valid;
}

JacobianSign classify_jacobian(const MultiIndexSet& set, const double* ctrl, int max_depth) {
  const MultiIndexSet det_set(set.dim(), set.dim() * (set.order() - 1));
  return classify_sign(det_set, jacobian_determinant_coefficients(set, ctrl), max_depth);
}

}  // namespace codt::bezier
