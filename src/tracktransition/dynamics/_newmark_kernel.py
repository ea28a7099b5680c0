"""The Newmark step loop (algorithm 2) as a numba kernel; its caller is
:mod:`tracktransition.dynamics.newmark`."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._jit import KERNEL_HELPER, njit
from ..track.elements import curve_force, update_element_forces
from ._kernels import (
    CONTACT_FAILED,
    DIVERGED,
    NONLINEAR_FAILED,
    OK,
    add_columns,
    band_solve_local,
    record,
    seat_range,
    solve_contact,
    wheel_geometry,
    wheel_positions,
)

__all__ = [
    "Implicit",
    "VehicleImplicit",
    "NewmarkState",
    "Tolerances",
    "newmark_run",
    "element_compliances",
]


class Implicit(NamedTuple):
    """The track's implicit matrix K^ = K + 2/dt C + 4/dt^2 M and what the step needs."""

    lrow: np.ndarray  #: band Cholesky factor of K^ by rows
    lcol: np.ndarray  #: ... by columns
    cols: np.ndarray  #: columns of K^-1 for the main-rail DoFs, on a band
    col_lo: np.ndarray  #: first DoF of each column's band
    ip: np.ndarray  #: CSR index pointer of the pattern shared by K, M, C
    ix: np.ndarray  #: CSR column indices
    K: np.ndarray  #: values of K on the pattern [N/m]
    M: np.ndarray  #: values of M [kg]
    C: np.ndarray  #: values of C [N s/m]
    fg: np.ndarray  #: self-weight [N]
    dof_x: np.ndarray  #: position of each unknown along the track [m]
    comp_c: np.ndarray  #: compliance of each contact's compression under K^ [m/N]
    comp_f: np.ndarray  #: the same for each fastening [m/N]


class VehicleImplicit(NamedTuple):
    """The vehicle's matrices; ``Kvi`` the inverse of its implicit matrix and ``Cw`` the
    wheels' compliance B Kvi B^T."""

    Kvi: np.ndarray
    M: np.ndarray
    C: np.ndarray
    f: np.ndarray
    B: np.ndarray
    Cw: np.ndarray


class NewmarkState(NamedTuple):
    """Track (u, v, a), vehicle (uv, vv, av), wheel-rail forces P, the pseudo-forces
    (total ``g``; per contact ``gc`` and fastening ``gf``), element forces (``fc``,
    ``ff``), contact states and the moving DoF range ``active``; updated in place."""

    u: np.ndarray
    v: np.ndarray
    a: np.ndarray
    uv: np.ndarray
    vv: np.ndarray
    av: np.ndarray
    P: np.ndarray
    g: np.ndarray
    gc: np.ndarray
    gf: np.ndarray
    fc: np.ndarray
    ff: np.ndarray
    cstate: np.ndarray
    active: np.ndarray
    gc_last: np.ndarray  #: each contact's pseudo-force one step before its last update
    gf_last: np.ndarray  #: the same for each fastening
    c_step: np.ndarray  #: the step of each contact's last update
    f_step: np.ndarray  #: the same for each fastening
    gc_prev: np.ndarray  #: each contact's pseudo-force before the iteration's update
    gf_prev: np.ndarray  #: the same for each fastening


class Tolerances(NamedTuple):
    """tol_g: pseudo-force change accepted in a step [N]; eps: band-solve truncation;
    eps_rest: increment below which the track is at rest; max_iter per step; wake:
    distance beyond the outermost wheels from which the track is held at rest [m]."""

    tol_g: float
    eps: float
    eps_rest: float
    max_iter: int
    wake: float


@njit(**KERNEL_HELPER)
def predict_pseudo_forces(step, s0, s1, q0, q1, el, g, gc, gf, gc_last, gf_last, c_step, f_step):
    """Extrapolate the pseudo-forces of the elements s0..s1, q0..q1 to this step.

    An element updated in the last step moves on by its last change, so that the
    first solve of the step starts near its fixed point; one not updated then keeps
    its value. The iteration of the step corrects the guess. The arrays of the state
    come one by one, not as the whole :class:`NewmarkState`: a tuple argument is taken
    apart into all its arrays at each call, for LLVM to put together again.
    """
    for i in range(s0, s1):
        d = gc[i] - gc_last[i] if c_step[i] == step - 1 else 0.0
        gc_last[i] = gc[i]
        c_step[i] = step
        if d != 0.0:
            gc[i] += d
            g[el.c_s[i]] += d
            if el.c_b[i] >= 0:
                g[el.c_b[i]] -= d
    for i in range(q0, q1):
        d = gf[i] - gf_last[i] if f_step[i] == step - 1 else 0.0
        gf_last[i] = gf[i]
        f_step[i] = step
        if d != 0.0:
            gf[i] += d
            g[el.f_r[i]] += d
            g[el.f_s[i]] -= d


@njit(cache=True)
def element_compliances(lrow, lcol, a, b, eps):
    """e^T K^-1 e for the relative displacement e = u[a] - u[b] of each element
    (b < 0: u[a] alone), from the band factor of K^ [m/N]."""
    n = lrow.shape[0]
    out = np.empty(a.shape[0])
    rhs = np.zeros(n)
    x = np.zeros(n)
    for i in range(a.shape[0]):
        lo = a[i] if b[i] < 0 or a[i] < b[i] else b[i]
        hi = (a[i] if b[i] < 0 or a[i] > b[i] else b[i]) + 1
        rhs[a[i]] = 1.0
        if b[i] >= 0:
            rhs[b[i]] = -1.0
        s0, s1 = band_solve_local(lrow, lcol, rhs, x, lo, hi, 1e-3 * eps)
        out[i] = x[a[i]] - (x[b[i]] if b[i] >= 0 else 0.0)
        for k in range(s0, s1):
            x[k] = 0.0
        rhs[a[i]] = 0.0
        if b[i] >= 0:
            rhs[b[i]] = 0.0
    return out


@njit(**KERNEL_HELPER)
def newton_scaling(u, el, s0, s1, q0, q1, c1, comp_c, comp_f, g, gc, gf, gc_prev, gf_prev, cstate):
    """Scale each element's pseudo-force change of the iteration by 1 / (1 + g' c).

    g' is the derivative of the element's pseudo-force by its deformation (an open
    contact: -(k + 2/dt c), since the matrix holds its closed law; a fastening: its
    curve's slope less the reference slope) and c its compliance under K^: the
    Newton step of each element's own fixed point, so that a hanging sleeper or a
    fastening off its reference slope converges in a few iterations, not tens.
    ``comp_c``, ``comp_f`` are :class:`Implicit`'s, the other arrays the state's.
    """
    for i in range(s0, s1):
        d = gc[i] - gc_prev[i]
        if d == 0.0 or cstate[i] == 1:
            continue
        den = 1.0 - (el.c_k[i] + c1 * el.c_c[i]) * comp_c[i]
        extra = d * (1.0 / max(den, 0.05) - 1.0)
        gc[i] += extra
        g[el.c_s[i]] += extra
        if el.c_b[i] >= 0:
            g[el.c_b[i]] -= extra
    for i in range(q0, q1):
        d = gf[i] - gf_prev[i]
        if d == 0.0:
            continue
        _, slope, _ = curve_force(u[el.f_r[i]] - u[el.f_s[i]], el.cd, el.cf, el.f_c0[i], el.f_c1[i])
        den = 1.0 + (slope - el.f_ref[i]) * comp_f[i]
        extra = d * (1.0 / max(den, 0.05) - 1.0)
        gf[i] += extra
        g[el.f_r[i]] += extra
        g[el.f_s[i]] -= extra


@njit(**KERNEL_HELPER)
def resolve_changes(lrow, lcol, el, s0, s1, q0, q1, gc, gf, gc_prev, gf_prev, rhs, du, x, slo, shi,
                    eps):  # fmt: skip
    """du -= K^-1 dg for the change dg of the pseudo-forces of contacts s0..s1 and
    fastenings q0..q1 in the last update (``gc``, ``gf`` against ``gc_prev``, ``gf_prev``), by a
    local solve around the elements that changed. Returns the range of du, widened
    where the correction reaches beyond it."""
    clo, chi = rhs.shape[0], np.int64(0)
    for i in range(s0, s1):
        if gc[i] != gc_prev[i]:
            for k in (el.c_s[i], el.c_b[i]):
                if k >= 0:
                    clo, chi = min(clo, k), max(chi, k + 1)
    for i in range(q0, q1):
        if gf[i] != gf_prev[i]:
            clo = min(clo, el.f_r[i], el.f_s[i])
            chi = max(chi, el.f_r[i] + 1, el.f_s[i] + 1)
    if chi <= clo:
        return slo, shi
    rhs[clo:chi] = 0.0
    for i in range(s0, s1):
        d = gc[i] - gc_prev[i]
        rhs[el.c_s[i]] -= d
        if el.c_b[i] >= 0:
            rhs[el.c_b[i]] += d
    for i in range(q0, q1):
        d = gf[i] - gf_prev[i]
        rhs[el.f_r[i]] -= d
        rhs[el.f_s[i]] += d
    a, b = band_solve_local(lrow, lcol, rhs, x, clo, chi, eps)
    if a < slo:
        du[a:slo] = 0.0
        slo = a
    if b > shi:
        du[shi:b] = 0.0
        shi = b
    for k in range(a, b):
        du[k] += x[k]
        x[k] = 0.0
    return slo, shi


@njit(**KERNEL_HELPER)
def rest_range(du, slo, shi, lo, hi, dmax, eps_rest, dof_x, xw, wake):
    """The unknowns that keep moving after a step: where the increment exceeds
    ``eps_rest`` of its largest, and no farther than ``wake`` from the outermost
    wheels (the far wake and the track far ahead are held at rest)."""
    new_lo, new_hi = shi, slo
    for k in range(slo, shi):
        if abs(du[k]) > eps_rest * dmax:
            new_lo = k
            break
    for k in range(shi - 1, slo - 1, -1):
        if abs(du[k]) > eps_rest * dmax:
            new_hi = k + 1
            break
    if new_hi <= new_lo:
        new_lo, new_hi = lo, hi
    x_min, x_max = xw[0], xw[0]  # a loop, not xw.min(): less to compile
    for x in xw:
        x_min, x_max = min(x_min, x), max(x_max, x)
    x_rear, x_front = x_min - wake, x_max + wake
    while new_lo < new_hi and dof_x[new_lo] < x_rear:
        new_lo += 1
    while new_hi > new_lo and dof_x[new_hi - 1] > x_front:
        new_hi -= 1
    return new_lo, new_hi


@njit(cache=True)
def newmark_run(i0, i1, dt, motion, mat, el, wheels, veh, tol, st, mon, out):
    """Newmark average acceleration (eqs. 4-5, beta = 1/4, gamma = 1/2), steps i0..i1.

    Incremental form K^ du = f - g - K u + M (4/dt v + a) + C v + N^T P, solved only
    over the part of the track that moves (:func:`band_solve_local`); ``st.active``
    holds that DoF range between calls. Per step one band solve with the wheel-rail
    forces and pseudo-forces of the last step; the wheel-rail forces by Newton with
    the exact local compliances of vehicle and rail, the track's response to their
    change added from the windowed columns of the inverse (linear superposition);
    further solves only where a non-linear element's pseudo-force moved by more than
    ``tol.tol_g`` (a gap opening or closing). Returns (status, step).
    """
    u, v, a, uv, vv, av, P = st.u, st.v, st.a, st.uv, st.vv, st.av, st.P
    g, active = st.g, st.active
    lrow, lcol, cols, col_lo = mat.lrow, mat.lcol, mat.cols, mat.col_lo
    KMC_ip, KMC_ix, K_d, M_d, C_d, fg = mat.ip, mat.ix, mat.K, mat.M, mat.C, mat.fg
    Kvi, Mv, Cv, fv, Bv, Cw = veh.Kvi, veh.M, veh.C, veh.f, veh.B, veh.Cw
    c_s, f_s = el.c_s, el.f_s
    G = motion.hertz_g
    n = u.shape[0]
    nv = uv.shape[0]
    nw = motion.offsets.shape[0]
    bw = lrow.shape[1] - 1
    wcol = cols.shape[1]
    c0, c1, c2 = 4.0 / dt**2, 2.0 / dt, 4.0 / dt
    rt = np.zeros(n)
    rhs = np.zeros(n)
    du = np.zeros(n)
    vt = np.zeros(n)
    xw = np.empty(nw)
    shape = np.empty((nw, 4))
    dofs = np.empty((nw, 4), np.int64)
    rnum = np.empty((nw, 4), np.int64)
    crail = np.empty((nw, nw))
    cloc = np.empty(nw)
    eta = np.empty(nw)
    A = np.empty((nw, nw))
    d0 = np.empty(nw)
    pn = np.empty(nw)
    dp = np.empty(nw)
    rv = np.empty(nv)
    uv0 = np.empty(nv)
    w0 = np.empty(nw)
    uvn = np.empty(nv)
    x = np.zeros(n)
    # one return at the end: numba releases every array of the kernel at each return,
    # a few thousand lines of IR for LLVM to take apart again per return
    status, last = OK, i1
    for i in range(i0, i1):
        t1 = (i + 1) * dt
        wheel_positions(t1, motion, xw)
        wheel_geometry(xw, wheels, cols, col_lo, shape, dofs, rnum, crail, cloc, eta)
        lo, hi = active[0], active[1]
        for j in range(nw):
            for q in range(4):
                if dofs[j, q] < lo:
                    lo = dofs[j, q]
                if dofs[j, q] + 1 > hi:
                    hi = dofs[j, q] + 1
        lo = lo - bw if lo - bw > 0 else 0
        hi = hi + bw if hi + bw < n else n
        for r in range(lo, hi):
            sm = fg[r]
            for q in range(KMC_ip[r], KMC_ip[r + 1]):
                col = KMC_ix[q]
                sm += -K_d[q] * u[col] + M_d[q] * (c2 * v[col] + a[col]) + C_d[q] * v[col]
            rt[r] = sm
        for p_ in range(nv):
            s = fv[p_]
            for q in range(nv):
                s += Mv[p_, q] * (c0 * uv[q] + c2 * vv[q] + av[q]) + Cv[p_, q] * (
                    c1 * uv[q] + vv[q]
                )
            rv[p_] = s
        for p_ in range(nv):
            s = 0.0
            for q in range(nv):
                s += Kvi[p_, q] * rv[q]
            uv0[p_] = s
        for j in range(nw):
            s = 0.0
            for q in range(nv):
                s += Bv[j, q] * uv0[q]
            w0[j] = s
            for k in range(nw):
                A[j, k] = Cw[j, k] + crail[j, k]
            A[j, j] += cloc[j]
        s0, s1 = seat_range(c_s, lo, hi)
        q0, q1 = seat_range(f_s, lo, hi)
        predict_pseudo_forces(i, s0, s1, q0, q1, el, g, st.gc, st.gf, st.gc_last, st.gf_last,
                              st.c_step, st.f_step)  # fmt: skip
        it = 0
        converged = False
        slo, shi = lo, hi
        while it < tol.max_iter:
            it += 1
            if it == 1:
                for k in range(slo, shi):
                    du[k] = 0.0
                for r in range(lo, hi):
                    rhs[r] = rt[r] - g[r]
                for j in range(nw):
                    for q in range(4):
                        rhs[dofs[j, q]] += shape[j, q] * P[j]
                slo, shi = band_solve_local(lrow, lcol, rhs, du, lo, hi, tol.eps)
            else:
                # only the pseudo-forces that moved: solve for their change alone
                slo, shi = resolve_changes(lrow, lcol, el, s0, s1, q0, q1, st.gc, st.gf, st.gc_prev,
                                           st.gf_prev, rhs, du, x, slo, shi, tol.eps)  # fmt: skip
            for j in range(nw):
                r = 0.0
                for q in range(4):
                    r += shape[j, q] * (u[dofs[j, q]] + du[dofs[j, q]])
                d = w0[j] - r - eta[j]
                for k in range(nw):
                    d += crail[j, k] * P[k]
                d0[j] = d
                pn[j] = P[j]
            if not solve_contact(d0, A, G, pn):
                status = CONTACT_FAILED
                break
            for j in range(nw):
                dp[j] = pn[j] - P[j]
                P[j] = pn[j]
                for q in range(4):
                    c_lo = col_lo[rnum[j, q]]
                    c_hi = c_lo + wcol if c_lo + wcol < n else n
                    if c_lo < slo:
                        for k in range(c_lo, slo):
                            du[k] = 0.0
                        slo = c_lo
                    if c_hi > shi:
                        for k in range(shi, c_hi):
                            du[k] = 0.0
                        shi = c_hi
            add_columns(du, cols, col_lo, shape, rnum, dp)
            for k in range(slo, shi):
                u[k] += du[k]
                vt[k] = c1 * du[k] - v[k]
            s0, s1 = seat_range(c_s, slo, shi)
            q0, q1 = seat_range(f_s, slo, shi)
            # loops, not slice copies: numba compiles a slice copy's shape check with
            # its error message, seconds of a cold start
            for k in range(s0, s1):
                st.gc_prev[k] = st.gc[k]
            for k in range(q0, q1):
                st.gf_prev[k] = st.gf[k]
            dg = update_element_forces(
                u, vt, el, s0, s1, q0, q1, it > 1, st.cstate, st.gc, st.gf, g, st.fc, st.ff
            )
            newton_scaling(u, el, s0, s1, q0, q1, c1, mat.comp_c, mat.comp_f, g, st.gc, st.gf,
                           st.gc_prev, st.gf_prev, st.cstate)  # fmt: skip
            if dg <= tol.tol_g:
                converged = True
                break
            for k in range(slo, shi):
                u[k] -= du[k]
                vt[k] = 0.0  # the next iteration may cover less: no stale velocity
        if status == OK and not converged:
            status = NONLINEAR_FAILED
        if status != OK:
            last = i
            break
        chk = 0.0
        dmax = 0.0
        for k in range(slo, shi):
            an = c0 * du[k] - c2 * v[k] - a[k]
            v[k] = vt[k]
            a[k] = an
            chk += abs(u[k])
            if abs(du[k]) > dmax:
                dmax = abs(du[k])
        # NaN and inf fail the comparison too: no ufunc to type and lower
        if not chk <= 1e3 * n:
            status, last = DIVERGED, i
            break
        # the range follows the vehicle and leaves the wake behind
        new_lo, new_hi = rest_range(du, slo, shi, lo, hi, dmax, tol.eps_rest, mat.dof_x, xw,
                                    tol.wake)  # fmt: skip
        for k in range(min(active[0], slo), max(active[1], shi)):
            if k < new_lo or k >= new_hi:
                v[k] = 0.0
                a[k] = 0.0
                vt[k] = 0.0
        active[0], active[1] = new_lo, new_hi
        for p_ in range(nv):
            s = uv0[p_]
            for q in range(nv):
                for j in range(nw):
                    s -= Kvi[p_, q] * Bv[j, q] * P[j]
            uvn[p_] = s
        for p_ in range(nv):
            an = c0 * (uvn[p_] - uv[p_]) - c2 * vv[p_] - av[p_]
            vv[p_] = c1 * (uvn[p_] - uv[p_]) - vv[p_]
            av[p_] = an
            uv[p_] = uvn[p_]
        for j in range(nw):
            s1_, s2_ = 0.0, 0.0
            for q in range(nv):
                s1_ += Bv[j, q] * uv[q]
                s2_ += Bv[j, q] * av[q]
            w0[j] = s1_
            eta[j] = s2_
        s0, s1 = seat_range(c_s, slo, shi)
        record(i - i0, xw, P, w0, eta, u, v, wheels, mon, st.fc, s0, s1, out)
        out.it[i - i0] = it
    return status, last
