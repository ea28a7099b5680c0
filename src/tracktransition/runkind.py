"""Run kinds: one class per kind of run, with a typed input spec and a typed result.

A run kind (:class:`RunKind`) has a name, a spec class (a frozen pydantic model,
:class:`Spec`), a result class and ``run(spec)``. The same spec is what the API builds
from its arguments, what the command line fills from its options (``tracktransition
kind NAME --set field=value``), what a study case is, what provenance records (as JSON)
and what ``tracktransition rerun`` rebuilds. A new kind is one module::

    class ToySpec(Spec):
        design: DesignInput = "standard"
        load: Quantity("N", "kN") = 95.6e3

    @RUN_KINDS.register
    class Toy(RunKind):
        name = "toy"
        spec = ToySpec

        def run(self, spec, context=RunContext()):
            ...

Its result has a typed ``summary`` (a dataclass with ``to_dict()``, or a dict), a
pure ``to_xarray()`` and ``save(folder) -> list[Path]`` (:class:`Result`). Plug-in
packages name their kinds in the entry-point group ``tracktransition.run_kinds``, as
this package names its built-in ones (:data:`BUILT_IN_RUN_KINDS`).

Values in a spec follow :data:`~tracktransition.units.UNITS_RULE`: built from Python
(:meth:`Spec.build`, :meth:`Spec.from_json`) a bare number is SI; read from a file or
the command line (:meth:`Spec.from_text`) a dimensional value carries its unit. A
speed is the one exception, stated once in :func:`~tracktransition.units.speed_si`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Annotated, Any, ClassVar, Protocol, Self, cast, runtime_checkable

from pydantic import BaseModel, ConfigDict, TypeAdapter, ValidationError

from .errors import InputError, TrackTransitionError
from .messages import format_with_hints
from .registry import Registry
from .units import FROM_FILE

__all__ = [
    "Spec",
    "RunKind",
    "RunContext",
    "Result",
    "BUILT_IN_RUN_KINDS",
    "RUN_KINDS",
    "run_kind",
    "default_json",
]


class Spec(BaseModel):
    """The typed inputs of a run (frozen; unknown fields refused).

    Subclasses declare fields with the annotations of :mod:`tracktransition.units`
    (``Quantity("m", "mm")``) and of :mod:`tracktransition.runs.fields` (designs,
    vehicles, speeds, options), so that one rule reads every value.
    """

    model_config = ConfigDict(
        frozen=True, extra="forbid", arbitrary_types_allowed=True, validate_default=True
    )

    @classmethod
    def build(cls, **values) -> Self:
        """The spec from Python values (a bare number is SI).

        Raises
        ------
        TrackTransitionError
            The error a field's reader raised (its message names the field), or an
            :class:`~tracktransition.errors.InputError` listing every problem.
        """
        return cls._validated(values, None, cls.__name__)

    @classmethod
    def from_text(cls, values: dict, origin: str) -> Self:
        """The spec from values as read from a file or the command line (a dimensional
        value carries its unit; a bare speed is km/h).

        Parameters
        ----------
        values : field name -> value as written
        origin : where the values come from, for messages ("study case 3", "--set")
        """
        return cls._validated(values, FROM_FILE, origin)

    @classmethod
    def from_json(cls, data: dict) -> Self:
        """The spec from :meth:`to_json` (as provenance records it).

        Parameters
        ----------
        data : the JSON object
        """
        return cls._validated(dict(data), FROM_FILE, "the recorded spec")

    def to_json(self) -> dict:
        """The spec as a JSON object written as a file would be (every dimensional value
        with its unit), which :meth:`from_json` and :meth:`from_text` read back to an
        equal spec."""
        return self.model_dump(mode="json")

    @classmethod
    def _validated(cls, values: dict, context: dict | None, origin: str) -> Self:
        if context is not None:  # defaults are Python values: given as their text
            values = {**_text_defaults(cls, frozenset(values)), **values}
        try:
            return cls.model_validate(values, context=context)
        except ValidationError as exc:
            errors = exc.errors(include_url=False)
            first = (errors[0].get("ctx") or {}).get("error") if errors else None
            if len(errors) == 1 and isinstance(first, TrackTransitionError):
                raise first from None  # its message names the field already
            raise InputError(format_with_hints(exc, origin, cls)) from None


def _text_defaults(cls: type[Spec], given: frozenset[str]) -> dict:
    """The defaults of the fields not ``given``, as text (their JSON form): a default is
    written in Python (SI), and text reads a bare number otherwise."""
    return {
        name: default_json(cls, name)
        for name, info in cls.model_fields.items()
        if name not in given and not info.is_required()
    }


def default_json(cls: type[Spec], name: str) -> Any:
    """The default of a spec's field as its JSON text form (None: no default).

    Parameters
    ----------
    cls : the spec class
    name : the field's name
    """
    info = cls.model_fields[name]
    if info.is_required():
        return None
    adapter = _adapter(cls, name)
    value = adapter.validate_python(info.get_default(call_default_factory=True))
    return adapter.dump_python(value, mode="json")


@cache
def _adapter(cls: type[Spec], name: str) -> TypeAdapter:
    info = cls.model_fields[name]
    if not info.metadata:
        return TypeAdapter(cast(Any, info.annotation))
    return TypeAdapter(cast(Any, Annotated)[(info.annotation, *info.metadata)])


@dataclass(frozen=True)
class RunContext:
    """How a run is carried out, apart from what it computes (not part of the spec).

    Attributes
    ----------
    progress : called with (work done, work) as the run goes
    checkpoint : a checkpoint file written as the run goes; None: none
    resume : continue from ``checkpoint``
    notes : added to the run's provenance (where an irregularity came from)
    """

    progress: Callable[..., None] | None = None
    checkpoint: str | Path | None = None
    resume: bool = False
    notes: dict = field(default_factory=dict)


@runtime_checkable
class Result(Protocol):
    """What every run kind's result offers."""

    @property
    def summary(self) -> Any:
        """The key figures (a typed summary with ``to_dict()``)."""

    def to_xarray(self) -> Any:
        """The result as an xarray Dataset; writes nothing."""

    def save(self, out: str | Path, plots: bool = True) -> list[Path]:
        """Write the result's files into ``out`` and return their paths."""


class RunKind:
    """One kind of run: its name, its spec class and how it runs.

    Subclasses set :attr:`name`, :attr:`spec` and :attr:`result` and implement
    :meth:`run`.
    """

    #: The kind's name, as studies, the command line and provenance write it.
    name: ClassVar[str] = ""
    #: The class of its inputs.
    spec: ClassVar[type[Spec]] = Spec
    #: The class of its results (a :class:`Result`).
    result: ClassVar[type] = object
    #: One line on what it computes, for the command line's help.
    help: ClassVar[str] = ""

    def run(self, spec: Any, context: RunContext = RunContext()) -> Any:
        """Compute the run of ``spec``.

        Parameters
        ----------
        spec : an instance of :attr:`spec`
        context : progress, checkpoint and notes

        Returns
        -------
        result : a :class:`Result`
        """
        raise NotImplementedError

    def study_record(self, result: Any) -> dict:
        """What a study keeps of a result: its key figures (numbers, words, flags).

        Parameters
        ----------
        result : what :meth:`run` returned
        """
        summary = result.summary
        data = summary.to_dict() if hasattr(summary, "to_dict") else dict(summary)
        return {"summary": {k: v for k, v in data.items() if _scalar(v)}}


def _scalar(v) -> bool:
    return v is None or isinstance(v, (bool, int, float, str))


#: The built-in run kinds: entry-point name -> ``"module:class"``, as ``pyproject.toml``
#: declares them in the group ``tracktransition.run_kinds`` (a test holds the two
#: equal). They are loaded as plug-ins are, on the first lookup of :data:`RUN_KINDS`.
BUILT_IN_RUN_KINDS = {
    "pass": "tracktransition.runs.train_run:TrainRunKind",
    "longterm": "tracktransition.runs.longterm:LongTermKind",
    "lifecycle": "tracktransition.runs.lifecycle:LifecycleKind",
    "minimum-length": "tracktransition.runs.minimum_length:MinimumLengthKind",
    "receptance": "tracktransition.runs.receptance:ReceptanceKind",
    "static": "tracktransition.runs.static:Static",
    "optimise": "tracktransition.runs.optimise:OptimiseKind",
    "sensitivity": "tracktransition.runs.sensitivity:SensitivityKind",
    "uncertainty": "tracktransition.runs.uncertainty:UncertaintyKind",
}

#: The run kinds by name: the built-ins, then the plug-ins of the entry-point group
#: ``tracktransition.run_kinds``, loaded on the first lookup; ``RUN_KINDS.register``
#: adds one from a script.
RUN_KINDS: Registry[type[RunKind]] = Registry(
    "run kind", key=lambda k: k.name, builtins=BUILT_IN_RUN_KINDS
)


def run_kind(name: str) -> RunKind:
    """The registered run kind called ``name``, ready to run.

    Parameters
    ----------
    name : its name

    Raises
    ------
    RegistryError
        For an unknown name (the message lists the known ones).
    """
    return RUN_KINDS.get(name)()
