"""The posterior of a calibrated transition as the scatter of a search's samples.

An uncertainty analysis or a robust objective of an optimisation on a calibrated
transition (``--calibration``) draws its samples from the posterior of the
assimilation (:class:`~tracktransition.assimilation.calibrated.CalibratedTrack`)
instead of an assumed CV: sample i takes posterior member i (the members that ran, in
order), its gamma per settling sleeper as a ``seat_scatter`` component (the one the
assimilation's own runs carried, :func:`~tracktransition.assimilation.forward.
member_design`) and its freed law parameters as ``settlement.<name>`` values. The
nominal case of an optimisation's trial takes the posterior mean (in log space).

Each sample is a long-term case from traffic zero: the calibrated track as built,
whose run passes through the posterior's state at the surveys (to the loop's
tolerance) and on beyond the last; its traffic axis is that of the surveys.
"""

from __future__ import annotations

import math

import numpy as np

from ..assimilation.calibrated import CalibratedTrack
from ..assimilation.forward import FACTOR_RANGE
from .spec import StudyError

__all__ = ["posterior_component", "posterior_values", "posterior_inputs", "check_base"]


def posterior_component(cal: CalibratedTrack, params: np.ndarray, name: str) -> dict:
    """The ``seat_scatter`` table of a member's gamma (as the assimilation's runs).

    Parameters
    ----------
    cal : the calibrated track
    params : the member's parameters [-] (ln gamma over the law's first)
    name : the component's name
    """
    n = cal.x.size
    x = cal.x
    f = np.clip(np.exp(np.asarray(params[:n], float)), *FACTOR_RANGE)
    if n == 1:  # a component needs two positions
        x, f = np.array([x[0], x[0] + 1e-3]), np.repeat(f, 2)
    return {
        "type": "seat_scatter",
        "name": name,
        "start": f"{max(0.0, float(x[0]) - 1e-3)!r} m",
        "end": f"{float(x[-1])!r} m",
        "x": [f"{float(v)!r} m" for v in x],
        "settlement_factor": [float(v) for v in f],
    }


def posterior_values(cal: CalibratedTrack, params: np.ndarray) -> dict:
    """A member's freed law parameters as study values (``settlement.<name>``).

    Parameters
    ----------
    cal : the calibrated track
    params : the member's parameters [-]
    """
    n = cal.x.size
    out = {}
    for k, name in enumerate(cal.free):
        v = getattr(cal.law, name) * math.exp(min(10.0, max(-10.0, float(params[n + k]))))
        out[f"settlement.{name}"] = min(max(v, 1.0), 1e12) if name == "n0" else v
    return out


def posterior_inputs(cal: CalibratedTrack, sample: int | None) -> tuple[tuple, dict]:
    """The component and the values of a sample (None: the posterior mean).

    Parameters
    ----------
    cal : the calibrated track
    sample : the sample's number (it takes member ``cal.draw``'s i-th); None: the mean
    """
    _check_subgrade(cal)
    if sample is None:
        p, name = cal.mean_params, "posterior mean"
    else:
        j = int(cal.draw(sample + 1)[sample])
        p, name = cal.params[j], f"posterior member {j}"
    return (posterior_component(cal, p, name),), posterior_values(cal, p)


def _check_subgrade(cal: CalibratedTrack) -> None:
    """Refuse a calibration with a freed subgrade modulus: a sample here is a
    ``seat_scatter`` component and law values, which do not carry it yet."""
    if cal.subgrade:
        raise StudyError(
            f"posterior: the calibration {cal.origin} freed the subgrade modulus, which "
            "the posterior samples of a study (uncertainty, optimise) do not carry yet; "
            "lifecycle decides on it"
        )


def check_base(cal: CalibratedTrack, case, what: str = "base") -> None:
    """Refuse a case whose design or train (or traffic mix) is not the calibration's,
    or whose traffic ends before the last survey.

    Parameters
    ----------
    cal : the calibrated track
    case : the plain case (:class:`~tracktransition.studies.spec.Case`)
    what : the table that named it (for the message)

    Raises
    ------
    StudyError
        Naming the field and both values.
    """
    _check_subgrade(cal)
    try:
        cal.check_design(case.design, f"{what}.designs")
        cal.check_train(case.vehicle, case.speed, case.direction, case.mix)
    except ValueError as exc:
        raise StudyError(str(exc)) from None
    if case.kind not in ("longterm", "lifecycle"):
        raise StudyError(f"{what}.kind: a calibration needs long-term or lifecycle cases")
    if case.law is not None and case.law != cal.law:
        raise StudyError(
            f"{what}.settlement: not the settlement law the calibration {cal.origin} learnt"
        )
    end = case.life.traffic_axles if case.life is not None else case.options.traffic_axles
    if end <= cal.last_survey:
        raise StudyError(
            f"{what}.traffic: ends before the calibration's last survey ({cal.last_survey:.0f} "
            "axle loads); the samples run from traffic zero through the surveys"
        )
