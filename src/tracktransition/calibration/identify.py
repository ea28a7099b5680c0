"""Subgrade bedding modulus per rail seat from measured rail deflections (§3.4).

What is measured (§3.4.1): "Static rail deflection under given wheel load has been
measured along the section" and "Since the results are measured under quasi-static
vehicle load, the vehicle in the model is simplified as a moving, constant load,
corresponding to static wheel force of 95 kN." A wagon rolls slowly over the
section; the deflection recorded at a rail seat is the one with the wheel over that
seat. So measurement i is s_F - s_0 of eq. (15) at seat i with the load F over seat
i: one load case per measured seat, not one deflection line under a standing load.
As in §3.4.1 the track is modelled without under-sleeper gaps ("The potential
existence of under sleeper gap was not considered"), and a gap shows as an
extremely low bedding modulus ("determined subgrade bedding modulus at 40th and
41st rail seat are extremely low ... which indicates the existence of under-sleeper
gap there").

Only the measured ballasted seats are calibrated; the others keep the design's
support. Deflections over slab or lumped-spring seats enter the least-squares
fit (they constrain their ballasted neighbours), not the fixed point, whose
update pairs each modulus with the deflection over its own seat.

How well a modulus can be identified: a measurement error sigma in s_i gives an
error of about sigma / (s_i S_i) in ln E_f when the moduli around change alike
(S_i the row sum of the sensitivity, ~0.2-0.5) and several times more for
changes from seat to seat, which the rail averages out. With sigma = 0.02 mm and
s = 1-1.5 mm that is 3-10 % per seat; the neighbour term trades that noise for
smoothing, and the exact fit (regularization 0) scatters by tens of per cent and
flags noise as hanging sleepers. The neighbour term would smear a hanging
sleeper over its neighbours, so seats whose own deflection calls for a modulus
far below the neighbours' are freed from it and fitted again
(:func:`_with_release`). ``iterations`` counts the model evaluations of all runs.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from ..errors import InputError
from ..model.design import Design
from ..track.assembly import ModelOptions, assemble
from ..track.components import BoundLayer
from ..track.layout import SeatLayout, in_range, resolve_layout, with_subgrade_bedding
from .forward import moving_load_deflection
from .schemes import METHODS, Problem

__all__ = [
    "CalibrationError",
    "CalibrationResult",
    "calibrate",
    "hanging_suspected",
    "DEFAULT_REGULARIZATION",
    "DEFAULT_BOUNDS",
]

log = logging.getLogger(__name__)


class CalibrationError(InputError):
    """A calibration that cannot be made as asked: the measurement, an option, or a
    result that does not fit the design (the message names the field)."""


#: Default weight of the neighbour term per method [-] (see the schemes).
DEFAULT_REGULARIZATION = {"fixed-point": 1.0, "fixed-point-row-sum": 1.0, "least-squares": 1.0}
#: A seat is freed from the neighbour term below this factor times the hanging ratio:
#: more lenient than the flag, since freeing a seat only costs it its smoothing [-].
RELEASE_FACTOR = 2.0
#: ... and only where the measured deflection exceeds the fit by this many robust
#: standard deviations (1.4826 MAD) of the residuals [-].
SIGNIFICANCE = 3.0
#: Default bounds of the identified bedding modulus [N/m^3] (0.0001 to 100 N/mm^3).
DEFAULT_BOUNDS = (1.0e5, 1.0e11)


@dataclass(frozen=True)
class CalibrationResult:
    """Identified subgrade bedding modulus per measured rail seat (arrays of length m).

    Seats that are not ballasted (slab, lumped spring) keep the design's support and
    are not ``calibrated``; their ``bedding_modulus`` is the design value (NaN for a
    lumped spring) and their ``sensitivity`` NaN.
    """

    method: str
    wheel_load: float  #: [N]
    seats: np.ndarray  #: seat numbers (1 = first seat of the design) [-]
    x: np.ndarray  #: seat positions [m]
    bedding_modulus: np.ndarray  #: identified E_f [N/m^3]
    calibrated: np.ndarray  #: True where E_f was identified (ballasted seats)
    measured: np.ndarray  #: measured deflection s_F - s_0 [m]
    computed: np.ndarray  #: computed deflection with the identified moduli [m]
    sensitivity: np.ndarray  #: -d ln s_i / d ln E_f,i at the result [-]
    hanging_suspected: np.ndarray  #: True where E_f is far below the neighbours' [-]
    at_lower_bound: np.ndarray  #: True where E_f sits at the lower bound [-]
    residual_rms: float  #: RMS of computed - measured [m]
    iterations: int  #: model evaluations [-]
    converged: bool
    history: np.ndarray  #: RMS residual per model evaluation [m]
    regularization: float  #: weight of the neighbour term used [-]
    bounds: tuple[float, float]  #: bounds of E_f [N/m^3]
    message: str

    @property
    def residual(self) -> np.ndarray:
        """computed - measured [m]."""
        return self.computed - self.measured


def _measured_index(layout: SeatLayout, measured, by: str | None, x_tol: float) -> np.ndarray:
    """Array indices of the measured seats; CalibrationError naming a seat off the track."""
    m = np.asarray(measured)
    if m.ndim != 1:
        raise CalibrationError(
            "measured: expected a one-dimensional array of seat numbers or positions"
        )
    if by is None:
        by = "seat" if np.issubdtype(m.dtype, np.integer) else "x"
    if by == "seat":
        try:
            return layout.seat_indices(m)
        except KeyError as exc:
            raise CalibrationError(f"measured: {exc.args[0]}") from None
    if by != "x":
        raise CalibrationError(f"by: expected 'seat' or 'x', got {by!r}")
    xs = layout.x[layout.in_design]
    first = int(np.flatnonzero(layout.in_design)[0])
    out = np.empty(len(m), int)
    for k, xv in enumerate(m.astype(float)):
        j = int(np.argmin(np.abs(xs - xv)))
        if not np.isfinite(xv) or abs(xs[j] - xv) > x_tol:
            raise CalibrationError(
                f"measured: no rail seat of the design track [{xs[0]:g}, {xs[-1]:g}] m at "
                f"x = {xv:g} m (nearest: seat {layout.number[first + j]} at {xs[j]:g} m)"
            )
        out[k] = first + j
    return out


def _check_inputs(layout: SeatLayout, idx: np.ndarray, deflection, wheel_load: float):
    w = np.asarray(deflection, float)
    if not (np.isfinite(wheel_load) and wheel_load > 0):
        raise CalibrationError(f"wheel_load: must be a positive force [N], got {wheel_load!r}")
    if w.shape != idx.shape:
        raise CalibrationError(
            f"deflection: expected {idx.size} values (one per measured seat), got {w.size}"
        )
    seats = layout.number[idx]
    dup = seats[np.flatnonzero(np.diff(np.sort(seats)) == 0)]
    if dup.size:
        raise CalibrationError(f"measured: rail seat {dup[0]} is given more than once")
    bad = ~(np.isfinite(w) & (w > 0))
    if bad.any():
        raise CalibrationError(
            f"deflection at rail seat {seats[bad][0]}: must be a positive "
            f"(downward) deflection [m], got {w[bad][0]!r}"
        )
    if not layout.has_ballast[idx].any():
        raise CalibrationError(
            "measured: no measured seat is on ballasted track, so there is no subgrade to calibrate"
        )
    return w


def _support_group(design: Design, layout: SeatLayout) -> np.ndarray:
    """Per seat: its section and the bound layers over it, as one integer label."""
    group = layout.section.astype(np.int64)
    for c in design.components:
        if isinstance(c, BoundLayer):
            group = 2 * group + in_range(layout.x, c.start, c.end)
    return group


def _pairs(layout: SeatLayout, params: np.ndarray, group: np.ndarray) -> np.ndarray:
    """Neighbouring calibrated seats on the same support, as index pairs into params.

    The regulariser does not reach across a section border or the edge of a bound
    layer: the design puts a jump of the support there (a bridge abutment modelled
    as a section border, the start of an HBL).
    """
    a, b = params[:-1], params[1:]
    ok = (b == a + 1) & (group[a] == group[b])
    i = np.flatnonzero(ok)
    return np.stack([i, i + 1], axis=1) if i.size else np.zeros((0, 2), int)


def hanging_suspected(
    seats: np.ndarray,
    modulus: np.ndarray,
    calibrated: np.ndarray,
    ratio: float = 0.3,
    window: int = 3,
) -> np.ndarray:
    """Seats whose modulus is far below their neighbours' (a hanging sleeper, §3.4.1).

    Parameters
    ----------
    seats : seat numbers [-]
    modulus : bedding modulus per seat [N/m^3]
    calibrated : which seats take part (others are neither flagged nor neighbours)
    ratio : flag below ``ratio`` times the neighbours' reference [-]
    window : neighbours are the calibrated seats within +-window seat numbers [-]

    Notes
    -----
    The reference is the lower median of the neighbours' moduli (for an even count,
    the lower of the two middle values), so that a seat next to a much stiffer
    stretch, such as the last seat before a bridge, is not flagged for the stiffness
    of the bridge, while a run of up to ``window`` low seats is.
    """
    modulus = np.asarray(modulus, float)
    ref = _neighbour_reference(seats, modulus, calibrated, window)
    return np.asarray(calibrated, bool) & (modulus < ratio * ref)


def _neighbour_reference(seats, modulus, calibrated, window: int) -> np.ndarray:
    """Lower median of the moduli of the calibrated seats within +-window (NaN: none)."""
    seats = np.asarray(seats)
    out = np.full(len(seats), np.nan)
    cal = np.flatnonzero(calibrated)
    for i in cal:
        nb = cal[(np.abs(seats[cal] - seats[i]) <= window) & (cal != i)]
        if nb.size:
            out[i] = np.sort(modulus[nb])[(nb.size - 1) // 2]
    return out


def calibrate(
    design: Design,
    measured,
    deflection,
    wheel_load: float,
    method: str = "fixed-point",
    *,
    by: Literal["seat", "x"] | None = None,
    regularization: float | None = None,
    max_iter: int = 100,
    tol: float = 1e-4,
    bounds: tuple[float, float] = DEFAULT_BOUNDS,
    hanging_ratio: float = 0.3,
    hanging_window: int = 3,
    max_rounds: int = 4,
    x_tol: float = 0.01,
    options: ModelOptions = ModelOptions(),
) -> CalibrationResult:
    """Identify the subgrade bedding modulus of every measured ballasted rail seat.

    Parameters
    ----------
    design : the track as built; its subgrade moduli are the start values
    measured : seat numbers (integer array; 1 = first seat of the design) or seat
        positions [m] (float array), one per measurement
    deflection : measured rail deflection s_F - s_0 with the wheel over each seat [m]
    wheel_load : static wheel load F [N] (95 kN in §3.4)
    method : a key of :data:`~tracktransition.calibration.schemes.METHODS`:
        ``"fixed-point"`` (convergent form of eq. 8, Newton-preconditioned),
        ``"fixed-point-row-sum"`` (its per-seat form) or ``"least-squares"``
    by : ``"seat"`` or ``"x"`` to override how ``measured`` is read
    regularization : weight mu (fixed point) or lambda (least squares) of the term
        on differences of neighbouring ln E_f (not across section borders or the
        edges of bound layers) [-]; by default
        :data:`DEFAULT_REGULARIZATION` (1.0, for measurement noise of some 0.02 mm);
        0 gives the exact fit of §3.4, which turns noise into scatter (see Notes)
    max_iter : limit of model evaluations per run of the scheme [-]
    tol : fixed point: largest |ln(s/s_tar) - mu L ln E| accepted; least squares:
        ``xtol``, ``ftol`` and ``gtol`` of scipy [-]
    bounds : (lower, upper) bedding modulus [N/m^3]
    hanging_ratio, hanging_window : see :func:`hanging_suspected`
    max_rounds : limit of runs of the scheme that free suspected hanging seats from
        the neighbour term (see :func:`_with_release`) [-]
    x_tol : largest distance of a given position from a rail seat [m]
    options : discretisation of the model

    Returns
    -------
    CalibrationResult

    Raises
    ------
    CalibrationError
        Empty measurement, a seat off the design track (named), a seat given twice,
        a non-positive deflection (seat named) or wheel load, no ballasted seat.

    Notes
    -----
    §3.4, eq. (8) and Fig. 3-15; what is measured, and how well a modulus can be
    identified from it, is set out in the module text.

    References
    ----------
    Chen, Lechner (2018) and D. Liu (2015), cited in §3.4.1 of the dissertation.
    """
    lo, hi, mu = _checked_options(method, measured, bounds, regularization, max_iter)
    layout = resolve_layout(design)
    idx = _measured_index(layout, measured, by, x_tol)
    wm = _check_inputs(layout, idx, deflection, wheel_load)
    order = np.argsort(layout.number[idx])
    idx, wm = idx[order], wm[order]
    rows = np.flatnonzero(layout.has_ballast[idx])
    params = idx[rows]
    pairs = _pairs(layout, params, _support_group(design, layout))
    problem = Problem(
        forward=_forward(design, layout, idx, params, wheel_load, options),
        x0=np.clip(np.log(layout.support_bedding[params]), np.log(lo), np.log(hi)),
        measured=wm,
        rows=rows,
        pairs=pairs,
        lower=np.log(lo),
        upper=np.log(hi),
        regularization=mu,
        pair_weights=np.ones(len(pairs)),
        max_iter=int(max_iter),
        tol=tol,
    )
    res = _with_release(
        METHODS[method], problem, layout.number[params], hanging_ratio, hanging_window, max_rounds
    )
    log.info("calibration (%s): %s after %d model evaluations", method, res.message, res.iterations)
    hanging = (hanging_ratio, hanging_window)
    return _result(method, float(wheel_load), layout, idx, rows, wm, res, mu, (lo, hi), *hanging)


def _checked_options(method, measured, bounds, regularization, max_iter):
    """(lower, upper bound [N/m^3], regularization weight); CalibrationError naming the option."""
    if method not in METHODS:
        raise CalibrationError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    if np.asarray(measured).size == 0:
        raise CalibrationError("measured: empty measurement (no rail seat given)")
    lo, hi = float(bounds[0]), float(bounds[1])
    if not (0 < lo < hi and np.isfinite(hi)):
        raise CalibrationError(f"bounds: need 0 < lower < upper, got {bounds!r}")
    mu = DEFAULT_REGULARIZATION[method] if regularization is None else float(regularization)
    if not (mu >= 0 and np.isfinite(mu)):
        raise CalibrationError("regularization: must be a non-negative number")
    if not (isinstance(max_iter, (int, np.integer)) and max_iter >= 1):
        raise CalibrationError("max_iter: must be a positive integer")
    return lo, hi, mu


def _forward(design: Design, layout: SeatLayout, idx, params, wheel_load, options):
    """The model as the schemes see it: ln E_f of the parameter seats to the deflections."""
    rail = design.rail

    def forward(x: np.ndarray):
        lay = with_subgrade_bedding(layout, params, np.exp(x))
        rayleigh = (rail.rayleigh_alpha, rail.rayleigh_beta)
        system = assemble(
            lay, rail.bending_stiffness, rail.mass_per_length, rayleigh, design.gravity, options
        )
        return moving_load_deflection(system, idx, wheel_load, params)

    return forward


def _local_modulus(problem: Problem, res) -> np.ndarray:
    """Each seat's modulus fitted to its own deflection, the others held [ln(N/m^3)].

    One Newton step in ln E_f,i alone from the result: x_i + ln(s_i / s_tar,i) / S_ii.
    Its noise is sigma / (s_i S_ii) (about 15 % for sigma = 0.02 mm), far less than
    the drop a hanging sleeper needs, so it tells a gap from noise where the fitted
    (smoothed) modulus cannot.
    """
    rows = problem.rows
    s_ii = np.maximum(np.diag(res.state.sensitivity[rows]), 1e-3)
    return res.x + np.log(res.state.deflection[rows] / problem.measured[rows]) / s_ii


def _robust_scale(r: np.ndarray) -> float:
    """Standard deviation estimated as 1.4826 x the median absolute deviation [m]."""
    return float(1.4826 * np.median(np.abs(r - np.median(r))))


def _with_release(
    scheme, problem: Problem, seats: np.ndarray, ratio: float, window: int, max_rounds: int
):
    """Run a scheme; free suspected hanging seats from the neighbour term and rerun.

    The neighbour term smears a hanging sleeper over its neighbours: the fit lowers a
    few seats a little instead of one a lot, and no seat stands out. A seat whose
    own-deflection estimate (:func:`_local_modulus`) lies below RELEASE_FACTOR x
    ``ratio`` times the lower median of its neighbours' fitted moduli, and whose
    measured deflection exceeds the fit by more than SIGNIFICANCE robust standard
    deviations of the residuals (so that noise on a weakly determined seat, such as
    one on a bridge deck, does not count), is released: the pairs that join it to
    seats not released get weight 0 (released neighbours, a gap under several
    sleepers, stay tied to each other). The scheme reruns from the last result
    until the released set no longer grows, at most ``max_rounds`` runs.
    """
    res = scheme(problem)
    total, history = res.iterations, [res.history]
    released = np.zeros(len(problem.x0), bool)
    rounds, settled = 1, problem.regularization == 0 or len(problem.pairs) == 0
    everywhere = np.ones(len(problem.x0), bool)
    while not settled:
        local = _local_modulus(problem, res)
        nb_ref = _neighbour_reference(seats, np.exp(res.x), everywhere, window)
        excess = problem.measured[problem.rows] - res.state.deflection[problem.rows]
        new = released | (
            (np.exp(local) < RELEASE_FACTOR * ratio * nb_ref)
            & (excess > SIGNIFICANCE * _robust_scale(excess))
        )
        settled = bool((new == released).all())
        if settled or rounds >= max_rounds:
            break
        released = new
        # a pair across the border of a released run lets go; within the run (a gap
        # under several sleepers) the seats stay tied to each other
        w = (released[problem.pairs[:, 0]] == released[problem.pairs[:, 1]]).astype(float)
        problem = replace(problem, pair_weights=w, x0=res.x)
        res = scheme(problem)
        total += res.iterations
        history.append(res.history)
        rounds += 1
    msg = res.message
    if released.any():
        msg += f"; {int(released.sum())} seat(s) freed from the neighbour term"
    if not settled:
        msg += f"; suspected hanging seats still changing after {rounds} rounds"
    return replace(
        res,
        iterations=total,
        converged=res.converged and settled,
        history=np.concatenate(history),
        message=msg,
    )


def _result(method, load, layout, idx, rows, wm, res, mu, bounds, ratio, window):
    m = len(idx)
    modulus = layout.support_bedding[idx].astype(float)
    modulus[rows] = np.exp(res.x)
    calibrated = np.zeros(m, bool)
    calibrated[rows] = True
    sens = np.full(m, np.nan)
    sens[rows] = np.diag(res.state.sensitivity[rows])
    low = np.zeros(m, bool)
    low[rows] = res.x <= np.log(bounds[0]) + 1e-9
    seats = layout.number[idx]
    hang = hanging_suspected(seats, modulus, calibrated, ratio, window) | low
    computed = res.state.deflection
    return CalibrationResult(
        method=method,
        wheel_load=load,
        seats=seats,
        x=layout.x[idx],
        bedding_modulus=modulus,
        calibrated=calibrated,
        measured=wm,
        computed=computed,
        sensitivity=sens,
        hanging_suspected=hang,
        at_lower_bound=low,
        residual_rms=float(np.sqrt(np.mean((computed - wm) ** 2))),
        iterations=res.iterations,
        converged=res.converged,
        history=res.history,
        regularization=mu,
        bounds=bounds,
        message=res.message,
    )
