"""Numba kernels of the time integrators: arrays and scalars only.

With ``NUMBA_DISABLE_JIT=1`` the same functions run as plain Python (slowly), for
debugging.
"""

from __future__ import annotations

import numpy as np
from numba import njit

# status codes returned by the step loops
OK, DIVERGED, CONTACT_FAILED, NONLINEAR_FAILED = 0, 1, 2, 3


@njit(cache=True)
def csr_matvec(indptr, indices, data, x, out):
    """out = A x for a CSR matrix."""
    for i in range(len(indptr) - 1):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            s += data[k] * x[indices[k]]
        out[i] = s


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


@njit(cache=True)
def curve_force(d, cd, cf, c0, c1):
    """Piecewise-linear curve (points c0..c1-1 of cd, cf), end segments extended.

    Returns (force, slope).
    """
    j = c0
    while j < c1 - 2 and d >= cd[j + 1]:
        j += 1
    slope = (cf[j + 1] - cf[j]) / (cd[j + 1] - cd[j])
    return cf[j] + slope * (d - cd[j]), slope


@njit(cache=True)
def track_nonlinear(u, v, c_s, c_b, c_k, c_c, c_gap, f_r, f_s, f_ref, f_c0, f_c1, cd, cf,
                    subtract_reference, freeze, state, g, fc, ff):
    """Forces of the sleeper-support contacts (eq. 2) and auxiliary fastenings.

    Contact: F = k (d - gap) + c d' while d = u_s - u_b >= gap, never pulling (F >= 0).
    ``state[i]`` (1 closed, 0 open) is set from that rule, or with ``freeze`` taken as
    given, so that an implicit step's iterations do not chatter across the jump of the
    damping force where the gap closes; a frozen closed contact keeps its linear law.
    With ``subtract_reference`` the reference linear part that the implicit matrix
    holds (contact closed: k d + c d'; fastening: f_ref d) is taken off, so ``g`` is
    the pseudo-force that corrects it. ``fc`` gets the contact forces (>= 0).
    """
    g[:] = 0.0
    for i in range(c_s.shape[0]):
        s, b = c_s[i], c_b[i]
        d = u[s]
        dv = v[s]
        if b >= 0:
            d -= u[b]
            dv -= v[b]
        f = c_k[i] * (d - c_gap[i]) + c_c[i] * dv
        if not freeze:
            state[i] = 1 if (d >= c_gap[i] and f > 0.0) else 0
        if state[i] == 0:
            f = 0.0
        fc[i] = f if f > 0.0 else 0.0
        if subtract_reference:
            f -= c_k[i] * d + c_c[i] * dv
        g[s] += f
        if b >= 0:
            g[b] -= f
    for i in range(f_r.shape[0]):
        r, s = f_r[i], f_s[i]
        d = u[r] - u[s]
        f, _ = curve_force(d, cd, cf, f_c0[i], f_c1[i])
        ff[i] = f
        if subtract_reference:
            f -= f_ref[i] * d
        g[r] += f
        g[s] -= f


@njit(cache=True)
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


@njit(cache=True)
def hermite4(xi, l, out):
    out[0] = 1 - 3 * xi**2 + 2 * xi**3
    out[1] = l * (xi - 2 * xi**2 + xi**3)
    out[2] = 3 * xi**2 - 2 * xi**3
    out[3] = l * (-xi**2 + xi**3)


@njit(cache=True)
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


@njit(cache=True)
def solve_contact(d0, A, G, p):
    """Hertz forces P with P = ((d0 - A P) / G)^1.5 for compression > 0, else 0.

    d0: compression with no contact force [m]; A: compliance matrix [m/N].
    Newton from the start value in p (overwritten). Returns True on convergence.
    """
    nw = d0.shape[0]
    J = np.empty((nw, nw))
    r = np.empty(nw)
    for it in range(50):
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
        dp = np.linalg.solve(J, r)
        for j in range(nw):
            p[j] -= dp[j]
            if p[j] < 0.0:
                p[j] = 0.0
    return False


@njit(cache=True)
def wheel_geometry(xw, rail_x, rail_dof, cols, col_lo, irr_x, irr_y, ei, shape, dofs, rnum,
                   crail, cloc, eta):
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
        e, xi, l = rail_element(xw[j], rail_x)
        hermite4(xi, l, shape[j])
        cloc[j] = l**3 * xi**3 * (1.0 - xi) ** 3 / (3.0 * ei)
        for a in range(4):
            rnum[j, a] = 2 * e + a
            dofs[j, a] = rail_dof[2 * e + a]
        eta[j] = interp(xw[j], irr_x, irr_y)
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


@njit(cache=True)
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
def record(k, xw, P, uw, aw, u, mon_s, mon_b, mon_e, rail_dof, rail_x, ei, fc, seat_x,
           peak, s0, s1, out_P, out_uw, out_aw, out_xw, out_us, out_ub, out_M):
    nw = xw.shape[0]
    for j in range(nw):
        out_P[k, j] = P[j]
        out_uw[k, j] = uw[j]
        out_aw[k, j] = aw[j]
        out_xw[k, j] = xw[j]
    for m in range(mon_s.shape[0]):
        out_us[k, m] = u[mon_s[m]]
        out_ub[k, m] = u[mon_b[m]] if mon_b[m] >= 0 else 0.0
        e = mon_e[m]
        if e < 0:  # not available (modal rail)
            out_M[k, m] = np.nan
            continue
        l = rail_x[e + 1] - rail_x[e]
        curv = ((-6.0 / l**2) * u[rail_dof[2 * e]] + (-4.0 / l) * u[rail_dof[2 * e + 1]]
                + (6.0 / l**2) * u[rail_dof[2 * e + 2]] + (-2.0 / l) * u[rail_dof[2 * e + 3]])
        out_M[k, m] = -ei * curv
    for i in range(s0, s1):
        best, jb = 1e300, 0
        for j in range(nw):
            dx = abs(seat_x[i] - xw[j])
            if dx < best:
                best, jb = dx, j
        if fc[i] > peak[i, jb]:
            peak[i, jb] = fc[i]


@njit(cache=True)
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


@njit(cache=True)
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


@njit(cache=True)
def nonlinear_local(u, v, c_s, c_b, c_k, c_c, c_gap, f_r, f_s, f_ref, f_c0, f_c1, cd, cf,
                    s0, s1, q0, q1, freeze, state, gc, gf, g, fc, ff):
    """Pseudo-forces of the non-linear elements of seats s0..s1 (contacts) and
    fastenings q0..q1, updated in place in g; returns the largest change [N].

    Contact: F = k (d - gap) + c d' while d = u_s - u_b >= gap, never pulling (F >= 0).
    ``state[i]`` (1 closed, 0 open) is set from that rule, or with ``freeze`` taken as
    given, so that the iterations of a step do not chatter across the jump of the
    damping force where a gap closes; a frozen closed contact keeps its linear law.
    The pseudo-force is the element force less the reference linear part that the
    implicit matrix holds (contact closed: k d + c d'; fastening: f_ref d).
    """
    dmax = 0.0
    for i in range(s0, s1):
        s, b = c_s[i], c_b[i]
        d = u[s]
        dv = v[s]
        if b >= 0:
            d -= u[b]
            dv -= v[b]
        f = c_k[i] * (d - c_gap[i]) + c_c[i] * dv
        if not freeze:
            state[i] = 1 if (d >= c_gap[i] and f > 0.0) else 0
        if state[i] == 0:
            f = 0.0
        fc[i] = f if f > 0.0 else 0.0
        f -= c_k[i] * d + c_c[i] * dv
        delta = f - gc[i]
        if delta != 0.0:
            g[s] += delta
            if b >= 0:
                g[b] -= delta
            gc[i] = f
            if abs(delta) > dmax:
                dmax = abs(delta)
    for i in range(q0, q1):
        r, s = f_r[i], f_s[i]
        d = u[r] - u[s]
        f, _ = curve_force(d, cd, cf, f_c0[i], f_c1[i])
        ff[i] = f
        f -= f_ref[i] * d
        delta = f - gf[i]
        if delta != 0.0:
            g[r] += delta
            g[s] -= delta
            gf[i] = f
            if abs(delta) > dmax:
                dmax = abs(delta)
    return dmax


@njit(cache=True)
def newmark_run(i0, i1, dt, speed, sgn, xlead0, offsets, G,
                lrow, lcol, cols, col_lo, KMC_ip, KMC_ix, K_d, M_d, C_d, fg,
                c_s, c_b, c_k, c_c, c_gap, f_r, f_s, f_ref, f_c0, f_c1, cd, cf,
                rail_x, rail_dof, ei,
                Kvi, Mv, Cv, fv, Bv, Cw, irr_x, irr_y, tol_g, eps, eps_rest, max_iter,
                u, v, a, uv, vv, av, P, g, gc, gf, fc, ff, cstate, active,
                mon_s, mon_b, mon_e, seat_x, peak,
                out_P, out_uw, out_aw, out_xw, out_us, out_ub, out_M, out_it):
    """Newmark average acceleration (eqs. 4-5, beta = 1/4, gamma = 1/2), steps i0..i1.

    Incremental form K^ du = f - g - K u + M (4/dt v + a) + C v + N^T P, solved only
    over the part of the track that moves (:func:`band_solve_local`); ``active``
    holds that DoF range between calls. Per step one band solve with the wheel-rail
    forces and pseudo-forces of the last step; the wheel-rail forces by Newton with
    the exact local compliances of vehicle and rail, the track's response to their
    change added from the windowed columns of the inverse (linear superposition);
    further solves only where a non-linear element's pseudo-force moved by more than
    ``tol_g`` (a gap opening or closing). Returns (status, step).
    """
    n = u.shape[0]
    nv = uv.shape[0]
    nw = offsets.shape[0]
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
    for i in range(i0, i1):
        t1 = (i + 1) * dt
        for j in range(nw):
            xw[j] = xlead0 + sgn * (speed * t1 - offsets[j])
        wheel_geometry(xw, rail_x, rail_dof, cols, col_lo, irr_x, irr_y, ei, shape, dofs, rnum,
                       crail, cloc, eta)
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
                s += Mv[p_, q] * (c0 * uv[q] + c2 * vv[q] + av[q]) + Cv[p_, q] * (c1 * uv[q] + vv[q])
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
        it = 0
        converged = False
        slo, shi = lo, hi
        while it < max_iter:
            it += 1
            for k in range(slo, shi):
                du[k] = 0.0
            for r in range(lo, hi):
                rhs[r] = rt[r] - g[r]
            for j in range(nw):
                for q in range(4):
                    rhs[dofs[j, q]] += shape[j, q] * P[j]
            slo, shi = band_solve_local(lrow, lcol, rhs, du, lo, hi, eps)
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
                return CONTACT_FAILED, i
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
            dg = nonlinear_local(u, vt, c_s, c_b, c_k, c_c, c_gap, f_r, f_s, f_ref, f_c0, f_c1,
                                 cd, cf, s0, s1, q0, q1, it > 1, cstate, gc, gf, g, fc, ff)
            if dg <= tol_g:
                converged = True
                break
            for k in range(slo, shi):
                u[k] -= du[k]
                vt[k] = 0.0  # the next iteration may cover less: no stale velocity
        if not converged:
            return NONLINEAR_FAILED, i
        chk = 0.0
        dmax = 0.0
        for k in range(slo, shi):
            an = c0 * du[k] - c2 * v[k] - a[k]
            v[k] = vt[k]
            a[k] = an
            chk += abs(u[k])
            if abs(du[k]) > dmax:
                dmax = abs(du[k])
        if not np.isfinite(chk) or chk > 1e3 * n:
            return DIVERGED, i
        # the track moves where the increment is above eps_rest of its largest; the
        # rest comes to rest (the range follows the vehicle and leaves the wake behind)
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
        record(i - i0, xw, P, w0, eta, u, mon_s, mon_b, mon_e, rail_dof, rail_x, ei, fc,
               seat_x, peak, s0, s1, out_P, out_uw, out_aw, out_xw, out_us, out_ub, out_M)
        out_it[i - i0] = it
    return OK, i1


@njit(cache=True)
def zhai_run(i0, i1, dt, speed, sgn, xlead0, offsets, G, psi, phi,
             mrow, mcol, K_ip, K_ix, K_d, C_d, fg,
             c_s, c_b, c_k, c_c, c_gap, f_r, f_s, f_ref, f_c0, f_c1, cd, cf,
             rail_x, rail_dof, ei,
             Mvi, Kv, Cv, fv, Bv, irr_x, irr_y, phim,
             u, v, a, a_prev, uv, vv, av, av_prev, P, g, fc, ff, cstate,
             mon_s, mon_b, mon_e, seat_x, peak,
             out_P, out_uw, out_aw, out_xw, out_us, out_ub, out_M):
    """Zhai's explicit method (eqs. 6-7), steps i0..i1; the first step (i = 0) with
    psi = phi = 0. ``mrow, mcol``: band Cholesky factor of the mass matrix (diagonal:
    bandwidth 0). With a modal rail, ``phim`` (n_rail_dof, n_modes) maps the first
    n_modes unknowns to the rail's nodal DoFs; otherwise it has no columns and
    ``rail_dof`` points at the rail DoFs directly."""
    nm = phim.shape[1]
    n = u.shape[0]
    nv = uv.shape[0]
    nw = offsets.shape[0]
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
    nolo = np.full(2 * rail_x.shape[0], n + 10, np.int64)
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
        for j in range(nw):
            xw[j] = xlead0 + sgn * (speed * t1 - offsets[j])
        wheel_geometry(xw, rail_x, rail_dof, nocols, nolo, irr_x, irr_y, ei, shape, dofs, rnum,
                       crail, cloc, eta)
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
        track_nonlinear(u, v, c_s, c_b, c_k, c_c, c_gap, f_r, f_s, f_ref, f_c0, f_c1,
                        cd, cf, False, False, cstate, g, fc, ff)
        chk = 0.0
        for r in range(n):
            sm = 0.0
            for q in range(K_ip[r], K_ip[r + 1]):
                col = K_ix[q]
                sm += K_d[q] * u[col] + C_d[q] * v[col]
            rhs[r] = fg[r] - sm - g[r]
            chk += abs(u[r])
        if not np.isfinite(chk) or chk > 1e3 * n:
            return DIVERGED, i
        for j in range(nw):
            for q in range(4):
                if nm == 0:
                    rhs[dofs[j, q]] += shape[j, q] * P[j]
                else:
                    rr = rnum[j, q]
                    for k in range(nm):
                        rhs[k] += shape[j, q] * phim[rr, k] * P[j]
        band_solve(mrow, mcol, rhs, a)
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
        record(i - i0, xw, P, wv, eta, u, mon_s, mon_b, mon_e, rail_dof, rail_x, ei, fc,
               seat_x, peak, 0, seat_x.shape[0], out_P, out_uw, out_aw, out_xw, out_us, out_ub,
               out_M)
    return OK, i1
