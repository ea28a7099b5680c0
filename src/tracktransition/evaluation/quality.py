"""Module IV: track-quality evaluation (§6.2.2): chord versine, SR values, thresholds."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .limits import sr_thresholds

__all__ = [
    "UNSUPPORTED_GAP",
    "unsupported_sleepers",
    "chord_versine",
    "chord_transfer",
    "sr_profile",
    "sr_thresholds",
    "first_exceedance",
    "CHORD_A",
    "CHORD_B",
]

#: A sleeper counts as unsupported (hanging) in a long-term state above this gap [m].
UNSUPPORTED_GAP = 1e-6

#: Chord lengths of the longitudinal-level measurement of Ril 821.2001 [m].
CHORD_A, CHORD_B = 2.6, 6.0


def chord_versine(
    x: np.ndarray, level: np.ndarray, a: float = CHORD_A, b: float = CHORD_B
) -> tuple[np.ndarray, np.ndarray]:
    """Chord-based measured level m(x) = h3 - a/(a+b) h1 - b/(a+b) h2.

    h3 = g(x); h2 = g(x - a) at distance a behind, h1 = g(x + b) at distance b ahead, so
    that the weights interpolate the chord at x and m vanishes on any straight line
    (docs/model.md, reading the dissertation).

    Parameters
    ----------
    x : positions along the track, increasing [m]
    level : longitudinal level g(x) [m]
    a : chord length behind the measuring point [m]
    b : chord length ahead of the measuring point [m]

    Returns
    -------
    x : the positions where the whole chord lies on the profile [m]
    m : the measured level (versine) there [m]

    Notes
    -----
    Eq. (16) of the dissertation (§6.2.2).
    """
    x = np.asarray(x, float)
    g = np.asarray(level, float)
    ok = (x - a >= x[0] - 1e-12) & (x + b <= x[-1] + 1e-12)
    xs = x[ok]
    h3 = g[ok]
    h2 = np.interp(xs - a, x, g)
    h1 = np.interp(xs + b, x, g)
    return xs, h3 - a / (a + b) * h1 - b / (a + b) * h2


def chord_transfer(wavelength, a: float = CHORD_A, b: float = CHORD_B) -> np.ndarray:
    """Complex transfer function of the chord filter for g = exp(i k x), k = 2 pi / L.

    Parameters
    ----------
    wavelength : wavelength L of the harmonic level, scalar or array [m]
    a : chord length behind the measuring point [m]
    b : chord length ahead of the measuring point [m]

    Returns
    -------
    h : m / g of :func:`chord_versine` for each wavelength, complex [-]
    """
    k = 2 * np.pi / np.asarray(wavelength, float)
    return 1 - (a * np.exp(1j * k * b) + b * np.exp(-1j * k * a)) / (a + b)


def sr_profile(x: np.ndarray, versine: np.ndarray, window: float = CHORD_A + CHORD_B):
    """SR value as the peak-to-peak of the versine within ``window`` around each x.

    Ril 821.2001 judges single faults by the peak-to-peak value of the chord
    measurement; the dissertation evaluates it over the chord length (8.6 m).

    Parameters
    ----------
    x : positions along the track, increasing [m]
    versine : measured level m(x) of :func:`chord_versine` [m]
    window : length of the window centred on each x [m]

    Returns
    -------
    sr : the SR value at each x [m]
    """
    x = np.asarray(x, float)
    m = np.asarray(versine, float)
    lo = np.searchsorted(x, x - window / 2, side="left")
    hi = np.searchsorted(x, x + window / 2, side="right")
    out = np.empty_like(m)
    for i, (a, b) in enumerate(zip(lo, hi)):
        seg = m[a:b]
        out[i] = seg.max() - seg.min()
    return out


def first_exceedance(traffic: ArrayLike, value: ArrayLike, threshold: float) -> float | None:
    """Traffic at which ``value`` first exceeds ``threshold`` (linear between points).

    Parameters
    ----------
    traffic : traffic at each point, increasing (any unit; the result has the same)
    value : the quantity at each point (same unit as ``threshold``)
    threshold : the limit (same unit as ``value``)

    Returns
    -------
    traffic : the traffic of the first exceedance, or None if it never does
    """
    t = np.asarray(traffic, float)
    v = np.asarray(value, float)
    above = np.flatnonzero(v > threshold)
    if above.size == 0:
        return None
    k = above[0]
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (threshold - v[k - 1]) / (v[k] - v[k - 1]) * (t[k] - t[k - 1]))


def unsupported_sleepers(gap: np.ndarray, threshold: float = UNSUPPORTED_GAP) -> int:
    """Number of sleepers whose gap under self-weight exceeds ``threshold`` (§6.2.2).

    Parameters
    ----------
    gap : gap under each sleeper [m]
    threshold : gap above which a sleeper counts as unsupported [m]
    """
    return int((np.asarray(gap) > threshold).sum())
