"""Which design: a search of the design space with Optuna, trials run as study cases.

An optimisation file (``search = "optimise"``) names a base case (see
:mod:`~tracktransition.studies.search`), the design ``[variables]`` with their ranges or
choices, one or more ``[[objectives]]`` (an output and ``minimize``/``maximize``), and
``[[constraints]]`` (an output with ``max`` and/or ``min``). Optuna proposes the trials
(ask-and-tell): TPE by default, for one objective or several; NSGA-II, Optuna's
Gaussian-process sampler (needs PyTorch) or random sampling on request. Each batch of
trials is a list of study cases given to the study runner, so trials run on the same
local or remote Dask cluster as studies, are cached by their case key under
``OUT/cases``, and a failing trial is recorded (state FAIL) while the others go on.

On a calibrated transition (``calibration`` of :func:`run_optimisation`'s spec, the
command's ``--calibration``) the scatter is the posterior of its assimilation
(:mod:`~.posterior`): each trial's nominal case carries the posterior mean's gamma per
sleeper (the candidate built on the calibrated ground), sample i posterior member i's
(and its freed law parameters); ``[scatter]`` then needs neither ``samples`` (default:
every member that ran) nor a ``[scatter.settlement]``, which it refuses.

A robust objective takes a percentile over the per-sleeper scatter of an uncertainty
analysis (:mod:`~tracktransition.studies.uncertainty`) in place of the nominal figure:
``percentile = 90`` in an ``[[objectives]]`` table and a ``[scatter]`` table (``samples``,
``seed``, ``[scatter.subgrade]`` with ``cv``, ``correlation_length``, ``model``, ``mean``,
``[scatter.settlement]`` with ``gamma_cv``). Each trial then runs its design as drawn
(the nominal case: constraints and the plain outputs) and ``samples`` scattered copies
of it; the objective is the percentile (linear interpolation between order
statistics, numpy's default) of the output over those copies. Sample i has the same
seeds in every trial and for every reference (common random numbers), so trials are
compared on the same ground and the search does not chase sampling noise; a failed
sample fails the trial.

Optuna's study lives in a journal file (``OUT/optuna.journal``). Run again with the same
``--out``, an optimisation continues where it stopped: finished trials are kept, a
trial that was running when it was interrupted is finished from the case cache (or
computed), and only the trials still missing are asked for. With ``restart_after`` the
budget is spent in independent searches of that many trials, one after the other, each
a study of its own in the same journal with a seed of its own (:func:`restart_seed`):
one search can settle in a poor region and stay there, and a fresh start is the cheap
way out of it (docs/search.md measures it on the shipped example).

The file is read by its typed spec
(:class:`~tracktransition.studies.search_specs.OptimisationFile`), which is also the
spec of the ``optimise`` run kind (:mod:`tracktransition.runs.optimise`).

Why Optuna and ask-and-tell rather than its Dask storage: the trials then go through
the one runner that every study uses (cache, failure records, ``--scheduler``), and
the journal file needs no database server.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..assimilation.calibrated import CalibratedTrack
from .posterior import check_base, posterior_inputs
from .runner import open_cluster, run_study, workers_of
from .search import OUTPUTS, base_table, base_values, output_value, trial_case
from .search_specs import SAMPLERS, STATIC_ONLY, OptimisationFile
from .spec import StudyError, single_case
from .uncertainty import UncertaintySpec, sample_components

__all__ = [
    "Objective",
    "Constraint",
    "OptimisationSpec",
    "Trial",
    "read_optimisation",
    "optimisation_spec",
    "run_optimisation",
    "finished_trials",
    "SAMPLERS",
    "dominates",
    "pareto",
    "achievement",
    "reference_outputs",
    "Scatter",
    "percentile",
    "penalised",
    "with_posterior",
]

_STATIC_ONLY = STATIC_ONLY


@dataclass(frozen=True)
class Objective:
    """An output to minimise or maximise: its nominal value, or a percentile over the
    scatter (``percentile`` in [0, 100]; see :class:`Scatter`)."""

    output: str
    direction: str = "minimize"
    percentile: float | None = None

    @property
    def key(self) -> str:
        """The name of its value in a trial's outputs: the output's, or "P90 of <output>"."""
        if self.percentile is None:
            return self.output
        return f"P{self.percentile:g} of {self.output}"


@dataclass(frozen=True)
class Scatter:
    """The per-sleeper scatter a robust objective takes its percentile over.

    ``cv`` and ``correlation_length`` [m] describe the log-normal random field of the
    subgrade bedding modulus (``model``, ``mean`` [N/m^3] as in an uncertainty file),
    ``gamma_cv`` the sleeper-to-sleeper scatter of Varandas's gamma; a CV of 0 is
    allowed (unit factors: the nominal design, a check of the machinery).
    """

    samples: int
    seed: int = 1
    cv: float | None = None
    correlation_length: float | None = None
    model: str = "exponential"
    mean: float | None = None
    gamma_cv: float | None = None
    #: a calibrated track whose posterior the samples draw (:mod:`~.posterior`)
    posterior: CalibratedTrack | None = None

    def nominal(self, design=None) -> tuple[tuple, dict]:
        """The components and values of a trial's nominal case: the posterior mean's
        gamma and law parameters (and subgrade moduli, on ``design``, the trial's design
        without the posterior) on a calibrated track, else none."""
        if self.posterior is None:
            return (), {}
        return posterior_inputs(self.posterior, None, design)

    def components(self, design, i: int) -> tuple:
        """Sample ``i``'s components over ``design`` (:meth:`sample`'s first)."""
        return self.sample(design, i)[0]

    def sample(self, design, i: int) -> tuple[tuple, dict]:
        """Sample ``i``'s components and values over ``design`` (the trial's design
        without the posterior): its ``seat_scatter`` component (its seeds from ``seed``
        and ``i`` alone: the same in every trial); on a calibrated track, posterior
        member i's gamma besides and its law parameters and subgrade moduli as values."""
        own, values = (
            ((), {}) if self.posterior is None else posterior_inputs(self.posterior, i, design)
        )
        u = UncertaintySpec(
            name="scatter",
            base={},
            designs=(),
            samples=self.samples,
            seed=self.seed,
            cv=self.cv,
            correlation_length=self.correlation_length,
            model=self.model,
            mean=self.mean,
            gamma_cv=self.gamma_cv,
        )
        return sample_components(u, design, i) + own, values


def percentile(values, p: float) -> float | None:
    """The ``p``-th percentile [in the values' unit] of ``values``; None if one is None.

    Linear interpolation between the order statistics (numpy's default), so that the
    objective moves continuously with the samples and is non-decreasing in ``p``.

    Parameters
    ----------
    values : the output of each scatter sample (None for a failed one)
    p : the percentile [%], in [0, 100]
    """
    if not values or any(v is None for v in values):
        return None
    return float(np.percentile(np.asarray(values, float), p))


@dataclass(frozen=True)
class Constraint:
    """An output kept within ``[min, max]`` (either may be None)."""

    output: str
    max: float | None = None
    min: float | None = None

    def violation(self, value: float | None) -> float:
        """How far ``value`` lies outside the bounds (0 inside; inf for no value)."""
        if value is None:
            return math.inf
        over = 0.0 if self.max is None else value - self.max
        under = 0.0 if self.min is None else self.min - value
        return max(over, under, 0.0)


@dataclass(frozen=True)
class OptimisationSpec:
    """An optimisation file, read and checked."""

    name: str
    base: dict
    components: tuple
    variables: tuple
    objectives: tuple
    constraints: tuple
    trials: int
    sampler: str = "tpe"
    seed: int = 1
    batch: int | None = None
    start_from_base: bool = True
    startup_trials: int = 10
    references: tuple = ()
    table: dict | None = None
    #: None: Optuna sees every objective (a Pareto search); "reference": one objective,
    #: the achievement function of the first reference design (see :func:`achievement`)
    scalarise: str | None = None
    #: how the first ``startup_trials`` are drawn: "random" or "qmc" (scrambled Sobol')
    startup: str = "random"
    #: the scatter of the robust objectives (None: every objective is nominal)
    scatter: Scatter | None = None
    #: check the static constraints on the static companion first, and run nothing
    #: else for a trial that fails them (see :func:`run_optimisation`)
    screen: bool = False
    #: with ``scalarise = "reference"``: the weight of the constraint violations added
    #: to the achievement (see :func:`penalised`); None: constraints as constraints
    penalty: float | None = None
    #: the trials of one search; the budget is then spent in independent searches of
    #: this many trials, one after the other, each with a seed of its own (see
    #: :func:`restart_seed`); None: one search of every trial
    restart_after: int | None = None

    def searches(self) -> list[int]:
        """How many trials each of the searches takes, in order (their sum: ``trials``)."""
        n = self.restart_after or self.trials
        return [min(n, self.trials - k) for k in range(0, self.trials, n)]

    def search_of(self, number: int) -> int:
        """The search that trial ``number`` belongs to: every search before the last is
        full, so search k numbers its trials from k * ``restart_after``."""
        return number // self.restart_after if self.restart_after else 0

    def first_trial(self, search: int) -> int:
        """The number of search ``search``'s first trial (see :meth:`search_of`)."""
        return search * (self.restart_after or 0)


@dataclass(frozen=True)
class Trial:
    """One finished trial: its inputs, its outputs, and whether it meets the constraints."""

    number: int
    values: dict  #: input label -> value (in the input's unit, or the choice)
    outputs: dict  #: output name -> value (None when missing)
    violation: float  #: sum of the constraint violations (0: feasible)
    state: str  #: "COMPLETE" or "FAIL"
    case: str  #: the case's key (its record is OUT/cases/<key>.json)
    error: str | None = None

    @property
    def feasible(self) -> bool:
        """Finished and within every constraint."""
        return self.state == "COMPLETE" and self.violation == 0.0


def with_posterior(spec: OptimisationSpec, cal: CalibratedTrack) -> OptimisationSpec:
    """The optimisation on a calibrated track (read with ``calibrated=True``): its
    scatter draws the posterior, as many samples as ``[scatter]`` asks (at most, and by
    default, every member that ran) for the robust objectives, none without one.

    Parameters
    ----------
    spec : the optimisation
    cal : the calibrated track

    Raises
    ------
    StudyError
        A base whose design, train or law is not the calibration's.
    """
    check_base(cal, single_case(spec.base, {}, spec.components))
    sc = spec.scatter or Scatter(0)
    robust = any(o.percentile is not None for o in spec.objectives)
    ran = int(cal.ran.size)
    n = (min(sc.samples, ran) if sc.samples else ran) if robust else 0
    return replace(spec, scatter=replace(sc, samples=n, posterior=cal))


def read_optimisation(
    table: dict, trials: int | None = None, *, calibrated: bool = False
) -> OptimisationSpec:
    """An optimisation file's table, checked, with every trial's case buildable.

    Parameters
    ----------
    table : the file's table (:func:`~tracktransition.studies.search.load_search`)
    trials : the number of trials; None: the file's ``trials``
    calibrated : the trials run on a calibrated track (:func:`with_posterior`), whose
        posterior scatters gamma

    Raises
    ------
    StudyError
        Naming the field: an unknown field, path or output, reversed bounds, a
        sampler that is not one of :data:`SAMPLERS`, a trial count below 1.
    """
    file = OptimisationFile.read(table, {"trials": trials}, calibrated=calibrated)
    return optimisation_spec(file)


def optimisation_spec(file: OptimisationFile) -> OptimisationSpec:
    """The optimisation of a file's typed spec, with every trial's case buildable.

    Parameters
    ----------
    file : the file's spec (:class:`~tracktransition.studies.search_specs.OptimisationFile`);
        read for a calibrated track (``calibrated=True``), its scatter is that of
        :func:`with_posterior` (samples 0 until the posterior is set)

    Raises
    ------
    StudyError
        Naming the field: an unknown path or design, a value the design refuses.
    """
    base, comps = base_table({"base": file.base})
    objectives = tuple(
        Objective(o.output, o.direction or OUTPUTS.get(o.output).better, o.percentile)
        for o in file.objectives
    )
    spec = OptimisationSpec(
        name=file.name,
        base=base,
        components=comps,
        variables=file.variables,
        objectives=objectives,
        constraints=tuple(Constraint(c.output, c.max, c.min) for c in file.constraints),
        trials=file.trials,
        sampler=file.sampler,
        seed=file.seed,
        batch=file.batch,
        start_from_base=file.start_from_base,
        startup_trials=file.startup_trials,
        references=tuple(file.references),
        table=file.table,
        scalarise=file.scalarise,
        startup=file.startup,
        scatter=_scatter(file, objectives),
        screen=file.screen,
        penalty=file.penalty,
        restart_after=file.restart_after,
    )
    _check_cases(spec, file.calibrated)
    return spec


def _scatter(file: OptimisationFile, objectives: tuple) -> Scatter | None:
    """The scatter of a ``[scatter]`` table (the cases are checked with the spec). On a
    calibrated track there is always one, its gamma the posterior's: samples 0 until
    :func:`with_posterior` sets them, and 0 without a robust objective."""
    t = file.scatter
    if not file.calibrated and t is None:
        return None
    if t is None:
        return Scatter(0)
    robust = any(o.percentile is not None for o in objectives)
    sub = t.subgrade
    return Scatter(
        samples=(t.samples or 0) if robust else 0,
        seed=t.seed,
        cv=sub.cv,
        correlation_length=sub.correlation_length,
        model=sub.model,
        mean=sub.mean,
        gamma_cv=t.settlement.gamma_cv,
    )


def _check_cases(spec: OptimisationSpec, calibrated: bool = False) -> None:
    """Every path and value is checked before anything runs: the range's ends and
    middle of each variable, each reference design, a scattered copy of the middle
    (not on a calibrated track: its posterior is set later, :func:`with_posterior`)."""
    variables = spec.variables
    for v in variables:
        for x in {v.low, v.high, v.middle} if v.choices is None else v.choices:
            _cases(spec, {**{u.label: u.middle for u in variables}, v.label: x}, "check")
    for r in spec.references:
        single_case(dict(spec.base, designs=[r]), {}, ())
    if spec.scatter is not None and not calibrated:  # one scattered copy of the middle
        one = replace(spec, scatter=replace(spec.scatter, samples=1))  # point builds
        _groups(one, {v.label: v.middle for v in variables}, "check")


def _needs_static(spec: OptimisationSpec) -> bool:
    names = {o.output for o in spec.objectives} | {c.output for c in spec.constraints}
    return spec.base.get("kind") != "static" and bool(names & _STATIC_ONLY)


def _cases(spec: OptimisationSpec, x: dict, name: str, extra: tuple = (), static=None,
           values: dict | None = None) -> list:  # fmt: skip
    """The case of a point (and its static companion when an output needs one).

    ``extra``: components added after the base's (a scatter sample's); ``static``:
    whether to add the static companion (None: when an objective or constraint needs it);
    ``values``: paths set besides the point's (a posterior member's law parameters).
    """
    comps = spec.components + tuple(extra)
    case = trial_case(spec.base, comps, spec.variables, x, name, values)
    if not (_needs_static(spec) if static is None else static):
        return [case]
    base = dict(spec.base, kind="static")
    return [case, trial_case(base, comps, spec.variables, x, name + " (static)", values)]


def _groups(spec: OptimisationSpec, x: dict, name: str) -> list[list]:
    """The cases of a point: the nominal case (with its static companion) first, then
    those of each scatter sample, whose seeds are the same for every point.
    """
    if spec.scatter is None:
        return [_cases(spec, x, name)]
    sc = spec.scatter
    plain = _cases(spec, x, name, static=False)[0].design if sc.posterior else None
    nominal = _cases(spec, x, name, *_nominal(sc, plain))
    design = plain if plain is not None else nominal[0].design
    static = spec.base.get("kind") != "static" and any(
        o.output in _STATIC_ONLY for o in spec.objectives if o.percentile is not None
    )
    samples = [(i, *sc.sample(design, i)) for i in range(sc.samples)]
    return [nominal] + [
        _cases(spec, x, f"{name} sample {i}", comps, static, values) for i, comps, values in samples
    ]


def _nominal(sc: Scatter, design=None) -> tuple:
    """The ``_cases`` arguments (extra, static, values) of a trial's nominal case
    (``design``: the trial's design without the posterior, on a calibrated track)."""
    comps, values = sc.nominal(design)
    return comps, None, values


def _objective_values(spec: OptimisationSpec, records: list[dict]) -> dict:
    """Each objective's value (by its key) from a point's merged records, nominal first.

    The plain outputs of the robust objectives' nominal cases are kept beside them.
    """
    nominal, samples = records[0], records[1:]
    out = {}
    for o in spec.objectives:
        out[o.output] = output_value(nominal, o.output)
        if o.percentile is not None:
            out[o.key] = percentile([output_value(r, o.output) for r in samples], o.percentile)
    return out


def _merged(records: list[dict]) -> dict:
    """One record from a case and its static companion (the case's figures win)."""
    if len(records) == 1:
        return records[0]
    main, static = records
    return dict(
        main,
        error=main.get("error") or static.get("error"),
        summary=(static.get("summary") or {}) | (main.get("summary") or {}),
    )


def _optuna():
    try:
        import optuna
    except ImportError:
        raise StudyError("optimisation needs Optuna: pip install optuna") from None
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    return optuna


def restart_seed(seed: int, search: int) -> int:
    """The seed of search ``search`` (0, 1, ...) of an optimisation seeded ``seed``.

    The first search has the file's seed (a file without restarts searches as before);
    each later one a seed drawn from numpy's ``SeedSequence([seed, search])``, so that
    the searches of one seed are independent of each other and of every other seed's
    first search (``seed + search`` would make seed 1's second search seed 2's first).
    """
    if search == 0:
        return seed
    return int(np.random.SeedSequence([seed, search]).generate_state(1)[0] % 2**31)


def _sampler(spec: OptimisationSpec, optuna, seed: int):
    """The sampler; constraints reach it through each trial (``Trial.set_constraint``)."""
    s = optuna.samplers
    if spec.sampler == "tpe":
        return s.TPESampler(
            seed=seed,
            multivariate=True,
            constant_liar=True,
            n_startup_trials=spec.startup_trials,
        )
    if spec.sampler == "nsga2":
        return s.NSGAIISampler(seed=seed)
    if spec.sampler == "gp":
        try:
            import torch  # noqa: F401
        except ImportError:
            raise StudyError(
                "sampler: 'gp' needs PyTorch (pip install torch); use 'tpe' without it"
            ) from None
        return s.GPSampler(seed=seed)
    return s.RandomSampler(seed=seed)


def _distributions(spec: OptimisationSpec, optuna):
    d = optuna.distributions
    out = {}
    for v in spec.variables:
        if v.choices is not None:
            out[v.label] = d.CategoricalDistribution(list(v.choices))
        elif v.integer:
            out[v.label] = d.IntDistribution(int(math.ceil(v.low)), int(v.high), log=v.log)
        else:
            out[v.label] = d.FloatDistribution(v.low, v.high, log=v.log)
    return out


def _storage(out: Path):
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    out.mkdir(parents=True, exist_ok=True)
    return JournalStorage(JournalFileBackend(str(out / "optuna.journal")))


def _study_name(spec: OptimisationSpec, search: int) -> str:
    """Search ``search``'s study (the first keeps the file's name, so that a journal
    written before restarts existed continues)."""
    return spec.name if search == 0 else f"{spec.name} (search {search + 1})"


def _study_names(storage, optuna) -> set[str]:
    """The studies of the journal ``storage`` (:func:`_storage`)."""
    return set(optuna.get_all_study_names(storage))


def _searches(spec: OptimisationSpec, names: set[str]) -> list[int]:
    """The searches to run or read: those of the budget, and any later ones that a run
    with a larger budget began (in the journal's ``names``: their trials are kept, not
    hidden)."""
    k = len(spec.searches())
    while spec.restart_after and _study_name(spec, k) in names:
        k += 1
    return list(range(k))


def _study(spec: OptimisationSpec, storage, optuna, search: int = 0):
    """The Optuna study of search ``search`` (0, 1, ...) in the journal ``storage`` (one
    :func:`_storage` for all the searches: each opening reads the whole journal)."""
    study = optuna.create_study(
        study_name=_study_name(spec, search),
        directions=_directions(spec),
        sampler=_sampler(spec, optuna, restart_seed(spec.seed, search)),
        load_if_exists=True,
        storage=storage,
    )
    # the base design is the first search's first trial; a later search starts afresh
    if spec.start_from_base and search == 0 and not study.trials:
        start = base_values(spec.base, spec.components, spec.variables)
        if start:
            study.enqueue_trial(start, skip_if_exists=True)
    return study


def finished_trials(spec: OptimisationSpec, out: Path) -> int:
    """How many trials an earlier run into ``out`` finished (0 without its journal).

    Parameters
    ----------
    spec : the optimisation
    out : its output folder
    """
    if not (Path(out) / "optuna.journal").is_file():
        return 0
    optuna = _optuna()
    state = optuna.trial.TrialState
    storage = _storage(Path(out))
    names = _study_names(storage, optuna)
    done = 0
    for k in _searches(spec, names):
        if _study_name(spec, k) not in names:  # the later searches have not begun
            break
        trials = _study(spec, storage, optuna, k).get_trials(deepcopy=False)
        done += sum(t.state in (state.COMPLETE, state.FAIL) for t in trials)
    return done


def _finish(spec: OptimisationSpec, study, trial, recs: list, optuna, reference=None) -> None:
    """Tell Optuna a trial's result from its merged records (the nominal one first)."""
    rec = recs[0]
    outs = _objective_values(spec, recs)
    viol = [c.violation(output_value(rec, c.output)) for c in spec.constraints]
    trial.set_user_attr("case", rec.get("key"))
    viol = [min(v, 1e300) for v in viol]
    trial.set_user_attr("constraints", viol or [0.0])
    if spec.penalty is None:  # else the sampler sees the violations in the value alone
        for c, v in zip(spec.constraints, viol):
            trial.set_constraint(c.output, v)
    error = next((r["error"] for r in recs if r.get("error")), None)
    if error:
        trial.set_user_attr("error", str(error)[:500])
    trial.set_user_attr("outputs", outs)
    values = [outs[o.key] for o in spec.objectives]
    if error or any(v is None for v in values):
        study.tell(trial, state=optuna.trial.TrialState.FAIL)
    elif spec.scalarise:
        value = achievement(outs, reference, spec.objectives)
        if spec.penalty is not None:
            value = penalised(value, spec.constraints, viol, spec.penalty)
        study.tell(trial, value)
    else:
        study.tell(trial, values)


def penalised(value: float, constraints, violations, weight: float) -> float:
    """``value`` plus ``weight`` times the sum of the violations relative to their bounds.

    A design just outside a bound then ranks just behind the feasible designs of the
    same value instead of behind every feasible design, so that a sampler can follow
    good designs that lie along a constraint's boundary (the exterior penalty method).

    Parameters
    ----------
    value : the achievement [-]
    constraints : the constraints (:class:`Constraint`)
    violations : each constraint's violation [in its output's unit]
    weight : the penalty's weight [-]
    """
    total = 0.0
    for c, v in zip(constraints, violations):
        bound = c.max if c.max is not None else c.min
        total += v / (abs(bound) if bound else 1.0)
    return float(value + weight * total)


def achievement(outputs: dict, reference: dict, objectives) -> float:
    """The largest ratio of an output to the reference's (its inverse for a maximised one).

    Below 1 when the outputs are better than the reference in every objective: the
    achievement function of the reference-point method (Wierzbicki 1980) in ratios,
    so that objectives of different units weigh alike.

    Parameters
    ----------
    outputs : output name -> value of a trial
    reference : output name -> value of the reference design
    objectives : the objectives (:class:`Objective`)
    """
    ratios = []
    for o in objectives:
        y, r = outputs[o.key], reference[o.key]
        if r is None or r <= 0 or y <= 0:
            ratios.append(y - (r or 0.0) if o.direction == "minimize" else (r or 0.0) - y)
        else:
            ratios.append(y / r if o.direction == "minimize" else r / y)
    return float(max(ratios))


def run_optimisation(
    spec: OptimisationSpec,
    out: Path,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    serial: bool = False,
    progress: Callable[[dict], None] | None = None,
) -> tuple[list[Trial], dict]:
    """Run (or continue) an optimisation until it has ``spec.trials`` finished trials.

    Parameters
    ----------
    spec : the optimisation (:func:`read_optimisation`)
    out : output folder: the journal, the case cache
    scheduler, workers, serial : where the trials run, as for studies
    progress : called with each trial's case record as it is finished or found

    Returns
    -------
    trials, references : every finished trial, in order; each reference design's outputs
    """
    optuna = _optuna()
    out = Path(out)
    with open_cluster(scheduler, workers, serial) as client:
        batch = spec.batch or workers_of(client)
        refs = reference_outputs(spec, out, client, serial, progress)
        reference = refs[spec.references[0]] if spec.scalarise else None
        sizes, studies = spec.searches(), []
        storage = _storage(out)
        for k in _searches(spec, _study_names(storage, optuna)):
            first = spec.first_trial(k)
            study = _study(spec, storage, optuna, k)
            if k < len(sizes):
                _search(spec, study, k, sizes[k], first, out, batch, client, serial, progress,
                        optuna, reference)  # fmt: skip
            studies.append((first, study))
    return [t for first, study in studies for t in trials_of(spec, study, optuna, first)], refs


def _search(spec: OptimisationSpec, study, search: int, size: int, first: int, out: Path,
            batch: int, client, serial, progress, optuna, reference) -> None:  # fmt: skip
    """Run (or continue) search ``search`` (its ``study``) until it has ``size``
    finished trials; its trial numbers start at ``first`` of the whole optimisation."""
    dists = _distributions(spec, optuna)
    state = optuna.trial.TrialState
    main, start = study.sampler, _startup_sampler(spec, optuna, restart_seed(spec.seed, search))
    while True:
        trials = study.get_trials(deepcopy=False)
        done = sum(t.state in (state.COMPLETE, state.FAIL) for t in trials)
        study.sampler = start if start is not None and done < spec.startup_trials else main
        running = [
            optuna.trial.Trial(study, t._trial_id) for t in trials if t.state == state.RUNNING
        ]  # left by an interruption
        if done >= size and not running:
            return
        asked = [study.ask(dists) for _ in range(max(0, min(batch, size - done)))]
        todo = running + asked
        if spec.screen:
            todo = _screened(spec, study, todo, out, client, serial, progress, optuna, first)
        groups = [_groups(spec, t.params, f"trial {first + t.number}") for t in todo]
        flat = [c for g in groups for u in g for c in u]
        records = iter(run_study(flat, out, progress=progress, client=client, serial=serial))
        for t, g in zip(todo, groups):
            recs = [_merged([next(records) for _ in u]) for u in g]
            _finish(spec, study, t, recs, optuna, reference)


def _screened(spec: OptimisationSpec, study, todo, out, client, serial, progress, optuna,
               first: int = 0):  # fmt: skip
    """The trials of ``todo`` that meet the constraints on their static companion; the
    others are told now, without their other cases.

    An infeasible trial is told as complete with the worst value of each objective:
    TPE and NSGA-II rank infeasible trials by their constraint violation alone, so they
    propose the same trials as without the screen, and the long-term case of a design
    that the 0.5 mm rule rules out is never run. Its objectives are left blank.
    """
    statics = [_cases(spec, t.params, f"trial {first + t.number}", static=True)[-1] for t in todo]
    records = run_study(statics, out, progress=progress, client=client, serial=serial)
    keep = []
    for t, rec in zip(todo, records):
        viol = [min(c.violation(output_value(rec, c.output)), 1e300) for c in spec.constraints]
        if rec.get("error") or sum(viol) == 0.0:
            keep.append(t)  # feasible (or failed: the full trial records why)
            continue
        t.set_user_attr("case", rec.get("key"))
        t.set_user_attr("constraints", viol)
        t.set_user_attr("screened", True)
        for c, v in zip(spec.constraints, viol):
            t.set_constraint(c.output, v)
        t.set_user_attr("outputs", {o.key: None for o in spec.objectives})
        worst = [math.inf if d == "minimize" else -math.inf for d in _directions(spec)]
        study.tell(t, worst)
    return keep


def _directions(spec: OptimisationSpec) -> list[str]:
    return ["minimize"] if spec.scalarise else [o.direction for o in spec.objectives]


def _startup_sampler(spec: OptimisationSpec, optuna, seed: int):
    """A scrambled Sobol' sampler for the first trials (None: the main sampler's own)."""
    if spec.startup != "qmc" or spec.sampler != "tpe":
        return None
    return optuna.samplers.QMCSampler(
        qmc_type="sobol", scramble=True, seed=seed, warn_independent_sampling=False
    )


def reference_outputs(
    spec: OptimisationSpec, out: Path, client=None, serial=True, progress=None
) -> dict:
    """Each reference design's outputs, computed as cases on the base (cached).

    Parameters
    ----------
    spec : the optimisation
    out : output folder (the case cache)
    client : a Dask client to run on (None: in this process when ``serial``)
    serial : run in this process
    progress : called with each case's record
    """
    refs = {}
    for r in spec.references:
        plain = replace(spec, base=dict(spec.base, designs=[r]), components=(), variables=())
        groups = _groups(plain, {}, f"reference {r}")
        flat = [c for u in groups for c in u]
        records = iter(run_study(flat, out, progress=progress, client=client, serial=serial))
        outs = _objective_values(plain, [_merged([next(records) for _ in u]) for u in groups])
        refs[r] = outs
    return refs


def trials_of(spec: OptimisationSpec, study, optuna, first: int = 0) -> list[Trial]:
    """The finished trials of an Optuna study as :class:`Trial` records, numbered from
    ``first`` (the study's first trial's number in the whole optimisation)."""
    state = optuna.trial.TrialState
    out = []
    for t in study.get_trials(deepcopy=False, states=(state.COMPLETE, state.FAIL)):
        values = t.values if t.state == state.COMPLETE else [None] * len(spec.objectives)
        outs = t.user_attrs.get("outputs") or {o.key: v for o, v in zip(spec.objectives, values)}
        viol = float(sum(t.user_attrs.get("constraints", [0.0])))
        out.append(
            Trial(
                first + t.number,
                dict(t.params),
                outs,
                viol,
                t.state.name,
                t.user_attrs.get("case", ""),
                t.user_attrs.get("error"),
            )
        )
    return out


def dominates(a: dict, b: dict, objectives) -> bool:
    """Whether outputs ``a`` are at least as good as ``b`` in every objective and better
    in one (for each objective's direction).

    Parameters
    ----------
    a, b : output name -> value
    objectives : the objectives (:class:`Objective`)
    """
    better = False
    for o in objectives:
        x, y = a.get(o.key), b.get(o.key)
        if x is None or y is None:
            return False
        if o.direction == "maximize":
            x, y = -x, -y
        if x > y:
            return False
        better |= x < y
    return better


def pareto(trials: list[Trial], objectives) -> list[Trial]:
    """The feasible trials that no other feasible trial dominates (the best, for one).

    Parameters
    ----------
    trials : the finished trials (:class:`Trial`)
    objectives : the objectives (:class:`Objective`)
    """
    ok = [t for t in trials if t.feasible]
    return [t for t in ok if not any(dominates(u.outputs, t.outputs, objectives) for u in ok)]
