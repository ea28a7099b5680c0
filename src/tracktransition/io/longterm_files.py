"""Result files of a long-term run: longterm.nc (history and profiles), summary.json."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._atomic import strict_json
from .._version import __version__
from ..evaluation.components import ComponentLoads
from ..evaluation.summaries import Summary
from ..evaluation.transition import differential_settlement_history
from ..model.design import Design
from ..units import AXLE_LOAD_TONNES
from .files import design_to_toml
from .names import DESIGN_TOML, LONGTERM_NC, SETTLEMENT_CSV, SUMMARY_JSON, VEHICLE_TOML
from .netcdf import Contents, to_xarray
from .provenance import provenance_json
from .results import atomic_write_text, write_netcdf, write_summary_json

if TYPE_CHECKING:  # a pass's files do not import the long-term loop
    from ..longterm.loop import LongTermResult

__all__ = [
    "longterm_contents",
    "longterm_dataset",
    "write_longterm_results",
    "write_run_folder",
    "write_settlement_csv",
    "with_tables",
]


def longterm_dataset(res: LongTermResult, design: Design, traffic_rate: float | None = None):
    """The long-term histories and profiles as an xarray Dataset (:func:`longterm_contents`).

    Parameters
    ----------
    res : the result of the long-term loop
    design : the design it ran on
    traffic_rate : traffic per year [axle loads/year]; None: none
    """
    return to_xarray(longterm_contents(res, design, traffic_rate))


def longterm_contents(
    res: LongTermResult, design: Design, traffic_rate: float | None = None
) -> Contents:
    """The long-term histories and profiles as the contents of longterm.nc (SI units).

    Parameters
    ----------
    res : the result of the long-term loop
    design : the design it ran on (kept as TOML in the attributes)
    traffic_rate : traffic per year [axle loads/year] (a ``years`` history and the
        summary in years); None: none

    Returns
    -------
    contents : scalars along ``reevaluation``, profiles along ``reevaluation`` and
        ``seat``; units in the variables' attributes
    """
    r = np.arange(len(res.traffic))
    prof = lambda name: (("reevaluation", "seat"), np.asarray(getattr(res, name)))  # noqa: E731
    contents = Contents(
        {
            "axle_loads": (("reevaluation",), np.asarray(res.traffic)),
            "mgt": (
                ("reevaluation",),
                np.asarray(res.traffic) * AXLE_LOAD_TONNES / 1e6,
                {"long_name": "traffic in million gross tonnes at 19.5 t per axle"},
            ),
            "max_settlement": (("reevaluation",), np.asarray(res.max_settlement), {"units": "m"}),
            "max_gap": (("reevaluation",), np.asarray(res.max_gap), {"units": "m"}),
            "unsupported_sleepers": (("reevaluation",), np.asarray(res.unsupported)),
            "dynamic_factor": (("reevaluation",), np.asarray(res.dynamic_factor), {"units": "%"}),
            "cv": (("reevaluation",), np.asarray(res.cv), {"units": "%"}),
            "max_sr": (("reevaluation",), np.asarray(res.max_sr), {"units": "m"}),
            "settlement": prof("settlement") + ({"units": "m"},),
            "gap": prof("gap") + ({"units": "m"},),
            "wrc_force": prof("force")
            + (
                {
                    "units": "N",
                    "long_name": "largest wheel-rail force of any wheelset near the seat",
                },
            ),
            "loaded_level": prof("level") + ({"units": "m"},),
            "versine": prof("versine")
            + ({"units": "m", "long_name": "chord measurement, eq. (16)"},),
            "seat_x": (("seat",), res.seat_x, {"units": "m"}),
        },
        coords={"reevaluation": r, "seat": res.seat_number},
        attrs={
            "case": res.case,
            "tracktransition_version": __version__,
            "design_toml": design_to_toml(design),
            "summary_json": strict_json(res.summary(traffic_rate).to_dict()),
            "settlement_law": res.law,
        },
    )
    contents.data_vars.update(_transition_histories(res, traffic_rate))
    if res.mix is not None:
        _add_members(contents, res)
    contents.data_vars.update(_layer_histories(res))
    return contents


def _add_members(contents: Contents, res: LongTermResult) -> None:
    """A traffic mix's members: their histories along ``reevaluation`` and ``member``,
    speeds and shares along ``member``, names and sides in the attributes (a run
    without a mix has none of these, so its file is as before)."""
    mix = res.mix
    if mix is None:
        return
    along = ("reevaluation", "member")
    contents.coords["member"] = np.arange(len(mix.members))
    contents.data_vars.update({
        "member_dynamic_factor": (along, np.asarray(res.member_dynamic_factor), {"units": "%"}),
        "member_cv": (along, np.asarray(res.member_cv), {"units": "%"}),
        "member_max_sr": (along, np.asarray(res.member_max_sr), {"units": "m"}),
        "member_speed": ("member", np.array([m.speed for m in mix.members]), {"units": "m/s"}),
        "member_axle_share": ("member", np.array(mix.axle_shares()),
                              {"long_name": "share of the axle passages"}),
    })  # fmt: skip
    contents.attrs["members"] = strict_json([m.label for m in mix.members])
    contents.attrs["member_directions"] = "".join(m.direction for m in mix.members)
    contents.attrs["member_vehicles"] = strict_json([m.vehicle.name for m in mix.members])
    contents.attrs["line_member"] = mix.line_index


def _layer_histories(res: LongTermResult) -> dict:
    """The settlement of each layer of a law in series (none for a law of one layer),
    and the differential settlement across the boundary of the seats whose subgrade
    settles (the abutment of a bridge)."""
    out: dict[str, tuple] = {}
    for name, profiles in res.parts.items():
        out[f"{name}_settlement"] = (
            ("reevaluation", "seat"),
            np.asarray(profiles, float),
            {"units": "m", "long_name": _LAYER.get(name, f"settlement of the {name}")},
        )
    if "subgrade" in res.parts and res.settlement:
        ground = np.asarray(res.parts["subgrade"][-1]) > 0
        diff, _ = differential_settlement_history(res.seat_x, res.settlement, ground)
        out["differential_settlement_at_structure"] = (
            "reevaluation",
            diff,
            {"units": "m", "long_name": _DIFF_GROUND},
        )
    return out


_LAYER = {
    "ballast": "settlement of the ballast since its last tamping",
    "subgrade": "settlement of the subgrade since the track was built",
}
_DIFF_GROUND = (
    "settlement of the earthworks far from the structure minus that of the structure's "
    "seat at the boundary of the seats whose subgrade settles"
)


def _transition_histories(res: LongTermResult, traffic_rate: float | None) -> dict:
    """Differential settlement, largest gradient (and years) per re-evaluation."""
    out = {}
    if traffic_rate:
        years = np.asarray(res.traffic) / traffic_rate
        out["years"] = ("reevaluation", years, {"units": "year", "long_name": "years of service"})
    if res.settles is None or not res.settlement:
        return out
    diff, grad = differential_settlement_history(res.seat_x, res.settlement, res.settles)
    out["settles"] = ("seat", np.asarray(res.settles, np.int8), {"long_name": _SETTLES})
    out["differential_settlement"] = ("reevaluation", diff, {"units": "m", "long_name": _DIFF})
    out["max_settlement_gradient"] = ("reevaluation", grad, {"units": "1", "long_name": _GRAD})
    return out


#: What the transition's histories in longterm.nc are.
_SETTLES = "1 where the ballast settles"
_DIFF = "settlement of the open track far from the transition minus the structure's"
_GRAD = "largest settlement difference of adjacent seats over their distance"


def write_longterm_results(
    out: Path,
    res: LongTermResult,
    design: Design,
    provenance: dict | None = None,
    traffic_rate: float | None = None,
    summary=None,
    component_loads: ComponentLoads | None = None,
) -> dict:
    """Write longterm.nc, summary.json, design.toml and settlement.csv into ``out``.

    Parameters
    ----------
    out : output folder (created if missing)
    res : the result of the long-term loop
    design : the design it ran on
    provenance : what the run was computed from (:mod:`.provenance`)
    traffic_rate : traffic per year [axle loads/year], for the figures in years;
        None: none
    summary : the summary to write (a LongTermSummary, say judged by EN 13848-5
        limits); None: the result's own
    component_loads : the last train run's, as the table ``component_loads`` of
        summary.json; None: none (a result read back)

    Returns
    -------
    summary : the summary as written to summary.json
    """
    contents = longterm_contents(res, design, traffic_rate)
    summary = res.summary(traffic_rate) if summary is None else summary
    tables = None if component_loads is None else {"component_loads": component_loads}
    data = write_run_folder(out, LONGTERM_NC, contents, summary, design, provenance, tables)
    write_settlement_csv(Path(out) / SETTLEMENT_CSV, res)
    return data


def write_settlement_csv(path: Path, res: LongTermResult) -> Path:
    """settlement.csv: the final settlement of the design seats, as ``static --settlement``
    reads it (columns seat, x_m, settlement_mm).

    Parameters
    ----------
    path : the CSV file
    res : the long-term result

    Returns
    -------
    path : the file written
    """
    from .results import write_csv

    final = 1e3 * np.asarray(res.settlement[-1], float)  # per design seat
    rows = [(int(n), float(x), float(s)) for n, x, s in zip(res.seat_number, res.seat_x, final)]
    write_csv(path, ("seat", "x_m", "settlement_mm"), rows)
    return Path(path)


def with_tables(summary, tables: dict | None):
    """The summary with each of ``tables`` as a dict of its own after the key figures.

    Parameters
    ----------
    summary : the key figures (a summary object or a dict)
    tables : further summaries or dicts by name; None or empty: none

    Returns
    -------
    summary : a dict with the tables; ``summary`` as it is without tables
    """
    if not tables:
        return summary
    data = summary.to_dict() if isinstance(summary, Summary) else dict(summary)
    for name, t in tables.items():
        data[name] = t.to_dict() if isinstance(t, Summary) else dict(t)
    return data


def write_run_folder(
    out: Path,
    nc_name: str,
    contents: Contents,
    summary,
    design: Design,
    provenance: dict | None = None,
    tables: dict | None = None,
) -> dict:
    """Write a run's NetCDF file (atomically), summary.json and design.toml into ``out``;
    with a provenance, also vehicle.toml (the vehicle as run) and the provenance in the
    NetCDF attribute ``provenance_json`` and in summary.json.

    Parameters
    ----------
    out : output folder (created if missing)
    nc_name : the NetCDF file's name
    contents : what the NetCDF file holds
    summary : the key figures (a summary object or a dict)
    design : the design the run was made on
    provenance : what the run was computed from (:mod:`.provenance`)
    tables : further summaries by name (the component loads, say), each a table of
        its own in summary.json after the key figures; None: none

    Returns
    -------
    summary : the summary as written to summary.json
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    summary = with_tables(summary, tables)
    if provenance:
        contents.attrs["provenance_json"] = provenance_json(provenance)
    write_netcdf(contents, out / nc_name)
    data = write_summary_json(out / SUMMARY_JSON, summary, provenance)
    atomic_write_text(out / DESIGN_TOML, design_to_toml(design))
    if provenance and provenance.get("vehicle_toml"):
        atomic_write_text(out / VEHICLE_TOML, provenance["vehicle_toml"])
    return data
