"""Identification schemes: a convergent form of eq. (8) and a regularised least-squares fit.

Both work on x = ln E_f of the calibrated seats. ``forward(x)`` returns the
:class:`~tracktransition.calibration.forward.MovingLoadDeflection` of the model
with those moduli; ``rows`` picks the measurements taken over the calibrated seats,
in the same order as x, and ``pairs`` the neighbouring calibrated seats whose
log-moduli the regulariser ties together.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import numpy as np
from scipy.linalg import solve_banded

from .forward import MovingLoadDeflection

__all__ = [
    "SchemeResult",
    "Problem",
    "fixed_point",
    "regularised_least_squares",
    "METHODS",
    "difference_matrix",
    "MM",
]

log = logging.getLogger(__name__)

#: Scale of the deflection residual in the least-squares cost [m].
MM = 1e-3
#: Row sums S_i below this count as no sensitivity in the fixed-point preconditioner [-].
MIN_SENSITIVITY = 1e-3
#: Trust-region subproblem solver of least_squares: "lsmr" needs products with the
#: Jacobian only, no dense SVD per iteration [-].
TR_SOLVER = "lsmr"


@dataclass(frozen=True)
class Problem:
    """What a scheme needs: the model, the data and the settings."""

    forward: Callable[[np.ndarray], MovingLoadDeflection]
    x0: np.ndarray  #: start, ln E_f [ln(N/m^3)] (q,)
    measured: np.ndarray  #: all measured deflections [m] (m,)
    rows: np.ndarray  #: measurement row of each calibrated seat (q,)
    pairs: np.ndarray  #: (p, 2) neighbouring parameter pairs
    lower: float  #: ln of the lower bound of E_f
    upper: float  #: ln of the upper bound of E_f
    regularization: float  #: weight of the neighbour term [-]
    pair_weights: np.ndarray  #: relative weight of each neighbour pair (p,) [-]
    max_iter: int  #: iteration (model evaluation) limit [-]
    tol: float  #: convergence tolerance [-]
    max_step: float = 1.0  #: largest change of ln E_f in one fixed-point step [-]
    relaxation: float = 1.0  #: fixed point: factor omega on the step, 0 < omega < 2 [-]


@dataclass(frozen=True)
class SchemeResult:
    """Identified log-moduli and the work it took."""

    x: np.ndarray  #: ln E_f [ln(N/m^3)]
    state: MovingLoadDeflection  #: the model at x
    iterations: int  #: model evaluations (fixed point: updates + 1) [-]
    converged: bool
    history: np.ndarray  #: RMS deflection residual over all measurements per iteration [m]
    message: str


def difference_matrix(pairs: np.ndarray, q: int) -> np.ndarray:
    """Difference matrix D with (D x)_p = x_j - x_i for each pair (i, j) [-].

    Parameters
    ----------
    pairs : (p, 2) index pairs (i, j) into x
    q : number of parameters (length of x)

    Returns
    -------
    d : (p, q) array of -1, 0 and 1 [-]
    """
    d = np.zeros((len(pairs), q))
    if len(pairs):
        d[np.arange(len(pairs)), pairs[:, 0]] = -1.0
        d[np.arange(len(pairs)), pairs[:, 1]] = 1.0
    return d


def _rms(state: MovingLoadDeflection, measured: np.ndarray) -> float:
    return float(np.sqrt(np.mean((state.deflection - measured) ** 2)))


def _banded(diag: np.ndarray, pairs: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """R + L as a tridiagonal band for ``solve_banded`` ((1, 1) form).

    L = D^T diag(mu) D is the weighted graph Laplacian of the neighbour pairs; pairs
    join consecutive parameters (j = i + 1), so L is tridiagonal.
    """
    ab = np.zeros((3, len(diag)))
    ab[1] = diag
    for (i, j), m in zip(pairs, mu):
        ab[1, i] += m
        ab[1, j] += m
        ab[0, j] -= m  # upper diagonal: A[i, i+1]
        ab[2, i] -= m  # lower diagonal: A[i+1, i]
    return ab


def fixed_point(p: Problem, preconditioner: str = "newton") -> SchemeResult:
    """Multiplicative update of eq. (8) in a convergent form.

    One step, with rho = ln(s / s_tar) - L ln E_f over the calibrated seats:

        ln E_f <- ln E_f + P^-1 rho,   that is   k <- k * (s / s_tar)^(P^-1)

    so a seat whose computed deflection is too large is stiffened. The exponent is
    the inverse of the sensitivity S_ij = -d ln s_i / d ln E_f,j plus the neighbour
    term L = D^T diag(mu w_p) D:

    - ``"newton"`` (default): P = S + L, Newton's method on ln s(x) - ln s_tar = L x;
      converges quadratically near the solution (7-10 model evaluations, a hanging
      seat included);
    - ``"row-sum"``: P = R + L with R = diag(sum_j S_ij); without regularisation
      this is the per-seat form k_i <- k_i (s_i / s_tar,i)^(1 / S_i) of eq. (8).
      It converges too (below) but linearly, slowly where a seat is weakly
      determined (hundreds of evaluations at a hanging sleeper).

    Parameters
    ----------
    p : the model, the measurements and the settings
    preconditioner : ``"newton"`` or ``"row-sum"``, the matrix P above

    Notes
    -----
    Eq. (8) as printed, k <- k ((s - s_tar) / s)^2, sends k to zero as s -> s_tar; its
    intent, a multiplicative update that stiffens a seat whose computed deflection is
    too large, is kept. Why the row-sum form converges: linearised,
    ln s = ln s* - S (x - x*). For a linear track s_i is F times the i-th diagonal
    entry of the flexibility and S_ij = k_j' (du_bj)^2 / (F s_i) (see
    :func:`~tracktransition.calibration.forward.moving_load_deflection`). On a
    homogeneous track S is symmetric (translation and reflection invariance) and
    positive definite: du_bj = F C_ij with C the rail-to-ballast flexibility, whose
    Fourier symbol k_p k_c / det > 0 (rail, pad, sleeper, contact, ballast form a
    chain), so C and its Hadamard square are positive definite (Schur). R - S is
    diagonally dominant with a non-negative diagonal, so 0 < S <= R, and likewise
    0 < S + L <= R + L: the eigenvalues of (R + L)^-1 (S + L) lie in (0, 1] and
    those of the error propagator I - (R + L)^-1 (S + L) in [0, 1). Along a varying
    track this holds approximately; the step limit guards the rest. The row sum S_i
    is the share of the strain energy stored in the calibrated subgrade springs
    under load i (u^T K_sub u / u^T K u), so 0 < S_i < 1 and the exponent 1 / S_i is
    above 1; the square printed in eq. (8) is of that size (S_i ~ 0.2-0.5).

    The error components that alternate from seat to seat, which the rail averages
    out, are weakly determined (small eigenvalues of S); measurement noise excites
    them, and L (Lavrentiev regularisation of the monotone map ln E_f -> -ln s)
    damps them. Seats at a bound with the update pointing outwards are held there
    and leave the step and the convergence test (a seat at the lower bound is a
    sleeper the model cannot make soft enough: a gap). Steps are limited to
    ``max_step`` in ln E_f; converged when max |rho| over the free seats <= tol.
    """
    x = p.x0.copy()
    wm = p.measured[p.rows]
    mu = p.regularization * p.pair_weights
    history = []
    eps = 1e-12
    for it in range(1, p.max_iter + 1):
        st = p.forward(x)
        history.append(_rms(st, p.measured))
        w = st.deflection[p.rows]
        rho = np.log(w / wm)
        if len(p.pairs):
            rho -= _laplacian(x, p.pairs, mu)
        held = ((x <= p.lower + eps) & (rho < 0)) | ((x >= p.upper - eps) & (rho > 0))
        worst = float(np.abs(rho[~held]).max()) if (~held).any() else 0.0
        log.debug("fixed point %d: max |rho| = %.3e, rms = %.3e m", it, worst, history[-1])
        if worst <= p.tol:
            return SchemeResult(
                x,
                st,
                it,
                True,
                np.array(history),
                f"converged: max |ln(s/s_tar) - mu L ln E| = {worst:.2e}",
            )
        if it == p.max_iter:
            break
        step = np.zeros_like(x)
        step[~held] = _STEPS[preconditioner](st.sensitivity[p.rows], p.pairs, mu, rho, held)
        step = np.clip(p.relaxation * step, -p.max_step, p.max_step)
        x = np.clip(x + step, p.lower, p.upper)
    return SchemeResult(
        x,
        st,
        p.max_iter,
        False,
        np.array(history),
        f"not converged in {p.max_iter} iterations: max |rho| = {worst:.2e}",
    )


def _newton_step(sens, pairs, mu, rho, held):
    """(S + L)^-1 rho on the free seats: the exponent matrix is the inverse sensitivity."""
    d = difference_matrix(pairs, len(rho))
    a = sens + d.T @ (mu[:, None] * d)
    free = ~held
    a = a[np.ix_(free, free)]
    try:
        return np.linalg.solve(a, rho[free])
    except np.linalg.LinAlgError:  # a seat without any sensitivity and no neighbour term
        return np.linalg.lstsq(a, rho[free], rcond=None)[0]


def _row_sum_step(sens, pairs, mu, rho, held):
    """(R + L)^-1 rho, R = diag(row sums of S): the per-seat exponent 1 / S_i."""
    r = np.maximum(sens.sum(axis=1), MIN_SENSITIVITY)
    return solve_banded((1, 1), _banded(r, pairs, mu), rho)[~held]


_STEPS = {"newton": _newton_step, "row-sum": _row_sum_step}


def _laplacian(x: np.ndarray, pairs: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """L x = D^T diag(mu) D x for the neighbour pairs."""
    out = np.zeros_like(x)
    diff = mu * (x[pairs[:, 0]] - x[pairs[:, 1]])
    np.add.at(out, pairs[:, 0], diff)
    np.add.at(out, pairs[:, 1], -diff)
    return out


def regularised_least_squares(p: Problem) -> SchemeResult:
    """Least-squares fit of ln E_f with a Tikhonov term on neighbour differences.

    Minimises

        sum_i ((s_i - s_tar,i) / 1 mm)^2 + lambda sum_p w_p (ln E_f,j - ln E_f,i)^2

    over all measurements (seats on slab or lumped springs included: they constrain
    their ballasted neighbours) with ``scipy.optimize.least_squares`` (trust-region
    reflective, bounds on ln E_f) and the exact Jacobian of
    :func:`~tracktransition.calibration.forward.moving_load_deflection`. With noise
    of standard deviation sigma, lambda = (sigma / 1 mm)^2 / tau^2 for neighbouring
    log-moduli expected to differ by about tau.

    Parameters
    ----------
    p : the model, the measurements and the settings (``regularization`` is lambda,
        ``pair_weights`` are w_p)
    """
    d = difference_matrix(p.pairs, len(p.x0)) * np.sqrt(p.regularization * p.pair_weights)[:, None]
    memo: dict = {}
    history: list[float] = []

    def state(x):
        key = x.tobytes()
        if key not in memo:
            memo.clear()
            memo[key] = p.forward(x)
            history.append(_rms(memo[key], p.measured))
        return memo[key]

    def fun(x):
        return np.concatenate([(state(x).deflection - p.measured) / MM, d @ x])

    def jac(x):
        return np.vstack([state(x).jacobian / MM, d])

    from scipy.optimize import least_squares  # here: scipy.optimize imports slowly

    sol = least_squares(
        fun,
        np.clip(p.x0, p.lower, p.upper),
        jac=jac,
        bounds=(p.lower, p.upper),
        method="trf",
        x_scale=1.0,
        xtol=p.tol,
        ftol=p.tol,
        gtol=p.tol,
        max_nfev=p.max_iter,
        tr_solver=TR_SOLVER,
    )
    return SchemeResult(
        sol.x,
        state(sol.x),
        int(sol.nfev),
        bool(sol.status > 0),
        np.array(history),
        str(sol.message),
    )


#: Identification schemes by name.
METHODS: dict[str, Callable[[Problem], SchemeResult]] = {
    "fixed-point": fixed_point,
    "fixed-point-row-sum": partial(fixed_point, preconditioner="row-sum"),
    "least-squares": regularised_least_squares,
}
