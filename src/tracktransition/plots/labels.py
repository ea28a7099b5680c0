"""The names a reader sees for key figures and search variables: the summaries' labels
with their units (``max_sr_mm``: "Largest SR value [mm]"), for axes, titles and
report tables alike."""

from __future__ import annotations

from ..evaluation.components import ComponentLoads
from ..evaluation.deck import DeckFigures
from ..evaluation.summaries import (
    UNIT_SUFFIX,
    CalibrationSummary,
    LifecycleSummary,
    LongTermSummary,
    MinimumLengthSummary,
    PassSummary,
    SectionFigures,
    StaticSummary,
    Summary,
    label,
)

__all__ = ["SUMMARY_CLASSES", "summary_label", "suffix_label", "field_label", "variable_label"]

#: Summaries in the order a name is looked up in.
SUMMARY_CLASSES = (
    LongTermSummary,
    PassSummary,
    StaticSummary,
    LifecycleSummary,
    MinimumLengthSummary,
    CalibrationSummary,
    SectionFigures,
    ComponentLoads,
    DeckFigures,
)


def summary_label(name: str, cls: type[Summary] | None = None) -> str | None:
    """The label of a summary field with its unit; None for a name no summary has.

    Parameters
    ----------
    name : the field's name, e.g. ``"max_sr_mm"``
    cls : the summary to look it up in first; then the others
    """
    for c in (cls, *SUMMARY_CLASSES):
        if c is not None and name in c.units():
            return label(c, name)
    return None


def suffix_label(name: str) -> str:
    """A name read as words, the unit from its ending ("wall_s": "Wall [s]").

    Parameters
    ----------
    name : a key that follows the summaries' naming (the unit last)
    """
    for unit, suffix in UNIT_SUFFIX.items():
        if name.endswith(suffix) and len(name) > len(suffix):
            name = f"{name[: -len(suffix)].rstrip('_')} [{unit}]"
            break
    text = name.replace("_", " ")
    return text[:1].upper() + text[1:]


def field_label(name: str) -> str:
    """The label of a key figure or search output with its unit.

    Parameters
    ----------
    name : a summary field (``max_sr_mm``) or a search output (``mgt_to_SR_100``)

    Returns
    -------
    text : the summaries' label, else the output's description with its unit, else
        :func:`suffix_label`
    """
    from ..studies.search import OUTPUTS  # here: the search's specs import slowly

    text = summary_label(name)
    if text is not None:
        return text
    try:
        o = OUTPUTS.get(name)
    except KeyError:
        return suffix_label(name)
    text = o.description.split(" (")[0]
    text = text[:1].upper() + text[1:]
    return f"{text} [{o.unit}]" if o.unit else text


def variable_label(path: str, unit: str = "") -> str:
    """A search variable's parameter path as words with its unit:
    ``design.sections.subsection 3.pad.stiffness`` reads "subsection 3 pad stiffness".

    Parameters
    ----------
    path : the parameter path (or an input's own name)
    unit : the unit its range is written in ("" for none)
    """
    parts = path.split(".")
    if parts[0] == "design" and len(parts) > 2 and parts[1] in ("sections", "components"):
        parts = parts[2:]
    elif parts[0] in ("design", "vehicle", "settlement", "pass", "layout") and len(parts) > 1:
        parts = parts[1:]
    text = " ".join(p.replace("_", " ") for p in parts)
    return f"{text} [{unit}]" if unit else text
