"""Study files: cases as the product of designs x vehicles x speeds x directions x
parameter values, each a train run ("pass") or a long-term run ("longterm").

A parameter is addressed by a dotted path: ``design.<...>`` into the design's TOML
(sections and components by index or by name, e.g. ``design.sections.subsection 1.length``),
``vehicle.<field>``, ``settlement.<field>`` (SettlementOptions) or ``pass.<field>``
(PassOptions). Values take units as in design files. Every case is expanded up front
and validated, so that a wrong path or value stops the study before anything runs.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import tomllib
from dataclasses import dataclass, fields
from pathlib import Path

from .. import __version__
from ..io.files import InputError, design_from_dict, design_to_toml, read_toml, vehicle_from_dict

__all__ = ["Case", "StudyError", "load_study", "expand", "set_path", "KINDS"]

KINDS = ("pass", "longterm", "minimum-length")

#: SI unit of the options that carry one (others are plain numbers or words)
_SETTLEMENT_UNITS = {"traffic_axles": "", "delta_s": "m", "f0": "N", "gamma_stiff": "m",
                     "gamma_normal": "m", "gamma_soft": "m", "stiff_bedding": "N/m^3",
                     "soft_bedding": "N/m^3"}
_PASS_UNITS = {"time_step": "s", "margin": "m", "rail_modes_hz": "Hz"}


class StudyError(InputError):
    """A study that cannot be expanded as written (the message names the field)."""


@dataclass(frozen=True)
class Case:
    """One fully specified case; everything it needs travels with it (picklable)."""

    name: str
    kind: str
    design: str            # the design's name
    design_toml: str       # the full design, parameters applied
    vehicle: str
    vehicle_toml: str
    speed: float           # [m/s]
    direction: str
    traffic: float | None  # axle loads (longterm)
    settlement: tuple      # ((field, value), ...) SettlementOptions overrides
    passopt: tuple         # ((field, value), ...) PassOptions overrides
    params: tuple          # ((path, value as written), ...)
    extra: tuple = ()      # kind-specific: minimum-length (depth [m], limit [%], shape)

    @property
    def key(self) -> str:
        """Hash of the full input and the package version: the cache key."""
        blob = json.dumps({k: getattr(self, k) for k in (
            "kind", "design_toml", "vehicle_toml", "speed", "direction", "traffic",
            "settlement", "passopt", "extra")} | {"version": __version__}, sort_keys=True, default=str)
        return hashlib.sha256(blob.encode()).hexdigest()[:20]


def _resolve_segment(node, seg: str, path: str):
    if isinstance(node, list):
        if seg.lstrip("-").isdigit():
            i = int(seg)
            if not -len(node) <= i < len(node):
                raise StudyError(f"parameters: '{path}': index {i} outside 0..{len(node) - 1}")
            return i
        hits = [i for i, x in enumerate(node) if isinstance(x, dict) and x.get("name") == seg]
        if len(hits) != 1:
            known = [x.get("name") for x in node if isinstance(x, dict)]
            raise StudyError(f"parameters: '{path}': no single entry named '{seg}'; known: "
                             f"{', '.join(map(str, known))}")
        return hits[0]
    if isinstance(node, dict):
        if seg not in node:
            raise StudyError(f"parameters: '{path}': unknown field '{seg}'; known: "
                             f"{', '.join(sorted(node))}")
        return seg
    raise StudyError(f"parameters: '{path}': '{seg}' goes below a value")


def set_path(data: dict, path: str, segments: list[str], value) -> dict:
    """A copy of ``data`` with the entry at ``segments`` replaced by ``value``."""
    out = copy.deepcopy(data)
    node = out
    for seg in segments[:-1]:
        node = node[_resolve_segment(node, seg, path)]
    node[_resolve_segment(node, segments[-1], path)] = value
    return out


def _option(cls, units: dict, group: str, fieldname: str, value, path: str):
    from ..units import to_si

    names = {f.name for f in fields(cls)}
    if fieldname not in names:
        raise StudyError(f"'{path}': unknown {group} option '{fieldname}'; known: "
                         f"{', '.join(sorted(names))}")
    if units.get(fieldname) and isinstance(value, str):
        try:
            return to_si(value, units[fieldname])
        except ValueError as exc:
            raise StudyError(f"'{path}': {exc}") from None
    return value


def _parsed(parse, value, field: str):
    try:
        return parse(value)
    except ValueError as exc:
        raise StudyError(f"{field}: {exc}") from None


def stretch_subsections(ddict: dict, value, path: str) -> dict:
    """A copy of the complete design table ``ddict`` with every section named 'subsection ...' to the length ``value`` and move the
    components with the track: positions map piecewise linearly from the old section
    boundaries to the new ones (§6.8, Fig. 6-39)."""
    import numpy as np

    from ..units import to_si

    data = copy.deepcopy(ddict)
    try:
        x = to_si(value, "m")
    except ValueError as exc:
        raise StudyError(f"parameters: '{path}': {exc}") from None
    secs = data["sections"]
    hits = [i for i, sec in enumerate(secs) if str(sec.get("name", "")).startswith("subsection")]
    if not hits:
        raise StudyError(f"parameters: '{path}': the design has no section named 'subsection ...'")
    old = np.array([to_si(sec["length"], "m") for sec in secs])
    new = old.copy()
    new[hits] = x
    b_old = np.concatenate([[0.0], np.cumsum(old)])
    b_new = np.concatenate([[0.0], np.cumsum(new)])
    for i in hits:
        secs[i]["length"] = f"{x} m"
    for comp in data.get("components", []):
        for k in ("start", "end"):
            if k in comp:
                p = to_si(comp[k], "m")
                comp[k] = f"{float(np.interp(p, b_old, b_new, left=p, right=p + b_new[-1] - b_old[-1])):.6g} m"
    return data


def load_study(source: str | Path) -> dict:
    """A study file's table: a path, or a built-in study by name."""
    from .. import catalog

    p = Path(source)
    if p.suffix == ".toml" or p.exists():
        try:
            return read_toml(p)
        except InputError as exc:
            raise StudyError(str(exc)) from None
    try:
        return tomllib.loads(catalog.text("studies", str(source)))
    except KeyError as exc:
        raise StudyError(str(exc.args[0])) from None


def expand(study: dict) -> list[Case]:
    """All cases of a study, validated; StudyError naming the field otherwise."""
    from ..dynamics.run import PassOptions
    from ..io.files import _source
    from ..settlement.longterm import SettlementOptions

    known = {"name", "description", "kind", "designs", "vehicles", "speeds", "directions",
             "traffic", "parameters", "settlement", "pass", "reference",
             "settlement_differences", "limit_percent", "shape", "ramps"}
    extra = set(study) - known
    if extra:
        raise StudyError(f"study: unknown field(s) {', '.join(sorted(extra))}; known: "
                         f"{', '.join(sorted(known))}")
    kind = study.get("kind", "pass")
    if kind not in KINDS:
        raise StudyError(f"kind: must be one of {', '.join(KINDS)}, not '{kind}'")
    lists = {}
    for key, default in (("designs", None), ("vehicles", ["P"]), ("speeds", [300]),
                         ("directions", ["S"])):
        v = study.get(key, default)
        if v is None:
            raise StudyError(f"{key}: missing")
        if not isinstance(v, list):
            v = [v]
        if not v:
            raise StudyError(f"{key}: empty, so the study has no cases")
        lists[key] = v
    for d in lists["directions"]:
        if d not in ("B", "S"):
            raise StudyError(f"directions: '{d}' is not B or S")
    params = study.get("parameters", {})
    if not isinstance(params, dict):
        raise StudyError("parameters: expected a table of path = [values]")
    for path, vals in params.items():
        if not isinstance(vals, list) or not vals:
            raise StudyError(f"parameters: '{path}': expected a non-empty list of values")
        if path.split(".", 1)[0] not in ("design", "vehicle", "settlement", "pass",
                                         "layout") or "." not in path:
            raise StudyError(f"parameters: '{path}': a path starts with design., vehicle., "
                             "settlement., pass. or layout.")
        if path.startswith("layout.") and path != "layout.subsection_length":
            raise StudyError(f"parameters: '{path}': the only layout parameter is "
                             "layout.subsection_length")
    from ..settlement.longterm import traffic_axles_from
    from ..units import speed_from

    traffic = (_parsed(traffic_axles_from, study.get("traffic", 4.1e6), "traffic")
               if kind == "longterm" else None)
    fixed_s = dict(study.get("settlement", {}))
    fixed_p = dict(study.get("pass", {}))
    designs, vehicles = {}, {}
    for name in lists["designs"]:
        try:  # the complete design, every field written, so that any path exists
            designs[name] = tomllib.loads(design_to_toml(design_from_dict(
                *_source("designs", name))))
        except (InputError, KeyError) as exc:
            raise StudyError(f"designs: {exc.args[0] if exc.args else exc}") from None
    for name in lists["vehicles"]:
        try:
            vehicles[name] = _source("vehicles", name)[0]
        except (InputError, KeyError) as exc:
            raise StudyError(f"vehicles: {exc.args[0] if exc.args else exc}") from None

    ramp_cases = [None]  # minimum-length: (depth [m], ramp) pairs
    if kind == "minimum-length":
        from ..units import to_si

        raw = study.get("settlement_differences", ["10 mm"])
        if not isinstance(raw, list) or not raw:
            raise StudyError("settlement_differences: expected a non-empty list")
        try:
            depths = [to_si(x, "m") for x in raw]
        except ValueError as exc:
            raise StudyError(f"settlement_differences: {exc}") from None
        if min(depths) <= 0:
            raise StudyError("settlement_differences: must be positive")
        limit = float(study.get("limit_percent", 25.0))
        shape = study.get("shape", "linear")
        if shape not in ("linear", "cosine"):
            raise StudyError(f"shape: must be 'linear' or 'cosine', not '{shape}'")
        from .minimum_length import RAMPS

        ramps = study.get("ramps", ["ballast"])
        if not isinstance(ramps, list) or not ramps:
            raise StudyError("ramps: expected a non-empty list")
        for r in ramps:
            if r not in RAMPS:
                raise StudyError(f"ramps: '{r}' is not one of {', '.join(RAMPS)}")
        ramp_cases = [(dh, r) for r in ramps for dh in depths]
    cases = []
    pnames = list(params)
    for dn, vn, sp, di, ramp_case, *pv in itertools.product(
            lists["designs"], lists["vehicles"], lists["speeds"], lists["directions"], ramp_cases,
            *[params[p] for p in pnames]):
        ddict, vdict = designs[dn], vehicles[vn]
        sopt, popt = dict(fixed_s), dict(fixed_p)
        for path, value in zip(pnames, pv):
            head, rest = path.split(".", 1)
            segs = rest.split(".")
            if head == "layout":
                ddict = stretch_subsections(ddict, value, path)
            elif head == "design":
                ddict = set_path(ddict, path, segs, value)
            elif head == "vehicle":
                vdict = set_path(vdict, path, segs, value)
            elif head == "settlement":
                sopt[rest] = value
            else:
                popt[rest] = value
        sopt = {k: _option(SettlementOptions, _SETTLEMENT_UNITS, "settlement", k, v,
                           f"settlement.{k}") for k, v in sopt.items()}
        popt = {k: _option(PassOptions, _PASS_UNITS, "pass", k, v, f"pass.{k}")
                for k, v in popt.items()}
        if kind == "longterm":
            sopt["traffic_axles"] = traffic
        label = ", ".join(f"{p}={v}" for p, v in zip(pnames, pv))
        origin = f"design '{dn}'" + (f" with {label}" if label else "")
        try:
            design = design_from_dict(ddict, origin)
            vehicle_from_dict(vdict, f"vehicle '{vn}'")
            SettlementOptions(**sopt)
            PassOptions(**popt)
        except (ValueError, TypeError) as exc:
            raise StudyError(f"{origin}: {exc}") from None
        speed = _parsed(speed_from, sp, "speeds")
        name = f"{vn}-{speed * 3.6:.0f}-{di}-{dn}" + (f" [{label}]" if label else "")
        extra = ()
        if ramp_case is not None:
            depth, ramp = ramp_case
            name += f" [dH={depth * 1e3:g} mm]" + ("" if ramp == "ballast" else f" [{ramp} ramp]")
            extra = (("depth", depth), ("limit_percent", limit), ("shape", shape),
                     ("ramp", ramp))
        cases.append(Case(name=name, kind=kind, design=dn, design_toml=design_to_toml(design),
                          vehicle=vn, vehicle_toml=json.dumps(vdict, sort_keys=True, default=str),
                          speed=speed, direction=di, traffic=traffic,
                          settlement=tuple(sorted(sopt.items())),
                          passopt=tuple(sorted(popt.items())),
                          params=tuple((p, str(v)) for p, v in zip(pnames, pv)),
                          extra=extra))
    if not cases:
        raise StudyError("study: the product of its lists is empty")
    names = [c.name for c in cases]
    if len(set(names)) != len(names):
        raise StudyError("study: two cases have the same name (a list repeats a value)")
    return cases
