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

from .._jit import KERNEL_HELPER, njit

__all__ = ["harmonic", "prepare_block", "evaluate_block", "add_block", "refresh"]


@njit(**KERNEL_HELPER)
def _tail(m, beta):
    """Euler-Maclaurin expansion of sum n^-beta without its constant [-] (one power)."""
    p = m**-beta
    main = np.log(m) if beta == 1.0 else m * p / (1 - beta)
    r = 1.0 / m
    return main + p * (0.5 - r * (beta / 12.0 - r * r * beta * (beta + 1) * (beta + 2) / 720.0))


@njit(**KERNEL_HELPER)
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


@njit(**KERNEL_HELPER)
def _descending(loads, weights, out, wout):
    """``loads`` sorted in descending order into ``out``, their weights alongside into
    ``wout`` (insertion sort: a block holds a few axles, and numba compiles np.sort's
    quicksort for seconds)."""
    for i in range(loads.shape[0]):
        x = loads[i]
        j = i
        while j > 0 and out[j - 1] < x:
            out[j] = out[j - 1]
            wout[j] = wout[j - 1]
            j -= 1
        out[j] = x
        wout[j] = weights[i]
    return out


@njit(**KERNEL_HELPER)
def _merge(st, s, loads, weights, a1, lv, old, unit, pwm, hm):
    """Merge sleeper s's levels with a block's loads (> 0), descending.

    Returns the number of merged levels; fills, for each, the level, the cycles of the
    history and of one block at it (the loads' weights), level^(alpha+1) and H_beta of
    the history's cycles at or above it (both from the history's caches, a power for a
    new level).
    """
    levels, counts, pw, hc = st[0][s], st[1][s], st[2][s], st[3][s]
    n_old = st[4][s]
    na = loads.shape[0]
    wts = np.empty(na)
    new = _descending(loads, weights, np.empty(na), wts)
    i, j, m = 0, 0, 0
    while i < n_old or (j < na and new[j] > 0.0):
        take_old = j >= na or new[j] <= 0.0 or (i < n_old and levels[i] >= new[j])
        if take_old:
            x, c_old, c_unit = levels[i], counts[i], 0.0
            p_, h_ = pw[i], hc[i]
            i += 1
        else:
            x, c_old, c_unit = new[j], 0.0, wts[j]
            p_, h_ = x**a1, (hc[i - 1] if i > 0 else 0.0)
            j += 1
        if m > 0 and lv[m - 1] == x:
            old[m - 1] += c_old
            unit[m - 1] += c_unit
            hm[m - 1] = max(hm[m - 1], h_)
        else:
            lv[m], old[m], unit[m], pwm[m], hm[m] = x, c_old, c_unit, p_, h_
            m += 1
    return m


@njit(cache=True)
def prepare_block(st, loads, weights, alpha):
    """The merged levels of every sleeper's history and one block of loads, once.

    Parameters
    ----------
    st : the histories (levels [N], counts [-], levels^(alpha+1), H_beta of the
        cumulative counts, number of levels), see :func:`refresh`
    loads : load amplitudes of one block, per sleeper and axle [N]
    weights : cycles per repetition of each column of ``loads`` (1: one cycle) [-]
    alpha : exponent [-]

    Returns
    -------
    w : int_{lower}^{level} F^alpha dF of each merged level [N^(alpha+1)]
    old : cycles of the history at or above each level [-]
    unit : cycles of one block at or above each level (levels with none are left out) [-]
    h_old : H_beta(old) [-]
    offsets : sleeper i owns entries offsets[i]..offsets[i+1]-1
    """
    levels, nlev = st[0], st[4]
    ns = levels.shape[0]
    cap = levels.shape[1] + loads.shape[1]
    lv, o, u, pwm, hm = np.empty(cap), np.empty(cap), np.empty(cap), np.empty(cap), np.empty(cap)
    total = 0
    for s in range(ns):
        total += nlev[s] + loads.shape[1]
    w, old, unit, h_old = np.empty(total), np.empty(total), np.empty(total), np.empty(total)
    offsets = np.zeros(ns + 1, np.int64)
    a1 = alpha + 1.0
    e = 0
    for s in range(ns):
        m = _merge(st, s, loads[s], weights, a1, lv, o, u, pwm, hm)
        n_old, n_unit = 0.0, 0.0
        for q in range(m):
            n_old += o[q]
            n_unit += u[q]
            if n_unit == 0.0:
                continue  # above every new load: the block adds nothing here
            w[e] = (pwm[q] - (pwm[q + 1] if q + 1 < m else 0.0)) / a1
            old[e] = n_old
            unit[e] = n_unit
            h_old[e] = hm[q]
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
def refresh(st, s, alpha, beta, prefix):
    """Recompute the caches of sleeper s's history: level^(alpha+1) and H_beta of the
    cycles at or above each level.

    Parameters
    ----------
    st : the histories, see :func:`prepare_block`
    s : the sleeper [-]
    alpha, beta : exponents [-]
    prefix : exact partial sums of n^-beta [-]
    """
    levels, counts, pw, hc = st[0][s], st[1][s], st[2][s], st[3][s]
    n = 0.0
    for q in range(st[4][s]):
        n += counts[q]
        pw[q] = levels[q] ** (alpha + 1.0)
        hc[q] = harmonic(n, beta, prefix)


@njit(cache=True)
def add_block(st, loads, weights, k, resolution, alpha, beta, prefix):
    """Add k cycles of each load of ``loads[i]`` to the history of sleeper i, in place.

    Two adjacent levels below the highest whose cycles together are at most
    ``resolution`` times the cycles at or above the upper one become one level, with
    level^(alpha+1) the count-weighted mean of theirs: n(F) then changes by that
    fraction at most, only between the two, and in opposite directions on either
    side of the new level, so that the increments of later loads keep their
    first-order value; the highest level (the history's maximum) is never moved.

    Parameters
    ----------
    st : the histories, see :func:`prepare_block`
    loads : load amplitudes of one block, per sleeper and axle [N]
    weights : cycles per repetition of each column of ``loads`` (1: one cycle) [-]
    k : repetitions [-]
    resolution : relative change of n(F) accepted in merging levels (0: exact) [-]
    alpha, beta : exponents [-]
    prefix : exact partial sums of n^-beta [-]

    Returns
    -------
    done : False when a history would outgrow the arrays (the caller then enlarges
        them and calls again; nothing has been changed)
    """
    levels, counts, pw, hc, nlev = st
    cap = levels.shape[1]
    for s in range(levels.shape[0]):
        if nlev[s] + loads.shape[1] > cap:
            return False
    lv, old, unit, pwm, hm = (
        np.empty(cap),
        np.empty(cap),
        np.empty(cap),
        np.empty(cap),
        np.empty(cap),
    )
    a1 = alpha + 1.0
    for s in range(levels.shape[0]):
        m = _merge(st, s, loads[s], weights, a1, lv, old, unit, pwm, hm)
        kept = 0
        above = 0.0  # cycles at the kept levels above the last one
        for q in range(m):
            c = old[q] + k * unit[q]
            a = kept - 1
            if kept > 1 and counts[s, a] + c <= resolution * (above + counts[s, a]):
                # one level for both, where the work of the cycles in the band between
                # them is kept: level^(alpha+1) their count-weighted mean
                ca = counts[s, a]
                pw[s, a] = (ca * pw[s, a] + c * pwm[q]) / (ca + c)
                levels[s, a] = pw[s, a] ** (1.0 / a1)
                counts[s, a] = ca + c
            else:
                if kept > 0:
                    above += counts[s, a]
                levels[s, kept] = lv[q]
                counts[s, kept] = c
                pw[s, kept] = pwm[q]
                kept += 1
        for q in range(kept, nlev[s]):
            levels[s, q] = 0.0
            counts[s, q] = 0.0
        nlev[s] = kept
        n = 0.0
        for q in range(kept):
            n += counts[s, q]
            hc[s, q] = harmonic(n, beta, prefix)
    return True
