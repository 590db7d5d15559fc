#!/usr/bin/python3
"""Boltzmann's shear viscosity and heat conductivity of elastic hard disks, Sonine order by order.

usage: /usr/bin/python3 tools/sonine_disks.py [--orders N] [--json FILE]

The first Sonine approximation of the Chapman-Enskog solution gives the eta0 and kappa0 that
physics.md, the paper and hydro use,
    eta0 = (1/(2 sigma)) sqrt(m T / pi),   kappa0 = (2/sigma) sqrt(T / (pi m)),
and the dense Enskog coefficients (Gass 1971, physics::enskog_disk_transport) are multiples
of them. Higher Sonine orders raise both (the variational principle: each order can only add).
This script computes eta_n / eta0 and kappa_n / kappa0 for n = 1 .. N Sonine polynomials, so
that the md's measured coefficients (docs/md.md) can be compared with the converged
Boltzmann-Enskog values rather than with the first approximation.

Method (Chapman & Cowling, The Mathematical Theory of Non-uniform Gases, ch. 7 and 9, in two
dimensions). With f = f0 (1 + phi) and the linearised collision operator, the shear solution
is phi = -(du_x/dy) sum_p a_p psi_p with psi_p = v^(2p) v_x v_y, the heat solution
phi = -(dT/dx / T) sum_p a_p chi_p with chi_p = S_1^(p)(m v^2 / 2T) v_x (p >= 1: the Sonine
polynomials orthogonal to the momentum v_x). Projecting the Chapman-Enskog equation on the
basis gives (1/4) A a = (source), with the bracket integrals
    A_pq = int int int f0(v1) f0(v2) g [Delta psi_p] [Delta psi_q] db dv1 dv2,
    Delta psi = psi(v1') + psi(v2') - psi(v1) - psi(v2),
over the impact parameter b in (-sigma, sigma) of disks of diameter sigma, and
    eta = (4 m^2 / T) s^T A^-1 s,   s_p = int f0 v_x v_y psi_p dv,
    kappa = 4 s^T A^-1 s,           s_p = int f0 (m v^2 / 2T - 2) v_x chi_p dv.
The integrals are done by quadrature that is exact for these polynomial integrands, up to the
smooth dependence on the impact angle (Gauss-Legendre, converged to round-off): the centre-of-
mass velocity by Gauss-Hermite, the relative speed by generalised Gauss-Laguerre (the weight
holds the g of the collision rate and of the polar Jacobian), its direction by the trapezoidal
rule. The order-1 values reproduce eta0 and kappa0 to round-off, which checks the kernel and
every constant; the test suite asserts that (tests/cli/test_sonine_disks.sh). `--monte-carlo`
estimates order 2 a second way, for disks and for hard spheres, where Chapman & Cowling's
1 + 3/202 (eta) and 1 + 1/44 (kappa) check the method itself.

It needs numpy and scipy (tools/setup.sh installs both).
"""
import argparse
import json
import math
import sys

import numpy as np
from scipy.special import eval_genlaguerre, roots_genlaguerre, roots_hermite, roots_legendre

# Units: m = 1, sigma = 1, T = 1/2, so that the thermal speed sqrt(2T/m) is 1 and
# f0 = (n/pi) exp(-v^2) with n = 1.
T = 0.5


def quadrature(order):
    """Nodes and weights of the pair-collision integral int dG dg db f0 f0 g (...)."""
    deg = 4 * order + 4  # highest polynomial degree in the velocities of Delta psi_p Delta psi_q
    hx, hw = roots_hermite(deg // 2 + 2)  # weight exp(-x^2)
    # v1 = G + g/2, v2 = G - g/2: f0(v1) f0(v2) = exp(-2 G^2 - g^2/2) / pi^2.
    Gc, Gw = hx / math.sqrt(2.0), hw / math.sqrt(2.0)  # weight exp(-2 G^2) per component
    # int_0^inf r dr (r) exp(-r^2/2) P(r^2): u = r^2/2 gives sqrt(2) u^(1/2) exp(-u) du.
    u, uw = roots_genlaguerre(deg // 2 + 2, 0.5)
    r, rw = np.sqrt(2.0 * u), math.sqrt(2.0) * uw
    m_theta = deg + 3
    theta = 2.0 * math.pi * np.arange(m_theta) / m_theta
    tw = np.full(m_theta, 2.0 * math.pi / m_theta)
    # Impact angle psi: b = sin(psi), db = cos(psi) dpsi; the line of centres at contact is
    # n = cos(psi) g_hat + sin(psi) g_perp.
    x, xw = roots_legendre(64)
    psi, pw = 0.5 * math.pi * x, 0.5 * math.pi * xw * np.cos(0.5 * math.pi * x)
    grids = np.meshgrid(Gc, Gc, r, theta, psi, indexing="ij")
    w = np.einsum("a,b,c,d,e->abcde", Gw, Gw, rw, tw, pw) / math.pi**2
    Gx, Gy, rr, th, ps = (a.ravel() for a in grids)
    w = w.ravel()
    gx, gy = rr * np.cos(th), rr * np.sin(th)
    nx = np.cos(ps) * np.cos(th) - np.sin(ps) * np.sin(th)
    ny = np.cos(ps) * np.sin(th) + np.sin(ps) * np.cos(th)
    gn = gx * nx + gy * ny
    v1 = (Gx + gx / 2, Gy + gy / 2)
    v2 = (Gx - gx / 2, Gy - gy / 2)
    v1p = (v1[0] - gn * nx, v1[1] - gn * ny)
    v2p = (v2[0] + gn * nx, v2[1] + gn * ny)
    return w, (v1, v2, v1p, v2p)


def single_average(points, dim=2):
    """Weights W and nodes V (one row per node) of int f0(v) (...) d^dim v, f0 = exp(-v^2) /
    pi^(dim/2): Gauss-Hermite with `points` per component, exact for polynomials of degree
    below 2 points in each."""
    x, w = roots_hermite(points)
    V = np.stack([c.ravel() for c in np.meshgrid(*([x] * dim), indexing="ij")], axis=1)
    W = np.prod(np.stack([c.ravel() for c in np.meshgrid(*([w] * dim), indexing="ij")]), axis=0)
    return W / math.pi ** (dim / 2.0), V


def coefficient(basis, source, order):
    """s^T A^-1 s for the first `order` basis functions."""
    w, (v1, v2, v1p, v2p) = quadrature(order)
    delta = [basis(p, *v1p) + basis(p, *v2p) - basis(p, *v1) - basis(p, *v2) for p in range(order)]
    A = np.array([[np.sum(w * dp * dq) for dq in delta] for dp in delta])
    sw, V = single_average(2 * order + 6)
    vx, vy = V[:, 0], V[:, 1]
    s = np.array([np.sum(sw * source(vx, vy) * basis(p, vx, vy)) for p in range(order)])
    return float(s @ np.linalg.solve(A, s))


def shear_basis(p, vx, vy):
    return (vx * vx + vy * vy) ** p * vx * vy


def heat_basis(p, vx, vy):
    # S_1^(p+1)(v^2) v_x: p + 1 >= 1, orthogonal to the momentum v_x under f0.
    return eval_genlaguerre(p + 1, 1.0, vx * vx + vy * vy) * vx


def viscosity(order):
    return 4.0 / T * coefficient(shear_basis, lambda vx, vy: vx * vy, order)


def conductivity(order):
    return 4.0 * coefficient(heat_basis, lambda vx, vy: (vx * vx + vy * vy - 2.0) * vx, order)


def monte_carlo_order2(dim, samples, seed=1):
    """eta_2/eta_1 and kappa_2/kappa_1 of hard disks (dim = 2) or spheres (dim = 3), by a Monte
    Carlo estimate of the same brackets: an independent check of the quadrature and of the
    method. Pairs from f0 = exp(-v^2), the line of centres n uniform on the unit sphere, each
    pair weighted by its collision rate |g . n|; the overall constants cancel in the ratio
    s^T A^-1 s A_00 / s_0^2. For spheres Chapman & Cowling (ch. 10) give 1 + 3/202 and
    1 + 1/44."""
    rng = np.random.default_rng(seed)
    a = dim / 2.0  # the heat basis S_(d/2)^(p)(v^2) v_x
    shear = [lambda v, p=p: np.sum(v * v, axis=1) ** p * v[:, 0] * v[:, 1] for p in (0, 1)]
    heat = [lambda v, p=p: eval_genlaguerre(p, a, np.sum(v * v, axis=1)) * v[:, 0] for p in (1, 2)]
    A = {"eta": np.zeros((2, 2)), "kappa": np.zeros((2, 2))}
    chunk = 1_000_000
    for _ in range(max(1, samples // chunk)):
        v1, v2 = (rng.normal(0.0, math.sqrt(0.5), (chunk, dim)) for _ in range(2))
        nh = rng.normal(size=(chunk, dim))
        nh /= np.linalg.norm(nh, axis=1)[:, None]
        gn = np.sum((v1 - v2) * nh, axis=1)
        v1p, v2p = v1 - gn[:, None] * nh, v2 + gn[:, None] * nh
        for name, basis in (("eta", shear), ("kappa", heat)):
            d = [f(v1p) + f(v2p) - f(v1) - f(v2) for f in basis]
            A[name] += [[np.mean(np.abs(gn) * x * y) for y in d] for x in d]
    W, V = single_average(12, dim)
    v2s = np.sum(V * V, axis=1)
    src = {"eta": [np.sum(W * (V[:, 0] * V[:, 1]) * f(V)) for f in shear],
           "kappa": [np.sum(W * (v2s - (dim + 2) / 2.0) * V[:, 0] * f(V)) for f in heat]}
    out = {}
    for name in A:
        s = np.array(src[name])
        out[name] = float(s @ np.linalg.solve(A[name], s) * A[name][0, 0] / s[0] ** 2)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--orders", type=int, default=6, help="Sonine orders 1..N (default 6)")
    ap.add_argument("--json", help="also write the table to this file")
    ap.add_argument("--monte-carlo", type=float, metavar="SAMPLES",
                    help="instead: order 2 by Monte Carlo with SAMPLES pairs (at least 1e6), in 2D "
                    "and for hard spheres in 3D against Chapman & Cowling's 1 + 3/202, 1 + 1/44")
    a = ap.parse_args()
    if a.monte_carlo is not None:
        rows = {}
        for dim, known in ((2, None), (3, {"eta": 1 + 3 / 202, "kappa": 1 + 1 / 44})):
            r = monte_carlo_order2(dim, int(a.monte_carlo))
            rows[dim] = r
            ref = "" if known is None else (f"  (Chapman & Cowling: {known['eta']:.6f}, "
                                            f"{known['kappa']:.6f})")
            print(f"d = {dim}: eta_2/eta_1 = {r['eta']:.6f}, kappa_2/kappa_1 = {r['kappa']:.6f}{ref}")
        if a.json:
            with open(a.json, "w") as f:
                json.dump(rows, f, indent=1)
        return
    if not 1 <= a.orders <= 10:
        sys.exit("sonine_disks: --orders must be 1..10")
    eta0 = 0.5 * math.sqrt(T / math.pi)  # m = sigma = 1
    kappa0 = 2.0 * math.sqrt(T / math.pi)
    rows = []
    print("order  eta_n/eta0  kappa_n/kappa0  (elastic hard disks, Boltzmann; eta0, kappa0: order 1)")
    for n in range(1, a.orders + 1):
        e, k = viscosity(n) / eta0, conductivity(n) / kappa0
        rows.append({"order": n, "eta_over_eta0": e, "kappa_over_kappa0": k})
        print(f"{n:5d}  {e:10.6f}  {k:14.6f}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
