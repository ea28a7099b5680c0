"""Figures of a calibration: measured and computed deflection (Fig. 3-16), identified
bedding modulus with the suspected hanging sleepers (Fig. 3-17)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .figure import pyplot as _plt
from .figure import save

__all__ = ["plot_calibration"]


def plot_calibration(res, out: Path) -> list[Path]:
    """The figures of a :class:`~tracktransition.calibration.CalibrationResult`.

    Measured and computed deflection (Fig. 3-16) and the identified bedding modulus
    with the suspected hanging sleepers (Fig. 3-17).

    Parameters
    ----------
    res : the calibration
    out : output folder

    Returns
    -------
    files : the paths of the PNG files written
    """
    plt = _plt()
    out = Path(out)
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(res.seats, res.measured * 1e3, "o", ms=3, label="measured")
    ax.plot(res.seats, res.computed * 1e3, "-", label="computed, calibrated")
    ax.invert_yaxis()
    ax.set(
        xlabel="rail seat [-]",
        ylabel="rail deflection [mm]",
        title=f"deflection under {res.wheel_load / 1e3:.1f} kN, RMS residual "
        f"{res.residual_rms * 1e3:.3f} mm",
    )
    ax.grid(alpha=0.3)
    ax.legend()
    files = [save(fig, out / "calibration_deflection.png")]
    fig, ax = plt.subplots(figsize=(9, 3.5))
    k = np.where(res.calibrated, res.bedding_modulus, np.nan) / 1e9
    ax.semilogy(res.seats, k, ".-", label="identified")
    h = res.hanging_suspected
    if h.any():
        ax.semilogy(res.seats[h], k[h], "rv", ms=8, label="hanging sleeper suspected")
    ax.set(xlabel="rail seat [-]", ylabel="bedding modulus [N/mm^3]", title=res.method)
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    files.append(save(fig, out / "calibration_modulus.png"))
    return files
