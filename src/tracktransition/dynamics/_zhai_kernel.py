"""Zhai's explicit step loop (algorithm 1) as a numba kernel; its caller is
:mod:`tracktransition.dynamics.zhai`."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._jit import njit
from ..track.elements import element_forces
from ._kernels import (
    CONTACT_FAILED,
    DIVERGED,
    OK,
    band_solve,
    record,
    solve_contact,
    wheel_geometry,
    wheel_positions,
)

__all__ = ["Explicit", "VehicleExplicit", "ZhaiState", "zhai_run"]


class Explicit(NamedTuple):
    """The track for the explicit method: band Cholesky factor of the mass matrix
    (bandwidth 0 when diagonal), K and C on a shared CSR pattern, self-weight, and
    with a modal rail the mode shapes ``phi`` (n_rail_dof, n_modes) that map the first
    unknowns to the rail's nodal DoFs (no columns: a nodal rail)."""

    mrow: np.ndarray
    mcol: np.ndarray
    ip: np.ndarray
    ix: np.ndarray
    K: np.ndarray
    C: np.ndarray
    fg: np.ndarray
    phi: np.ndarray


class VehicleExplicit(NamedTuple):
    """The vehicle's matrices, ``Mvi`` the inverse of its mass matrix."""

    Mvi: np.ndarray
    K: np.ndarray
    C: np.ndarray
    f: np.ndarray
    B: np.ndarray


class ZhaiState(NamedTuple):
    """Track (u, v, a, a_prev), vehicle (uv, vv, av, av_prev), wheel-rail forces P,
    element forces g, fc, ff, contact states and scratch; updated in place."""

    u: np.ndarray
    v: np.ndarray
    a: np.ndarray
    a_prev: np.ndarray
    uv: np.ndarray
    vv: np.ndarray
    av: np.ndarray
    av_prev: np.ndarray
    P: np.ndarray
    g: np.ndarray
    fc: np.ndarray
    ff: np.ndarray
    cstate: np.ndarray
    fslope: np.ndarray
    fseg: np.ndarray


@njit(cache=True)
def zhai_run(i0, i1, dt, psi, phi, motion, mat, el, wheels, veh, st, mon, out):
    """Zhai's explicit method (eqs. 6-7), steps i0..i1; the first step (i = 0) with
    psi = phi = 0. Returns (status, step)."""
    u, v, a, a_prev = st.u, st.v, st.a, st.a_prev
    uv, vv, av, av_prev, P, g = st.uv, st.vv, st.av, st.av_prev, st.P, st.g
    K_ip, K_ix, K_d, C_d, fg, phim = mat.ip, mat.ix, mat.K, mat.C, mat.fg, mat.phi
    Mvi, Kv, Cv, fv, Bv = veh.Mvi, veh.K, veh.C, veh.f, veh.B
    G = motion.hertz_g
    nm = phim.shape[1]
    n = u.shape[0]
    nv = uv.shape[0]
    nw = motion.offsets.shape[0]
    rhs = np.empty(n)
    xw = np.empty(nw)
    shape = np.empty((nw, 4))
    dofs = np.empty((nw, 4), np.int64)
    rnum = np.empty((nw, 4), np.int64)
    crail = np.empty((nw, nw))
    cloc = np.empty(nw)
    eta = np.empty(nw)
    wv = np.empty(nw)
    one = np.empty((1, 1))
    d1 = np.empty(1)
    g1 = np.empty(1)
    p1 = np.empty(1)
    rv = np.empty(nv)
    nocols = np.zeros((1, 1))
    nolo = np.full(2 * wheels.rail_x.shape[0], n + 10, np.int64)
    for i in range(i0, i1):
        ps, ph = (psi, phi) if i > 0 else (0.0, 0.0)
        t1 = (i + 1) * dt
        for k in range(n):
            du = dt * v[k] + (0.5 + ps) * dt**2 * a[k] - ps * dt**2 * a_prev[k]
            v[k] += (1.0 + ph) * dt * a[k] - ph * dt * a_prev[k]
            u[k] += du
            a_prev[k] = a[k]
        for p_ in range(nv):
            du = dt * vv[p_] + (0.5 + ps) * dt**2 * av[p_] - ps * dt**2 * av_prev[p_]
            vv[p_] += (1.0 + ph) * dt * av[p_] - ph * dt * av_prev[p_]
            uv[p_] += du
            av_prev[p_] = av[p_]
        wheel_positions(t1, motion, xw)
        wheel_geometry(xw, wheels, nocols, nolo, shape, dofs, rnum, crail, cloc, eta)
        for j in range(nw):
            s = 0.0
            for q in range(nv):
                s += Bv[j, q] * uv[q]
            wv[j] = s
            r = 0.0
            for q in range(4):
                if nm == 0:
                    r += shape[j, q] * u[dofs[j, q]]
                else:
                    rr = rnum[j, q]
                    for k in range(nm):
                        r += shape[j, q] * phim[rr, k] * u[k]
            # P = H(d - cloc P): the element's local flexibility, solved by Newton
            d1[0] = s - r - eta[j]
            one[0, 0] = cloc[j]
            g1[0] = G[j]
            p1[0] = P[j]
            if not solve_contact(d1, one, g1, p1):
                return CONTACT_FAILED, i
            P[j] = p1[0]
        element_forces(u, v, el, False, False, st.cstate, g, st.fc, st.ff, st.fslope, st.fseg)
        chk = 0.0
        for r in range(n):
            sm = 0.0
            for q in range(K_ip[r], K_ip[r + 1]):
                col = K_ix[q]
                sm += K_d[q] * u[col] + C_d[q] * v[col]
            rhs[r] = fg[r] - sm - g[r]
            chk += abs(u[r])
        # NaN and inf fail the comparison too: no ufunc to type and lower
        if not chk <= 1e3 * n:
            return DIVERGED, i
        for j in range(nw):
            for q in range(4):
                if nm == 0:
                    rhs[dofs[j, q]] += shape[j, q] * P[j]
                else:
                    rr = rnum[j, q]
                    for k in range(nm):
                        rhs[k] += shape[j, q] * phim[rr, k] * P[j]
        band_solve(mat.mrow, mat.mcol, rhs, a)
        for p_ in range(nv):
            s = fv[p_]
            for q in range(nv):
                s -= Kv[p_, q] * uv[q] + Cv[p_, q] * vv[q]
            for j in range(nw):
                s -= Bv[j, p_] * P[j]
            rv[p_] = s
        for p_ in range(nv):
            s = 0.0
            for q in range(nv):
                s += Mvi[p_, q] * rv[q]
            av[p_] = s
        for j in range(nw):
            s = 0.0
            for q in range(nv):
                s += Bv[j, q] * av[q]
            eta[j] = s
        record(i - i0, xw, P, wv, eta, u, v, wheels, mon, st.fc, 0, mon.seat_x.shape[0], out)
    return OK, i1
