"""Numba kernels shared by the time integrators, and the records they take.

Kernels take arrays and scalars only, grouped into a few named tuples (numba reads
their fields as struct members): :class:`Motion` (where the wheels are), :class:`Wheels`
(the rail as the wheels meet it), :class:`Monitor` (what is recorded besides the wheels)
and :class:`Outputs` (the histories of one chunk of steps). The non-linear track
elements come from :mod:`tracktransition.track.elements`. With
``NUMBA_DISABLE_JIT=1`` the same functions run as plain Python (slowly), for debugging.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._jit import KERNEL_HELPER, njit
from ..track.beam import local_flexibility, rail_shape_into

__all__ = [
    "Motion",
    "Wheels",
    "Monitor",
    "Outputs",
    "OK",
    "DIVERGED",
    "CONTACT_FAILED",
    "NONLINEAR_FAILED",
]

# status codes returned by the step loops
OK, DIVERGED, CONTACT_FAILED, NONLINEAR_FAILED = 0, 1, 2, 3


class Motion(NamedTuple):
    """The vehicle's path: x_lead(t) = x_lead0 + sgn (speed t - offset)."""

    speed: float  #: [m/s]
    sgn: float  #: +1 towards +x, -1 towards -x
    x_lead0: float  #: leading wheel at t = 0 [m]
    offsets: np.ndarray  #: distance of each wheel behind the leading one [m]
    hertz_g: np.ndarray  #: Hertz constant G of each wheel [m/N^(2/3)]


class Wheels(NamedTuple):
    """The main rail as the wheels meet it."""

    rail_x: np.ndarray  #: node positions [m]
    rail_dof: np.ndarray  #: unknown of rail DoF 2k (deflection), 2k+1 (slope)
    ei: float  #: bending stiffness [N m^2]
    irr_x: np.ndarray  #: irregularity profile positions [m] (may be empty)
    irr_y: np.ndarray  #: irregularity, down + [m]
    shear: float = 0.0  #: shear flexibility EI / (kappa G A) [m^2]; 0: Euler-Bernoulli
    #: the wheels' own profiles (a wheel flat): rolled distance over one revolution,
    #: from 0 to the circumference [m] (empty: none) ...
    roll_s: np.ndarray = np.zeros(0)
    #: ... each wheel's profile there (n_w, len(roll_s)), down + [m] ...
    roll_y: np.ndarray = np.zeros((0, 0))
    #: ... where each wheel has rolled 0 [m], and the direction of travel (+1 towards +x)
    roll_x0: np.ndarray = np.zeros(0)
    roll_sgn: float = 1.0


class Monitor(NamedTuple):
    """What is recorded of the track: monitored seats and the peak contact forces."""

    sleeper: np.ndarray  #: unknown of each monitored sleeper
    ballast: np.ndarray  #: unknown of its ballast mass (-1: none)
    element: np.ndarray  #: rail element over it (-1: no moment, as with a modal rail)
    seat_x: np.ndarray  #: position of every seat [m]
    peak: np.ndarray  #: peak sleeper-support force under each wheel (n_seat, n_w) [N]
    deck: np.ndarray  #: unknown of each node's deflection of the beams under the track
    deck_peak: np.ndarray  #: largest deflection of each of those nodes so far [m]
    #: unknown of the main rail's deflection over every seat (-1: not recorded, as with
    #: a modal rail) and of the sleeper below it
    pad_rail: np.ndarray
    pad_sleeper: np.ndarray
    pad_k: np.ndarray  #: rail pad stiffness of every seat [N/m]
    pad_c: np.ndarray  #: its damping [N s/m]
    #: peak rail-seat (pad) force under each wheel (n_seat, n_w) [N]; NaN: not recorded
    pad_peak: np.ndarray


class Outputs(NamedTuple):
    """Histories of a chunk of steps: (steps, wheels) and (steps, monitored seats)."""

    P: np.ndarray  #: wheel-rail force [N]
    uw: np.ndarray  #: wheel displacement [m]
    aw: np.ndarray  #: wheel acceleration [m/s^2]
    xw: np.ndarray  #: wheel position [m]
    us: np.ndarray  #: sleeper displacement [m]
    ub: np.ndarray  #: ballast displacement [m]
    M: np.ndarray  #: rail moment over the seat [N m]
    it: np.ndarray  #: iterations per step [-]


@njit(cache=True)
def band_solve(lrow, lcol, rhs, out):
    """Solve L L^T x = rhs for a band Cholesky factor L of half-bandwidth b.

    ``lrow[i, k] = L[i, i - b + k]`` (rows, for the forward sweep) and
    ``lcol[j, k] = L[j + k, j]`` (columns, for the backward sweep): both sweeps run
    over contiguous memory.
    """
    n = rhs.shape[0]
    b = lrow.shape[1] - 1
    for i in range(n):
        s = rhs[i]
        k0 = b - i if i < b else 0
        base = i - b
        for k in range(k0, b):
            s -= lrow[i, k] * out[base + k]
        out[i] = s / lrow[i, b]
    for i in range(n - 1, -1, -1):
        s = out[i]
        k1 = n - 1 - i if n - 1 - i < b else b
        for k in range(1, k1 + 1):
            s -= lcol[i, k] * out[i + k]
        out[i] = s / lcol[i, 0]


@njit(**KERNEL_HELPER)
def rail_element(x, rail_x):
    """Element index and local coordinate of position x on the main rail."""
    n = rail_x.shape[0]
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if rail_x[mid] <= x:
            lo = mid
        else:
            hi = mid
    l = rail_x[lo + 1] - rail_x[lo]
    xi = (x - rail_x[lo]) / l
    if xi < 0.0:
        xi = 0.0
    if xi > 1.0:
        xi = 1.0
    return lo, xi, l


@njit(**KERNEL_HELPER)
def interp(x, xs, ys):
    """Linear interpolation, zero outside or for an empty profile."""
    n = xs.shape[0]
    if n == 0 or x <= xs[0] or x >= xs[n - 1]:
        if n > 0 and x <= xs[0]:
            return ys[0]
        if n > 0:
            return ys[n - 1]
        return 0.0
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xs[mid] <= x:
            lo = mid
        else:
            hi = mid
    t = (x - xs[lo]) / (xs[hi] - xs[lo])
    return ys[lo] * (1 - t) + ys[hi] * t


@njit(**KERNEL_HELPER)
def solve_contact(d0, A, G, p):
    """Hertz forces P with P = ((d0 - A P) / G)^1.5 for compression > 0, else 0.

    d0: compression with no contact force [m]; A: compliance matrix [m/N].
    Newton from the start value in p (overwritten). Returns True on convergence.
    """
    nw = d0.shape[0]
    J = np.empty((nw, nw))
    r = np.empty(nw)
    for _ in range(50):
        err = 0.0
        for j in range(nw):
            d = d0[j]
            for k in range(nw):
                d -= A[j, k] * p[k]
            h, dh = 0.0, 0.0
            if d > 0.0:
                h = (d / G[j]) ** 1.5
                dh = 1.5 * np.sqrt(d / G[j]) / G[j]
            r[j] = p[j] - h
            for k in range(nw):
                J[j, k] = dh * A[j, k]
            J[j, j] += 1.0
            if abs(r[j]) > err:
                err = abs(r[j])
        if err < 1e-7:
            return True
        gauss_solve(J, r)
        for j in range(nw):
            p[j] -= r[j]
            if p[j] < 0.0:
                p[j] = 0.0
    return False


@njit(**KERNEL_HELPER)
def gauss_solve(J, r):
    """Solve J x = r in place (x in r, J overwritten) by Gaussian elimination with
    partial pivoting: the few wheels' Newton system, without allocating."""
    n = r.shape[0]
    for c in range(n):
        piv = c
        big = abs(J[c, c])
        for i in range(c + 1, n):
            if abs(J[i, c]) > big:
                big = abs(J[i, c])
                piv = i
        if piv != c:
            for k in range(n):
                J[c, k], J[piv, k] = J[piv, k], J[c, k]
            r[c], r[piv] = r[piv], r[c]
        for i in range(c + 1, n):
            f = J[i, c] / J[c, c]
            if f != 0.0:
                for k in range(c, n):
                    J[i, k] -= f * J[c, k]
                r[i] -= f * r[c]
    for c in range(n - 1, -1, -1):
        s = r[c]
        for k in range(c + 1, n):
            s -= J[c, k] * r[k]
        r[c] = s / J[c, c]


@njit(**KERNEL_HELPER)
def wheel_positions(t1, motion, xw):
    """Positions of the wheels at time t1 [m]."""
    for j in range(xw.shape[0]):
        xw[j] = motion.x_lead0 + motion.sgn * (motion.speed * t1 - motion.offsets[j])


@njit(**KERNEL_HELPER)
def wheel_profile(x, j, wheels):
    """Wheel j's own profile (a flat) where it touches the rail at x, a revolution
    repeating every ``roll_s[-1]`` of rolled distance [m]."""
    period = wheels.roll_s[wheels.roll_s.shape[0] - 1]
    s = wheels.roll_sgn * (x - wheels.roll_x0[j])
    s -= period * np.floor(s / period)
    return interp(s, wheels.roll_s, wheels.roll_y[j])


@njit(**KERNEL_HELPER)
def wheel_geometry(xw, wheels, cols, col_lo, shape, dofs, rnum, crail, cloc, eta):
    """Shape functions, rail DoFs, rail compliance matrix and irregularity per wheel.

    ``cols[r]`` holds column r of the implicit matrix's inverse (main-rail DoF r) on
    the band of DoFs from ``col_lo[r]``; ``crail[j, k] = N_j^T A^-1 N_k``.
    ``cloc[j]`` is the local flexibility of the rail element under the wheel: the
    deflection of a clamped element of length l under a unit load at a = xi l,
    a^3 b^3 / (3 EI l^3), which the cubic interpolation of the nodal values misses
    (without it the wheel would feel a spurious bump at every element).
    """
    nw = xw.shape[0]
    w = cols.shape[1]
    for j in range(nw):
        e, xi, l = rail_element(xw[j], wheels.rail_x)
        rail_shape_into(xi, l, shape[j], wheels.shear)
        cloc[j] = local_flexibility(l, xi, wheels.ei, wheels.shear)
        for a in range(4):
            rnum[j, a] = 2 * e + a
            dofs[j, a] = wheels.rail_dof[2 * e + a]
        eta[j] = interp(xw[j], wheels.irr_x, wheels.irr_y)
        if wheels.roll_s.shape[0] > 0:
            eta[j] += wheel_profile(xw[j], j, wheels)
    for j in range(nw):
        for k in range(nw):
            c = 0.0
            for b in range(4):
                r = rnum[k, b]
                for a in range(4):
                    off = dofs[j, a] - col_lo[r]
                    if 0 <= off < w:
                        c += shape[j, a] * cols[r, off] * shape[k, b]
            crail[j, k] = c


@njit(**KERNEL_HELPER)
def record(k, xw, P, uw, aw, u, v, wheels, mon, fc, s0, s1, out):
    """Write step k of the histories; raise the peak contact and rail-seat forces of
    seats s0..s1 and the peak deflections of the deck nodes.

    The rail-seat force is the rail pad's, k (u_rail - u_sleeper) + c (v_rail -
    v_sleeper), compression positive (the linear pad of the assembly)."""
    nw = xw.shape[0]
    for j in range(nw):
        out.P[k, j] = P[j]
        out.uw[k, j] = uw[j]
        out.aw[k, j] = aw[j]
        out.xw[k, j] = xw[j]
    rail_x, rail_dof = wheels.rail_x, wheels.rail_dof
    for m in range(mon.sleeper.shape[0]):
        out.us[k, m] = u[mon.sleeper[m]]
        out.ub[k, m] = u[mon.ballast[m]] if mon.ballast[m] >= 0 else 0.0
        e = mon.element[m]
        if e < 0:  # not available (modal rail)
            out.M[k, m] = np.nan
            continue
        l = rail_x[e + 1] - rail_x[e]
        if wheels.shear == 0.0:
            curv = (
                (-6.0 / l**2) * u[rail_dof[2 * e]]
                + (-4.0 / l) * u[rail_dof[2 * e + 1]]
                + (6.0 / l**2) * u[rail_dof[2 * e + 2]]
                + (-2.0 / l) * u[rail_dof[2 * e + 3]]
            )
        else:  # d(rotation)/dx of the Timoshenko element at its first node
            p = 12.0 * wheels.shear / l**2
            curv = (
                (-6.0 / l**2) * u[rail_dof[2 * e]]
                + (-(4.0 + p) / l) * u[rail_dof[2 * e + 1]]
                + (6.0 / l**2) * u[rail_dof[2 * e + 2]]
                + (-(2.0 - p) / l) * u[rail_dof[2 * e + 3]]
            ) / (1.0 + p)
        out.M[k, m] = -wheels.ei * curv
    for m in range(mon.deck.shape[0]):
        if u[mon.deck[m]] > mon.deck_peak[m]:
            mon.deck_peak[m] = u[mon.deck[m]]
    seat_x, peak = mon.seat_x, mon.peak
    for i in range(s0, s1):
        best, jb = 1e300, 0
        for j in range(nw):
            dx = abs(seat_x[i] - xw[j])
            if dx < best:
                best, jb = dx, j
        if fc[i] > peak[i, jb]:
            peak[i, jb] = fc[i]
        r, q = mon.pad_rail[i], mon.pad_sleeper[i]
        if r >= 0:
            f = mon.pad_k[i] * (u[r] - u[q]) + mon.pad_c[i] * (v[r] - v[q])
            if f > mon.pad_peak[i, jb]:
                mon.pad_peak[i, jb] = f


@njit(**KERNEL_HELPER)
def band_solve_local(lrow, lcol, rhs, out, lo, hi, eps):
    """Solve L L^T x = rhs for a right-hand side that vanishes outside [lo, hi).

    Exact in exact arithmetic up to the truncation: the forward sweep starts at lo
    (y = 0 before it) and stops past hi once b + 1 rows in a row are below ``eps``
    of the largest |y|; the backward sweep likewise stops below lo. The implicit
    matrix is dominated by mass / dt^2, so the solution decays within a few metres
    and the sweeps cover only the part of the track that moves. ``out`` must be zero
    on entry outside [lo, hi); returns the range (start, end) where x was computed.
    """
    n = rhs.shape[0]
    b = lrow.shape[1] - 1
    ymax = 0.0
    quiet = 0
    i = lo
    while i < n:
        s = rhs[i] if i < hi else 0.0
        k0 = b - (i - lo) if i - lo < b else 0
        for k in range(k0, b):
            s -= lrow[i, k] * out[i - b + k]
        y = s / lrow[i, b]
        out[i] = y
        ay = abs(y)
        if ay > ymax:
            ymax = ay
        i += 1
        if i > hi:
            quiet = quiet + 1 if ay <= eps * ymax else 0
            if quiet > b:
                break
    end = i
    xmax = 0.0
    quiet = 0
    i = end - 1
    while i >= 0:
        s = out[i] if i >= lo else 0.0
        k1 = end - 1 - i if end - 1 - i < b else b
        for k in range(1, k1 + 1):
            s -= lcol[i, k] * out[i + k]
        x = s / lcol[i, 0]
        out[i] = x
        ax = abs(x)
        if ax > xmax:
            xmax = ax
        if i < lo:
            quiet = quiet + 1 if ax <= eps * xmax else 0
            if quiet > b:
                break
        i -= 1
    start = i if i > 0 else 0
    return start, end


@njit(**KERNEL_HELPER)
def seat_range(c_s, lo, hi):
    """Seats whose sleeper DoF lies in [lo, hi) (sleeper DoFs increase with the seat)."""
    n = c_s.shape[0]
    a, b_ = 0, n
    while a < b_:
        m = (a + b_) // 2
        if c_s[m] < lo:
            a = m + 1
        else:
            b_ = m
    s0 = a
    a, b_ = s0, n
    while a < b_:
        m = (a + b_) // 2
        if c_s[m] < hi:
            a = m + 1
        else:
            b_ = m
    return s0, a


@njit(**KERNEL_HELPER)
def add_columns(u, cols, col_lo, shape, rnum, dp):
    """u += A^-1 sum_j N_j dp_j with the windowed columns."""
    w = cols.shape[1]
    n = u.shape[0]
    for j in range(dp.shape[0]):
        if dp[j] == 0.0:
            continue
        for a in range(4):
            r = rnum[j, a]
            c = shape[j, a] * dp[j]
            lo = col_lo[r]
            hi = lo + w if lo + w < n else n
            for q in range(lo, hi):
                u[q] += c * cols[r, q - lo]


@njit(cache=True)
def rail_columns(lrow, lcol, rail_dof, rel_tol):
    """Windowed columns of A^-1 for the DoFs ``rail_dof`` (see
    :func:`tracktransition.dynamics.system.rail_columns`), by local solves.

    One solve per column: its values over the solved range are kept until the widest
    window, which every column's band takes, is known.
    """
    n = lrow.shape[0]
    nr = rail_dof.shape[0]
    rhs = np.zeros(n)
    x = np.zeros(n)
    lo = np.empty(nr, np.int64)
    hi = np.empty(nr, np.int64)
    sa = np.empty(nr, np.int64)
    sb = np.empty(nr, np.int64)
    off = np.zeros(nr + 1, np.int64)
    kept = np.empty(64 * nr + 1)
    for r in range(nr):
        d = rail_dof[r]
        rhs[d] = 1.0
        a, b = band_solve_local(lrow, lcol, rhs, x, d, d + 1, 1e-3 * rel_tol)
        rhs[d] = 0.0
        big = 0.0
        for k in range(a, b):
            big = max(big, abs(x[k]))
        first, last = b, a
        for k in range(a, b):
            if abs(x[k]) > rel_tol * big:
                first = min(first, k)
                last = max(last, k)
        lo[r], hi[r] = first, last
        sa[r], sb[r] = a, b
        off[r + 1] = off[r] + (b - a)
        if off[r + 1] > kept.shape[0]:
            grown = np.empty(max(2 * kept.shape[0], off[r + 1]))
            for k in range(off[r]):  # a loop, not a slice copy: less to compile
                grown[k] = kept[k]
            kept = grown
        for k in range(a, b):
            kept[off[r] + k - a] = x[k]
            x[k] = 0.0
    w = 1
    for r in range(nr):
        w = max(w, hi[r] - lo[r] + 1)
    cols = np.zeros((nr, w))
    for r in range(nr):
        start = min(lo[r], max(0, n - w))
        lo[r] = start
        for k in range(max(start, sa[r]), min(n, start + w, sb[r])):
            cols[r, k - start] = kept[off[r] + k - sa[r]]
    return cols, lo
