"""rerun: repeat a run from the provenance its result folder records, and compare."""

from __future__ import annotations

import json
import math
import shlex
from pathlib import Path
from typing import Annotated

import typer

from .._version import __version__
from ..io.names import DESIGN_TOML, STUDY_TOML, SUMMARY_CSV, SUMMARY_JSON, VEHICLE_TOML
from ..io.provenance import file_sha1, recording_command_line
from ..runkind import RUN_KINDS
from .app import Fail, app, err_console, out_console, plain, table
from .outfolder import overwrite_given, resolve, results_folder

#: Exit code of a rerun whose key figures differ from the recorded ones.
EXIT_DIFFERENT = 1
#: Files of a result folder that stand in for the inputs it was run with.
SUBSTITUTES = {"design": DESIGN_TOML, "vehicle": VEHICLE_TOML, "file": STUDY_TOML}


def read_provenance(folder: Path) -> dict:
    """The provenance of a result folder: summary.json's, else a NetCDF file's attribute."""
    summary = folder / SUMMARY_JSON
    if summary.is_file():
        prov = json.loads(summary.read_text(encoding="utf-8")).get("provenance")
        if prov:
            return prov
    import xarray as xr  # heavy: only for a folder without summary.json provenance

    for nc in sorted(folder.glob("*.nc")):
        with xr.open_dataset(nc, engine="h5netcdf") as ds:
            text = ds.attrs.get("provenance_json")
        if text and text != "{}":
            return json.loads(text)
    raise Fail(f"{folder}: no provenance recorded (summary.json or a .nc file of a run)")


def _check_irregularity(prov: dict, path) -> None:
    src = prov.get("irregularity_source") or {}
    if path is None or "sha1" not in src:
        return
    p = Path(path)
    if not p.is_file() or file_sha1(p) != src["sha1"]:
        raise Fail(f"--irregularity: {p} is missing or has changed since the run "
                   "(its SHA-1 differs); rerun needs the same profile")  # fmt: skip


def rerun_arguments(argv: list[str], folder: Path, out: Path, prov: dict) -> list[str]:
    """The recorded command line with the folder's own inputs and a new --out.

    The design, vehicle and study come from the folder's design.toml, vehicle.toml and
    study.toml (what was run, whatever the catalogue or the files hold now); --resume
    and --restart are dropped; every other option keeps its recorded value.
    """
    group = typer.main.get_command(app)
    argv = list(argv)
    while argv and argv[0].startswith("-"):  # global options (--strict) change no number
        argv.pop(0)
    name, *rest = argv or [""]
    if name == "rerun":
        raise Fail(
            f"{folder}: the recorded command is itself a rerun "
            f"({shlex.join(['tracktransition', *argv])}); rerun the folder it names instead"
        )
    cmd = getattr(group, "commands", {}).get(name)  # the app is a group of commands
    if cmd is None:
        raise Fail(f"{folder}: the recorded command '{name}' is not one of this version's")
    params = dict(cmd.make_context(name, list(rest), resilient_parsing=True).params)
    for key, file in SUBSTITUTES.items():
        if key in params and (folder / file).is_file():
            params[key] = str(folder / file)
    _check_irregularity(prov, params.get("irregularity"))
    params.update({k: False for k in ("resume", "restart") if k in params})
    params["out"] = str(out)
    args = [name]
    for p in cmd.params:
        v = params.get(p.name)
        if p.param_type_name == "argument":
            args += [] if v is None else [str(v)]
        elif p.is_flag and p.secondary_opts:
            args.append(p.opts[0] if v else p.secondary_opts[0])
        elif p.is_flag:
            args += [p.opts[0]] if v else []
        elif v is not None:
            args += [x for item in (v if p.multiple else [v]) for x in (p.opts[0], str(item))]
    return args


def spec_rerun(prov: dict, argv: list[str] | None) -> bool:
    """Whether a run is repeated from its recorded spec (``kind NAME --from FOLDER``):
    a run of a registered kind that recorded its spec, made from Python or by the
    ``kind`` command. A run of another command is repeated by its command line, as
    results written before specs were recorded are."""
    if not isinstance(prov.get("spec"), dict) or prov.get("kind") not in RUN_KINDS:
        return False
    command = next((a for a in argv or () if not str(a).startswith("-")), None)
    return command is None or command == "kind"


def _flat(d: dict) -> dict:
    """A summary with its tables (``component_loads``) as dotted names, one level."""
    out = {}
    for k, v in d.items():
        if isinstance(v, dict) and k != "provenance":
            out.update({f"{k}.{n}": x for n, x in v.items()})
        else:
            out[k] = v
    return out


def _differences(old: dict, new: dict) -> list[tuple[str, object, object]]:
    """The key figures that differ (numbers beyond 1e-9 relative), as (name, old, new);
    a table of figures (``component_loads``) figure by figure, and not at all where the
    recorded folder has none (written before there was such a table); a figure the
    recorded table lacks (written before the figure) is not compared either."""
    skip = {"provenance", "tracktransition_version"}
    skip |= {k for k, v in new.items() if isinstance(v, dict) and k not in old}
    old = _flat(old)
    new = _flat({k: v for k, v in new.items() if k not in skip})
    skip |= {k for k in new if "." in k and k not in old}
    out = []
    for k in sorted((set(old) | set(new)) - skip):
        a, b = old.get(k), new.get(k)
        if isinstance(a, (int, float)) and isinstance(b, (int, float)):
            same = math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12) or (a != a and b != b)
        else:
            same = a == b
        if not same:
            out.append((k, a, b))
    return out


@app.command()
def rerun(
    folder: Annotated[Path, typer.Argument(help="result folder of a run (summary.json inside)")],
    out: Annotated[Path | None, typer.Option(help="output folder (default: FOLDER/rerun)")] = None,
) -> None:
    """Repeat the run in FOLDER from its provenance and compare the key figures."""
    if not folder.is_dir():
        raise Fail(f"{folder}: not a folder")
    prov = read_provenance(folder)
    argv = prov.get("command_line")
    by_spec = spec_rerun(prov, argv)
    if not argv and not by_spec:
        raise Fail(f"{folder}: the run was made from Python, not from the command line, "
                   "so no command is recorded; repeat it with its provenance's values")  # fmt: skip
    target = out or folder / "rerun"
    if target.resolve() == folder.resolve():
        raise Fail(f"--out: {target} is the folder being rerun; its results are what the "
                   "rerun is compared with: give another folder")  # fmt: skip
    if by_spec or not argv:
        args = ["kind", prov["kind"], "--from", str(folder), "--out", str(target)]
    else:
        args = rerun_arguments(argv, folder, target, prov)
    if prov.get("tracktransition_version") != __version__:
        err_console.print(f"note: recorded with version {prov.get('tracktransition_version')}, "
                          f"rerun with {__version__}")  # fmt: skip
    # one line, not wrapped, so that it can be pasted into a shell
    plain("rerun: " + shlex.join(["tracktransition", *args]), soft_wrap=True)  # fmt: skip
    found = resolve(args) or (args[0], {})
    with recording_command_line(args), results_folder(*found, args, overwrite_given()):
        app(args=args, standalone_mode=False)
    _compare(folder, target)


def _compare_tables(old: Path, new: Path) -> None:
    """A study's summary.csv, row by row (the cases' key figures to 6 digits)."""
    if not (old.is_file() and new.is_file()):
        out_console.print(f"written to {new.parent}; no summary to compare")
        return
    a, b = (f.read_text(encoding="utf-8").splitlines() for f in (old, new))
    bad = [i for i in range(max(len(a), len(b))) if i >= len(a) or i >= len(b) or a[i] != b[i]]
    if not bad:
        out_console.print(f"reproduced: all {len(a) - 1} cases of {old.name} are equal")
        return
    raise Fail(f"not reproduced: {len(bad)} rows of {old} differ (first: row {bad[0]})",
               EXIT_DIFFERENT)  # fmt: skip


def _compare(folder: Path, target: Path) -> None:
    old_f, new_f = folder / SUMMARY_JSON, target / SUMMARY_JSON
    if not (old_f.is_file() and new_f.is_file()):
        _compare_tables(folder / SUMMARY_CSV, target / SUMMARY_CSV)
        return
    old, new = (json.loads(f.read_text(encoding="utf-8")) for f in (old_f, new_f))
    diff = _differences(old, new)
    if not diff:
        n = len(set(old) - {"provenance", "tracktransition_version"})
        out_console.print(f"reproduced: all {n} key figures of {folder} are equal")
        return
    t = table("key figure", "recorded", "rerun", title=f"{len(diff)} key figures differ")
    for k, a, b in diff:
        t.add_row(k, str(a), str(b))
    out_console.print(t)
    raise Fail(f"not reproduced: {len(diff)} key figures differ from {folder}", EXIT_DIFFERENT)


__all__ = ["rerun", "rerun_arguments", "read_provenance", "spec_rerun"]
