"""Equivalent linearization of the 2-D Morison drag |u| u about a steady current.

Normal to a slender member the relative velocity is a 2-vector u = U + v: U the current's
normal-plane part (steady), v the wave part (zero mean). The drag per unit length is
f = k |u| u (k = (1/2) rho C_D D), replaced by f ~ f_mean + k D v with

    f_mean = k E[|u| u],      D = E[J(u)],   J(u) = d(|u| u)/du = |u| I + u u^T / |u|.

:mod:`otecdyn.motion.drag_current` does this per component, exact when U and v lie on one line;
here the components are coupled (a current damps every direction of the plane: J has |U| on its
diagonal however small the waves). Used by every drag of the pipes (the horizontal plane) and of
the body Morison members (the plane of their normals), the axial drag apart
(:func:`plane_and_axis`), about the current or about U = 0: the same for any choice of the axes.

Random sea (statistical linearization, Atalik & Utku 1976: for a Gaussian v the coefficient
minimizing E[|f - f_mean - k D v|^2] is the expected Jacobian, Stein's lemma). v ~ N(0, C), C the
2x2 covariance (any rank). With |u|^3 = (3 / (4 sqrt pi)) int_0^inf (e^{-s|u|^2} - 1 + s|u|^2)
s^{-5/2} ds (the Gamma(-3/2) integral) and the Gaussian expectation, per s,

    g(s) = E[e^{-s|u|^2}] = det(I + 2 s C)^{-1/2} exp(-s U^T M U),   M = (I + 2 s C)^{-1},

the gradient and Hessian of E|u|^3 / 3 with respect to U give (derived here)

    E[|u| u] = (1 / (2 sqrt pi)) int_0^inf (I - g M) U s^{-3/2} ds
    E[J]     = (1 / (2 sqrt pi)) int_0^inf (I - g M + 2 s g M U U^T M) s^{-3/2} ds

(C = 0: |U| U and |U| I + U U^T / |U|; U = 0: E[J] = the isotropic form, zero mean). One
integral over s, no kink: with s = tau^2 / q, q = |U|^2 + tr C, and tau = y / (1 - y) the
integrand is smooth on y in [0, 1] (features at tau >~ 1 only; one at tau = T >> 1 carries a
weight ~ 1/T), integrated by Gauss-Legendre. Error: the GAUSS_POINTS rule and the rule of twice
as many are both evaluated; their largest difference relative to k-free scale sqrt(q) is
:func:`gaussian_drag_2d`'s third return (below 1e-10 over the tested range of C and U,
tests/test_current_cross.py).

Regular wave, v(t) = Re(a e^{i w t}), a a complex 2-vector (an ellipse). Harmonic balance: the
mean is the cycle average of |u| u, and D is the real 2x2 matrix with D a = F_1, the first
harmonic (1/pi) int |u| u e^{-i theta} d theta. With the phase of a chosen so that a = A e_1 +
i B e_2 (principal axes, A >= B >= 0), D e_1 = Re F_1 / A, D e_2 = Im F_1 / B. When a is
linearly polarized (B <= LINEAR_RATIO A) only D e_1 is fixed; the rule is

    D = (1 / pi) int_0^{2 pi} J(U + A e_1 cos theta) sin^2 theta d theta,

the limit B -> 0 of the elliptic D (derived by a first-order expansion in B; it is symmetric, and
D e_1 = Re F_1 / A by parts, so along e_1 it is the 1-D describing function; U along e_1 gives
the closed forms of :func:`otecdyn.motion.drag_current.harmonic_drag`, U = 0 gives 8 A / (3 pi)
along and 4 A / (3 pi) across). The theta integrals are split at the minima of |u(theta)|^2 (the
kinks where the flow reverses) and each arc integrated by Gauss-Legendre after the sigmoidal map
theta = alpha + (beta - alpha) t^p / (t^p + (1 - t)^p), which flattens a kink at the ends.

Depends on: numpy.
"""

from __future__ import annotations

import functools

import numpy as np

GAUSS_POINTS = 96
"""Gauss-Legendre points of the s-integral (and twice as many for the error estimate)."""
ARC_POINTS = 64
"""Gauss-Legendre points per arc of the cycle (two arcs)."""
SIGMOID_POWER = 4
"""p of the sigmoidal map of each arc."""
LINEAR_RATIO = 1e-8
"""B / A below which a wave velocity counts as linearly polarized (the elliptic D would lose
digits to the division by B; the linear rule is off by O(B / A))."""


@functools.lru_cache(maxsize=8)
def _legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on (0, 1), computed once per n (a 192-point rule costs
    about as much as the 2-D drag of a 60-node pipe); read-only."""
    y, w = np.polynomial.legendre.leggauss(n)
    y, w = 0.5 * (y + 1.0), 0.5 * w
    y.flags.writeable = w.flags.writeable = False
    return y, w


def _s_rule(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(tau, weight of d tau) for tau = y / (1 - y), y on Gauss-Legendre nodes in (0, 1)."""
    y, w = _legendre(n)
    return y / (1.0 - y), w / (1.0 - y) ** 2, y


def _gaussian(U: np.ndarray, C: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    q = np.einsum("...i,...i->...", U, U) + np.trace(C, axis1=-2, axis2=-1)
    qs = np.where(q > 0, q, 1.0)[..., None]
    tau, w, _ = _s_rule(n)
    s = tau**2 / qs                                                     # [..., n]
    A = np.eye(2) + 2.0 * s[..., None, None] * C[..., None, :, :]       # [..., n, 2, 2]
    det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
    M = np.stack([np.stack([A[..., 1, 1], -A[..., 0, 1]], -1), np.stack([-A[..., 1, 0], A[..., 0, 0]], -1)], -2)
    M = M / det[..., None, None]
    MU = np.einsum("...nij,...j->...ni", M, U)
    g = np.exp(-s * np.einsum("...i,...ni->...n", U, MU)) / np.sqrt(det)
    base = np.eye(2) - g[..., None, None] * M                          # I - g M
    # s^{-3/2} ds = q^{1/2} 2 tau^{-2} d tau
    wt = (2.0 * np.sqrt(qs) * w / tau**2) / (2.0 * np.sqrt(np.pi))
    mean = np.einsum("...n,...nij,...j->...i", wt, base, U)
    jac = np.einsum("...n,...nij->...ij", wt, base + 2.0 * (s * g)[..., None, None] * MU[..., :, None] * MU[..., None, :])
    zero = (q <= 0)
    return np.where(zero[..., None, None], 0.0, jac), np.where(zero[..., None], 0.0, mean)


def gaussian_drag_2d(mean, covariance, estimate: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """(D, m, err): E[J(u)] [m/s] (..., 2, 2), E[|u| u] [m^2/s^2] (..., 2) and the quadrature's
    error estimate [m/s] (...,) for u = U + v, U = `mean` (..., 2) [m/s], v ~ N(0, C), C =
    `covariance` (..., 2, 2) [m^2/s^2], symmetric positive semi-definite (module docstring).
    `estimate` False: the 2 GAUSS_POINTS rule alone, err None (the linearization's passes).

    Multiply D and m by k = (1/2) rho C_D D [kg/m^2] (or times the tributary length) to get the
    linear damping and the mean drag.
    """
    U = np.asarray(mean, float)
    C = np.asarray(covariance, float)
    U, C = np.broadcast_arrays(U[..., None, :], C)
    U = U[..., 0, :]
    d2, m2 = _gaussian(U, C, 2 * GAUSS_POINTS)
    if not estimate:
        return d2, m2, None
    d1, m1 = _gaussian(U, C, GAUSS_POINTS)
    err = np.maximum(np.abs(d2 - d1).max(axis=(-2, -1)),
                     np.abs(m2 - m1).max(axis=-1) / np.maximum(np.sqrt(np.einsum("...i,...i->...", U, U)
                                                                         + np.trace(C, axis1=-2, axis2=-1)), 1e-300))
    return d2, m2, err


def _principal(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """a e^{i phi} = A e_1 + i B e_2 with e_1 . e_2 = 0, A >= B >= 0: (A, B, e_1, e_2)."""
    # |Re(a e^{i phi})|^2 is largest at 2 phi = -arg(a . a) (a . a without conjugation)
    phi = -0.5 * np.angle(np.einsum("...i,...i->...", a, a))
    b = a * np.exp(1j * phi)[..., None]
    A = np.linalg.norm(b.real, axis=-1)
    e1 = np.where(A[..., None] > 0, b.real / np.where(A > 0, A, 1.0)[..., None], np.array([1.0, 0.0]))
    e2 = np.stack([-e1[..., 1], e1[..., 0]], -1)
    B = np.einsum("...i,...i->...", b.imag, e2)
    e2 = np.where(B[..., None] < 0, -e2, e2)
    return A, np.abs(B), e1, e2


def _cycle_nodes(U: np.ndarray, A: np.ndarray, B: np.ndarray, e1: np.ndarray, e2: np.ndarray):
    """theta nodes [..., 2 ARC_POINTS] and weights (of d theta / (2 pi)) for u = U + A e1 cos theta
    - B e2 sin theta, the cycle split at the two minima of |u|^2."""
    ua, ub = np.einsum("...i,...i->...", U, e1), np.einsum("...i,...i->...", U, e2)
    # |u|^2 = const + 2 A ua cos - 2 B ub sin + (A^2 - B^2) cos^2: its derivative's zeros
    coarse = np.linspace(0.0, 2 * np.pi, 64, endpoint=False)

    def dp(t):
        c, s = np.cos(t), np.sin(t)
        return (-2 * A[..., None] * ua[..., None] * s - 2 * B[..., None] * ub[..., None] * c
                - 2 * (A**2 - B**2)[..., None] * c * s)

    def p(t):
        c, s = np.cos(t), np.sin(t)
        return (2 * A[..., None] * ua[..., None] * c - 2 * B[..., None] * ub[..., None] * s
                + (A**2 - B**2)[..., None] * c**2)

    vals = p(coarse)
    # the two lowest local minima on the coarse grid (a single one counts twice), refined by bisection
    left, right = np.roll(vals, 1, -1), np.roll(vals, -1, -1)
    score = np.where((vals <= left) & (vals <= right), vals, np.inf)
    order = np.argsort(score, axis=-1)[..., :2]
    lone = np.take_along_axis(score, order[..., 1:2], -1) == np.inf
    order[..., 1:2] = np.where(lone, order[..., 0:1], order[..., 1:2])
    h = coarse[1]
    lo, hi = coarse[order] - h, coarse[order] + h
    flo = dp(lo)
    for _ in range(50):  # dp rises through each minimum: bisection to ~h 2^-50
        mid = 0.5 * (lo + hi)
        fm = dp(mid)
        go = (fm < 0) == (flo < 0)
        lo, flo = np.where(go, mid, lo), np.where(go, fm, flo)
        hi = np.where(go, hi, mid)
    m = np.mod(0.5 * (lo + hi), 2 * np.pi)
    # one minimum: split the cycle opposite it too (no kink there; it halves the arcs)
    m[..., 1] = np.where(lone[..., 0], np.mod(m[..., 0] + np.pi, 2 * np.pi), m[..., 1])
    m = np.sort(m, axis=-1)
    arcs = np.stack([m[..., 0], m[..., 1], m[..., 1], m[..., 0] + 2 * np.pi], -1).reshape(m.shape[:-1] + (2, 2))
    t, w = _legendre(ARC_POINTS)
    pw = SIGMOID_POWER
    den = t**pw + (1 - t) ** pw
    sig = t**pw / den
    dsig = pw * (t ** (pw - 1) * (1 - t) ** pw + t**pw * (1 - t) ** (pw - 1)) / den**2
    length = arcs[..., 1] - arcs[..., 0]                              # [..., 2]
    theta = arcs[..., 0:1] + length[..., None] * sig                  # [..., 2, n]
    weight = length[..., None] * w * dsig / (2 * np.pi)
    return theta.reshape(theta.shape[:-2] + (-1,)), weight.reshape(weight.shape[:-2] + (-1,))


def harmonic_drag_2d(mean, amplitude) -> tuple[np.ndarray, np.ndarray]:
    """(D, m): the real 2x2 linear coefficient [m/s] (..., 2, 2) with D a = first harmonic of
    |u| u, and its cycle mean [m^2/s^2] (..., 2), for u = U + Re(a e^{i theta}), U = `mean`
    (..., 2) [m/s], a = `amplitude` (..., 2) complex [m/s] (module docstring; a linearly
    polarized a takes the sin^2-weighted Jacobian)."""
    U = np.asarray(mean, float)
    a = np.asarray(amplitude, complex)
    if not np.any(U):  # about zero flow: the arcs and D's axes are known (no search, no 2x2 per node)
        return _harmonic_still(a)
    U, a = np.broadcast_arrays(U, a)
    U = U.real.astype(float)
    A, B, e1, e2 = _principal(a)
    linear = B <= LINEAR_RATIO * A
    Bq = np.where(linear, 0.0, B)
    theta, w = _cycle_nodes(U, A, Bq, e1, e2)
    c, s = np.cos(theta), np.sin(theta)
    u = U[..., None, :] + A[..., None, None] * c[..., None] * e1[..., None, :] - (Bq[..., None, None] * s[..., None]
                                                                                 * e2[..., None, :])
    r = np.linalg.norm(u, axis=-1)
    f = r[..., None] * u                                             # |u| u at the nodes
    m = np.einsum("...n,...ni->...i", w, f)
    # first harmonic: F_1 = 2 <f e^{-i theta}> = 2 <f cos> - 2i <f sin>
    re_f1 = 2 * np.einsum("...n,...ni->...i", w * c, f)
    im_f1 = -2 * np.einsum("...n,...ni->...i", w * s, f)
    with np.errstate(divide="ignore", invalid="ignore"):
        rs = np.where(r > 0, 1.0 / r, 0.0)
    jac = r[..., None, None] * np.eye(2) + u[..., :, None] * u[..., None, :] * rs[..., None, None]
    d_lin = 2 * np.einsum("...n,...nij->...ij", w * s**2, jac)
    safe_a = np.where(A > 0, A, 1.0)[..., None, None]
    safe_b = np.where(Bq > 0, Bq, 1.0)[..., None, None]
    d_ell = (re_f1[..., :, None] * e1[..., None, :] / safe_a + im_f1[..., :, None] * e2[..., None, :] / safe_b)
    d = np.where(linear[..., None, None], d_lin, d_ell)
    # no wave at all: the steady Jacobian
    still = A <= 0
    Un = np.linalg.norm(U, axis=-1)
    rs0 = np.where(Un > 0, 1.0 / np.where(Un > 0, Un, 1.0), 0.0)
    j0 = Un[..., None, None] * np.eye(2) + U[..., :, None] * U[..., None, :] * rs0[..., None, None]
    return np.where(still[..., None, None], j0, d), np.where(still[..., None], Un[..., None] * U, m)


def _harmonic_still(amplitude: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`harmonic_drag_2d` for U = 0. On u = A e_1 cos theta - B e_2 sin theta, |u| =
    r = A sqrt(1 - m sin^2 theta), m = 1 - B^2 / A^2, is even about both axes, so D is diagonal in
    (e_1, e_2) and the mean is zero; with D e_1 = Re F_1 / A, D e_2 = Im F_1 / B,

        D_11 = (1/pi) int_0^{2 pi} r cos^2 = (4 A / pi) (E - J),   D_22 = (1/pi) int r sin^2 = (4 A / pi) J,
        J = int_0^{pi/2} sin^2 sqrt(1 - m sin^2) = ((1 - m) K(m) + (2 m - 1) E(m)) / (3 m)

    (derived here from int sin^2 / Delta = (K - E) / m and int sin^4 / Delta = ((2 + m) K -
    2 (1 + m) E) / (3 m^2), K, E the complete elliptic integrals of parameter m). For m <=
    SERIES_M, where that form cancels, the binomial series of sqrt(1 - m sin^2) term by term.
    A circular orbit (m = 0): D = A I (|u| u = A u is linear); a straight one (m = 1, and B <=
    LINEAR_RATIO A): D = (4 A / (3 pi)) (I + e_1 e_1^T), 8 A / (3 pi) along (Paulling eq. 4)."""
    from scipy.special import ellipe, ellipk

    a = np.asarray(amplitude, complex)
    A, B, e1, e2 = _principal(a)
    linear = B <= LINEAR_RATIO * A
    safe_a = np.where(A > 0, A, 1.0)
    m = np.where(linear | (A <= 0), 0.5, 1.0 - (B / safe_a) ** 2)      # 0.5: a stand-in where unused
    big = m > SERIES_M
    mb = np.where(big, m, 0.5)
    e_big = ellipe(mb)
    j_big = ((1.0 - mb) * ellipk(mb) + (2.0 * mb - 1.0) * e_big) / (3.0 * mb)
    ms = np.where(big, 0.0, m)
    e_small, j_small = np.zeros_like(ms), np.zeros_like(ms)
    coef, term = 1.0, np.ones_like(ms)
    wallis = [np.pi / 2]                                                # int_0^{pi/2} sin^{2n}
    for k in range(SERIES_TERMS):
        wallis.append(wallis[-1] * (2 * k + 1) / (2 * k + 2))
        e_small += coef * term * wallis[k]
        j_small += coef * term * wallis[k + 1]
        coef *= (k - 0.5) / (k + 1)                                     # binomial (1/2 choose k+1) (-1)^(k+1)
        term = term * ms
    e_m = np.where(big, e_big, e_small)
    j_m = np.where(big, j_big, j_small)
    d11 = np.where(linear, 8 * A / (3 * np.pi), 4 * A / np.pi * (e_m - j_m))
    d22 = np.where(linear, 4 * A / (3 * np.pi), 4 * A / np.pi * j_m)
    d = d11[..., None, None] * e1[..., :, None] * e1[..., None, :] + d22[..., None, None] * e2[..., :, None] * e2[..., None, :]
    d = np.where((A <= 0)[..., None, None], 0.0, d)
    return d, np.zeros(d.shape[:-1])


SERIES_M = 0.05
"""m below which :func:`_harmonic_still` sums the binomial series (the elliptic form loses
eps / m to cancellation there)."""
SERIES_TERMS = 14
"""Terms of that series: the next is below m^14 / 14 < 1e-19 at m = SERIES_M."""


def covariance(transfer: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """C = sum over frequencies and headings of weights Re(V V^H) [m^2/s^2], shape [1, 1, ..., 2, 2],
    of a random velocity with transfer functions V = `transfer` [nw, nbeta, ..., 2] and the
    sea's `weights` [nw, nbeta] [m^2] (its diagonal is the variance of
    :meth:`otecdyn.motion.components.IrregularSea.level`, squared)."""
    w = np.asarray(weights, float)
    w = w.reshape(w.shape + (1,) * (transfer.ndim - 2))
    c = np.einsum("wb...i,wb...j->...ij", w * transfer, np.conj(transfer)).real
    return 0.5 * (c + np.swapaxes(c, -1, -2))[None, None]


def _steady(current, transfer: np.ndarray) -> np.ndarray:
    """The steady flow [..., k] [m/s] of a drag: `current`, or zero (None: no current) of the nodes of
    `transfer` [nw, nbeta, ..., k]."""
    return np.zeros(transfer.shape[2:]) if current is None else np.asarray(current, float)


def sea_drag(transfer: np.ndarray, sea, current: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """(D, m) of :func:`gaussian_drag_2d` (random `sea`: shapes [1, 1, ..., 2, 2] and [1, 1, ..., 2])
    or :func:`harmonic_drag_2d` (regular: per frequency and heading, [nw, nbeta, ...]) for the
    wave relative velocity `transfer` [nw, nbeta, ..., 2] per unit amplitude about the steady
    `current` [..., 2] [m/s] (None: about zero flow)."""
    U = _steady(current, transfer)
    if sea.kind == "random":
        d, m, _ = gaussian_drag_2d(U, covariance(transfer, sea.weights), estimate=False)
        return d, m
    amp = np.asarray(sea.amplitude, float)
    amp = amp.reshape(amp.shape + (1,) * (transfer.ndim - amp.ndim)) if amp.ndim else amp
    return harmonic_drag_2d(U, amp * transfer)


def plane_and_axis(transfer: np.ndarray, sea, current: np.ndarray | None, quadratic: np.ndarray,
                   plane: tuple[int, int], axis: int) -> tuple[np.ndarray, np.ndarray]:
    """(C_L, f_mean): the 3x3 linear drag [N s/m] (.., n, 3, 3) and the mean drag [N] (.., n, 3)
    of a drag with a 2-D part k_n |u_n| u_n in the components `plane` (normal to a member) and a
    1-D part k_t u_t |u_t| along `axis` (:func:`otecdyn.motion.drag_current.drag_about_current`).

    `transfer` [nw, nbeta, n, 3] the wave relative velocity per unit amplitude, `current` [n, 3]
    [m/s] (None: zero flow) and `quadratic` [n, 3] [kg/m] (k per component; the two `plane`
    entries equal), in the same axes.
    """
    from otecdyn.motion.drag_current import drag_about_current

    p = list(plane)
    q = np.asarray(quadratic, float)
    U = _steady(current, transfer)
    d2, m2 = sea_drag(transfer[..., p], sea, U[..., p])
    c1, m1 = drag_about_current(sea.level(transfer[..., axis]), U[..., axis], sea.kind)
    lead = np.broadcast_shapes(d2.shape[:-2], np.shape(c1))
    c = np.zeros(lead + (3, 3))
    m = np.zeros(lead + (3,))
    for i in range(2):
        m[..., p[i]] = q[..., p[0]] * m2[..., i]
        for j in range(2):
            c[..., p[i], p[j]] = q[..., p[0]] * d2[..., i, j]
    c[..., axis, axis] = q[..., axis] * c1
    m[..., axis] = q[..., axis] * m1
    return c, m


def steady_plane_and_axis(current: np.ndarray, quadratic: np.ndarray, plane: tuple[int, int],
                          axis: int) -> np.ndarray:
    """The current's drag alone [N] (.., n, 3): k_n |U_n| U_n in `plane`, k_t U_t |U_t| along `axis`."""
    U = np.asarray(current, float)
    q = np.asarray(quadratic, float)
    f = q * U * np.abs(U)
    p = list(plane)
    f[..., p] = q[..., p] * U[..., p] * np.linalg.norm(U[..., p], axis=-1, keepdims=True)
    f[..., axis] = q[..., axis] * U[..., axis] * np.abs(U[..., axis])
    return f
