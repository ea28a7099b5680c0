"""Ballast settlement laws of §4: Varandas (eqs. 12-13) and, for comparison, eqs. (9)-(11).

The Varandas law sums, over load cycles N, the integral of F^alpha (h(F, N) + 1)^-beta
from 0 to the cycle's amplitude, h being the number of earlier cycles with an
amplitude of at least F (the inverted cumulative histogram). At every force level F
the cycles that reach it contribute 1^-beta + 2^-beta + ... + n(F)^-beta whatever
their order, so the settlement after any load history is

    u = gamma / M  int_0^inf F^alpha H_beta(n(F)) dF,   H_beta(m) = sum_{n=1}^m n^-beta,

and K identical cycles cost no more than one: the partial sums H_beta come in closed
form (Euler-Maclaurin beyond a few thousand terms).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

__all__ = [
    "VarandasParameters",
    "generalized_harmonic",
    "varandas_normalisation",
    "load_path_curves",
    "DEMHARTER_CONTACT_AREA",
    "LoadHistogram",
    "harmonic_prefix",
    "hettler_dietrich_settlement",
    "sato_dahlberg_rate",
    "demharter_settlement",
    "DEMHARTER_CASES",
]

_EXACT = 4096


#: The one default of Varandas's reference number of cycles N0 [-]: 1e6, the value of the
#: paper that applies the law to transitions (Varandas, Holscher & Silva 2014), with which
#: the chapter 6 benchmark settles as the dissertation reports; Table 4-3 prints 1e5
#: (docs/validation.md shows both). Every default in the package is this one.
N0 = 1e6
#: The largest reference number of cycles [-]: 10 000 times the most traffic a run
#: takes (:data:`~tracktransition.units.MAX_TRAFFIC_AXLES`); beyond it the law settles
#: nothing measurable.
MAX_N0 = 1e12


@dataclass(frozen=True)
class VarandasParameters:
    """Parameters of eqs. (12)-(13) (Table 4-3).

    Parameters
    ----------
    gamma : settlement after n0 cycles at f0 [m]
    f0 : reference load amplitude [N]
    n0 : reference number of cycles [-]
    alpha, beta : exponents [-]

    Raises
    ------
    ValueError
        For a parameter that is not positive and finite, or an n0 outside
        [1, :data:`MAX_N0`] (H_beta(n0) of eq. 13 is zero below one cycle).
    """

    gamma: float = 10e-3
    f0: float = 50e3
    n0: float = N0
    alpha: float = 0.6
    beta: float = 0.82

    def __post_init__(self):
        for name in ("gamma", "f0", "n0", "alpha", "beta"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and v > 0 and math.isfinite(v)):
                raise ValueError(f"{name}: must be positive and finite, not {v!r}")
        if not 1 <= self.n0 <= MAX_N0:
            raise ValueError(
                f"n0: {self.n0:g} cycles is outside [1, {MAX_N0:g}] (the reference number "
                "of cycles of eq. 13; Table 4-3: 1e5, the package's default 1e6)"
            )


#: Betas whose partial sums are kept: a run uses one or two, a fit (settlement.fit)
#: tries a new beta at every step and must not keep them all.
_PREFIX_KEPT = 8


@lru_cache(maxsize=_PREFIX_KEPT)
def harmonic_prefix(beta: float) -> np.ndarray:
    """The exact partial sums H_beta(0..4096) [-] (kept for the last few betas).

    Parameters
    ----------
    beta : exponent [-]
    """
    return np.concatenate([[0.0], np.cumsum(np.arange(1, _EXACT + 1, dtype=float) ** -beta)])


def _tail(m, beta):
    """Euler-Maclaurin expansion of sum n^-beta without its constant [-]."""
    m = np.asarray(m, float)
    if beta == 1.0:
        main = np.log(m)
    else:
        main = m ** (1 - beta) / (1 - beta)
    return (
        main
        + 0.5 * m**-beta
        - beta / 12.0 * m ** (-beta - 1)
        + beta * (beta + 1) * (beta + 2) / 720.0 * m ** (-beta - 3)
    )


def generalized_harmonic(m, beta: float) -> np.ndarray:
    """H_beta(m) = sum_{n=1}^{m} n^-beta for (non-integer m rounded down) m >= 0.

    Parameters
    ----------
    m : number of terms, scalar or array, m >= 0 [-]
    beta : exponent [-]

    Returns
    -------
    h : H_beta(m), an array of the shape of ``m`` [-]

    Notes
    -----
    Exact partial sums up to 4096 terms, the Euler-Maclaurin expansion beyond
    (see the module text).
    """
    m = np.floor(np.asarray(m, float))
    p = harmonic_prefix(beta)
    small = m <= _EXACT
    out = np.empty_like(m)
    out[small] = p[m[small].astype(np.int64)]
    big = ~small
    if big.any():
        out[big] = p[_EXACT] + _tail(m[big], beta) - _tail(float(_EXACT), beta)
    return out


def varandas_normalisation(par: VarandasParameters) -> float:
    """M_alpha_beta of eq. (13) [N^(alpha+1)].

    Parameters
    ----------
    par : the law's parameters (f0, n0, alpha, beta are used)

    Notes
    -----
    Eq. (13): M = f0^(alpha+1) / (alpha+1) H_beta(n0).
    """
    return (
        par.f0 ** (par.alpha + 1) / (par.alpha + 1) * float(generalized_harmonic(par.n0, par.beta))
    )


class LoadHistogram:
    """Inverted cumulative load histogram of one sleeper, and its Varandas settlement.

    Levels are kept as the distinct amplitudes seen, with their cycle counts.

    Parameters
    ----------
    par : the law's parameters for this sleeper

    Notes
    -----
    Eqs. (12)-(13), in the closed form of the module text.

    References
    ----------
    Varandas et al. (2010), as cited in §4.1 of the dissertation.
    """

    def __init__(self, par: VarandasParameters):
        self.par = par
        self.levels = np.zeros(0)  # descending amplitudes [N]
        self.counts = np.zeros(0)  # cycles at each level [-]
        self._m = varandas_normalisation(par)

    def copy(self) -> LoadHistogram:
        """An independent copy of the histogram."""
        h = LoadHistogram(self.par)
        h.levels, h.counts = self.levels.copy(), self.counts.copy()
        return h

    def settlement(self) -> float:
        """Total settlement of the history so far [m] (the closed form above)."""
        return _settlement(self.levels, self.counts, self.par, self._m)

    def increment(self, amplitudes, cycles) -> float:
        """Settlement caused by adding ``cycles[k]`` cycles of ``amplitudes[k]`` [m].

        The history itself is left unchanged.

        Parameters
        ----------
        amplitudes : load amplitudes [N]
        cycles : cycles at each amplitude, or one count for all [-]
        """
        lv, ct = _merged(self.levels, self.counts, amplitudes, cycles)
        return _settlement(lv, ct, self.par, self._m) - self.settlement()

    def add(self, amplitudes, cycles) -> None:
        """Add cycles to the history.

        Parameters
        ----------
        amplitudes : load amplitudes [N]
        cycles : cycles at each amplitude, or one count for all [-]

        Raises
        ------
        ValueError
            For a negative or non-finite amplitude or a negative count.
        """
        self.levels, self.counts = _merged(self.levels, self.counts, amplitudes, cycles)


def _merged(levels, counts, amplitudes, cycles):
    a = np.atleast_1d(np.asarray(amplitudes, float))
    c = np.broadcast_to(np.asarray(cycles, float), a.shape)
    if np.any(a < 0) or np.any(c < 0) or not np.all(np.isfinite(a)):
        raise ValueError("load cycles: amplitudes and counts must be finite and >= 0")
    lv = np.concatenate([levels, a])
    ct = np.concatenate([counts, c])
    keep = (lv > 0) & (ct > 0)
    lv, ct = lv[keep], ct[keep]
    u, inv = np.unique(lv, return_inverse=True)
    summed = np.zeros(len(u))
    np.add.at(summed, inv, ct)
    return u[::-1], summed[::-1]


def _settlement(levels, counts, par: VarandasParameters, m_norm: float) -> float:
    if levels.size == 0:
        return 0.0
    # n(F) is constant between consecutive levels: n = cumulative count from the top
    n = np.cumsum(counts)
    upper = levels
    lower = np.concatenate([levels[1:], [0.0]])
    a1 = par.alpha + 1
    w = (upper**a1 - lower**a1) / a1
    return float(par.gamma / m_norm * np.sum(w * generalized_harmonic(n, par.beta)))


# --- the other laws of §4.1, for comparison --------------------------------------------


def hettler_dietrich_settlement(n, u1: float, c: float) -> np.ndarray:
    """u_N = u_1 (1 + c ln N), eq. (9) [units of u1].

    Parameters
    ----------
    n : number of load cycles N, scalar or array (N < 1 counts as 1) [-]
    u1 : settlement after the first cycle (any unit; the result has the same)
    c : constant parameter [-]

    Notes
    -----
    Eq. (9) of the dissertation (Hettler / Dietrich); it has no load in it.

    References
    ----------
    Dietrich (1978); Hettler (1984), as cited in §4.1 of the dissertation.
    """
    n = np.asarray(n, float)
    return u1 * (1 + c * np.log(np.maximum(n, 1.0)))


def sato_dahlberg_rate(force) -> np.ndarray:
    """Settlement per cycle [m] for a ballast force [N], eq. (10).

    y = 4.365e-12 p^5.276 mm per 10 000 cycles with p in kN.

    Parameters
    ----------
    force : ballast force p, scalar or array [N]

    Notes
    -----
    Eq. (10) of the dissertation (Sato, via Dahlberg).

    References
    ----------
    Dahlberg (2001), a regression of the measurements of Sato (1995), as cited in §4.1
    of the dissertation.
    """
    p = np.asarray(force, float) / 1e3
    return 4.365e-12 * p**5.276 * 1e-3 / 1e4


#: Coefficients (a, b) of eq. (11): delta_s = a p^b ln(N1/N2), p in N/mm^2, s in mm,
#: for N < 1e4 and N >= 1e4.
DEMHARTER_CASES = {
    "optimal": ((1.57, 1.0), (3.04, 1.21)),
    "neutral": ((1.89, 1.0), (5.15, 1.21)),
    "pessimistic": ((2.33, 1.0), (15.2, 1.21)),
}


def demharter_settlement(pressures, cycles, case: str = "neutral") -> np.ndarray:
    """Cumulative settlement [m] of Demharter's law, eq. (11), for a load path.

    Each block k applies ``cycles[k]`` cycles of pressure ``pressures[k]`` [Pa]; the
    increment from N1 to N2 cycles is a p^b ln(N2/N1) (the printed ln(N1/N2) with the
    cycles in increasing order), with the coefficients switching at N = 1e4.

    Parameters
    ----------
    pressures : pressure of each block [Pa]
    cycles : cycles of each block [-]
    case : coefficient set of :data:`DEMHARTER_CASES`: "optimal", "neutral" or
        "pessimistic"

    Returns
    -------
    settlement : the settlement after each block [m]

    Raises
    ------
    ValueError
        For an unknown ``case``.

    Notes
    -----
    Eq. (11) of the dissertation, read with the cycles in increasing order.

    References
    ----------
    Demharter (1982), as cited in §4.1 of the dissertation.
    """
    if case not in DEMHARTER_CASES:
        raise ValueError(f"case: one of {', '.join(DEMHARTER_CASES)}")
    lo, hi = DEMHARTER_CASES[case]
    out, s, n = [], 0.0, 1.0
    for p, k in zip(np.atleast_1d(pressures), np.atleast_1d(cycles)):
        pm = p / 1e6
        n1, n2 = n, n + k
        for (a, b), (x0, x1) in ((lo, (n1, min(n2, 1e4))), (hi, (max(n1, 1e4), n2))):
            if x1 > x0:
                s += a * pm**b * np.log(x1 / x0) * 1e-3
        n = n2
        out.append(s)
    return np.array(out)


#: Half the contact area of a B70 sleeper, Demharter's laboratory test (§4.2) [m^2].
DEMHARTER_CONTACT_AREA = 0.2826


def load_path_curves(
    amplitudes,
    cycles,
    par: VarandasParameters = VarandasParameters(),
    area: float = DEMHARTER_CONTACT_AREA,
    points: int = 40,
) -> dict:
    """Settlement against cycles for a load path under the laws of §4.1 (Fig. 4-1).

    Blocks of ``cycles[k]`` cycles at ``amplitudes[k]`` [N]. Varandas (eqs. 12-13),
    Sato via Dahlberg (eq. 10, linear in cycles) and Demharter (eq. 11, optimal /
    neutral / pessimistic; pressure = force / ``area``). Eq. (9) has no load in it and
    is left out.

    Parameters
    ----------
    amplitudes : load amplitude of each block [N]
    cycles : cycles of each block [-]
    par : parameters of the Varandas law
    area : contact area that turns a force into Demharter's pressure [m^2]
    points : points per block, spaced geometrically in cycles [-]

    Returns
    -------
    curves : a dict of arrays: "cycles" [-] and one settlement curve [m] per law
        ("varandas", "sato_dahlberg", "demharter_optimal", ...)

    Notes
    -----
    §4.1, Fig. 4-1: eqs. (10), (11) and (12)-(13) on the same load path.
    """
    amplitudes = np.atleast_1d(np.asarray(amplitudes, float))
    cycles = np.atleast_1d(np.asarray(cycles, float))
    n_out, var, sato = [0.0], [0.0], [0.0]
    dem = {c: [0.0] for c in DEMHARTER_CASES}
    h = LoadHistogram(par)
    n_done, s_sato = 0.0, 0.0
    dem_state: dict[str, tuple[list, list]] = {c: ([], []) for c in DEMHARTER_CASES}
    for f, k in zip(amplitudes, cycles):
        steps = np.unique(np.round(np.geomspace(1, k, points))).astype(float)
        prev = 0.0
        for kk in steps:
            h.add([f], [kk - prev])
            s_sato += sato_dahlberg_rate(f) * (kk - prev)
            prev = kk
            n_out.append(n_done + kk)
            var.append(h.settlement())
            sato.append(s_sato)
            for c in DEMHARTER_CASES:
                ps, ks = dem_state[c]
                dem[c].append(float(demharter_settlement(ps + [f / area], ks + [kk], c)[-1]))
        n_done += k
        for c in DEMHARTER_CASES:
            dem_state[c][0].append(f / area)
            dem_state[c][1].append(k)
    out = {"cycles": np.array(n_out), "varandas": np.array(var), "sato_dahlberg": np.array(sato)}
    out.update({f"demharter_{c}": np.array(v) for c, v in dem.items()})
    return out
