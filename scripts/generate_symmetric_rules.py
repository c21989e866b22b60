#!/usr/bin/python3
"""Generates fully symmetric cubature rules on the triangle and the tetrahedron.

Every rule has positive weights and points strictly inside the simplex, and integrates every
polynomial up to its degree exactly. A rule is a set of symmetry orbits of barycentric points:

  triangle (S3):    S3 (1/3,1/3,1/3) 1 pt · S21 (a,a,1-2a) 3 pts · S111 (a,b,1-a-b) 6 pts
  tetrahedron (S4): S4 1 pt · S31 (a,a,a,1-3a) 4 · S22 (a,a,1/2-a,1/2-a) 6 · S211 (a,a,b,1-2a-b) 12
                    · S1111 (a,b,c,1-a-b-c) 24

For a degree p and a point count N, the script enumerates the orbit compositions with N points and
at least as many unknowns as there are symmetric moment equations, and solves the moment equations
(an orthonormal Dubiner basis against the exact moments) by Levenberg–Marquardt from random starts,
as Witherden and Vincent (Comput. Math. Appl. 2015) do. Starting from a target count it moves to
N + 1, N + 2, ... until a valid rule is found or the time budget of the degree is spent.

Output: lib/cubature/symmetric_rule_data.inc (orbits and per-point weights; expanded in C++ by
lib/cubature/symmetric_rules.cpp) and a table of points per degree on stdout.

Usage: scripts/generate_symmetric_rules.py [--dim 2|3] [--degrees 1-20] [--seconds S] [--out FILE]
Runs with Debian's python3-numpy: call it with /usr/bin/python3.
"""
import argparse
import itertools
import math
import re
import sys
import time

import numpy as np

ORBITS = {
    2: [("S3", 0, 1), ("S21", 1, 3), ("S111", 2, 6)],
    3: [("S4", 0, 1), ("S31", 1, 4), ("S22", 1, 6), ("S211", 2, 12), ("S1111", 3, 24)],
}
# Witherden-Vincent point counts, the target to start from.
WV_COUNTS = {
    2: {1: 1, 2: 3, 3: 6, 4: 6, 5: 7, 6: 12, 7: 15, 8: 16, 9: 19, 10: 25, 11: 28, 12: 33, 13: 37, 14: 42,
        15: 49, 16: 55, 17: 60, 18: 67, 19: 73, 20: 79},
    3: {1: 1, 2: 4, 3: 8, 4: 14, 5: 14, 6: 24, 7: 35, 8: 46, 9: 59, 10: 81},
}


def orbit_points(dim, kind, params):
    """Barycentric points of one orbit, in the order lib/cubature/symmetric_rules.cpp produces them:
    the distinct permutations of the sorted base tuple, in lexicographic order."""
    if dim == 2:
        base = {"S3": lambda: (1 / 3, 1 / 3, 1 / 3),
                "S21": lambda: (params[0], params[0], 1 - 2 * params[0]),
                "S111": lambda: (params[0], params[1], 1 - params[0] - params[1])}[kind]()
    else:
        base = {"S4": lambda: (0.25, 0.25, 0.25, 0.25),
                "S31": lambda: (params[0],) * 3 + (1 - 3 * params[0],),
                "S22": lambda: (params[0], params[0], 0.5 - params[0], 0.5 - params[0]),
                "S211": lambda: (params[0], params[0], params[1], 1 - 2 * params[0] - params[1]),
                "S1111": lambda: (params[0], params[1], params[2], 1 - params[0] - params[1] - params[2])}[kind]()
    return sorted(set(itertools.permutations(sorted(base))))


def jacobi(n, alpha, x):
    """P_0..P_n^{(alpha, 0)}(x), shape (n + 1, len(x))."""
    P = np.zeros((n + 1,) + x.shape)
    P[0] = 1.0
    if n >= 1:
        P[1] = 0.5 * ((alpha + 2) * x + alpha)
    for k in range(1, n):
        a = alpha
        c = 2 * k + a
        A = (c + 1) * (c + 2) / (2 * (k + 1) * (k + a + 1))
        B = (c + 1) * a * a / (2 * (k + 1) * (k + a + 1) * c)
        C = k * (k + a) * (c + 2) / ((k + 1) * (k + a + 1) * c)
        P[k + 1] = (A * x + B) * P[k] - C * P[k - 1]
    return P


def dubiner(dim, p, u):
    """Dubiner (Proriol-Koornwinder) polynomials of total degree <= p at barycentric points u (N, dim+1),
    in collapsed coordinates on the reference simplex with vertices (-1,...,-1), e_k - (1,...,1) + e_k."""
    x = -1 + 2 * u[:, 1:]  # reference coordinates in [-1, 1]^dim
    rows = []
    if dim == 2:
        r, s = x[:, 0], x[:, 1]
        a = 2 * (1 + r) / np.maximum(1 - s, 1e-300) - 1
        Pa = jacobi(p, 0, a)
        for i in range(p + 1):
            Pb = jacobi(p - i, 2 * i + 1, s)
            for j in range(p - i + 1):
                rows.append(Pa[i] * ((1 - s) / 2) ** i * Pb[j])
    else:
        r, s, t = x[:, 0], x[:, 1], x[:, 2]
        a = 2 * (1 + r) / np.maximum(-s - t, 1e-300) - 1
        b = 2 * (1 + s) / np.maximum(1 - t, 1e-300) - 1
        Pa = jacobi(p, 0, a)
        for i in range(p + 1):
            Pb = jacobi(p - i, 2 * i + 1, b)
            for j in range(p - i + 1):
                Pc = jacobi(p - i - j, 2 * i + 2 * j + 2, t)
                for k in range(p - i - j + 1):
                    rows.append(Pa[i] * ((1 - b) / 2) ** i * Pb[j] * ((1 - t) / 2) ** (i + j) * Pc[k])
    return np.array(rows)


def gauss_jacobi(m, alpha):
    """m-point Gauss rule on [0, 1] for the weight (1 - x)^alpha (Golub-Welsch)."""
    k = np.arange(m, dtype=float)
    a, b = float(alpha), 0.0
    s = 2 * k + a + b
    diag = np.where(k == 0, (b - a) / (a + b + 2), (b * b - a * a) / np.maximum(s * (s + 2), 1e-300))
    j = np.arange(1, m, dtype=float)
    t = 2 * j + a + b
    off = np.sqrt(4 * j * (j + a) * (j + b) * (j + a + b) / (t * t * (t + 1) * (t - 1)))
    T = np.diag(diag) + np.diag(off, 1) + np.diag(off, -1)
    nodes, vecs = np.linalg.eigh(T)
    return (1 + nodes) / 2, vecs[0] ** 2 / (alpha + 1)


def product_rule(dim, p):
    """Collapsed Gauss-Jacobi rule exact to degree p, weights normalized to 1."""
    m = p // 2 + 1
    axes = [gauss_jacobi(m, dim - 1 - k) for k in range(dim)]
    pts, wts = [], []
    for idx in itertools.product(range(m), repeat=dim):
        remaining, w, u = 1.0, 1.0, [0.0] * (dim + 1)
        for k, j in enumerate(idx):
            u[k + 1] = remaining * axes[k][0][j]
            remaining *= 1 - axes[k][0][j]
            w *= axes[k][1][j]
        u[0] = remaining
        pts.append(u)
        wts.append(w)
    w = np.array(wts)
    return np.array(pts), w / w.sum()


class MomentSystem:
    """Orthonormal Dubiner basis of degree <= p and its exact moments over the simplex (mean = 1)."""

    def __init__(self, dim, p):
        self.dim, self.p = dim, p
        pts, w = product_rule(dim, 2 * p)
        psi = dubiner(dim, p, pts)
        self.norm = np.sqrt((psi * psi) @ w)
        self.target = (psi @ w) / self.norm

    def residual(self, points, weights):
        return (dubiner(self.dim, self.p, points) / self.norm[:, None]) @ weights - self.target


def count_invariants(dim, p):
    """Dimension of the symmetric polynomials of degree <= p (generated by e2, e3[, e4])."""
    if dim == 2:
        return sum(1 for a in range(p // 2 + 1) for b in range(p // 3 + 1) if 2 * a + 3 * b <= p)
    return sum(1 for a in range(p // 2 + 1) for b in range(p // 3 + 1) for c in range(p // 4 + 1)
               if 2 * a + 3 * b + 4 * c <= p)


def compositions(dim, npoints, ninv):
    """Orbit counts with exactly npoints points and at least ninv unknowns, fewest unknowns first."""
    kinds = ORBITS[dim]
    out = []

    def rec(k, left, counts):
        if k == len(kinds):
            if left == 0:
                unknowns = sum(c * (kinds[i][1] + 1) for i, c in enumerate(counts))
                if unknowns >= ninv:
                    out.append((unknowns, tuple(counts)))
            return
        limit = 1 if kinds[k][1] == 0 else left // kinds[k][2]
        for c in range(limit + 1):
            if c * kinds[k][2] <= left:
                rec(k + 1, left - c * kinds[k][2], counts + [c])

    rec(0, npoints, [])
    return [c for _, c in sorted(out)]


def softmax(t):
    e = np.exp(np.asarray(t, dtype=float) - np.max(t))
    return e / e.sum()


def orbit_params(dim, kind, t):
    """Orbit parameters from unconstrained values t, so that every point is strictly inside:
    the free barycentric coordinates of the base point are a softmax (with the last logit 0)."""
    if kind in ("S3", "S4"):
        return []
    if kind in ("S21", "S22"):  # (a, a, 1-2a) and (a, a, 1/2-a, 1/2-a): a in (0, 1/2)
        return [0.5 / (1 + math.exp(-t[0]))]
    if kind == "S31":  # a in (0, 1/3)
        return [1 / 3 / (1 + math.exp(-t[0]))]
    if kind == "S211":  # (2a, b, rest) a softmax
        p = softmax([t[0], t[1], 0.0])
        return [p[0] / 2, p[1]]
    return list(softmax(list(t) + [0.0])[:len(t)])  # S111, S1111


def random_logits(kind, nparams, rng):
    return list(rng.normal(0.0, 1.5, nparams))


class Layout:
    """Unknown vector θ = per orbit: its parameters, then the weight of each of its points."""

    def __init__(self, dim, counts):
        self.dim = dim
        self.orbits = [kind for (kind, _, _), c in zip(ORBITS[dim], counts) for _ in range(c)]
        self.nparams = {k: n for k, n, _ in ORBITS[dim]}
        self.sizes = {k: m for k, _, m in ORBITS[dim]}
        self.npoints = sum(self.sizes[k] for k in self.orbits)

    def split(self, theta):
        """[(kind, params, weight)] per orbit: θ holds per orbit its logits and the square root of the
        weight of each of its points, so that every iterate has interior points and weights >= 0."""
        out, i = [], 0
        for kind in self.orbits:
            n = self.nparams[kind]
            out.append((kind, orbit_params(self.dim, kind, theta[i:i + n]), theta[i + n] ** 2))
            i += n + 1
        return out

    def unpack(self, theta):
        pts, wts = [], []
        for kind, par, w in self.split(theta):
            orbit = orbit_points(self.dim, kind, par)
            pts += orbit
            wts += [w] * len(orbit)
        return np.array(pts), np.array(wts)


def residual_and_jacobian(system, layout, theta, with_jacobian, h=1e-7):
    """Moment residual r(θ) and, if asked, ∂r/∂θ: weight columns exactly, logit columns by one-sided
    differences of the orbit's own points, all points through one batched basis evaluation."""
    blocks, columns = [], []  # columns: (orbit block, perturbed block or None, weight, sqrt weight)
    i = 0
    for kind in layout.orbits:
        n = layout.nparams[kind]
        logits, s = list(theta[i:i + n]), theta[i + n]
        i += n + 1
        orbit = orbit_points(layout.dim, kind, orbit_params(layout.dim, kind, logits))
        if len(orbit) != layout.sizes[kind]:
            return None, None  # the orbit collapsed onto a smaller one
        base = len(blocks)
        blocks.append(np.array(orbit))
        if with_jacobian:
            for k in range(n):
                moved = list(logits)
                moved[k] += h
                pert = orbit_points(layout.dim, kind, orbit_params(layout.dim, kind, moved))
                if len(pert) != len(orbit):
                    return None, None
                columns.append((base, len(blocks), s))
                blocks.append(np.array(pert))
            columns.append((base, None, s))
    starts = np.concatenate([[0], np.cumsum([len(b) for b in blocks])])
    with np.errstate(all="ignore"):
        psi = dubiner(layout.dim, system.p, np.vstack(blocks)) / system.norm[:, None]
    if not np.all(np.isfinite(psi)):
        return None, None
    sums = np.stack([psi[:, starts[k]:starts[k + 1]].sum(axis=1) for k in range(len(blocks))], axis=1)
    orbit_ids = [c[0] for c in columns if c[1] is None] if with_jacobian else list(range(len(blocks)))
    weights = np.array([w for _, _, w in layout.split(theta)])
    r = sums[:, orbit_ids] @ weights - system.target
    if not with_jacobian:
        return r, None
    J = np.empty((len(r), len(theta)))
    for col, (base, pert, s) in enumerate(columns):
        J[:, col] = 2 * s * sums[:, base] if pert is None else s * s * (sums[:, pert] - sums[:, base]) / h
    return r, J


def solve(system, layout, rng, iterations=200):
    """Levenberg-Marquardt from a random start; returns (theta, |residual|)."""
    theta = []
    for kind in layout.orbits:
        theta += random_logits(kind, layout.nparams[kind], rng) + [math.sqrt(1.0 / layout.npoints)]
    theta = np.array(theta)
    r, J = residual_and_jacobian(system, layout, theta, True)
    if r is None:
        return theta, math.inf
    mu = 1e-2
    eye = np.eye(len(theta))
    history = []
    for it in range(iterations):
        norm = np.linalg.norm(r)
        history.append(norm)
        if norm < 1e-15:
            break
        # Most starts fall into a local minimum within a few dozen steps: give up on those early.
        if it >= 20 and norm > 1e-6 and norm > 0.5 * history[it - 10]:
            break
        improved = False
        for _ in range(10):
            A = np.vstack([J, math.sqrt(mu) * eye])
            step = np.linalg.lstsq(A, np.concatenate([-r, np.zeros(len(theta))]), rcond=None)[0]
            rt, _ = residual_and_jacobian(system, layout, theta + step, False)
            if rt is not None and np.linalg.norm(rt) < norm:
                theta = theta + step
                mu = max(mu / 3, 1e-14)
                improved = True
                break
            mu *= 4
        if not improved:
            break
        r, J = residual_and_jacobian(system, layout, theta, True)
        if r is None:
            return theta, math.inf
    return theta, np.linalg.norm(r)


def valid(layout, theta, tol=1e-9):
    pts, wts = layout.unpack(theta)
    if len(pts) != layout.npoints or np.any(wts <= 0) or np.any(pts <= tol):
        return False
    # distinct points (no orbit collapsed onto another)
    d = np.linalg.norm(pts[:, None, :] - pts[None, :, :], axis=2) + np.eye(len(pts))
    return d.min() > 1e-6


def find_rule(dim, p, seconds, rng, log, start_count=None, share_seconds=None):
    """The rule with the fewest points found within the time budget, or None."""
    system = MomentSystem(dim, p)
    ninv = count_invariants(dim, p)
    start = time.time()
    # Start at the Witherden-Vincent count, or where each point's d+1 unknowns could meet dim P_p.
    n = start_count or WV_COUNTS[dim].get(p, math.ceil(math.comb(p + dim, dim) / (dim + 1)))
    product_size = (p // 2 + 1) ** dim
    while n < product_size and time.time() - start < seconds:
        comps = compositions(dim, n, ninv)
        if not comps:
            n += 1
            continue
        deadline = start + seconds
        # Spend this count's share of the time over its compositions, round-robin.
        share = time.time() + (share_seconds or max(seconds / 6, 2.0))
        attempt = 0
        while time.time() < min(share, deadline):
            counts = comps[attempt % len(comps)]
            attempt += 1
            layout = Layout(dim, counts)
            theta, res = solve(system, layout, rng)
            if res < 1e-14 and valid(layout, theta):
                pts, _ = layout.unpack(theta)
                params = layout.split(theta)
                log(f"dim {dim} degree {p}: {len(pts)} points ({counts}), |r| = {res:.1e}, {attempt} tries, "
                    f"{time.time() - start:.1f} s")
                return params, len(pts)
        n += max(1, n // 40)
    log(f"dim {dim} degree {p}: no symmetric rule with fewer than {min(n, product_size)} points "
        f"(the product rule has {product_size}) in {time.time() - start:.0f} s")
    return None


def cpp_rule(dim, p, params, npoints):
    kinds = {k: i for i, (k, _, _) in enumerate(ORBITS[dim])}
    lines = [f"// dim {dim}, degree {p}: {npoints} points, {len(params)} orbits"]
    lines.append(f"constexpr SymmetricOrbit kRule{dim}d{p}[] = {{")
    for kind, par, w in params:
        vals = list(par) + [0.0] * (3 - len(par))
        lines.append(f"    {{{kinds[kind]}, {{{', '.join(repr(float(v)) for v in vals)}}}, {float(w)!r}}},  // {kind}")
    lines.append("};")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dim", type=int, choices=[2, 3], action="append")
    ap.add_argument("--degrees", default=None, help="e.g. 1-20 (default: 1-20 in 2D, 1-10 in 3D)")
    ap.add_argument("--seconds", type=float, default=120.0, help="time budget per degree")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--start", type=int, default=None, help="point count to start from (default: Witherden-Vincent's)")
    ap.add_argument("--share", type=float, default=None, help="seconds spent per point count (default: budget / 6)")
    ap.add_argument("--out", default=None, help="write the C++ data file here")
    ap.add_argument("--keep", action="append", default=[], help="a data file whose rules are kept unless regenerated")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    found = {}
    for path in args.keep:
        for m in re.finditer(r"// dim (\d), degree (\d+):.*?\n};", open(path).read(), re.S):
            found[(int(m.group(1)), int(m.group(2)))] = m.group(0)
    log = lambda s: print(s, file=sys.stderr, flush=True)
    for dim in args.dim or [2, 3]:
        lo, hi = (1, 20) if dim == 2 else (1, 10)
        if args.degrees:
            lo, hi = (int(x) for x in args.degrees.split("-"))
        for p in range(lo, hi + 1):
            result = find_rule(dim, p, args.seconds, rng, log, args.start, args.share)
            if result:
                found[(dim, p)] = cpp_rule(dim, p, *result)
    body = "\n\n".join(found[k] for k in sorted(found))
    table = ",\n".join(f"    {{{d}, {p}, kRule{d}d{p}, std::size(kRule{d}d{p})}}" for d, p in sorted(found))
    text = ("// Generated by scripts/generate_symmetric_rules.py: do not edit.\n"
            "// Orbits of fully symmetric cubature rules (types and expansion in symmetric_rules.cpp);\n"
            "// each weight is that of every point of its orbit, all weights summing to 1.\n\n"
            f"{body}\n\nconstexpr StoredSymmetricRule kSymmetricRules[] = {{\n{table},\n}};\n")
    if args.out:
        open(args.out, "w").write(text)
    else:
        sys.stdout.write(text)
    for d, p in sorted(found):
        n = int(re.search(r": (\d+) points", found[(d, p)]).group(1))
        print(f"dim {d} degree {p:2d}: {n} points (Witherden-Vincent {WV_COUNTS[d].get(p, '-')}, "
              f"Gauss-Jacobi {(p // 2 + 1) ** d})", file=sys.stderr)


if __name__ == "__main__":
    main()
