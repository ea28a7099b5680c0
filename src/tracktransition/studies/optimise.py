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

Optuna's study lives in a journal file (``OUT/optuna.journal``). Run again with the same
``--out``, an optimisation continues where it stopped: finished trials are kept, a
trial that was running when it was interrupted is finished from the case cache (or
computed), and only the trials still missing are asked for.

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

from ..evaluation.summaries import StaticSummary
from ..model.limits import limit
from .runner import open_cluster, run_study, workers_of
from .search import (
    base_table,
    base_values,
    check_count,
    check_output,
    output_value,
    parse_variables,
    trial_case,
)
from .spec import StudyError, single_case

__all__ = [
    "Objective",
    "Constraint",
    "OptimisationSpec",
    "Trial",
    "read_optimisation",
    "run_optimisation",
    "finished_trials",
    "SAMPLERS",
    "dominates",
    "pareto",
    "achievement",
    "reference_outputs",
]

SAMPLERS = ("tpe", "nsga2", "gp", "random")
_STATIC_ONLY = set(StaticSummary.__dataclass_fields__) - {
    "max_gap_mm",
    "unsupported_sleepers",
}
_KNOWN = {
    "search",
    "name",
    "description",
    "trials",
    "sampler",
    "seed",
    "batch",
    "start_from_base",
    "startup_trials",
    "base",
    "variables",
    "objectives",
    "constraints",
    "references",
    "scalarise",
    "startup",
}


@dataclass(frozen=True)
class Objective:
    """An output to minimise or maximise."""

    output: str
    direction: str = "minimize"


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


def _objectives(table) -> tuple[Objective, ...]:
    raw = table.get("objectives")
    if isinstance(raw, dict):
        raw = [raw]
    if not isinstance(raw, list) or not raw:
        raise StudyError("objectives: expected [[objectives]] tables with an output")
    out = []
    for i, o in enumerate(raw):
        where = f"objectives[{i}]"
        if not isinstance(o, dict) or set(o) - {"output", "direction"}:
            raise StudyError(f"{where}: expected {{ output = '...', direction = 'minimize' }}")
        from .search import OUTPUTS

        name = check_output(o.get("output"), f"{where}.output")
        d = o.get("direction", OUTPUTS.get(name).better)
        if d not in ("minimize", "maximize"):
            raise StudyError(f"{where}.direction: 'minimize' or 'maximize', not {d!r}")
        out.append(Objective(name, d))
    return tuple(out)


def _constraints(table) -> tuple[Constraint, ...]:
    raw = table.get("constraints", [])
    if not isinstance(raw, list):
        raise StudyError("constraints: expected [[constraints]] tables")
    out = []
    for i, c in enumerate(raw):
        where = f"constraints[{i}]"
        if not isinstance(c, dict) or set(c) - {"output", "max", "min"}:
            raise StudyError(f"{where}: expected {{ output = '...', max = ... }}")
        name = check_output(c.get("output"), f"{where}.output")
        bounds = {}
        for k in ("max", "min"):
            v = c.get(k)
            if v is not None and (
                isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)
            ):
                raise StudyError(f"{where}.{k}: expected a number in the output's unit")
            bounds[k] = None if v is None else float(v)
        if bounds["max"] is None and bounds["min"] is None:
            raise StudyError(f"{where}: give max, min or both")
        lo, hi = bounds["min"], bounds["max"]
        if lo is not None and hi is not None and lo > hi:
            raise StudyError(f"{where}: min is above max")
        out.append(Constraint(name, **bounds))
    return tuple(out)


def read_optimisation(table: dict, trials: int | None = None) -> OptimisationSpec:
    """An optimisation file's table, checked, with every trial's case buildable.

    Parameters
    ----------
    table : the file's table (:func:`~tracktransition.studies.search.load_search`)
    trials : the number of trials; None: the file's ``trials``

    Raises
    ------
    StudyError
        Naming the field: an unknown field, path or output, reversed bounds, a
        sampler that is not one of :data:`SAMPLERS`, a trial count below 1.
    """
    unknown = set(table) - _KNOWN
    if unknown:
        raise StudyError(
            f"optimise: unknown field(s) {', '.join(sorted(unknown))}; known: "
            f"{', '.join(sorted(_KNOWN))}"
        )
    base, comps = base_table(table)
    variables = tuple(parse_variables(table.get("variables"), "variables"))
    n = check_count(table.get("trials", 50) if trials is None else trials, "trials", 1,
                    int(limit("study_cases")))  # fmt: skip
    sampler = table.get("sampler", "tpe")
    if sampler not in SAMPLERS:
        raise StudyError(f"sampler: one of {', '.join(SAMPLERS)}, not {sampler!r}")
    refs = table.get("references", [])
    if not isinstance(refs, list) or not all(isinstance(r, str) for r in refs):
        raise StudyError("references: expected a list of design names or files")
    scalarise, startup = table.get("scalarise"), table.get("startup", "random")
    if scalarise not in (None, "reference"):
        raise StudyError(f"scalarise: 'reference' or left out, not {scalarise!r}")
    if scalarise and not refs:
        raise StudyError("scalarise: 'reference' needs a design in references")
    if startup not in ("random", "qmc"):
        raise StudyError(f"startup: 'random' or 'qmc', not {startup!r}")
    spec = OptimisationSpec(
        name=str(table.get("name", "optimisation")),
        base=base,
        components=comps,
        variables=variables,
        objectives=_objectives(table),
        constraints=_constraints(table),
        trials=n,
        sampler=sampler,
        seed=check_count(table.get("seed", 1), "seed", 0, 2**31),
        batch=None if table.get("batch") is None else check_count(table["batch"], "batch", 1, 64),
        start_from_base=bool(table.get("start_from_base", True)),
        startup_trials=check_count(table.get("startup_trials", 10), "startup_trials", 0, 1000),
        references=tuple(refs),
        table=table,
        scalarise=scalarise,
        startup=startup,
    )
    for v in variables:  # every path and value is checked before anything runs
        for x in {v.low, v.high, v.middle} if v.choices is None else v.choices:
            _cases(spec, {**{u.label: u.middle for u in variables}, v.label: x}, "check")
    for r in refs:
        single_case(dict(base, designs=[r]), {}, ())
    return spec


def _needs_static(spec: OptimisationSpec) -> bool:
    names = {o.output for o in spec.objectives} | {c.output for c in spec.constraints}
    return spec.base.get("kind") != "static" and bool(names & _STATIC_ONLY)


def _cases(spec: OptimisationSpec, x: dict, name: str) -> list:
    """The case of a point (and its static companion when an output needs one)."""
    case = trial_case(spec.base, spec.components, spec.variables, x, name)
    if not _needs_static(spec):
        return [case]
    static = trial_case(
        dict(spec.base, kind="static"), spec.components, spec.variables, x, name + " (static)"
    )
    return [case, static]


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


def _sampler(spec: OptimisationSpec, optuna):
    """The sampler; constraints reach it through each trial (``Trial.set_constraint``)."""
    s = optuna.samplers
    if spec.sampler == "tpe":
        return s.TPESampler(
            seed=spec.seed,
            multivariate=True,
            constant_liar=True,
            n_startup_trials=spec.startup_trials,
        )
    if spec.sampler == "nsga2":
        return s.NSGAIISampler(seed=spec.seed)
    if spec.sampler == "gp":
        try:
            import torch  # noqa: F401
        except ImportError:
            raise StudyError(
                "sampler: 'gp' needs PyTorch (pip install torch); use 'tpe' without it"
            ) from None
        return s.GPSampler(seed=spec.seed)
    return s.RandomSampler(seed=spec.seed)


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


def _study(spec: OptimisationSpec, out: Path, optuna):
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    out.mkdir(parents=True, exist_ok=True)
    storage = JournalStorage(JournalFileBackend(str(out / "optuna.journal")))
    study = optuna.create_study(
        study_name=spec.name,
        storage=storage,
        directions=["minimize"] if spec.scalarise else [o.direction for o in spec.objectives],
        sampler=_sampler(spec, optuna),
        load_if_exists=True,
    )
    if spec.start_from_base and not study.trials:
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
    trials = _study(spec, Path(out), optuna).get_trials(deepcopy=False)
    return sum(t.state in (state.COMPLETE, state.FAIL) for t in trials)


def _finish(spec: OptimisationSpec, study, trial, rec: dict, optuna, reference=None) -> None:
    outs = {o.output: output_value(rec, o.output) for o in spec.objectives}
    viol = [c.violation(output_value(rec, c.output)) for c in spec.constraints]
    trial.set_user_attr("case", rec.get("key"))
    viol = [min(v, 1e300) for v in viol]
    trial.set_user_attr("constraints", viol or [0.0])
    for c, v in zip(spec.constraints, viol):
        trial.set_constraint(c.output, v)
    if rec.get("error"):
        trial.set_user_attr("error", str(rec["error"])[:500])
    trial.set_user_attr("outputs", outs)
    values = list(outs.values())
    if rec.get("error") or any(v is None for v in values):
        study.tell(trial, state=optuna.trial.TrialState.FAIL)
    elif spec.scalarise:
        study.tell(trial, achievement(outs, reference, spec.objectives))
    else:
        study.tell(trial, values)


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
        y, r = outputs[o.output], reference[o.output]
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
    study = _study(spec, out, optuna)
    dists = _distributions(spec, optuna)
    state = optuna.trial.TrialState
    main, first = study.sampler, _startup_sampler(spec, optuna)
    with open_cluster(scheduler, workers, serial) as client:
        batch = spec.batch or workers_of(client)
        refs = reference_outputs(spec, out, client, serial, progress)
        reference = refs[spec.references[0]] if spec.scalarise else None
        while True:
            trials = study.get_trials(deepcopy=False)
            done = sum(t.state in (state.COMPLETE, state.FAIL) for t in trials)
            study.sampler = first if first is not None and done < spec.startup_trials else main
            running = [
                optuna.trial.Trial(study, t._trial_id) for t in trials if t.state == state.RUNNING
            ]  # left by an interruption
            if done >= spec.trials and not running:
                break
            asked = [study.ask(dists) for _ in range(max(0, min(batch, spec.trials - done)))]
            todo = running + asked
            groups = [_cases(spec, t.params, f"trial {t.number}") for t in todo]
            flat = [c for g in groups for c in g]
            records = run_study(flat, out, progress=progress, client=client, serial=serial)
            i = 0
            for t, g in zip(todo, groups):
                _finish(spec, study, t, _merged(records[i : i + len(g)]), optuna, reference)
                i += len(g)
    return trials_of(spec, study, optuna), refs


def _startup_sampler(spec: OptimisationSpec, optuna):
    """A scrambled Sobol' sampler for the first trials (None: the main sampler's own)."""
    if spec.startup != "qmc" or spec.sampler != "tpe":
        return None
    return optuna.samplers.QMCSampler(
        qmc_type="sobol", scramble=True, seed=spec.seed, warn_independent_sampling=False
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
        cases = _cases(
            replace(spec, base=dict(spec.base, designs=[r]), components=(), variables=()),
            {},
            f"reference {r}",
        )
        recs = run_study(cases, out, progress=progress, client=client, serial=serial)
        refs[r] = {o.output: output_value(_merged(recs), o.output) for o in spec.objectives}
    return refs


def trials_of(spec: OptimisationSpec, study, optuna) -> list[Trial]:
    """The finished trials of an Optuna study as :class:`Trial` records."""
    state = optuna.trial.TrialState
    out = []
    for t in study.get_trials(deepcopy=False, states=(state.COMPLETE, state.FAIL)):
        values = t.values if t.state == state.COMPLETE else [None] * len(spec.objectives)
        outs = t.user_attrs.get("outputs") or {o.output: v for o, v in zip(spec.objectives, values)}
        viol = float(sum(t.user_attrs.get("constraints", [0.0])))
        out.append(
            Trial(
                t.number,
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
        x, y = a.get(o.output), b.get(o.output)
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
