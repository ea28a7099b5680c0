"""A made-up long-term study of many cases, as the study runner returns its records,
for the figures and reports of studies (no case is run)."""

from __future__ import annotations

import numpy as np

from tracktransition.evaluation.limits import SR_THRESHOLD_NAMES, sr_thresholds

DESIGNS = ("benchmark", "SS", "SL", "FS", "L12", "L123", "L1234", "L123_U", "L123_U2")


def study_records(n: int, seed: int = 1) -> list[dict]:
    """``n`` long-term cases of a made-up study (P at 300 km/h, both directions, with a
    parameter in the names), as the study runner returns their records: histories of
    the largest SR value growing with the logarithm of the traffic, some past SR_lim,
    one case failed."""
    rng = np.random.default_rng(seed)
    thr = {k: v * 1e3 for k, v in sr_thresholds(300 / 3.6).items()}
    axles = np.geomspace(1e4, 4.1e6, 16)
    out = []
    for i in range(n):
        design, side = DESIGNS[(i // 2) % len(DESIGNS)], "SB"[i % 2]
        name = f"P-300-{side}-{design}-pad_stiffness={20 + 5 * (i // 18)}kN_per_mm"
        rec = {
            "name": name,
            "kind": "longterm",
            "design": design,
            "vehicle": "P",
            "speed_kmh": 300.0,
            "direction": side,
            "error": None,
        }
        if i == n - 2:
            out.append({**rec, "error": "solver: no convergence", "summary": None})
            continue
        sr = (0.4 + 2.2 * rng.random()) * np.log1p(axles / 2e4)
        hist = {
            "axle_loads": axles,
            "max_sr_mm": sr,
            "max_settlement_mm": 0.9 * sr + 2,
            "max_gap_mm": 0.3 * sr,
            "dynamic_factor_percent": 2 + 3 * sr,
        }
        s = {k: float(v[-1]) for k, v in hist.items()} | {
            "unsupported_sleepers": i % 7,
            "reevaluations": 15,
            "cv_percent": 1.0 + 0.1 * i,
        }
        for k in SR_THRESHOLD_NAMES:
            past = np.nonzero(sr > thr[k])[0]
            s[f"{k}_exceeded_at_axle_loads"] = float(axles[past[0]]) if past.size else None
        out.append({**rec, "summary": s, "history": hist})
    return out
