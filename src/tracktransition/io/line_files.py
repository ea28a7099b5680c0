"""A line run's files: a folder per transition as it finishes, and the ranking.

- ``OUT/transitions/<folder>/``: a transition's files, made in a hidden folder beside
  it and moved into place once all are written (a transition's folder is whole or
  absent): ``record.json`` (its line of the ranking, its key and status) and, for a
  calibrated one, what ``assimilate`` writes (assimilation.nc, summary.json,
  predictive.csv, the figures) and its report page. A line run again finds a finished
  transition by its ``record.json`` of the same key and does not run it again.
- ``OUT/line.csv``: the ranking, a row per transition (:data:`LINE_COLUMNS`), in the
  order of the ranking asked for (by tamping rank unless told), the failed ones last;
- ``OUT/summary.json`` (strict JSON): the same records, the horizon, what the ranking
  compares, the ranking asked for, the orders by tamping, by risk and by cost, the
  failed transitions.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

from .._atomic import atomic_write_text, strict_json
from .._version import __version__
from ..assimilation import Assimilation
from ..evaluation.limits import SR_THRESHOLD_NAMES
from ..studies.line import COST_FIELDS, TAMPING_LEVEL, Transition, in_order, ranked_by
from .names import LINE_CSV, RECORD_JSON, SUMMARY_JSON, TRANSITIONS_DIR
from .results import write_csv

__all__ = ["FolderStore", "write_line", "LINE_COLUMNS", "COST_COLUMNS", "TRANSITIONS", "RECORD"]

#: The folder of the transitions inside a line run's output folder.
TRANSITIONS = TRANSITIONS_DIR
#: A transition's record in its folder.
RECORD = RECORD_JSON

#: The cost columns of line.csv, after the forecast's: the life-cycle cost of tamping
#: alone on the calibrated track (:data:`~tracktransition.studies.line.COST_FIELDS`).
COST_COLUMNS: tuple[str, ...] = ("costs", *COST_FIELDS)

#: The columns of line.csv, in order.
LINE_COLUMNS = (
    "tamping_rank",
    "risk_rank",
    "cost_rank",
    "name",
    "status",
    "design",
    "measurements",
    "vehicle",
    "speed_kmh",
    "direction",
    "traffic_rate_mgt_per_year",
    "opened",
    "surveys",
    "last_survey_mgt",
    "last_survey_date",
    "horizon_mgt",
    "horizon_date",
    *(
        f"{name}_{what}"
        for name in SR_THRESHOLD_NAMES
        for what in (
            "threshold_mm",
            "P10_mgt",
            "P50_mgt",
            "P90_mgt",
            "P10_years",
            "P50_years",
            "P90_years",
            "P10_date",
            "P50_date",
            "P90_date",
            "p_by_horizon",
        )
    ),
    *COST_COLUMNS,
    "members",
    "not_identified",
    "error",
    "folder",
    "key",
    "wall_s",
)


class FolderStore:
    """The transitions' results as folders under ``OUT/transitions`` (see the module text).

    Parameters
    ----------
    out : the line run's output folder
    write : writes a calibrated transition's files into the folder it is given, as
        ``write(folder, transition, record, assimilation)`` (the assimilation's files,
        its figures, its report page); None: the record alone
    """

    def __init__(self, out: str | Path, write: Callable[..., object] | None = None):
        self.root = Path(out) / TRANSITIONS
        self.write = write

    def sweep(self) -> None:
        """Remove what a killed run left half-made (hidden folders); call it only while
        holding the output folder's lock."""
        if self.root.is_dir():
            for d in self.root.iterdir():
                if d.name.startswith(".") and d.is_dir():
                    shutil.rmtree(d, ignore_errors=True)

    def folder(self, t: Transition) -> Path:
        """A transition's folder."""
        return self.root / t.folder

    def load(self, t: Transition, key: str) -> dict | None:
        """The record of ``t`` finished under ``key``; None when there is none, it
        failed, is damaged or is of other inputs (then it is run again).

        Parameters
        ----------
        t : the transition
        key : its key
        """
        try:
            rec = json.loads((self.folder(t) / RECORD).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        ok = isinstance(rec, dict) and rec.get("key") == key and rec.get("status") == "done"
        return rec if ok else None

    def save(self, t: Transition, record: dict, assimilation: Assimilation | None) -> dict:
        """Write a transition's folder whole, replacing what was there.

        Parameters
        ----------
        t : the transition
        record : its record
        assimilation : its assimilation (None for a failed one: the record alone)

        Returns
        -------
        record : the record as written
        """
        self.root.mkdir(parents=True, exist_ok=True)
        work = Path(tempfile.mkdtemp(dir=self.root, prefix=f".{t.folder}."))
        try:
            if self.write is not None:
                self.write(work, t, record, assimilation)
            atomic_write_text(work / RECORD, strict_json(record, indent=1) + "\n")
            _swap(work, self.folder(t))
        except BaseException:
            shutil.rmtree(work, ignore_errors=True)
            raise
        return record

    def update(self, t: Transition, record: dict) -> None:
        """Rewrite a finished transition's record and page, priced again (its other
        files stay: they do not follow from the prices).

        Parameters
        ----------
        t : the transition
        record : its record, priced again
        """
        folder = self.folder(t)
        if self.write is not None:
            self.write(folder, t, record, None)  # with no assimilation: its page alone
        atomic_write_text(folder / RECORD, strict_json(record, indent=1) + "\n")


def _swap(new: Path, target: Path) -> None:
    """Put the folder ``new`` in the place of ``target`` (renames only)."""
    old = None
    if target.exists():
        old = target.with_name(f".{target.name}.old")
        shutil.rmtree(old, ignore_errors=True)
        os.replace(target, old)
    os.replace(new, target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, list):
        return "; ".join(map(str, v))
    if isinstance(v, dict):
        return "; ".join(f"{k}={x}" for k, x in v.items())
    return v


def line_summary(
    ranked: list[dict], horizon: str, provenance: dict | None = None, rank_by: str = "tamping"
) -> dict:
    """What summary.json holds: the ranked records and what the ranking compares.

    Parameters
    ----------
    ranked : the records, ranked (:func:`~tracktransition.studies.line.rank`)
    horizon : the horizon, as text
    provenance : what the run was computed from
    rank_by : the ranking the records are in the order of
    """
    done = [r for r in ranked if r.get("status") == "done"]

    def by(what: str) -> list[str]:
        return [r["name"] for r in in_order(done, what) if r.get(f"{what}_rank") is not None]

    out = {
        "transitions": len(ranked),
        "done": len(done),
        "failed": [
            {"name": r["name"], "error": r.get("error")}
            for r in ranked
            if r.get("status") != "done"
        ],
        "horizon": horizon,
        "tamping_level": TAMPING_LEVEL,
        "ranked_by": ranked_by(done) if done else None,
        "rank_by": rank_by,
        "by_tamping": by("tamping"),
        "by_risk": by("risk"),
        "by_cost": by("cost"),
        "records": ranked,
        "tracktransition_version": __version__,
    }
    if provenance:
        out["provenance"] = provenance
    return out


def write_line(
    out: str | Path,
    ranked: list[dict],
    horizon: str,
    provenance: dict | None = None,
    rank_by: str = "tamping",
) -> list[Path]:
    """Write line.csv and summary.json into ``out``.

    Parameters
    ----------
    out : the line run's output folder
    ranked : the records, ranked, in the order of ``rank_by``
    horizon : the horizon, as text
    provenance : what the run was computed from
    rank_by : the ranking they are in the order of

    Returns
    -------
    files : the paths written
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = [[_cell(r.get(c)) for c in LINE_COLUMNS] for r in ranked]
    write_csv(out / LINE_CSV, LINE_COLUMNS, rows)
    text = strict_json(line_summary(ranked, horizon, provenance, rank_by), indent=1)
    atomic_write_text(out / SUMMARY_JSON, text + "\n")
    return [out / LINE_CSV, out / SUMMARY_JSON]
