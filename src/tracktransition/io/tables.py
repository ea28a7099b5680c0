"""Small result tables as CSV: the rail-seat stiffness design (§6.5.2, Fig. 6-23) and the
settlement curves of the laws of §4 (Fig. 4-1)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..design_rules import PadDesign
from .results import write_csv

__all__ = ["write_pad_design", "write_pad_curves", "write_settlement_curves"]


def write_pad_design(path: Path, res: PadDesign) -> Path:
    """Write pad_design.csv: the rail-seat stiffness design, one row per subsection.

    Subsections from the ballasted side (and their names in the design files, where
    subsection n meets the ballasted track and subsection 1 the ballastless), each with
    its eq. (17) target deflection, bedding modulus and pad stiffness.

    Parameters
    ----------
    path : the CSV file
    res : the rail-seat stiffness design

    Returns
    -------
    path : the file written
    """
    write_csv(
        path,
        (
            "subsection_from_ballasted_side",
            "subsection",
            "target_deflection_mm",
            "bedding_modulus_N_per_mm3",
            "pad_stiffness_kN_per_mm",
        ),
        [
            (i, f"subsection {len(res.pad_stiffness) - i + 1}", s * 1e3, b / 1e9, k / 1e6)
            for i, (s, b, k) in enumerate(
                zip(res.target_deflection, res.bedding_modulus, res.pad_stiffness), start=1
            )
        ],
    )
    return Path(path)


def write_pad_curves(
    path: Path, pads: np.ndarray, bedding: list[float], deflection: np.ndarray
) -> Path:
    """Write pad_curves.csv: deflection per bedding modulus and pad stiffness (Fig. 6-23).

    Parameters
    ----------
    path : the CSV file
    pads : rail pad stiffnesses [N/m]
    bedding : subgrade bedding moduli [N/m^3]
    deflection : static deflection per bedding modulus (rows) and pad (cols) [m]

    Returns
    -------
    path : the file written
    """
    write_csv(
        path,
        ("bedding_modulus_N_per_mm3", "pad_stiffness_kN_per_mm", "deflection_mm"),
        [
            (b / 1e9, p / 1e6, d * 1e3)
            for b, ds in zip(bedding, deflection)
            for p, d in zip(pads, ds)
        ],
    )
    return Path(path)


def write_settlement_curves(path: Path, curves: dict) -> Path:
    """Write settlement_laws.csv: cycles, then the settlement of each law [mm].

    Parameters
    ----------
    path : the CSV file
    curves : ``"cycles"`` and one settlement curve [m] per law, as
        :func:`~tracktransition.settlement.laws.load_path_curves` returns them

    Returns
    -------
    path : the file written
    """
    keys = [k for k in curves if k != "cycles"]
    rows = [
        [f"{curves['cycles'][i]:.0f}"] + [float(curves[k][i] * 1e3) for k in keys]
        for i in range(len(curves["cycles"]))
    ]
    write_csv(path, ["cycles"] + [f"{k}_mm" for k in keys], rows)
    return Path(path)
