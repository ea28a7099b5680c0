"""The track's force elements, each defined once: the linear two-node spring, the
sleeper-support contact of eq. (2) and the piecewise-linear fastening curve.

The static Newton solver, both time integrators (and the modal rail) and the
calibration all use these definitions; the numba functions run as plain Python with
``NUMBA_DISABLE_JIT=1``.

Sign conventions: z downwards positive; an element between DoF a (above) and DoF b
(below, or -1 for the ground) is deformed by d = u_a - u_b, compression positive,
and pushes a up (+F on a's equation as an internal force) and b down.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._jit import njit

__all__ = [
    "spring_triplets",
    "NonlinearElements",
    "contact_force",
    "curve_force",
    "element_forces",
    "update_element_forces",
    "element_states",
    "curve_slopes",
]


def spring_triplets(a, b, k) -> tuple[list, list, list]:
    """COO triplets of linear springs k between DoFs a and b (b = -1: to the ground).

    Returns (rows, cols, values) as lists of arrays, in the order (a, a), (b, b),
    (a, b), (b, a), ready to be concatenated into a sparse matrix (duplicates add).

    Parameters
    ----------
    a, b : DoF indices, same length (b may hold -1)
    k : stiffness (or damping) of each spring [N/m] or [N s/m]
    """
    a, b = np.asarray(a), np.asarray(b)
    k = np.broadcast_to(np.asarray(k, float), a.shape)
    g = b >= 0
    return ([a, b[g], a[g], b[g]], [a, b[g], b[g], a[g]], [k, k[g], -k[g], -k[g]])


class NonlinearElements(NamedTuple):
    """Tables of the non-linear elements, in a DoF numbering (arrays and scalars only).

    Contacts (one per rail seat, eq. 2): sleeper DoF ``c_s`` over support DoF ``c_b``
    (-1: rigid ground), stiffness ``c_k`` [N/m], damping ``c_c`` [N s/m], support
    offset ``c_gap`` [m] (delta_sb: the contact closes when u_s - u_b >= c_gap).
    Curves (auxiliary-rail fastenings): rail DoF ``f_r`` over sleeper DoF ``f_s``,
    curve points ``cd[f_c0:f_c1]`` [m], ``cf[f_c0:f_c1]`` [N]; ``f_ref`` [N/m] is the
    slope an implicit matrix holds for the element (0 when none).
    """

    c_s: np.ndarray
    c_b: np.ndarray
    c_k: np.ndarray
    c_c: np.ndarray
    c_gap: np.ndarray
    f_r: np.ndarray
    f_s: np.ndarray
    f_ref: np.ndarray
    f_c0: np.ndarray
    f_c1: np.ndarray
    cd: np.ndarray
    cf: np.ndarray

    def renumbered(self, new: np.ndarray) -> NonlinearElements:
        """The same elements with every DoF d replaced by ``new[d]`` (-1 stays -1).

        Parameters
        ----------
        new : new index of every old DoF [-]
        """
        new = np.asarray(new, np.int64)
        m = lambda d: np.where(d >= 0, new[np.maximum(d, 0)], -1).astype(np.int64)  # noqa: E731
        return self._replace(c_s=m(self.c_s), c_b=m(self.c_b), f_r=m(self.f_r), f_s=m(self.f_s))


@njit(cache=True)
def contact_force(d, dv, k, c, gap):
    """Sleeper-support contact, eq. (2): force [N] and whether it is closed.

    F = k (d - gap) + c d' while the contact is closed: d >= gap and the force does
    not pull (F >= 0); otherwise F = 0 (the sleeper hangs, or lifts off faster than
    the spring-damper would follow).

    Parameters
    ----------
    d : compression u_sleeper - u_support [m]
    dv : its rate [m/s]
    k, c : contact stiffness [N/m] and damping [N s/m]
    gap : support offset delta_sb [m]

    Notes
    -----
    Eq. (2) of the dissertation.
    """
    f = k * (d - gap) + c * dv
    closed = d >= gap and f >= 0.0
    return f, closed


@njit(cache=True)
def curve_force(d, cd, cf, c0, c1):
    """Piecewise-linear curve (points c0..c1-1 of cd, cf), end segments extended.

    Parameters
    ----------
    d : deformation, rail relative to sleeper, downwards positive [m]
    cd : deflections of the curve points of all curves [m]
    cf : forces of the curve points of all curves, compression positive [N]
    c0, c1 : this curve's points are ``cd[c0:c1]``, ``cf[c0:c1]`` [-]

    Returns
    -------
    force, slope, segment : force [N], slope [N/m] and segment index j from c0 [-]
    """
    j = c0
    while j < c1 - 2 and d >= cd[j + 1]:
        j += 1
    slope = (cf[j + 1] - cf[j]) / (cd[j + 1] - cd[j])
    return cf[j] + slope * (d - cd[j]), slope, j - c0


@njit(cache=True)
def element_forces(u, v, el, subtract_reference, freeze, state, g, fc, ff, fslope, fseg):
    """Internal force vector ``g`` of all non-linear elements (zeroed first).

    ``state[i]`` (1 closed, 0 open) is set from eq. (2), or with ``freeze`` taken as
    given, so that an implicit step's iterations do not chatter across the jump of
    the damping force where the gap closes; a frozen closed contact keeps its linear
    law. With ``subtract_reference`` the linear part an implicit matrix holds
    (contact closed: k d + c d'; fastening: f_ref d) is taken off, so that ``g`` is the
    pseudo-force correcting it.

    Parameters
    ----------
    u : displacement of all DoFs [m, rad]
    v : velocity of all DoFs [m/s, rad/s]
    el : the element tables
    subtract_reference : take off the linear part an implicit matrix holds
    freeze : take the contact states ``state`` as given instead of setting them
    state : contact state per seat, 1 closed, 0 open (int8, in and out)
    g : internal force vector, overwritten [N]
    fc : contact forces (>= 0), overwritten [N]
    ff : fastening forces, overwritten [N]
    fslope : fastening slopes, overwritten [N/m]
    fseg : fastening curve segments, overwritten [-]

    Notes
    -----
    The contact law of eq. (2), see :func:`contact_force`.
    """
    g[:] = 0.0
    for i in range(el.c_s.shape[0]):
        s, b = el.c_s[i], el.c_b[i]
        d = u[s]
        dv = v[s]
        if b >= 0:
            d -= u[b]
            dv -= v[b]
        f, closed = contact_force(d, dv, el.c_k[i], el.c_c[i], el.c_gap[i])
        if not freeze:
            state[i] = 1 if closed else 0
        if state[i] == 0:
            f = 0.0
        fc[i] = f if f > 0.0 else 0.0
        if subtract_reference:
            f -= el.c_k[i] * d + el.c_c[i] * dv
        g[s] += f
        if b >= 0:
            g[b] -= f
    for i in range(el.f_r.shape[0]):
        r, s = el.f_r[i], el.f_s[i]
        d = u[r] - u[s]
        f, slope, j = curve_force(d, el.cd, el.cf, el.f_c0[i], el.f_c1[i])
        ff[i] = f
        fslope[i] = slope
        fseg[i] = j
        if subtract_reference:
            f -= el.f_ref[i] * d
        g[r] += f
        g[s] -= f


@njit(cache=True)
def update_element_forces(u, v, el, s0, s1, q0, q1, freeze, state, gc, gf, g, fc, ff):
    """Pseudo-forces of the contacts s0..s1 and fastenings q0..q1, updated in place.

    The same elements as :func:`element_forces` with the reference part taken off;
    ``gc``, ``gf`` hold each element's last pseudo-force and only its change is added
    to ``g``, so that a step works on the moving stretch of track alone.

    Parameters
    ----------
    u : displacement of all DoFs [m, rad]
    v : velocity of all DoFs [m/s, rad/s]
    el : the element tables
    s0, s1 : the contacts updated are s0..s1-1 [-]
    q0, q1 : the fastenings updated are q0..q1-1 [-]
    freeze : take the contact states ``state`` as given instead of setting them
    state : contact state per seat, 1 closed, 0 open (int8, in and out)
    gc, gf : last pseudo-force of each contact and fastening (in and out) [N]
    g : pseudo-force vector, changed in place [N]
    fc : contact forces (>= 0), updated [N]
    ff : fastening forces, updated [N]

    Returns
    -------
    dmax : the largest change of a pseudo-force [N]
    """
    dmax = 0.0
    for i in range(s0, s1):
        s, b = el.c_s[i], el.c_b[i]
        d = u[s]
        dv = v[s]
        if b >= 0:
            d -= u[b]
            dv -= v[b]
        f, closed = contact_force(d, dv, el.c_k[i], el.c_c[i], el.c_gap[i])
        if not freeze:
            state[i] = 1 if closed else 0
        if state[i] == 0:
            f = 0.0
        fc[i] = f if f > 0.0 else 0.0
        f -= el.c_k[i] * d + el.c_c[i] * dv
        delta = f - gc[i]
        if delta != 0.0:
            g[s] += delta
            if b >= 0:
                g[b] -= delta
            gc[i] = f
            if abs(delta) > dmax:
                dmax = abs(delta)
    for i in range(q0, q1):
        r, s = el.f_r[i], el.f_s[i]
        d = u[r] - u[s]
        f, _, _ = curve_force(d, el.cd, el.cf, el.f_c0[i], el.f_c1[i])
        ff[i] = f
        f -= el.f_ref[i] * d
        delta = f - gf[i]
        if delta != 0.0:
            g[r] += delta
            g[s] -= delta
            gf[i] = f
            if abs(delta) > dmax:
                dmax = abs(delta)
    return dmax


@njit(cache=True)
def element_states(u, el, closed, segment):
    """Which contacts are closed and on which curve segment each fastening lies, at rest.

    No rates: for each column of ``u`` (n_dof, m).

    Parameters
    ----------
    u : displacements, one state per column, shape (n_dof, m) [m, rad]
    el : the element tables
    closed : whether each contact is closed, shape (contacts, m), overwritten
    segment : curve segment of each fastening, shape (fastenings, m), overwritten [-]
    """
    for col in range(u.shape[1]):
        for i in range(el.c_s.shape[0]):
            s, b = el.c_s[i], el.c_b[i]
            d = u[s, col]
            if b >= 0:
                d -= u[b, col]
            _, ok = contact_force(d, 0.0, el.c_k[i], el.c_c[i], el.c_gap[i])
            closed[i, col] = ok
        for i in range(el.f_r.shape[0]):
            d = u[el.f_r[i], col] - u[el.f_s[i], col]
            _, _, j = curve_force(d, el.cd, el.cf, el.f_c0[i], el.f_c1[i])
            segment[i, col] = j


@njit(cache=True)
def curve_slopes(u, el, out):
    """Slope of each fastening curve at the state u [N/m].

    Parameters
    ----------
    u : displacement of all DoFs [m, rad]
    el : the element tables
    out : slope of each fastening, overwritten [N/m]
    """
    for i in range(el.f_r.shape[0]):
        d = u[el.f_r[i]] - u[el.f_s[i]]
        _, slope, _ = curve_force(d, el.cd, el.cf, el.f_c0[i], el.f_c1[i])
        out[i] = slope
