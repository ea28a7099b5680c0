"""The posterior of a calibrated transition as the scatter of a search's samples.

An uncertainty analysis or a robust objective of an optimisation on a calibrated
transition (``--calibration``) draws its samples from the posterior of the
assimilation (:class:`~tracktransition.assimilation.calibrated.CalibratedTrack`)
instead of an assumed CV: sample i takes posterior member i (the members that ran, in
order), its gamma per settling sleeper as a ``seat_scatter`` component (the one the
assimilation's own runs carried, :func:`~tracktransition.assimilation.forward.
member_design`) and its freed law parameters as ``settlement.<name>`` values; where
the assimilation freed the subgrade modulus by section, the sample's sections carry the
member's moduli (the sample's design's modulus times the member's factor) and its gamma
factors make up for the Table 4-3 class the new modulus gives, as in the member's own
runs. The nominal case of an optimisation's trial takes the posterior mean (in log
space).

Each sample is a long-term case from traffic zero: the calibrated track as built,
whose run passes through the posterior's state at the surveys (to the loop's
tolerance) and on beyond the last; its traffic axis is that of the surveys.
"""

from __future__ import annotations

import math

import numpy as np

from ..assimilation.calibrated import CalibratedTrack
from ..assimilation.forward import FACTOR_RANGE, class_correction, scaled_subgrade, subgrade_factor
from ..model.design import Design
from .spec import StudyError

__all__ = ["posterior_component", "posterior_values", "posterior_inputs", "check_base"]


def posterior_component(cal: CalibratedTrack, params: np.ndarray, name: str,
                        design: Design | None = None) -> dict:  # fmt: skip
    """The ``seat_scatter`` table of a member's gamma (as the assimilation's runs).

    Parameters
    ----------
    cal : the calibrated track
    params : the member's parameters [-] (ln gamma over the law's first)
    name : the component's name
    design : the sample's design without the posterior; needed where the calibration
        freed the subgrade modulus, whose Table 4-3 class the factors make up for (as
        :func:`~tracktransition.assimilation.forward.member_design` does)
    """
    n = cal.x.size
    x = cal.x
    f = np.clip(np.exp(np.asarray(params[:n], float)), *FACTOR_RANGE)
    if cal.subgrade:
        if design is None:
            raise ValueError("posterior_component: a freed subgrade needs the sample's design")
        scaled = scaled_subgrade(design, cal.subgrade, _subgrade_logs(cal, params))
        f = np.clip(f * class_correction(cal.law, design, scaled, x), *FACTOR_RANGE)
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


def _subgrade_logs(cal: CalibratedTrack, params: np.ndarray) -> np.ndarray:
    """A member's log factor on each freed section's subgrade modulus [-]."""
    k = cal.x.size + len(cal.free)
    return np.asarray(params[k : k + len(cal.subgrade)], float)


def posterior_values(cal: CalibratedTrack, params: np.ndarray,
                     design: Design | None = None) -> dict:  # fmt: skip
    """A member's freed law parameters as study values (``settlement.<name>``), and
    its subgrade modulus of each freed section
    (``design.sections.<index>.subgrade.bedding_modulus``: the sample's design's
    modulus times the member's factor).

    Parameters
    ----------
    cal : the calibrated track
    params : the member's parameters [-]
    design : the sample's design without the posterior (where the subgrade is freed)
    """
    n = cal.x.size
    out: dict = {}
    for k, name in enumerate(cal.free):
        v = getattr(cal.law, name) * math.exp(min(10.0, max(-10.0, float(params[n + k]))))
        out[f"settlement.{name}"] = min(max(v, 1.0), 1e12) if name == "n0" else v
    if cal.subgrade:
        if design is None:
            raise ValueError("posterior_values: a freed subgrade needs the sample's design")
        for i, s in zip(cal.subgrade, _subgrade_logs(cal, params)):
            k = design.sections[i].subgrade.bedding_modulus * subgrade_factor(s)
            out[f"design.sections.{i}.subgrade.bedding_modulus"] = f"{k!r} N/m^3"
    return out


def posterior_inputs(cal: CalibratedTrack, sample: int | None,
                     design: Design | None = None) -> tuple[tuple, dict]:  # fmt: skip
    """The component and the values of a sample (None: the posterior mean).

    Parameters
    ----------
    cal : the calibrated track
    sample : the sample's number (it takes member ``cal.draw``'s i-th); None: the mean
    design : the sample's design without the posterior; needed where the calibration
        freed the subgrade modulus
    """
    if sample is None:
        p, name = cal.mean_params, "posterior mean"
    else:
        j = int(cal.draw(sample + 1)[sample])
        p, name = cal.params[j], f"posterior member {j}"
    return (posterior_component(cal, p, name, design),), posterior_values(cal, p, design)


def _check_subgrade(cal: CalibratedTrack, design: Design) -> None:
    """Refuse a base design that lacks a subgrade in a section the calibration freed."""
    for i in cal.subgrade:
        if i >= len(design.sections) or getattr(design.sections[i], "subgrade", None) is None:
            raise StudyError(
                f"posterior: the calibration {cal.origin} freed the subgrade modulus of "
                f"design section {i}, which the design '{design.name}' does not have"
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
    try:
        cal.check_design(case.design, f"{what}.designs")
        cal.check_train(case.vehicle, case.speed, case.direction, case.mix)
    except ValueError as exc:
        raise StudyError(str(exc)) from None
    _check_subgrade(cal, case.design)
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
