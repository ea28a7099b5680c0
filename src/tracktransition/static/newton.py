"""Newton-Raphson with line search for the static track (Appendix 2).

The static problem is K u + f_nl(u) = f with the piecewise-linear non-linear elements
of the track: the sleeper-support contact of eq. (2) (no force while the gap is open)
and the auxiliary-rail fastening curves. Both have forces that grow monotonically
with their deformation, so the problem is the minimum of a convex potential; the line
search of eq. (44) finds the zero of the directional derivative of that potential
along the Newton step, which makes every iteration decrease it. Since the
problem is piecewise linear, the iteration ends with an exact solve once the contact
states have settled; factorisations are cached by contact state.
"""

from __future__ import annotations

import logging
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import NumericalError
from ..track.assembly import TrackSystem
from ..track.elements import element_forces, spring_triplets

__all__ = [
    "StaticConvergenceError",
    "NewtonResult",
    "Factorisations",
    "ElementState",
    "solve_static",
    "internal_forces",
    "tangent_stiffness",
]

log = logging.getLogger(__name__)

#: Residual accepted after an exact piecewise-linear solve (round-off guard) [-].
EXACT_RTOL = 1e-6
#: Full Newton step kept while |g(1)| <= LINE_SEARCH_TOL g(0) [-].
LINE_SEARCH_TOL = 0.5


class StaticConvergenceError(NumericalError):
    """The static equilibrium could not be found; the message says why and where."""


class Factorisations(OrderedDict):
    """Tangent factorisations by contact state, the ``maxsize`` used last kept.

    A dict for :func:`solve_static`'s ``cache`` that many solves of one track can
    share (the train runs of a long-term run: each state's Newton iteration passes
    through some of the contact states of the one before).

    Parameters
    ----------
    maxsize : factorisations kept [-]
    """

    def __init__(self, maxsize: int = 64):
        super().__init__()
        self.maxsize = maxsize

    def get(self, key, default=None):
        if key in self:
            self.move_to_end(key)
            return self[key]
        return default

    def __setitem__(self, key, value):
        super().__setitem__(key, value)
        self.move_to_end(key)
        while len(self) > self.maxsize:
            self.popitem(last=False)


@dataclass(frozen=True)
class NewtonResult:
    """Converged static displacement and the work it took."""

    u: np.ndarray  #: displacement [m, rad]
    iterations: int  #: Newton iterations [-]
    residual: float  #: final residual norm [N]
    factorisations: int  #: distinct tangent factorisations [-]


@dataclass(frozen=True)
class ElementState:
    """Forces and state of the non-linear elements at a displacement."""

    force: np.ndarray  #: internal force vector of the non-linear elements [N]
    contact_force: np.ndarray  #: sleeper-support force per seat, compression + [N]
    fastening_force: np.ndarray  #: auxiliary fastening forces, compression + [N]
    closed: np.ndarray  #: contact closed per seat [-]
    slopes: np.ndarray  #: fastening slopes [N/m]
    segments: np.ndarray  #: fastening curve segments [-]

    @property
    def key(self) -> tuple[bytes, bytes]:
        """What fixes the tangent: closed contacts and curve segments."""
        return self.closed.tobytes(), self.segments.tobytes()


def internal_forces(system: TrackSystem, u: np.ndarray, gap: np.ndarray) -> ElementState:
    """Non-linear element forces at rest (eq. 2 contacts, fastening curves) at ``u``.

    Parameters
    ----------
    system : assembled track
    u : displacement of all DoFs [m, rad]
    gap : support offset delta_sb per seat [m]

    Notes
    -----
    The sleeper-support contact law of eq. (2), evaluated with no rates.
    """
    el = system.with_gap(gap)
    nc, nf = len(el.c_s), len(el.f_r)
    out = ElementState(
        np.zeros(system.n_dof),
        np.zeros(nc),
        np.zeros(nf),
        np.zeros(nc, np.int8),
        np.zeros(nf),
        np.zeros(nf, np.int64),
    )
    element_forces(
        np.asarray(u, float),
        np.zeros(system.n_dof),
        el,
        False,
        False,
        out.closed,
        out.force,
        out.contact_force,
        out.fastening_force,
        out.slopes,
        out.segments,
    )
    return out


def _tangent(system: TrackSystem, closed: np.ndarray, slopes: np.ndarray) -> sp.csc_matrix:
    el = system.elements
    rows, cols, vals = spring_triplets(el.c_s, el.c_b, np.where(closed == 1, el.c_k, 0.0))
    r2, c2, v2 = spring_triplets(el.f_r, el.f_s, slopes)
    kt = sp.csr_matrix(
        (np.concatenate(vals + v2), (np.concatenate(rows + r2), np.concatenate(cols + c2))),
        shape=system.K.shape,
    )
    return (system.K + kt).tocsc()


def tangent_stiffness(system: TrackSystem, u: np.ndarray, gap: np.ndarray) -> sp.csc_matrix:
    """Tangent stiffness at the state u with gaps ``gap`` [N/m, N, N m].

    Parameters
    ----------
    system : assembled track
    u : displacement of all DoFs [m, rad]
    gap : support offset delta_sb per seat [m]

    Returns
    -------
    k : sparse tangent: K plus the closed contacts and the fastening slopes at ``u``
    """
    st = internal_forces(system, u, gap)
    return _tangent(system, st.closed, st.slopes)


def _where(system: TrackSystem, r: np.ndarray) -> str:
    """Describe the location of the largest residual component."""
    i = int(np.argmax(np.abs(r)))
    lay = system.layout
    hit = np.flatnonzero(
        (system.sleeper_dof == i) | (system.ballast_dof == i) | (system.seat_rail_dof == i)
    )
    if hit.size:
        return f"rail seat {lay.number[hit[0]]} (x = {lay.x[hit[0]]:.2f} m)"
    return f"degree of freedom {i}"


def solve_static(
    system: TrackSystem,
    f_ext: np.ndarray,
    gap: np.ndarray,
    u0: np.ndarray | None = None,
    rtol: float = 1e-10,
    max_iter: int = 60,
    cache: dict | None = None,
) -> NewtonResult:
    """Static equilibrium K u + f_nl(u) = f_ext by Newton-Raphson with line search.

    Parameters
    ----------
    system : assembled track
    f_ext : external load [N]
    gap : sleeper-support gap per seat delta_sb of eq. (2) [m]
    u0 : start value [m]; zero by default
    rtol : convergence when ||R|| <= rtol ||f_ext|| [-]
    max_iter : iteration limit [-]
    cache : optional dict reused across calls for factorisations by contact state

    Raises
    ------
    StaticConvergenceError
        When the tangent is singular (part of the track unsupported) or the
        iteration does not converge.

    Notes
    -----
    Appendix 2 of the dissertation: Newton-Raphson with the line search of eq. (44);
    see the module text.
    """
    cache = {} if cache is None else cache
    if u0 is not None:
        return _newton(system, f_ext, gap, np.array(u0, float), rtol, max_iter, cache)
    try:
        return _newton(system, f_ext, gap, np.zeros(system.n_dof), rtol, max_iter, cache)
    except StaticConvergenceError as first:
        # From rest, a long stretch of settled sleepers hangs in its gaps and the first
        # tangent holds it by its ends only; start instead with the track resting on
        # the settled support (sleepers and rail lowered by each seat's gap).
        if not np.any(gap > 0):
            raise
        try:
            return _newton(system, f_ext, gap, settled_start(system, gap), rtol, max_iter, cache)
        except StaticConvergenceError:
            raise first from None


def settled_start(system: TrackSystem, gap: np.ndarray) -> np.ndarray:
    """A start for Newton: sleepers and their rail nodes lowered by the seat's gap [m].

    Parameters
    ----------
    system : assembled track
    gap : sleeper-support gap per seat delta_sb of eq. (2) [m]
    """
    u = np.zeros(system.n_dof)
    u[system.seat_rail_dof] = gap
    u[system.sleeper_dof] = gap
    return u


def _newton(system, f_ext, gap, u, rtol, max_iter, cache) -> NewtonResult:
    fnorm = max(float(np.linalg.norm(f_ext)), 1.0)
    n_fact = 0

    def residual(v):
        st = internal_forces(system, v, gap)
        return f_ext - system.K @ v - st.force, st

    r, state = residual(u)
    for it in range(1, max_iter + 1):
        key = state.key
        lu = cache.get(key)
        if lu is None:
            try:
                lu = spla.splu(_tangent(system, state.closed, state.slopes))
            except RuntimeError as exc:
                raise StaticConvergenceError(
                    "static equilibrium: the tangent stiffness is singular, so part of the "
                    "track has no support (every sleeper around it hangs in a gap); "
                    f"near {_where(system, r)} ({exc})"
                ) from None
            cache[key] = lu
            n_fact += 1
        du = lu.solve(r)
        if not np.all(np.isfinite(du)):
            raise StaticConvergenceError(
                f"static equilibrium: non-finite Newton step near {_where(system, r)}"
            )
        alpha = _line_search(_directional(residual, u, du), du @ r)
        u = u + alpha * du
        r, state = residual(u)
        rn = np.linalg.norm(r)
        log.debug("newton %d: alpha=%.3g residual=%.3e N", it, alpha, rn)
        # A full step that leaves every element in the state it was solved with is the
        # exact solution of the piecewise-linear problem, up to round-off.
        exact = alpha == 1.0 and key == state.key
        if rn <= rtol * fnorm or (exact and rn <= EXACT_RTOL * fnorm):
            return NewtonResult(u, it, float(rn), n_fact)
    raise StaticConvergenceError(
        f"static equilibrium did not converge in {max_iter} iterations: residual "
        f"{rn:.3e} N (load {fnorm:.3e} N), largest at {_where(system, r)}"
    )


def _directional(residual, u: np.ndarray, du: np.ndarray):
    """g(a) = du . R(u + a du): the directional derivative of the potential, negated."""
    return lambda a: du @ residual(u + a * du)[0]


def _line_search(g, g0: float) -> float:
    """Step length: zero of g(a) = du . R(u + a du) in (0, 1], eq. (44).

    g decreases with a (convex potential); the full step is kept when the potential
    has fallen by most of what the step offers (|g(1)| <= 0.5 g(0), the curvature
    condition of Belytschko et al. 2013), otherwise the zero is found by Brent's method.
    """
    g1 = g(1.0)
    if g0 <= 0.0 or g1 >= -LINE_SEARCH_TOL * g0:
        return 1.0
    from scipy.optimize import brentq  # here: scipy.optimize imports slowly

    return brentq(g, 0.0, 1.0, xtol=1e-10, rtol=1e-10)
