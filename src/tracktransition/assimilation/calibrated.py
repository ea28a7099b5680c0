"""A calibrated transition: the posterior of an assimilation, as the decisions use it.

An assimilation (:mod:`.run`) learns gamma per settling sleeper (and the freed law
parameters) from level surveys; :class:`CalibratedTrack` holds what the decisions on that
track need of it: the posterior members' parameters, their settlement at each survey,
and the inputs they were computed with (the design's digest, the train, the law, the
loop's options), so that a life cycle, an uncertainty analysis or a search for a
remedy runs on the track as measured rather than on a new one.

A calibration made under a traffic mix (``assimilate --mix``) records the mix
(:meth:`~tracktransition.longterm.traffic.TrafficMix.describe`); a decision on it must
run under the same traffic (the same members: vehicles, speeds, sides, shares and line
member; their names aside), and one made with one train without a mix: the state at the
last survey, and the settlement the posterior learnt, are those of that traffic.

The state of the calibrated track at its last survey is that of a posterior member's
long-term run to that traffic, with a re-evaluation at every survey as in the
assimilation (:func:`survey_state`): its settlement, and its law's state (the load
history that the settlement grows from later). This posterior predictive is taken
rather than the measured settlement: a survey measures some sleepers only, with its
noise, and from the first survey rather than the as-built level, while the law's
state has to match the settlement it goes on from.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, replace

import numpy as np

from ..digest import canonical
from ..dynamics.setup import PassOptions, options_content, run_irregularity
from ..errors import NumericalError
from ..longterm.loop import LastCheckpoint, LongTermOptions, LoopStart, run_longterm
from ..longterm.traffic import TrafficMix
from ..model.design import Design, fingerprint
from ..model.vehicle import Vehicle
from ..settlement.contract import SettlementLaw
from .data import AssimilationError
from .forward import Problem, member_inputs

__all__ = [
    "CalibratedTrack",
    "CalibratedTrackError",
    "survey_state",
    "design_sha1",
    "vehicle_sha1",
    "pass_options_sha1",
    "mix_content",
]


class CalibratedTrackError(AssimilationError):
    """A calibration that cannot be used for this run (the message says why)."""


def design_sha1(design: Design) -> str:
    """The digest of a design a calibration records (the provenance's ``design_sha1``).

    Parameters
    ----------
    design : the design
    """
    return hashlib.sha1(fingerprint(design).encode()).hexdigest()


def vehicle_sha1(vehicle: Vehicle) -> str:
    """The digest of a vehicle, as :func:`design_sha1`.

    Parameters
    ----------
    vehicle : the vehicle
    """
    return hashlib.sha1(fingerprint(vehicle).encode()).hexdigest()


def pass_options_sha1(options: PassOptions) -> str:
    """The digest of train-run options (their content, :func:`~tracktransition.digest.canonical`).

    Parameters
    ----------
    options : the options
    """
    return hashlib.sha1(json.dumps(canonical(options), sort_keys=True).encode()).hexdigest()


def mix_content(mix: TrafficMix | dict | None) -> dict | None:
    """What of a traffic mix a calibration holds a decision to: its members' vehicles
    (fingerprints), speeds [m/s], sides and shares, and the line member, without the
    names (:meth:`~tracktransition.longterm.traffic.TrafficMix.describe` less them).

    Parameters
    ----------
    mix : a mix, its ``describe()``, or None (one train)
    """
    if mix is None:
        return None
    d = mix.describe() if isinstance(mix, TrafficMix) else mix
    return {
        "line": d["line"],
        "members": [{k: v for k, v in m.items() if k != "name"} for m in d["members"]],
    }


def _mix_difference(got: dict, want: dict) -> str:
    """The first difference of two mixes' contents (:func:`mix_content`), as
    "FIELD: GOT, the calibration's WANT"."""
    a, b = got["members"], want["members"]
    if len(a) != len(b):
        return f"{len(a)} members, the calibration's {len(b)}"
    for i, (x, y) in enumerate(zip(a, b)):
        for k in ("vehicle", "speed", "direction", "share"):
            if x[k] != y[k]:
                shown = (
                    (f"'{x[k]['name']}'", f"'{y[k]['name']}' (another vehicle table)")
                    if k == "vehicle"
                    else (f"{x[k] * 3.6:g} km/h", f"{y[k] * 3.6:g} km/h")
                    if k == "speed"
                    else (repr(x[k]), repr(y[k]))
                )
                return f"member[{i}].{k} is {shown[0]}, the calibration's {shown[1]}"
    return f"the line member is member[{got['line']}], the calibration's member[{want['line']}]"


@dataclass(frozen=True)
class CalibratedTrack:
    """The posterior of an assimilation (m members, k surveys, n settling sleepers).

    Attributes
    ----------
    origin : where it was read from (the assimilation's output folder)
    key : the assimilation's key (a hash of its inputs)
    design : the as-built design's name
    design_sha1 : its digest (:func:`design_sha1`)
    law : the settlement law the parameters scale
    free : the freed law parameters besides gamma
    params : the posterior members' parameters (m, n + len(free) + len(subgrade)) [-]:
        ln of each sleeper's gamma over the law's, then ln of each freed parameter over
        the law's, then ln of each freed section's subgrade modulus over the design's
    gamma : the posterior members' gamma of each settling sleeper (m, n) [m]
    seat : the settling sleepers' seat numbers (n,) [-]
    x : their positions (n,) [m]
    surveys : traffic of each survey (k,) [axle loads]
    settlement : each member's settlement at each survey (m, k, n) [m]; NaN for a
        member whose run failed
    vehicle, vehicle_sha1, speed, direction : the train of the assimilation
        (speed [m/s])
    options : the loop's options of the assimilation
    pass_options_sha1 : the digest of its train runs' options
    mix : the traffic mix of the assimilation (its ``describe()``); None: one train,
        ``vehicle``; under a mix, ``vehicle``, ``speed`` and ``direction`` are its line
        member's
    subgrade : the design sections whose subgrade modulus was freed (indices); empty:
        none
    """

    origin: str
    key: str
    design: str
    design_sha1: str
    law: SettlementLaw
    free: tuple[str, ...]
    params: np.ndarray
    gamma: np.ndarray
    seat: np.ndarray
    x: np.ndarray
    surveys: np.ndarray
    settlement: np.ndarray
    vehicle: str
    vehicle_sha1: str
    speed: float
    direction: str
    options: LongTermOptions
    pass_options_sha1: str
    mix: dict | None = None
    subgrade: tuple[int, ...] = ()

    @property
    def members(self) -> int:
        """Posterior members [-]."""
        return int(self.params.shape[0])

    @property
    def last_survey(self) -> float:
        """Traffic of the last survey [axle loads]."""
        return float(self.surveys[-1])

    @property
    def ran(self) -> np.ndarray:
        """Indices of the members whose posterior run did not fail [-]."""
        return np.flatnonzero(np.isfinite(self.settlement).all(axis=(1, 2)))

    @property
    def mean_params(self) -> np.ndarray:
        """The posterior mean of the parameters (as ``params``'s rows) [-]: in log space, so
        each gamma is the geometric mean of the members' (their median for a
        log-normal posterior)."""
        return self.params[self.ran].mean(axis=0)

    def check_design(self, design: Design, what: str = "design") -> None:
        """Refuse a design other than the calibrated one.

        Parameters
        ----------
        design : the run's design
        what : the option or field that named it (for the message)

        Raises
        ------
        CalibratedTrackError
            Naming both designs and their digests.
        """
        got = design_sha1(design)
        if got != self.design_sha1:
            raise CalibratedTrackError(
                f"{what}: '{design.name}' (sha1 {got[:12]}) is not the design the calibration "
                f"{self.origin} was made for, '{self.design}' (sha1 {self.design_sha1[:12]}): "
                "give the as-built design the surveys were assimilated on"
            )

    def check_train(
        self, vehicle: Vehicle, speed: float, direction: str, mix: TrafficMix | None = None
    ) -> None:
        """Refuse a train, or a traffic mix, other than the one the calibration's runs
        carried (a mix compared by :func:`mix_content`).

        Parameters
        ----------
        vehicle, speed, direction : the run's train (a mix's line member's) [m/s]
        mix : the run's traffic mix; None: the train alone

        Raises
        ------
        CalibratedTrackError
            Naming the field and both values (for a mix, the first difference).
        """
        cal = f"the calibration {self.origin} was made with"
        if mix is not None or self.mix is not None:
            self._check_mix(mix)
            return
        if vehicle_sha1(vehicle) != self.vehicle_sha1:
            raise CalibratedTrackError(
                f"vehicle: '{vehicle.name}' is not the vehicle {cal} ('{self.vehicle}')"
            )
        if not math.isclose(speed, self.speed, rel_tol=1e-12):
            raise CalibratedTrackError(
                f"speed: {speed * 3.6:g} km/h is not the speed {cal} ({self.speed * 3.6:g} km/h)"
            )
        if direction != self.direction:
            raise CalibratedTrackError(
                f"direction: '{direction}' is not the start side {cal} ('{self.direction}')"
            )

    def _check_mix(self, mix: TrafficMix | None) -> None:
        """Refuse a mix where the calibration had one train, no mix where it had one, or
        another mix than its (see :meth:`check_train`)."""
        if self.mix is None:
            raise CalibratedTrackError(
                f"mix: the calibration {self.origin} was made with one train ('{self.vehicle}' "
                f"at {self.speed * 3.6:g} km/h from {self.direction}), not a traffic mix: "
                "leave the mix out, or calibrate under the mix"
            )
        name = self.mix.get("name", "mix")
        if mix is None:
            raise CalibratedTrackError(
                f"mix: the calibration {self.origin} was made under the traffic mix '{name}' "
                f"({len(self.mix['members'])} members): give the same mix"
            )
        got, want = mix_content(mix), mix_content(self.mix)
        assert got is not None and want is not None
        if got != want:
            raise CalibratedTrackError(
                f"mix: '{mix.name}' is not the traffic mix the calibration {self.origin} was "
                f"made under ('{name}'): {_mix_difference(got, want)}"
            )

    def check_law(self, law: SettlementLaw) -> None:
        """Refuse a settlement law other than the calibration's.

        Raises
        ------
        CalibratedTrackError
            Naming the law field.
        """
        if fingerprint(law) != fingerprint(self.law):
            raise CalibratedTrackError(
                f"law: not the settlement law the calibration {self.origin} learnt the "
                f"parameters of ({fingerprint(self.law)}); leave the law out"
            )

    def problem(self, design: Design, vehicle: Vehicle, speed: float, direction: str,
                pass_options: PassOptions = PassOptions(), mix: TrafficMix | None = None,
                irregularity: tuple[np.ndarray, np.ndarray] | None = None) -> Problem:  # fmt: skip
        """The assimilation's forward model on ``design``, after checking that the design
        and the train (or the traffic mix) are the calibration's.

        Parameters
        ----------
        design, vehicle : the as-built design and the train (a mix's line member's)
        speed : [m/s]
        direction : start side, "B" or "S"
        pass_options : the train runs' options
        mix : the traffic mix; None: the train alone
        irregularity : the rail irregularity of the train runs (x [m], eta [m],
            downwards positive; checked: the calibration's, which its digest of the
            options holds); None: a smooth rail
        """
        self.check_design(design)
        self.check_train(vehicle, speed, direction, mix)
        pass_options, irregularity = run_irregularity(pass_options, irregularity)
        if pass_options_sha1(options_content(pass_options, irregularity)) != self.pass_options_sha1:
            raise CalibratedTrackError(
                f"pass_options: not the train-run options the calibration {self.origin} "
                "was made with (the state at the last survey would be another's)"
            )
        p = Problem(design, vehicle, self.speed, self.direction, self.options, pass_options,
                    self.law, self.free, tuple(float(t) for t in self.surveys),
                    mix, irregularity, self.subgrade)  # fmt: skip
        n = self.params.shape[1] - len(self.free) - len(self.subgrade)
        if p.n_sleepers != n:
            raise CalibratedTrackError(
                f"design: {p.n_sleepers} settling sleepers, the calibration {self.origin} has {n}"
            )
        return p

    def draw(self, samples: int) -> np.ndarray:
        """Which members ``samples`` draws take, in order: the members that ran, again
        from the first when more are asked for than there are (indices) [-].

        Parameters
        ----------
        samples : how many [-]
        """
        ran = self.ran
        if samples == 0:
            return ran[:0]
        if ran.size == 0:
            raise CalibratedTrackError(f"{self.origin}: no posterior member ran")
        return ran[np.arange(samples) % ran.size]


def survey_state(problem: Problem, params: np.ndarray) -> tuple[Design, SettlementLaw, LoopStart]:
    """A member's track, law and state at the last survey.

    The member's long-term run to the last survey, re-evaluated at every survey (as
    the assimilation's runs are, so that it follows the same steps); its last state.

    Parameters
    ----------
    problem : the forward model (:meth:`CalibratedTrack.problem`)
    params : the member's parameters (see :mod:`.forward`) [-]

    Returns
    -------
    design : the design with the member's gamma (a ``seat_scatter`` component)
    law : the law with its freed parameters
    start : the settlement and the law's state at the last survey
    """
    design, law = member_inputs(problem, params)
    store = LastCheckpoint()
    opt = replace(problem.options, traffic_axles=float(problem.stops[-1]), stop_at=None)
    run_longterm(design, *problem.loop_train, opt, problem.pass_options, law=law, store=store,
                 stops=problem.stops, mix=problem.mix,
                 irregularity=problem.irregularity)  # fmt: skip
    if store.checkpoint is None:  # a run saves at every re-evaluation
        raise NumericalError("calibration: the run to the last survey made no state")
    return design, law, LoopStart.of_checkpoint(store.checkpoint)
