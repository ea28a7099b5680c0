"""Numba kernels of the Varandas law for many sleepers at once; the caller is
:mod:`tracktransition.settlement.varandas`.

Each sleeper's history is its distinct load levels in descending order with the
cycles at each (rows of ``levels``, ``counts``, the first ``nlev[i]`` entries). The
settlement of k repetitions of a block of loads is the closed form of
:mod:`tracktransition.settlement.laws` evaluated on the merged levels, in the same
order of operations as the array version there.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["harmonic", "prepare_block", "evaluate_block", "add_block"]


@njit(cache=True)
def _tail(m, beta):
    """Euler-Maclaurin expansion of sum n^-beta without its constant [-] (one power)."""
    p = m**-beta
    main = np.log(m) if beta == 1.0 else m * p / (1 - beta)
    r = 1.0 / m
    return main + p * (0.5 - r * (beta / 12.0 - r * r * beta * (beta + 1) * (beta + 2) / 720.0))


@njit(cache=True)
def harmonic(m, beta, prefix):
    """H_beta(floor(m)) from the exact partial sums ``prefix`` and the expansion beyond.

    Parameters
    ----------
    m : number of terms, m >= 0 [-]
    beta : exponent [-]
    prefix : exact partial sums H_beta(0..n) [-]
    """
    m = np.floor(m)
    exact = prefix.shape[0] - 1
    if m <= exact:
        return prefix[int(m)]
    return prefix[exact] + _tail(m, beta) - _tail(float(exact), beta)


@njit(cache=True)
def _merge(levels, counts, n_old, loads, lv, old, unit):
    """Merge a sleeper's levels with a block's loads (> 0), descending; returns the
    number of merged levels, with the cycles of the history and of one block at each."""
    na = loads.shape[0]
    new = np.sort(loads)[::-1]
    i, j, m = 0, 0, 0
    while i < n_old or (j < na and new[j] > 0.0):
        take_old = j >= na or new[j] <= 0.0 or (i < n_old and levels[i] >= new[j])
        if take_old:
            x, c_old, c_unit = levels[i], counts[i], 0.0
            i += 1
        else:
            x, c_old, c_unit = new[j], 0.0, 1.0
            j += 1
        if m > 0 and lv[m - 1] == x:
            old[m - 1] += c_old
            unit[m - 1] += c_unit
        else:
            lv[m], old[m], unit[m] = x, c_old, c_unit
            m += 1
    return m


@njit(cache=True)
def prepare_block(levels, counts, nlev, loads, alpha, beta, prefix):
    """The merged levels of every sleeper's history and one block of loads, once.

    Parameters
    ----------
    levels, counts, nlev : the histories (descending levels [N], cycles [-], lengths)
    loads : load amplitudes of one block, per sleeper and axle [N]
    alpha, beta : exponents [-]
    prefix : exact partial sums of n^-beta [-]

    Returns
    -------
    w : int_{lower}^{level} F^alpha dF of each merged level [N^(alpha+1)]
    old : cycles of the history at or above each level [-]
    unit : cycles of one block at or above each level (levels with none are left out) [-]
    h_old : H_beta(old) [-]
    offsets : sleeper i owns entries offsets[i]..offsets[i+1]-1
    """
    ns = levels.shape[0]
    cap = levels.shape[1] + loads.shape[1]
    lv = np.empty(cap)
    o = np.empty(cap)
    u = np.empty(cap)
    total = 0
    for s in range(ns):
        total += nlev[s] + loads.shape[1]
    w = np.empty(total)
    old = np.empty(total)
    unit = np.empty(total)
    h_old = np.empty(total)
    offsets = np.zeros(ns + 1, np.int64)
    a1 = alpha + 1.0
    e = 0
    for s in range(ns):
        m = _merge(levels[s], counts[s], nlev[s], loads[s], lv, o, u)
        n_old, n_unit = 0.0, 0.0
        for q in range(m):
            n_old += o[q]
            n_unit += u[q]
            if n_unit == 0.0:
                continue  # above every new load: the block adds nothing here
            lower = lv[q + 1] if q + 1 < m else 0.0
            w[e] = (lv[q] ** a1 - lower**a1) / a1
            old[e] = n_old
            unit[e] = n_unit
            h_old[e] = harmonic(n_old, beta, prefix)
            e += 1
        offsets[s + 1] = e
    return w[:e], old[:e], unit[:e], h_old[:e], offsets


@njit(cache=True)
def evaluate_block(w, old, unit, h_old, offsets, rows, scale, k, beta, prefix, out):
    """Settlement of the sleepers ``rows`` for k repetitions of a prepared block [m].

    Parameters
    ----------
    w, old, unit, h_old, offsets : the block from :func:`prepare_block`
    rows : the sleepers to evaluate [-]
    scale : gamma / M of each sleeper, eq. (13) [m / N^(alpha+1)]
    k : repetitions [-]
    beta : exponent [-]
    prefix : exact partial sums of n^-beta [-]
    out : the increments [m]
    """
    for i in range(rows.shape[0]):
        s = rows[i]
        total = 0.0
        for q in range(offsets[s], offsets[s + 1]):
            total += w[q] * (harmonic(old[q] + k * unit[q], beta, prefix) - h_old[q])
        out[i] = total * scale[s]


@njit(cache=True)
def add_block(levels, counts, nlev, loads, k, resolution):
    """Add k cycles of each load of ``loads[i]`` to the history of sleeper i, in place.

    A level whose cycles are at most ``resolution`` times the cycles above it is
    counted at the next level up: the number of cycles n(F) reaching any force F then
    changes by that fraction at most (and the increments, which depend on F only
    through n(F), by about beta times it), while the history stays short.

    Parameters
    ----------
    levels, counts, nlev : the histories (descending levels [N], cycles [-], lengths)
    loads : load amplitudes of one block, per sleeper and axle [N]
    k : repetitions [-]
    resolution : relative change of n(F) accepted in merging levels (0: exact) [-]

    Returns
    -------
    done : False when a history would outgrow the arrays (the caller then enlarges
        them and calls again; nothing has been changed)
    """
    cap = levels.shape[1]
    for s in range(levels.shape[0]):
        if nlev[s] + loads.shape[1] > cap:
            return False
    lv = np.empty(cap)
    old = np.empty(cap)
    unit = np.empty(cap)
    for s in range(levels.shape[0]):
        m = _merge(levels[s], counts[s], nlev[s], loads[s], lv, old, unit)
        kept = 0
        above = 0.0
        for q in range(m):
            c = old[q] + k * unit[q]
            if kept > 0 and c <= resolution * above:
                counts[s, kept - 1] += c
            else:
                levels[s, kept] = lv[q]
                counts[s, kept] = c
                kept += 1
            above += c
        for q in range(kept, nlev[s]):
            levels[s, q] = 0.0
            counts[s, q] = 0.0
        nlev[s] = kept
    return True
