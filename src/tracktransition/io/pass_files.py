"""Result files of a train run: NetCDF histories (h5netcdf; xarray on request) and
summary.json."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .._version import __version__
from ..dynamics.run import PassResult
from ..evaluation.summaries import PassSummary
from ..model.design import Design
from .files import design_to_toml
from .longterm_files import write_run_folder
from .netcdf import Contents, to_xarray

__all__ = ["pass_contents", "pass_dataset", "write_pass_results"]


def pass_dataset(result: PassResult, design: Design, summary: PassSummary):
    """The histories of a run as an xarray Dataset (:func:`pass_contents`).

    Parameters
    ----------
    result : the histories of the train run
    design : the design it ran on
    summary : its key figures
    """
    return to_xarray(pass_contents(result, design, summary))


def pass_contents(result: PassResult, design: Design, summary: PassSummary) -> Contents:
    """The histories of a run as the contents of pass.nc (SI units in the attributes).

    Parameters
    ----------
    result : the histories of the train run
    design : the design it ran on (kept as TOML in the attributes)
    summary : its key figures (kept as JSON in the attributes)

    Returns
    -------
    contents : histories along ``time`` and ``wheelset`` or ``monitor_seat``, peak
        forces along ``seat``
    """
    wheel = np.arange(1, result.force.shape[1] + 1)
    return Contents(
        {
            "wheel_x": (("time", "wheelset"), result.wheel_x, {"units": "m"}),
            "wheel_seat": (("time", "wheelset"), result.wheel_seat, {"units": "1"}),
            "wrc_force": (
                ("time", "wheelset"),
                result.force,
                {"units": "N", "long_name": "wheel-rail contact force"},
            ),
            "wheel_displacement": (
                ("time", "wheelset"),
                result.wheel_displacement,
                {
                    "units": "m",
                    "long_name": "vertical wheel position "
                    "(loaded longitudinal level), downwards positive",
                },
            ),
            "wheel_acceleration": (
                ("time", "wheelset"),
                result.wheel_acceleration,
                {"units": "m s-2"},
            ),
            "evaluated": (("time", "wheelset"), result.evaluated.astype(np.int8)),
            "sleeper_displacement": (
                ("time", "monitor_seat"),
                result.sleeper_displacement,
                {"units": "m", "long_name": "from the self-weight state"},
            ),
            "ballast_displacement": (
                ("time", "monitor_seat"),
                result.ballast_displacement,
                {"units": "m"},
            ),
            "rail_moment": (
                ("time", "monitor_seat"),
                result.rail_moment,
                {"units": "N m", "long_name": "rail bending moment over the seat"},
            ),
            "monitor_gap": (("monitor_seat",), result.monitor_gap, {"units": "m"}),
            "peak_contact_force": (
                ("seat", "wheelset"),
                result.peak_contact_force,
                {
                    "units": "N",
                    "long_name": "peak sleeper-ballast force "
                    "under each wheelset (one load cycle per axle)",
                },
            ),
            "static_contact_force": (("seat",), result.static_contact_force, {"units": "N"}),
            "seat_x": (("seat",), result.seat_x, {"units": "m"}),
        },
        coords={
            "time": ("time", result.time, {"units": "s"}),
            "wheelset": wheel,
            "monitor_seat": result.monitor_seats,
            "seat": result.seat_number,
        },
        attrs={
            "case": result.case,
            "algorithm": result.algorithm,
            "time_step_s": result.time_step,
            "static_wheel_load_N": result.static_wheel_load,
            "tracktransition_version": __version__,
            "design_toml": design_to_toml(design),
            "summary_json": json.dumps(summary.to_dict()),
        },
    )


def write_pass_results(
    out: Path,
    result: PassResult,
    design: Design,
    summary: PassSummary,
    provenance: dict | None = None,
) -> dict:
    """Write pass.nc, summary.json and design.toml (and vehicle.toml) into ``out``.

    Parameters
    ----------
    out : output folder (created if missing)
    result : the histories of the train run
    design : the design it ran on
    summary : its key figures
    provenance : what the run was computed from (:mod:`.provenance`)

    Returns
    -------
    summary : the summary as written to summary.json
    """
    return write_run_folder(out, "pass.nc", pass_contents(result, design, summary), summary,
                            design, provenance)  # fmt: skip
