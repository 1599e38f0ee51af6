"""Wave spectra S(omega) [m^2 s/rad], one-sided, as functions of circular frequency omega [rad/s].

Every parametric spectrum here is normalized so that its zeroth moment is m0 = Hs^2 / 16.
A spectrum in Hz converts as S(omega) = S(f) / (2 pi).

Spectra
-------
bretschneider
    Paulling (1979, OTC 3543) eq. 33, rebuilt from the OCR: with f0 = 1/T the peak frequency [Hz],
    S(f) = (5/16) Hs^2 f0^-1 (f0/f)^5 exp[-(5/4) (f0/f)^4]. Integral Hs^2/16 and peak at f0
    follow in closed form (substitute u = (5/4)(f0/f)^4).
pierson_moskowitz
    Pierson & Moskowitz (1964) S = alpha g^2 omega^-5 exp[-(5/4)(omega_p/omega)^4], alpha = 8.1e-3
    (Phillips constant, as in the OpenFOAM and ndspec documentation of the spectrum): the one-parameter
    fully-developed sea; with both Hs and Tp it is the Bretschneider form.
jonswap
    Hasselmann et al. (1973): Bretschneider(Hs, Tp) * gamma^r, r = exp[-(omega-omega_p)^2 /
    (2 sigma^2 omega_p^2)], sigma = sigma_a (omega <= omega_p) or sigma_b, renormalized exactly (by
    quadrature of the shape, not by an empirical factor) to m0 = Hs^2/16.
ittc
    ITTC/ISSC two-parameter spectrum S = A omega^-5 exp(-B omega^-4) given Hs and the mean period
    T1 = 2 pi m0/m1 or the zero-crossing period Tz = 2 pi sqrt(m0/m2). Moments of this family are
    m_n = (A/4) B^((n-4)/4) Gamma(1 - n/4), so B = (2 pi / (Gamma(3/4) T1))^4 (= 691/T1^4) or
    B = 16 pi^3 / Tz^4 (= 496/Tz^4), and A = B Hs^2 / 4 (= 173 Hs^2/T1^4 or 124 Hs^2/Tz^4).
ochi_hubble
    Ochi & Hubble (1976) six-parameter spectrum, the sum over j = 1, 2 (swell, wind sea) of
    (1/4) [(4 lambda_j + 1)/4 omega_mj^4]^lambda_j / Gamma(lambda_j) Hs_j^2 omega^-(4 lambda_j + 1)
    exp[-(4 lambda_j + 1)/4 (omega_mj/omega)^4]; each part integrates to Hs_j^2/16 and peaks at
    omega_mj; lambda_j = 1 is Bretschneider. Same form as ndspec (docs.rs, src/waves/ochi.rs).
tabulated
    Linear interpolation of a table, zero outside it.

Depends on: numpy, scipy.special, scipy.integrate.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy import special

from otecdyn.waves.dispersion import G_STANDARD

PHILLIPS_ALPHA = 8.1e-3
"""Phillips constant of the Pierson-Moskowitz spectrum [-]."""

TWO_PI = 2.0 * np.pi


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not (value > 0 and np.isfinite(value)):
        raise ValueError(f"{name} must be > 0, got {value}")
    return value


def _omega(omega) -> np.ndarray:
    return np.asarray(omega, dtype=float)


def _shape_b(x: np.ndarray) -> np.ndarray:
    """Bretschneider shape in x = omega/omega_p: 5 x^-5 exp(-(5/4) x^-4), unit integral over x."""
    out = np.zeros_like(x)
    pos = x > 0
    xp = x[pos]
    with np.errstate(over="ignore", under="ignore"):
        out[pos] = 5.0 * xp**-5 * np.exp(-1.25 * xp**-4)
    return out


def bretschneider(omega, hs: float, tp: float) -> np.ndarray:
    """Bretschneider spectrum of Paulling (1979) eq. 33 [m^2 s/rad].

    S(f) = (5/16) Hs^2 / f0 (f0/f)^5 exp[-(5/4)(f0/f)^4], f0 = 1/Tp [Hz]; returned as
    S(omega) = S(f)/(2 pi) = (5/16) Hs^2 omega_p^4 omega^-5 exp[-(5/4)(omega_p/omega)^4].

    Parameters
    ----------
    omega
        Circular frequency [rad/s]; S = 0 at omega <= 0.
    hs
        Significant wave height Hs = 4 sqrt(m0) [m].
    tp
        Peak period T = 1/f0 [s].
    """
    hs = _positive("hs", hs)
    wp = TWO_PI / _positive("tp", tp)
    return hs**2 / 16.0 / wp * _shape_b(_omega(omega) / wp)


def bretschneider_hz(f, hs: float, tp: float) -> np.ndarray:
    """Paulling eq. 33 in Hz: S(f) [m^2/Hz], f [Hz], f0 = 1/tp."""
    hs = _positive("hs", hs)
    f0 = 1.0 / _positive("tp", tp)
    return hs**2 / 16.0 / f0 * _shape_b(np.asarray(f, dtype=float) / f0)


def pierson_moskowitz(omega, hs: float, tp: float | None = None, g: float = G_STANDARD) -> np.ndarray:
    """Pierson-Moskowitz spectrum [m^2 s/rad].

    With `tp` given this is the two-parameter (Bretschneider) form. Without, the fully developed sea
    of Pierson & Moskowitz (1964): S = alpha g^2 omega^-5 exp[-(5/4)(omega_p/omega)^4] with the
    Phillips constant alpha = 8.1e-3 and omega_p fixed by m0 = alpha g^2 / (5 omega_p^4) = Hs^2/16.
    """
    if tp is None:
        tp = pierson_moskowitz_peak_period(hs, g)
    return bretschneider(omega, hs, tp)


def pierson_moskowitz_peak_period(hs: float, g: float = G_STANDARD) -> float:
    """Peak period [s] of the fully developed Pierson-Moskowitz sea of height hs [m]:
    omega_p = (16 alpha g^2 / (5 Hs^2))^(1/4)."""
    hs = _positive("hs", hs)
    wp = (16.0 * PHILLIPS_ALPHA * g**2 / (5.0 * hs**2)) ** 0.25
    return TWO_PI / wp


@lru_cache(maxsize=64)
def _jonswap_norm(gamma: float, sigma_a: float, sigma_b: float) -> float:
    """Integral over x = omega/omega_p of the Bretschneider shape times gamma^r (x)."""

    def f(x: float) -> float:
        xa = np.array([x])
        return float((_shape_b(xa) * _peak_factor(xa, gamma, sigma_a, sigma_b))[0])

    from scipy import integrate  # on first use: scipy.integrate imports scipy.optimize (~0.2 s)

    # the shape decays like x^-5: split at the peak region for accuracy
    parts = [integrate.quad(f, a, b, limit=200, epsabs=0, epsrel=1e-12)[0] for a, b in ((0, 1), (1, 3), (3, np.inf))]
    return float(sum(parts))


def _peak_factor(x, gamma, sigma_a, sigma_b):
    sigma = np.where(x <= 1.0, sigma_a, sigma_b)
    return gamma ** np.exp(-((x - 1.0) ** 2) / (2.0 * sigma**2))


def jonswap(omega, hs: float, tp: float, gamma: float = 3.3, sigma_a: float = 0.07, sigma_b: float = 0.09) -> np.ndarray:
    """JONSWAP spectrum [m^2 s/rad], exactly normalized to m0 = Hs^2/16.

    S = Hs^2/16 / (N omega_p) B(x) gamma^r(x), x = omega/omega_p, B the unit Bretschneider shape,
    r = exp[-(x-1)^2/(2 sigma^2)], sigma = sigma_a for x <= 1 else sigma_b, N = int B gamma^r dx.
    gamma = 1 gives the Pierson-Moskowitz/Bretschneider spectrum with the same Hs and Tp.

    Parameters
    ----------
    gamma
        Peak enhancement factor, >= 1.
    sigma_a, sigma_b
        Peak widths below and above the peak, > 0.
    """
    hs = _positive("hs", hs)
    wp = TWO_PI / _positive("tp", tp)
    if not (gamma >= 1.0):
        raise ValueError(f"gamma must be >= 1, got {gamma}")
    sigma_a, sigma_b = _positive("sigma_a", sigma_a), _positive("sigma_b", sigma_b)
    x = _omega(omega) / wp
    norm = _jonswap_norm(float(gamma), sigma_a, sigma_b)
    return hs**2 / 16.0 / wp / norm * _shape_b(x) * _peak_factor(x, gamma, sigma_a, sigma_b)


def ittc_coefficients(hs: float, t1: float | None = None, tz: float | None = None) -> tuple[float, float]:
    """(A, B) of the ITTC two-parameter spectrum A omega^-5 exp(-B omega^-4) from Hs and T1 or Tz.

    B = (2 pi / (Gamma(3/4) T1))^4 or 16 pi^3 / Tz^4, A = B Hs^2/4 (module docstring).
    """
    hs = _positive("hs", hs)
    if (t1 is None) == (tz is None):
        raise ValueError("give exactly one of t1 (mean period) and tz (zero-crossing period)")
    if t1 is not None:
        b = (TWO_PI / (special.gamma(0.75) * _positive("t1", t1))) ** 4
    else:
        b = 16.0 * np.pi**3 / _positive("tz", tz) ** 4
    return b * hs**2 / 4.0, b


def ittc(omega, hs: float, t1: float | None = None, tz: float | None = None) -> np.ndarray:
    """ITTC/ISSC two-parameter spectrum [m^2 s/rad] with Hs and T1 (or Tz); see :func:`ittc_coefficients`."""
    a, b = ittc_coefficients(hs, t1, tz)
    w = _omega(omega)
    out = np.zeros_like(w)
    pos = w > 0
    with np.errstate(over="ignore", under="ignore"):
        out[pos] = a * w[pos] ** -5 * np.exp(-b * w[pos] ** -4)
    return out


def ochi_hubble(omega, hs: tuple[float, float], omega_m: tuple[float, float], lam: tuple[float, float]) -> np.ndarray:
    """Ochi-Hubble six-parameter spectrum [m^2 s/rad] (module docstring).

    Parameters
    ----------
    hs
        (Hs1, Hs2) significant heights of the two parts [m]; total Hs = sqrt(Hs1^2 + Hs2^2).
    omega_m
        (omega_m1, omega_m2) modal (peak) frequencies of the parts [rad/s].
    lam
        (lambda1, lambda2) shape parameters, > 0 (1 = Bretschneider shape).
    """
    w = _omega(omega)
    out = np.zeros_like(w)
    pos = w > 0
    wp_ = w[pos]
    for h, wm, la in zip(hs, omega_m, lam):
        if float(h) == 0.0:
            continue
        h, wm, la = _positive("hs", h), _positive("omega_m", wm), _positive("lambda", la)
        c = (4.0 * la + 1.0) / 4.0
        # log form: large lambda overflows c^lambda otherwise
        logs = (
            np.log(0.25 * h**2 / wm)
            + la * np.log(c)
            - special.gammaln(la)
            - (4.0 * la + 1.0) * np.log(wp_ / wm)
            - c * (wm / wp_) ** 4
        )
        out[pos] += np.exp(logs)
    return out


def tabulated(omega, omega_table, density_table) -> np.ndarray:
    """Spectrum from a table [m^2 s/rad]: linear interpolation, zero outside the table.

    `omega_table` [rad/s] strictly increasing, `density_table` >= 0 [m^2 s/rad].
    """
    wt = np.asarray(omega_table, dtype=float)
    st = np.asarray(density_table, dtype=float)
    if wt.ndim != 1 or wt.shape != st.shape or wt.size < 2:
        raise ValueError("tabulated spectrum: omega and density must be 1-D of the same length >= 2")
    if np.any(np.diff(wt) <= 0):
        raise ValueError("tabulated spectrum: omega must be strictly increasing")
    if np.any(st < 0) or not np.all(np.isfinite(st)):
        raise ValueError("tabulated spectrum: densities must be finite and >= 0")
    return np.interp(_omega(omega), wt, st, left=0.0, right=0.0)


# --- period conversions of the omega^-5 exp(-omega^-4) family (Bretschneider, PM, ITTC) ---------

T1_OVER_TP = 1.0 / (special.gamma(0.75) * 1.25**0.25)
"""T1/Tp of the Bretschneider family: omega_p = (4B/5)^(1/4), T1 = 2 pi B^(-1/4) / Gamma(3/4)."""

TZ_OVER_TP = (0.8 / np.pi) ** 0.25
"""Tz/Tp of the Bretschneider family: Tz = 2 pi (pi B)^(-1/4)."""


def tp_from_t1(t1: float) -> float:
    """Peak period [s] of the Bretschneider/PM/ITTC family from the mean period T1 [s]."""
    return _positive("t1", t1) / T1_OVER_TP


def tp_from_tz(tz: float) -> float:
    """Peak period [s] of the Bretschneider/PM/ITTC family from the zero-crossing period Tz [s]."""
    return _positive("tz", tz) / TZ_OVER_TP


def t1_from_tp(tp: float) -> float:
    """Mean period T1 = 2 pi m0/m1 [s] of the Bretschneider family from Tp [s]."""
    return _positive("tp", tp) * T1_OVER_TP


def tz_from_tp(tp: float) -> float:
    """Zero-crossing period Tz = 2 pi sqrt(m0/m2) [s] of the Bretschneider family from Tp [s]."""
    return _positive("tp", tp) * TZ_OVER_TP


def peak_frequency(omega, density) -> float:
    """omega [rad/s] of the largest ordinate of a sampled spectrum (refined by a parabola)."""
    w = np.asarray(omega, dtype=float)
    s = np.asarray(density, dtype=float)
    i = int(np.argmax(s))
    if 0 < i < len(w) - 1:
        x0, x1, x2 = w[i - 1 : i + 2]
        y0, y1, y2 = s[i - 1 : i + 2]
        den = (x0 - x1) * (x0 - x2) * (x1 - x2)
        a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
        b = (x2**2 * (y0 - y1) + x1**2 * (y2 - y0) + x0**2 * (y1 - y2)) / den
        if a < 0:
            return float(-b / (2 * a))
    return float(w[i])


@lru_cache(maxsize=64)
def jonswap_period_ratios(gamma: float = 3.3, sigma_a: float = 0.07, sigma_b: float = 0.09) -> tuple[float, float]:
    """(T1/Tp, Tz/Tp) of the JONSWAP spectrum, by quadrature of its shape in x = omega/omega_p.

    T1/Tp = N0/N1, Tz/Tp = sqrt(N0/N2) with N_n = int x^n B(x) gamma^r(x) dx; gamma = 1 gives
    :data:`T1_OVER_TP` and :data:`TZ_OVER_TP`.
    """
    if not (gamma >= 1.0):
        raise ValueError(f"gamma must be >= 1, got {gamma}")

    from scipy import integrate

    def moment(n: int) -> float:
        def f(x: float) -> float:
            xa = np.array([x])
            return float((xa**n * _shape_b(xa) * _peak_factor(xa, gamma, sigma_a, sigma_b))[0])

        return sum(integrate.quad(f, a, b, limit=200, epsabs=0, epsrel=1e-12)[0] for a, b in ((0, 1), (1, 3), (3, np.inf)))

    n0, n1, n2 = moment(0), moment(1), moment(2)
    return n0 / n1, float(np.sqrt(n0 / n2))
