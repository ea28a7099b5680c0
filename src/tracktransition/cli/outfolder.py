"""The results folder (``--out``) of a command.

Every command that writes a results folder runs inside :func:`results_folder`:

- The folder is locked while the command writes it; a second command on the same
  folder is refused (exit 2) with the holder's process, host, command and start time.
  A lock left by a run that no longer runs is taken over, with a note.
- An input file inside the folder is never replaced by a result of the same name
  (``static design.toml --out .``): the command is refused before it starts.
- A folder holding the results of another run (another command, or other inputs) is
  refused unless ``--overwrite``; the same command with the same inputs may replace its
  own results (``tracktransition run`` twice in a row). The results replaced go
  entirely: the files of the earlier run that this one does not write are removed
  once this one has finished, so that a folder holds one run. (``reproduce`` gathers
  a folder per study under its --out: it is locked, but neither refused nor cleared.)
- A run's files are made in a hidden work folder and moved into the folder when all
  are written (:func:`publish`); a long-term run keeps its checkpoint there until it
  finishes (:func:`checkpoint_path`), so that interrupting a second run of a finished
  folder leaves the finished run's files as they were, and nothing of the new one
  beside them but the hidden checkpoint that ``--resume`` continues.
"""

from __future__ import annotations

import json
import shlex
import shutil
import tempfile
from collections.abc import Callable
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field
from pathlib import Path

import typer

from .._atomic import WriteError, atomic_write_bytes, remove_stale_temporaries
from .._lazy import lazy
from ..io.folders import (
    LOCK,
    MANIFEST,
    WORK,
    FolderBusy,
    FolderLock,
    commit,
    read_manifest,
    snapshot,
    write_manifest,
)
from ..io.names import (
    CALIBRATED_CSV,
    CALIBRATED_TOML,
    CASES_DIR,
    CHECKPOINT_NPZ,
    COMPARISON_JSON,
    COMPARISON_MD,
    DESIGN_TOML,
    ENSEMBLE_DIR,
    INDICES_CSV,
    LINE_CSV,
    LINE_MD,
    MINIMUM_LENGTH_CSV,
    PAD_CURVES_CSV,
    PAD_DESIGN_CSV,
    RECEPTANCE_CSV,
    REPORT_HTML,
    SETTLEMENT_CSV,
    SETTLEMENT_LAWS_CSV,
    STATIC_CSV,
    STUDY_TOML,
    SUMMARY_CSV,
    SUMMARY_JSON,
    TRANSITIONS_DIR,
    TRIALS_CSV,
    UNCERTAINTY_CSV,
    VEHICLE_TOML,
)
from .app import Fail, for_command, plain

# What only some commands use, imported on its first call (see _lazy).
NpzCheckpoint = lazy("tracktransition.io.checkpoint", "NpzCheckpoint")

__all__ = [
    "results_folder",
    "resolve",
    "publish",
    "checkpoint_path",
    "run_work_folder",
    "current",
    "overwrite_given",
    "named_in",
]

#: Options that do not make a run another run: where it goes, how it is continued or
#: computed, whether figures are drawn, how far a search or a sample goes on.
IGNORED = frozenset({"out", "resume", "restart", "plots", "scheduler", "workers", "serial",
                     "docs", "trials", "samples"})  # fmt: skip
#: Commands whose --out is not a results folder they own (report writes one HTML file;
#: rerun manages its target itself).
UNMANAGED = frozenset({"report", "rerun"})
#: Commands whose --out gathers a folder per run (reproduce NAME writes OUT/NAME, each
#: whole): locked while they write, but neither refused nor cleared by another.
GATHERING = frozenset({"reproduce"})
#: Names of the files results use: an input of such a name inside --out would be
#: replaced by the run's own.
RESULT_NAMES = frozenset({
    DESIGN_TOML, VEHICLE_TOML, STUDY_TOML, CALIBRATED_TOML, SUMMARY_JSON,
    SUMMARY_CSV, STATIC_CSV, SETTLEMENT_CSV, CALIBRATED_CSV, RECEPTANCE_CSV,
    SETTLEMENT_LAWS_CSV, PAD_DESIGN_CSV, PAD_CURVES_CSV, TRIALS_CSV,
    INDICES_CSV, UNCERTAINTY_CSV, MINIMUM_LENGTH_CSV, CHECKPOINT_NPZ,
    COMPARISON_MD, COMPARISON_JSON, REPORT_HTML, LINE_CSV, LINE_MD,
})  # fmt: skip
RESULT_SUFFIXES = (".png", ".nc")
#: Files made from a run's results afterwards: they go with the results they show.
DERIVED = (REPORT_HTML,)
#: Folders of a cache that outlives runs (a study's cases, an assimilation's members'
#: runs, a line's transitions, keyed by their content).
CACHE = (f"{CASES_DIR}/", f"{ENSEMBLE_DIR}/", f"{TRANSITIONS_DIR}/")
#: The hidden work folders of commands without a checkpoint.
_STAGE = ".tracktransition-stage."


@dataclass
class RunFolder:
    """The results folder of the command running now."""

    out: Path
    inputs: frozenset[Path]  #: the input files (resolved)
    identity: dict  #: what makes another run the same
    argv: list[str]
    previous: dict | None = None  #: the manifest of the results there before
    before: dict = field(default_factory=dict)  #: the folder's files before the run
    committed: set[str] = field(default_factory=set)  #: files moved in from a work folder

    def record(self, targets) -> None:
        """Write the manifest of the files about to be moved in (before the move: a
        full disk then stops the run with the folder as it was)."""
        root = self.out.resolve()
        self.committed |= {Path(t).resolve().relative_to(root).as_posix() for t in targets}
        write_manifest(self.out, self.argv, self.identity, self.committed)


_CURRENT: ContextVar[RunFolder | None] = ContextVar("run_folder", default=None)
_OVERWRITE: ContextVar[bool] = ContextVar("overwrite", default=False)


def current() -> RunFolder | None:
    """The results folder of the command running now (None outside one)."""
    return _CURRENT.get()


def overwrite_given() -> bool:
    """Whether the command running now was given --overwrite."""
    return _OVERWRITE.get()


def resolve(args: list[str]) -> tuple[str, dict] | None:
    """The command of ``args`` and its parameters, defaults filled in; None when
    ``args`` names no command (or only asks for help)."""
    rest = list(args)
    while rest and rest[0].startswith("-"):  # global options (--strict)
        rest.pop(0)
    if not rest or "--help" in rest:
        return None
    group = typer.main.get_command(for_command(rest[:1]))
    cmd = getattr(group, "commands", {}).get(rest[0])  # the app is a group of commands
    if cmd is None:
        return None
    try:
        params = cmd.make_context(rest[0], rest[1:], resilient_parsing=True).params
    except Exception:  # a usage error: the command itself reports it
        return None
    return rest[0], dict(params)


def identity(command: str, params: dict) -> dict:
    """What makes two runs the same: the command and every option that changes what
    it computes (JSON values)."""
    return {"command": command} | {
        k: _plain(v) for k, v in sorted(params.items()) if k not in IGNORED
    }


def _plain(v):
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v if v is None or isinstance(v, (bool, int, float)) else str(v)


def input_files(params: dict) -> frozenset[Path]:
    """The files among the parameters' values (the inputs), resolved."""
    out = set()
    for k, v in params.items():
        for item in v if isinstance(v, (list, tuple)) else [v]:
            if k != "out" and isinstance(item, (str, Path)) and str(item):
                p = Path(item)
                if p.is_file():
                    out.add(p.resolve())
    return frozenset(out)


def _refuse_inputs_inside(out: Path, inputs) -> None:
    root = out.resolve()
    for p in sorted(inputs):
        if p.is_relative_to(root) and (p.name in RESULT_NAMES or p.suffix in RESULT_SUFFIXES):
            raise Fail(f"--out: {out} holds the input file {p.relative_to(root)}, which "
                       "this run would replace with a result of the same name; give a "
                       "folder of its own to --out")  # fmt: skip


def _holds_results(out: Path) -> bool:
    return any((out / n).exists() for n in (MANIFEST, SUMMARY_JSON, SUMMARY_CSV))


def _previous(out: Path) -> tuple[dict | None, str]:
    """(identity, description) of the run whose results ``out`` holds."""
    m = read_manifest(out)
    if m is not None and isinstance(m.get("identity"), dict):
        return m["identity"], "tracktransition " + shlex.join(m.get("command_line") or [])
    try:  # a folder written before manifests: the command its summary recorded
        s = json.loads((out / SUMMARY_JSON).read_text(encoding="utf-8"))
        argv = s["provenance"]["command_line"]
        found = resolve(list(argv))
    except (OSError, ValueError, KeyError, TypeError):
        found = None
    if not found:
        return None, "a run that recorded no command line"
    return identity(*found), "tracktransition " + shlex.join(argv)


def _check_previous(out: Path, ident: dict, overwrite: bool) -> dict | None:
    if overwrite or not _holds_results(out):
        return read_manifest(out)
    prev, desc = _previous(out)
    if prev != ident:
        raise Fail(f"--out: {out} holds the results of another run ({desc}); give "
                   "--overwrite to replace them, or another --out")  # fmt: skip
    return read_manifest(out)


def _busy(exc: FolderBusy) -> Fail:
    h = exc.holder
    who = ("a run that has not yet recorded who it is" if h is None else
           f"pid {h.pid} on host {h.host}, started {h.started}: {h.command}")  # fmt: skip
    return Fail(f"--out: {exc.folder} is being written by another run ({who}); wait for it "
                f"to finish or give another --out (if no run writes there, remove "
                f"{exc.folder / LOCK})")  # fmt: skip


def _made(out: Path) -> Path | None:
    """Make ``out``; the topmost folder made (None: it was there)."""
    top = None
    for p in [out, *out.parents]:
        if p.exists():
            break
        top = p
    out.mkdir(parents=True, exist_ok=True)
    return top


def _unmake(out: Path, top: Path | None) -> None:
    """Remove the folders :func:`_made` made, where they stayed empty."""
    if top is None:
        return
    for p in [out, *out.parents]:
        try:
            p.rmdir()
        except OSError:
            return
        if p == top:
            return


def _sweep(out: Path) -> None:
    """What runs that were killed left: temporary files and work folders of their own."""
    for d in out.glob(_STAGE + "*"):
        shutil.rmtree(d, ignore_errors=True)
    for d in (out, out / WORK):
        if d.is_dir():
            remove_stale_temporaries(d)


def _discard(run: RunFolder) -> None:
    """After a failed or interrupted run: nothing of it stays but an unfinished
    checkpoint (for --resume), in the hidden work folder."""
    for d in run.out.glob(_STAGE + "*"):
        shutil.rmtree(d, ignore_errors=True)
    work = run.out / WORK
    if not work.is_dir():
        return
    for p in work.iterdir():
        if p.name != CHECKPOINT_NPZ or _finished(p):
            shutil.rmtree(p) if p.is_dir() else p.unlink(missing_ok=True)
    if not any(work.iterdir()):
        work.rmdir()
    elif _holds_results(run.out):
        plain(f"note: the results in {run.out} are still those of the run before; this "
              "run's checkpoint is kept apart until it finishes", err=True)  # fmt: skip


def _finish(run: RunFolder) -> None:
    """After a run that succeeded: the earlier run's files it did not write go, and
    the manifest records this run."""
    after = snapshot(run.out)
    mine = {k for k, v in after.items() if run.before.get(k) != v} | run.committed
    root = run.out.resolve()
    inputs = {p.relative_to(root).as_posix() for p in run.inputs if p.is_relative_to(root)}
    old = set((run.previous or {}).get("files") or [])
    if run.previous is not None or _holds_results(run.out):
        old |= {d for d in DERIVED if d in run.before}
    for rel in sorted(old - mine - inputs):
        if not rel.startswith(CACHE) and (run.out / rel).is_file():
            (run.out / rel).unlink()
            _prune(run.out, (run.out / rel).parent)
    if mine != run.committed:  # files written straight into the folder (studies)
        write_manifest(run.out, run.argv, run.identity, mine)


#: Commands whose --out keeps finished cases for the next run.
_CACHING = ("study", "reproduce", "optimise", "sensitivity", "uncertainty")


def _say_what_happens(out: Path, command: str) -> None:
    """A note when ``out`` already holds files: what this run will do with them."""
    names = sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    if not names:
        return
    if command in _CACHING:
        n = len(list((out / CASES_DIR).glob("*.json"))) if (out / CASES_DIR).is_dir() else 0
        msg = f"{out} holds {n} finished case(s): those of this run are reused, not recomputed"
    elif _holds_results(out):
        msg = (f"{out} holds the results of an earlier run: they stay as they are until "
               "this run has finished, then this run's results replace them")  # fmt: skip
    else:
        msg = (f"{out} already holds {len(names)} file(s): those of the same name as "
               "this run's are replaced, others stay")  # fmt: skip
    plain(f"note: {msg}", err=True)


def _prune(out: Path, d: Path) -> None:
    while d != out and d.is_dir() and not any(d.iterdir()):
        d.rmdir()
        d = d.parent


def _prepare(out: Path, command: str, params: dict, argv: list[str], overwrite: bool):
    """Lock ``out`` and check what may be written there; returns the lock, the
    topmost folder made, and the RunFolder."""
    if out.exists() and not out.is_dir():
        raise Fail(f"--out: '{out}' is a file; give a folder (it is created if missing)")
    inputs = input_files(params)
    _refuse_inputs_inside(out, inputs)
    top = _made(out)
    lock = FolderLock(out, shlex.join(["tracktransition", *argv]))
    try:
        stale = lock.acquire()
    except FolderBusy as exc:
        _unmake(out, top)
        raise _busy(exc) from None
    except OSError as exc:
        _unmake(out, top)
        raise WriteError(out / LOCK, exc) from None
    try:
        if stale is not None:
            plain(f"note: {out}: took over the lock of a run that no longer runs ({stale})",
                  err=True)  # fmt: skip
        _sweep(out)
        ident = identity(command, params)
        previous = _check_previous(out, ident, overwrite or command in GATHERING)
        _say_what_happens(out, command)
        return lock, top, RunFolder(out, inputs, ident, list(argv), previous, snapshot(out))
    except BaseException:
        lock.release()
        _unmake(out, top)
        raise


@contextmanager
def results_folder(command: str, params: dict, argv: list[str], overwrite: bool = False):
    """Run a command in its results folder (see the module's description).

    Parameters
    ----------
    command : the command's name
    params : its parameters, defaults filled in (:func:`resolve`)
    argv : its command-line arguments, as recorded
    overwrite : whether the results of another run there may be replaced

    Yields
    ------
    run : the RunFolder, or None for a command without a results folder
    """
    out = params.get("out")
    given = _OVERWRITE.set(overwrite)
    try:
        if command in UNMANAGED or out is None:
            yield None
            return
        out = Path(out)
        lock, top, run = _prepare(out, command, params, argv, overwrite)
        token = _CURRENT.set(run)
        try:
            yield run
            if command not in GATHERING:
                _finish(run)
        except BaseException:
            _discard(run)
            raise
        finally:
            _CURRENT.reset(token)
            lock.release()
            _unmake(out, top)
    finally:
        _OVERWRITE.reset(given)


def _protected() -> frozenset[Path]:
    run = current()
    return run.inputs if run is not None else frozenset()


def _commit(work: Path, out: Path) -> list[Path]:
    run = current()
    record = run.record if run is not None and Path(out) == run.out else None
    try:
        return commit(work, out, _protected(), before_moving=record)
    except FileExistsError as exc:
        shutil.rmtree(work, ignore_errors=True)
        raise Fail(f"--out: the run would replace its input file {exc.args[0]}; give a "
                   "folder of its own to --out (nothing was written)") from None  # fmt: skip


def publish(out: Path, write: Callable[[Path], list[Path]]) -> list[Path]:
    """Make a run's files in a hidden work folder inside ``out`` and move them into
    ``out`` once all are written.

    Parameters
    ----------
    out : the results folder
    write : writes the files into the folder it is given and returns their paths

    Returns
    -------
    files : the files, now in ``out``
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(dir=out, prefix=_STAGE))
    try:
        with named_in(out, work):
            write(work)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    return _commit(work, out)


@contextmanager
def named_in(out: Path, work: Path):
    """Within the block, a refused write in ``work`` names the file it was to become
    in ``out``."""
    try:
        yield
    except WriteError as exc:
        if not exc.path.is_relative_to(work):
            raise
        raise WriteError(Path(out) / exc.path.relative_to(work), exc.cause) from None


def run_work_folder(out: Path) -> Path:
    """The work folder of a run with a checkpoint, emptied of all but the checkpoint."""
    work = Path(out) / WORK
    work.mkdir(parents=True, exist_ok=True)
    for p in work.iterdir():
        if p.name != CHECKPOINT_NPZ and not p.name.startswith("."):
            shutil.rmtree(p) if p.is_dir() else p.unlink(missing_ok=True)
    return work


def _finished(ckpt: Path) -> bool:
    """Whether a checkpoint file is that of a finished run (False: unfinished, or
    unreadable)."""
    from ..longterm.loop import CheckpointError

    try:
        cp = NpzCheckpoint(ckpt).load()
    except CheckpointError:
        return False
    return cp is not None and cp.completed


def checkpoint_path(out: Path, resume: bool) -> Path:
    """Where a long-term run keeps its checkpoint: in the work folder of ``out``.

    A checkpoint in ``out`` itself (that of the finished run whose results are there,
    or an unfinished one written before work folders) is copied there for ``resume``,
    and an unfinished one also without (so that it is not started over unasked).

    Returns
    -------
    path : the checkpoint the run reads and writes
    """
    work = run_work_folder(out)
    ckpt, there = work / CHECKPOINT_NPZ, Path(out) / CHECKPOINT_NPZ
    if not ckpt.exists() and there.is_file() and (resume or not _finished(there)):
        atomic_write_bytes(ckpt, there.read_bytes())
    return ckpt


def finish_run(work: Path, out: Path) -> list[Path]:
    """Move a run's finished files (checkpoint included) from its work folder into
    ``out``."""
    return _commit(work, out)
