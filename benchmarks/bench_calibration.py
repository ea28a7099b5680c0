"""Benchmark (not a test): calibration of the standard design (241 seats, 161 ballasted).

Synthetic measurement: the standard design's deflection with the wheel over each seat
(eq. 15), its subgrade modulus varied by +-30 % along the track, plus 0.02 mm of noise.

Run: python benchmarks/bench_calibration.py
"""

from __future__ import annotations

import time
from types import SimpleNamespace

import numpy as np

from tracktransition.calibration import calibrate, calibrated_design
from tracktransition.inputs import load_design
from tracktransition.static import track_stiffness
from tracktransition.track.assembly import build_track
from tracktransition.track.layout import resolve_layout


def main() -> None:
    design = load_design("standard")
    lay = resolve_layout(design)
    seats = lay.number[lay.in_design]
    ballasted = lay.in_design & lay.has_ballast
    factor = 1.0 + 0.3 * np.sin(lay.x / 8.0)
    truth = calibrated_design(design, _fake(lay, seats, factor))
    res = track_stiffness(build_track(truth), 95e3)
    w = res.deflection + np.random.default_rng(0).normal(0.0, 0.02e-3, res.deflection.size)
    true = (lay.support_bedding * factor)[ballasted]
    for method in ("fixed-point", "least-squares", "fixed-point-row-sum"):
        best = float("inf")
        for _ in range(3):
            t = time.perf_counter()
            r = calibrate(design, seats, w, 95e3, method)
            best = min(best, time.perf_counter() - t)
        err = np.abs(r.bedding_modulus[r.calibrated] / true - 1)
        print(
            f"{method:20s} best of 3 {best:.2f} s, {r.iterations} model evaluations, "
            f"converged {r.converged}, rms residual {r.residual_rms * 1e3:.4f} mm, "
            f"median / max error {np.median(err):.1%} / {err.max():.1%}"
        )


def _fake(lay, seats, factor):
    """A result-like object carrying the true moduli, for calibrated_design."""
    idx = lay.seat_indices(seats)
    return SimpleNamespace(
        seats=seats,
        x=lay.x[idx],
        calibrated=lay.has_ballast[idx],
        bedding_modulus=(lay.support_bedding * factor)[idx],
        method="synthetic truth",
    )


if __name__ == "__main__":
    main()
