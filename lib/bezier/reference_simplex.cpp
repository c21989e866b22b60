#include "bezier/reference_simplex.hpp"

#include <cmath>

#include "core/verify.hpp"

namespace codt::bezier {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// N(a, b, c) = (b×c + c×a + a×b) / 2, the area-weighted normal of triangle (a, b, c) — Eq. (28).
Vec3 area_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 bc = cross(b, c), ca = cross(c, a), ab = cross(a, b);
  return {(bc[0] + ca[0] + ab[0]) / 2, (bc[1] + ca[1] + ab[1]) / 2, (bc[2] + ca[2] + ab[2]) / 2};
}

ReferenceSimplex make_reference_simplex(int dim) {
  ReferenceSimplex s;
  s.dim = dim;
  double factorial = 1.0;
  for (int k = 2; k <= dim; ++k) factorial *= k;
  s.volume = std::sqrt(dim + 1.0) / (std::pow(2.0, dim / 2.0) * factorial);  // Lemma 2.1
  auto& v = s.vertices;
  auto& U = s.barycentric_gradient;
  if (dim == 1) {
    v[0] = {0, 0, 0};
    v[1] = {1, 0, 0};
    U[0] = {-1, 0, 0};
    U[1] = {1, 0, 0};
  } else if (dim == 2) {
    v[0] = {0, 0, 0};
    v[1] = {1, 0, 0};
    v[2] = {0.5, std::sqrt(3.0) / 2, 0};
    for (int k = 0; k < 3; ++k) {
      // Row k of Eq. (26): (v̄_{k+1} - v̄_{k+2})^T [0 -1; 1 0] / (2|τ̄|).
      const Vec3& p = v[(k + 1) % 3];
      const Vec3& q = v[(k + 2) % 3];
      const double ex = p[0] - q[0], ey = p[1] - q[1];
      U[k] = {ey / (2 * s.volume), -ex / (2 * s.volume), 0};
    }
  } else {
    v[0] = {0, 0, 0};
    v[1] = {1, 0, 0};
    v[2] = {0.5, std::sqrt(3.0) / 2, 0};
    v[3] = {0.5, std::sqrt(3.0) / 6, std::sqrt(2.0 / 3.0)};
    // Rows of Eq. (27): N(v2,v4,v3), N(v1,v3,v4), N(v1,v4,v2), N(v1,v2,v3), over 3|τ̄|.
    const std::array<Vec3, 4> normals = {area_normal(v[1], v[3], v[2]), area_normal(v[0], v[2], v[3]),
                                         area_normal(v[0], v[3], v[1]), area_normal(v[0], v[1], v[2])};
    for (int k = 0; k < 4; ++k)
      for (int c = 0; c < 3; ++c) U[k][c] = normals[k][c] / (3 * s.volume);
  }
  return s;
}

}  // namespace

const ReferenceSimplex& reference_simplex(int dim) {
  CODT_VERIFY(dim >= 1 && dim <= 3, "reference simplex dimension must be 1, 2 or 3 (got " << dim << ")");
  static const std::array<ReferenceSimplex, 3> simplices = {make_reference_simplex(1), make_reference_simplex(2),
                                                            make_reference_simplex(3)};
  return simplices[dim - 1];
}

}  // namespace codt::bezier
