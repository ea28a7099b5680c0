"""Module IV: track-quality evaluation (§6.2.2): chord versine, SR values, thresholds."""

from __future__ import annotations

import numpy as np

from .limits import sr_thresholds

__all__ = [
    "chord_versine",
    "chord_transfer",
    "sr_profile",
    "sr_thresholds",
    "first_exceedance",
    "CHORD_A",
    "CHORD_B",
]

#: Chord lengths of the longitudinal-level measurement of Ril 821.2001 [m].
CHORD_A, CHORD_B = 2.6, 6.0


def chord_versine(
    x: np.ndarray, level: np.ndarray, a: float = CHORD_A, b: float = CHORD_B
) -> tuple[np.ndarray, np.ndarray]:
    """Chord-based measured level m(x) = h3 - a/(a+b) h1 - b/(a+b) h2, eq. (16).

    h3 = g(x); h2 = g(x - a) at distance a behind, h1 = g(x + b) at distance b ahead, so
    that the weights interpolate the chord at x and m vanishes on any straight line
    (docs/model.md, reading the dissertation). Returns (x, m) where the whole chord
    lies on the profile.

    Parameters
    ----------
    x : positions, increasing [m]
    level : longitudinal level g(x) [m]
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
    """Complex transfer function of the chord filter for g = exp(i k x), k = 2 pi / L."""
    k = 2 * np.pi / np.asarray(wavelength, float)
    return 1 - (a * np.exp(1j * k * b) + b * np.exp(-1j * k * a)) / (a + b)


def sr_profile(x: np.ndarray, versine: np.ndarray, window: float = CHORD_A + CHORD_B):
    """SR value as the peak-to-peak of the versine within ``window`` around each x [m].

    Ril 821.2001 judges single faults by the peak-to-peak value of the chord
    measurement; the dissertation evaluates it over the chord length (8.6 m).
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


def first_exceedance(traffic: np.ndarray, value: np.ndarray, threshold: float) -> float | None:
    """Traffic at which ``value`` first exceeds ``threshold`` (linear between points),
    or None if it never does."""
    t = np.asarray(traffic, float)
    v = np.asarray(value, float)
    above = np.flatnonzero(v > threshold)
    if above.size == 0:
        return None
    k = above[0]
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (threshold - v[k - 1]) / (v[k] - v[k - 1]) * (t[k] - t[k - 1]))
