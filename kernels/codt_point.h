/* Per-cubature-point math of the Curved ODT energy (Feng et al., ACM TOG 2018).
 *
 * The one source of truth shared by the OpenMP backend (included from C++, lib/energy/) and the
 * OpenCL kernels (included from the .cl sources in kernels/). Plain C on plain arrays: no templates,
 * no std::, no allocation, no recursion. Matrices are d×d and row-major; d is 2 or 3.
 *
 * Inputs per cubature point q of an element with n control points c_i ∈ R^d:
 *   g[i*d + s] = (𝓑_i(u_q) Ū)_s   the reference gradient of B_i (Eq. 8, 10–11), pre-evaluated
 *   b[i]       = B_i(u_q)          the Bernstein value (Eq. 6), pre-evaluated
 * Tables come from global memory on a device (CODT_GLOBAL); the element's control points and the
 * outputs live in private memory.
 */
#ifndef CODT_POINT_H
#define CODT_POINT_H

#ifdef __OPENCL_C_VERSION__
#define CODT_DEVICE inline
#define CODT_GLOBAL __global
#else
#define CODT_DEVICE static inline
#define CODT_GLOBAL
#endif

/* The penalty factor for a negative determinant (Sec. 3.7): det < 0 ⇒ det is replaced by -100·det. */
#define CODT_NEGATIVE_DET_FACTOR (-100.0)

/* J_rs = Σ_i c_i[r] g_i[s] — Eq. (10). */
CODT_DEVICE void codt_jacobian(int d, int n, const double* c, const CODT_GLOBAL double* g, double* J) {
  for (int e = 0; e < d * d; ++e) J[e] = 0.0;
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < d; ++r)
      for (int s = 0; s < d; ++s) J[r * d + s] += c[i * d + r] * g[i * d + s];
}

/* h^-(d+2), the sizing modulation of the energy density (Eq. 20): d+2 products, no pow. */
CODT_DEVICE double codt_sizing_weight(int d, double h) {
  double p = h;
  for (int k = 1; k < d + 2; ++k) p *= h;
  return 1.0 / p;
}

/* x = Σ_i c_i B_i(u) — Eq. (9), the cubature sample x_q. */
CODT_DEVICE void codt_position(int d, int n, const double* c, const CODT_GLOBAL double* b, double* x) {
  for (int r = 0; r < d; ++r) x[r] = 0.0;
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < d; ++r) x[r] += b[i] * c[i * d + r];
}

CODT_DEVICE double codt_det(int d, const double* J) {
  if (d == 2) return J[0] * J[3] - J[1] * J[2];
  return J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) + J[2] * (J[3] * J[7] - J[4] * J[6]);
}

/* ‖J‖_F² = trace(J Jᵗ). */
CODT_DEVICE double codt_frobenius2(int d, const double* J) {
  double s = 0.0;
  for (int e = 0; e < d * d; ++e) s += J[e] * J[e];
  return s;
}

/* Cofactor matrix C = adj(J)ᵗ = ∂det(J)/∂J — Jacobi's formula, Eq. (16–17). */
CODT_DEVICE void codt_cofactor(int d, const double* J, double* C) {
  if (d == 2) {
    C[0] = J[3];
    C[1] = -J[2];
    C[2] = -J[1];
    C[3] = J[0];
    return;
  }
  C[0] = J[4] * J[8] - J[5] * J[7];
  C[1] = J[5] * J[6] - J[3] * J[8];
  C[2] = J[3] * J[7] - J[4] * J[6];
  C[3] = J[2] * J[7] - J[1] * J[8];
  C[4] = J[0] * J[8] - J[2] * J[6];
  C[5] = J[1] * J[6] - J[0] * J[7];
  C[6] = J[1] * J[5] - J[2] * J[4];
  C[7] = J[2] * J[3] - J[0] * J[5];
  C[8] = J[0] * J[4] - J[1] * J[3];
}

/* Energy density at one point and its derivative with respect to J:
 *   e = k · f(det J) · ‖J‖²,   P = ∂e/∂J = k · (f'(det J) ‖J‖² C + 2 f(det J) J)   — Eq. (12), (17–19)
 * with f(t) = t for t ≥ 0 and -100 t otherwise (Sec. 3.7), and k the point's weight (cubature weight ×
 * |τ̄| / (2(d+2)) × h^{-(d+2)}). Returns e; P may be null when only the energy is wanted. */
CODT_DEVICE double codt_point_energy(int d, const double* J, double k, double* P) {
  const double det = codt_det(d, J);
  const double frob2 = codt_frobenius2(d, J);
  const double slope = det < 0.0 ? CODT_NEGATIVE_DET_FACTOR : 1.0;
  const double f = slope * det;
  if (P) {
    double C[9];
    codt_cofactor(d, J, C);
    for (int e = 0; e < d * d; ++e) P[e] = k * (slope * frob2 * C[e] + 2.0 * f * J[e]);
  }
  return k * f * frob2;
}

/* ∂E/∂c_i += P g_i: the chain rule through ∂J/∂c_i = 𝓑_i Ū — Eq. (11), (13). */
CODT_DEVICE void codt_add_jacobian_gradient(int d, int n, const CODT_GLOBAL double* g, const double* P, double* grad) {
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < d; ++r) {
      double s = 0.0;
      for (int t = 0; t < d; ++t) s += P[r * d + t] * g[i * d + t];
      grad[i * d + r] += s;
    }
}

/* ∂E/∂c_i += coef · B_i ∇h, with coef = -(d+2) e / h: the sizing term of Eq. (21–24), through
 * ∂h(x)/∂c_i = B_i(u) ∇h(x) (Eq. 23). */
CODT_DEVICE void codt_add_sizing_gradient(int d, int n, const CODT_GLOBAL double* b, double coef, const double* grad_h,
                                          double* grad) {
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < d; ++r) grad[i * d + r] += coef * b[i] * grad_h[r];
}

/* Floating-point operations per cubature point of codt_jacobian + codt_point_energy (with P) +
 * codt_add_jacobian_gradient, counted from the code above (an add or a multiply is one operation;
 * negations are not counted): J: 2·n·d²; det: 3 (2D) / 14 (3D); ‖J‖²: 2·d²; cofactor: 0 (2D) /
 * 27 (3D); f: 1; P: 6·d²; e: 2; gradient: 2·n·d² + n·d. */
CODT_DEVICE int codt_point_flops(int d, int n) {
  const int det = d == 2 ? 3 : 14, cof = d == 2 ? 0 : 27;
  return 4 * n * d * d + n * d + det + 2 * d * d + cof + 1 + 6 * d * d + 2;
}

#endif /* CODT_POINT_H */
