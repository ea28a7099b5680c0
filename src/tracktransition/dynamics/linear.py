"""The two time-integration schemes of §3.2 for a linear system M a + C v + K u = f(t).

These small reference implementations define the schemes that the fused kernels of
:mod:`._kernels` apply to the coupled vehicle-track system; tests check them on
closed forms (order of accuracy on a damped oscillator).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["newmark_linear", "zhai_linear", "SCHEMES"]


def newmark_linear(
    M,
    C,
    K,
    f: Callable[[float], np.ndarray],
    u0,
    v0,
    dt: float,
    n: int,
    beta: float = 0.25,
    gamma: float = 0.5,
) -> np.ndarray:
    """Newmark-beta, eqs. (4)-(5) (average acceleration by default); displacements (n+1, dof).

    Notes
    -----
    The dissertation writes the displacement parameter as alpha in eq. (4) and as
    beta in eq. (5); we use the usual (beta, gamma). Sparse M, C, K (a whole track)
    are factorised once (SuperLU); dense ones are solved each step.
    """
    u, v = np.atleast_1d(np.asarray(u0, float)), np.atleast_1d(np.asarray(v0, float))
    if sp.issparse(K):
        M, C, K = (sp.csc_matrix(x) for x in (M, C, K))
        a = spla.spsolve(M, f(0.0) - C @ v - K @ u)
        solve = spla.splu(sp.csc_matrix(K + gamma / (beta * dt) * C + M / (beta * dt**2))).solve
        return _newmark_steps(M, C, solve, f, u, v, a, dt, n, beta, gamma)
    M, C, K = (np.atleast_2d(np.asarray(x, float)) for x in (M, C, K))
    a = np.linalg.solve(M, f(0.0) - C @ v - K @ u)
    kh = K + gamma / (beta * dt) * C + M / (beta * dt**2)
    return _newmark_steps(M, C, lambda p: np.linalg.solve(kh, p), f, u, v, a, dt, n, beta, gamma)


def _newmark_steps(M, C, solve, f, u, v, a, dt, n, beta, gamma) -> np.ndarray:
    """The steps of :func:`newmark_linear` with the effective stiffness's solver."""
    out = [u.copy()]
    for i in range(n):
        t1 = (i + 1) * dt
        p = (
            f(t1)
            + M @ (u / (beta * dt**2) + v / (beta * dt) + (0.5 / beta - 1) * a)
            + C
            @ (gamma / (beta * dt) * u + (gamma / beta - 1) * v + dt * (gamma / (2 * beta) - 1) * a)
        )
        un = solve(p)
        an = (un - u) / (beta * dt**2) - v / (beta * dt) - (0.5 / beta - 1) * a
        v = v + dt * ((1 - gamma) * a + gamma * an)
        u, a = un, an
        out.append(u.copy())
    return np.array(out)


def zhai_linear(
    M,
    C,
    K,
    f: Callable[[float], np.ndarray],
    u0,
    v0,
    dt: float,
    n: int,
    psi: float = 0.5,
    phi: float = 0.5,
) -> np.ndarray:
    """Zhai's explicit two-step method, eqs. (6)-(7); displacements (n+1, dof).

    The first step has no previous acceleration and uses psi = phi = 0.
    """
    M, C, K = (np.atleast_2d(np.asarray(x, float)) for x in (M, C, K))
    u, v = np.atleast_1d(np.asarray(u0, float)), np.atleast_1d(np.asarray(v0, float))
    a = np.linalg.solve(M, f(0.0) - C @ v - K @ u)
    a_prev = a.copy()
    out = [u.copy()]
    for i in range(n):
        ps, ph = (psi, phi) if i > 0 else (0.0, 0.0)
        u = u + dt * v + (0.5 + ps) * dt**2 * a - ps * dt**2 * a_prev
        v = v + (1 + ph) * dt * a - ph * dt * a_prev
        a_prev = a
        a = np.linalg.solve(M, f((i + 1) * dt) - C @ v - K @ u)
        out.append(u.copy())
    return np.array(out)


SCHEMES = {"newmark": newmark_linear, "zhai": zhai_linear}
