"""What each figure file shows, in one or two sentences: the captions of the report.

In the order a report shows the figures: the profiles along the track first, then
the histories, then the rest.
"""

from __future__ import annotations

from ..evaluation.limits import SR_THRESHOLD_NAMES
from ..io import names

__all__ = ["CAPTIONS", "DESIGN_CAPTION", "caption"]

_ALONG = (
    " against the position x along the track [m]. Shaded bands: the design's sections,"
    " named above the plot"
)
_TRAVEL = "; red arrow: the direction of travel."
#: The SR levels, as the text names them ("SR_A, SR_100 and SR_lim").
_LEVELS = " and ".join([", ".join(SR_THRESHOLD_NAMES[:-1]), SR_THRESHOLD_NAMES[-1]])

#: The design drawing that the report makes from design.toml.
DESIGN_CAPTION = (
    "The design along the track, x in metres: its sections as coloured bands (brown:"
    " ballasted, grey: ballastless), the components as bars above them, and the rail-pad"
    " stiffness per seat [kN/mm] below."
)

#: Caption of each figure file the plots write, by file name.
CAPTIONS = {
    names.STATIC_DEFLECTION_PNG: "Static rail deflection [mm] under a point load placed over"
    " each rail seat in turn (Fig. 5-3), plotted downwards," + _ALONG + ".",
    names.STATIC_STIFFNESS_PNG: "Static track stiffness [kN/mm], the point load over the"
    " deflection under it (eq. 15, Fig. 5-4)," + _ALONG + ".",
    names.PASS_FORCE_PNG: "Wheel-rail contact force [kN] of every wheelset"
    + _ALONG
    + "; dashed: the static wheel load"
    + _TRAVEL,
    names.PASS_WHEEL_LEVEL_PNG: "Vertical position of every wheelset [mm] (the loaded level,"
    " down positive)" + _ALONG + _TRAVEL,
    names.PASS_SLEEPERS_PNG: "Deflection of the monitored sleepers from the self-weight state"
    " [mm] against the position x of the leading wheelset [m]; dotted lines: the monitored"
    " seats. Shaded bands: the design's sections" + _TRAVEL,
    names.SETTLEMENT_PNG: "Ballast settlement [mm], plotted downwards, at up to four stages of"
    " the traffic (legend)" + _ALONG + _TRAVEL,
    names.GAP_PNG: "Under-sleeper gap [mm] after the traffic" + _ALONG + _TRAVEL,
    names.LOADED_LEVEL_PNG: "Loaded longitudinal level [mm] (the rail under the wheels, down"
    " positive) after the traffic" + _ALONG + _TRAVEL,
    names.VERSINE_PNG: "Chord measurement m(x) [mm] of the loaded level after the traffic (eq."
    " 16; the SR value is its largest peak-to-peak)" + _ALONG + _TRAVEL,
    names.WRC_FORCE_PNG: "Largest wheel-rail force near each seat [kN] in the last train run"
    + _ALONG
    + _TRAVEL,
    names.CALIBRATION_DEFLECTION_PNG: "Measured rail deflection (dots) and the deflection"
    " computed with the identified bedding moduli (line) [mm], plotted downwards, against x"
    " [m] (Fig. 3-16). Shaded bands: the design's sections.",
    names.CALIBRATION_MODULUS_PNG: "Identified subgrade bedding modulus [N/mm³, log scale]"
    " against x [m] (Fig. 3-17); triangles: seats where a hanging sleeper is suspected."
    " Shaded bands: the design's sections.",
    names.SR_DEVELOPMENT_PNG: "Largest SR value [mm] against traffic [MGT], one point per"
    " train run (years on the top axis when the run has a traffic rate); dashed lines:"
    f" the thresholds {_LEVELS} of Table 6-3 at the line speed.",
    names.DIFFERENTIAL_SETTLEMENT_PNG: "Differential settlement across the transition (top:"
    " the open track far from it minus the structure at the boundary) [mm] and the"
    " largest settlement gradient between adjacent seats (bottom) [mm/m] against traffic"
    " [MGT], one point per train run.",
    names.COMPARE_PNG: "The result folders compared: ballast settlement along the track after"
    " the traffic (left, plotted downwards) and the largest SR value against traffic"
    " (right) [MGT]; dashed lines: the SR thresholds of Table 6-3.",
    names.LIFECYCLE_SR_PNG: "Largest SR value (top) and largest settlement (bottom) [mm] against"
    " traffic [MGT], years on the top axis; red lines: the tampings; dotted: the SR"
    " thresholds.",
    names.LIFECYCLE_COST_PNG: "Cumulative discounted cost against the year of the service life:"
    " the construction at year 0 (dot), each year's tampings added at the start of their"
    " year; the title gives the net present value.",
    names.RECEPTANCE_PNG: "Point and transfer receptance of the rail |u/F| [m/N] against"
    " frequency [Hz], both on log scales; dots: the resonances; dotted line: the"
    " pinned-pinned frequency of the closed form.",
    names.SETTLEMENT_LAWS_PNG: "Settlement [mm] against load cycles for the load path, one curve"
    " per settlement law of §4 (Fig. 4-1).",
    names.CONVERGENCE_PNG: "The search's convergence: the objective of each feasible trial"
    " (dots) and the best so far (step line) against the trial number; crosses:"
    " infeasible or failed trials.",
    names.PARETO_FRONT_PNG: "The two objectives of every feasible trial (grey), the Pareto front"
    " (red) and the reference designs (stars).",
    names.PARALLEL_COORDINATES_PNG: "Each feasible trial as a line through the position of each"
    " numeric variable in its range (0: low, 1: high; each axis names its variable and"
    " range; a single variable: a dot per trial), coloured by the first objective (colour"
    " bar).",
    names.SOBOL_INDICES_PNG: "Sobol indices of each input, first order S1 and total ST with"
    " their confidence intervals, one panel per output.",
    names.FAN_CHART_PNG: "Percentile bands over the Monte Carlo samples (P10 to P90, line: P50)"
    " of the largest SR value (left; dotted: the thresholds) and the largest gap (right)"
    " [mm] against traffic [MGT].",
    names.EXCEEDANCE_PROBABILITY_PNG: "Probability that the largest SR value exceeds each"
    " threshold against traffic [MGT], per design; band: two standard errors.",
    names.MC_CONVERGENCE_PNG: "Mean (band: two standard errors) and P90 of the final largest SR"
    " value [mm] against the number of Monte Carlo samples.",
    names.GAMMA_PNG: "Varandas gamma [mm] of every settling sleeper along the track: the prior's"
    " and the posterior's credible bands (grey, blue) and the posterior median (line);"
    " ticks at zero: the sleepers a survey measured; dots: the true gamma of a twin.",
    names.PREDICTIVE_PNG: "Top: measured settlement [mm] of each survey (error bars: the"
    " reading's standard deviation) over the posterior predictive (band and median, one"
    " colour per survey). Bottom: the posterior's credible band and median of the largest"
    " SR value [mm] against traffic [MGT], the thresholds dashed, the surveys dotted.",
    names.RANKING_PNG: "The transitions of a line by tamping rank (top: first): left, when"
    " SR_A is first exceeded (line: P10 to P90 of the posterior; dot: P50, the ranking's"
    " key; triangle: P50 beyond the horizon; bar: the transition's horizon); right, the"
    " probability that SR_A is exceeded by the horizon (the risk ranking's key).",
}


def caption(name: str) -> str:
    """The caption of a figure file; for a file the plots do not write, its name.

    Parameters
    ----------
    name : the file's name, e.g. ``"settlement.png"``

    Returns
    -------
    caption : what the figure shows
    """
    return CAPTIONS.get(name) or name.rsplit(".", 1)[0].replace("_", " ")
