"""What the search kinds (optimise, sensitivity, uncertainty) share: the work folder of
their cases, where the cases run, and the count of the work done.

A search runs its cases through the study runner, which caches each under
``FOLDER/cases`` by its key. The folder is the one the API or the search's command
gives (run again there, a search continues where it stopped), else the run context's
``checkpoint``, else a temporary folder that goes when the run has finished. The cases
run in this process unless a scheduler or a number of workers is given: a search that
is itself a study case runs inside a worker of that study, where no second cluster is
started.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

from ..runkind import RunContext, RunKind, Spec
from ..studies.spec import StudyError
from .provenance import kind_provenance

if TYPE_CHECKING:
    from ..assimilation.calibrated import CalibratedTrack
    from ..studies.search_specs import SearchFile

__all__ = [
    "search_folder",
    "in_process",
    "case_counter",
    "run_cases",
    "given_folder",
    "check_calibrated",
    "calibration_items",
    "search_provenance",
]

T = TypeVar("T")


@contextmanager
def search_folder(out: str | Path | None, context: RunContext) -> Iterator[Path]:
    """The work folder of a search's cases (made if missing).

    Parameters
    ----------
    out : the folder; None: ``context.checkpoint``, else a temporary folder
    context : the run's context
    """
    given = out if out is not None else context.checkpoint
    if given is not None:
        Path(given).mkdir(parents=True, exist_ok=True)
        yield Path(given)
        return
    with tempfile.TemporaryDirectory(prefix="tracktransition-search-") as tmp:
        yield Path(tmp)


def in_process(serial: bool | None, scheduler: str | None, workers: int | None) -> bool:
    """Whether a search's cases run one after another in this process: as asked, or
    (None) unless a scheduler or a number of workers is given.

    Parameters
    ----------
    serial : as asked; None: not said
    scheduler, workers : where the cases would run otherwise
    """
    return serial if serial is not None else (scheduler is None and workers is None)


def case_counter(
    on_case: Callable[[dict], None] | None,
    progress: Callable[..., None] | None,
    total: int,
    counts: Callable[[dict], bool] | None = None,
) -> Callable[[dict], None] | None:
    """The callback a search gives the study runner: ``on_case`` with each case's
    record, and ``progress`` with (units done, ``total``) as records finish units.

    Parameters
    ----------
    on_case : called with each record (None: not)
    progress : called with (done, total) (None: not)
    total : the units of work (trials, points, samples)
    counts : whether a record finishes one unit; None: every record does
    """
    if progress is None:
        return on_case
    done = [0]

    def one(rec: dict) -> None:
        if on_case is not None:
            on_case(rec)
        if counts is None or counts(rec):
            done[0] = min(done[0] + 1, total)
            progress(done[0], total)

    return one


def run_cases(
    runner: Callable[..., T],
    search: object,
    context: RunContext,
    *,
    out: str | Path | None,
    scheduler: str | None,
    workers: int | None,
    serial: bool | None,
    on_case: Callable[[dict], None] | None,
    total: int,
    counts: Callable[[dict], bool] | None = None,
    **more,
) -> T:
    """What a search's ``runner`` returns, run on ``search`` in its work folder
    (:func:`search_folder`), in this process or not (:func:`in_process`), with the
    callback of :func:`case_counter`.

    Parameters
    ----------
    runner : the search's study function, called as ``runner(search, folder, scheduler=,
        workers=, serial=, progress=, **more)``
    search : the search as ``runner`` takes it
    context : the run's context (``checkpoint``, ``progress``)
    out, scheduler, workers, serial, on_case : as the search kind's ``run`` was given
    total, counts : as for :func:`case_counter`
    **more : further arguments of ``runner``
    """
    progress = case_counter(on_case, context.progress, total, counts)
    with search_folder(out, context) as folder:
        return runner(
            search,
            folder,
            scheduler=scheduler,
            workers=workers,
            serial=in_process(serial, scheduler, workers),
            progress=progress,
            **more,
        )


def given_folder(out: str | Path | None) -> Path | None:
    """The work folder a search's result records: the one given (None: a temporary or
    the context's one, not recorded).

    Parameters
    ----------
    out : the folder given; None: none
    """
    return None if out is None else Path(out)


def check_calibrated(spec: SearchFile, calibration: CalibratedTrack | None) -> None:
    """A search on a calibrated track needs its file read for one, and the other way
    round (:meth:`~tracktransition.studies.search_specs.SearchFile.read`'s
    ``calibrated``: the checks between its fields differ).

    Parameters
    ----------
    spec : the search file's spec
    calibration : the calibrated track; None: none
    """
    if spec.calibrated and calibration is None:
        raise StudyError(f"calibration: the {spec.what} file was read for a calibration; give one")
    if calibration is not None and not spec.calibrated:
        raise StudyError(
            f"calibration: read the {spec.what} file for it ({type(spec).__name__}.read(table, "
            "calibrated=True))"
        )


def calibration_items(calibration: CalibratedTrack | None) -> dict:
    """The provenance of a search's calibration: the assimilation's folder and key
    (none without one).

    Parameters
    ----------
    calibration : the calibrated track; None: none
    """
    if calibration is None:
        return {}
    return {"calibration": {"folder": calibration.origin, "key": calibration.key}}


def search_provenance(
    kind: RunKind, spec: Spec, name: str, calibration: CalibratedTrack | None, **counts
) -> dict:
    """The provenance of a search: its name, its ``counts`` (trials, samples), its
    calibration's items (:func:`calibration_items`), then the spec.

    Parameters
    ----------
    kind : the search's run kind
    spec : the search file's spec
    name : the search's name
    calibration : the calibrated track; None: none
    **counts : the size of the search
    """
    return kind_provenance(kind, spec, search=name, **counts, **calibration_items(calibration))
