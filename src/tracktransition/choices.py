"""The names a user chooses among in the assimilation, the line and ``reproduce``, in
one place.

The command line lists them in its help and checks its options against them; the
modules that act on them (:mod:`tracktransition.assimilation.forward`,
:mod:`tracktransition.studies.line`, :mod:`tracktransition.io.line_table`) take them
from here. The table sits with the foundation so that naming them imports nothing
else: a command that runs a single train pass does not import the assimilation, the
line or the long-term loop to build the help of the commands that do.
"""

from __future__ import annotations

__all__ = [
    "SCALARS",
    "SUBGRADE",
    "RANKINGS",
    "TAMPING_LEVEL",
    "LINE_REQUIRED",
    "LINE_OPTIONAL",
    "LINE_OVERRIDE",
    "REPRODUCIBLE",
]

#: The dissertation's studies shipped as study files that ``reproduce`` compares.
REPRODUCIBLE = ("chapter-5", "chapter-6", "scenarios", "transition-length", "minimum-length")

#: Law parameters an assimilation may free besides gamma (each in log space).
SCALARS = ("n0", "beta", "alpha")
#: The name that frees the subgrade bedding modulus of every section that has one.
SUBGRADE = "subgrade"

#: The SR level whose first exceedance says that a transition needs tamping.
TAMPING_LEVEL = "SR_A"
#: The rankings of a line, each a record field ``<name>_rank``.
RANKINGS = ("tamping", "risk", "cost")

#: The columns every row of a line table has.
LINE_REQUIRED = ("name", "design", "measurements", "speed", "traffic_rate")
#: The optional columns with their defaults.
LINE_OPTIONAL = {
    "vehicle": "P",
    "direction": "S",
    "opened": "",
    "reference": "first-survey",
    "noise": "0.5 mm",
    "costs": "",
}
#: The start of a column that overrides the design.
LINE_OVERRIDE = "design."
