"""The README's figure: the chapter 6 benchmark transition against its countermeasure
L123_U2 after 80 MGT (a few seconds).

Run: python scripts/make_readme_figure.py [--out docs/figures/benchmark_vs_L123_U2.png]
Draws the long-term results that scripts/run_chapter6.py wrote to
docs/data/chapter6.json (P power car at 300 km/h from the ballastless side, Varandas
law with N0 = 1e6): the ballast settlement along the track after 80 MGT, and the largest
SR value against traffic with the thresholds of Table 6-3. The seats' positions and
sections come from the designs themselves. Nothing in the figure is typed by hand.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from tracktransition.api import static_analysis
from tracktransition.evaluation.limits import sr_thresholds
from tracktransition.plots.figure import pyplot, save
from tracktransition.units import AXLE_LOAD_TONNES

ROOT = Path(__file__).resolve().parents[1]
CASES = {  # label: case in docs/data/chapter6.json
    "benchmark": "benchmark N0=1e6",
    "L123_U2 (§6.6)": "L123_U2 N0=1e6",
}
SPEED = 300 / 3.6  # [m/s], as in scripts/run_chapter6.py


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--data", type=Path, default=ROOT / "docs/data/chapter6.json")
    ap.add_argument("--out", type=Path, default=ROOT / "docs/figures/benchmark_vs_L123_U2.png")
    args = ap.parse_args()
    data = json.loads(args.data.read_text())
    plt = pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 2.9), width_ratios=(1.6, 1))
    for label, case in CASES.items():
        c = data[case]
        seats = static_analysis(c["design"]).to_xarray()
        x = seats["x"].sel(seat=c["seat_number"]).values
        left.plot(x, np.asarray(c["settlement_final"]) * 1e3, lw=1.2, label=label)
        mgt = np.asarray(c["traffic"]) * AXLE_LOAD_TONNES / 1e6
        right.plot(mgt, np.asarray(c["max_sr"]) * 1e3, marker=".", lw=1.2, label=label)
    # where the ballastless track begins (the same in both designs)
    section = seats["section"].values
    x_slab = float(seats["x"].values[np.argmax(section == "ballastless track")])
    left.axvline(x_slab, color="0.4", ls=":", lw=0.8)
    left.text(x_slab - 2, 0.3, "ballasted  ", ha="right", va="top", fontsize=8, color="0.3")
    left.text(x_slab + 2, 0.3, "ballastless", ha="left", va="top", fontsize=8, color="0.3")
    left.invert_yaxis()
    left.set(xlabel="position along the track [m]", ylabel="settlement [mm]",
             title="ballast settlement after 80 MGT")  # fmt: skip
    left.legend(fontsize=8, loc="upper left")
    for name, value in sr_thresholds(SPEED).items():
        right.axhline(value * 1e3, ls="--", lw=0.8, color="0.4")
        right.text(1, value * 1e3, name, fontsize=8, va="bottom", color="0.3")
    right.set(xlabel="traffic [MGT]", ylabel="largest SR value [mm]", ylim=(0, 10),
              title="track geometry (SR) against traffic")  # fmt: skip
    for ax in (left, right):
        ax.grid(alpha=0.3)
        ax.title.set_fontsize(10)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    save(fig, args.out, dpi=100)
    print(f"{args.out}: {args.out.stat().st_size / 1e3:.0f} kB")


if __name__ == "__main__":
    main()
