"""Benchmark (not a test): where a warm pass's time goes inside the compiled kernels.

Run: python benchmarks/bench_pass_profile.py [--passes 40] [--frequency 2000]
                                             [--out docs/data/pass-profile.json]

One P-300 pass over `standard` (the pass row of docs/speed.md), repeated ``--passes``
times in a fresh interpreter under Linux ``perf record``, with an empty numba cache (so
that each kernel's compiled object is at hand; the compilation before the first pass is
not counted) and numba's debug information (line numbers). Each sample in compiled
code is given to the function whose code it fell in (numba compiles every helper of
the Newmark kernel as a function of its own, called from it), and the samples in
``newmark_run``'s own code to its source lines. The shares are of the samples in
compiled code (the kernels), not of the process.

Needs ``perf`` (and ``objdump``) on the path and permission to sample this process
(``/proc/sys/kernel/perf_event_paranoid`` at 2 or less); says so and exits otherwise.
docs/speed.md renders the JSON (``bench_speed.py --render``).
"""

from __future__ import annotations

import argparse
import bisect
import collections
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
KERNEL = ROOT / "src/tracktransition/dynamics/_newmark_kernel.py"

CHILD = r"""
import importlib, json, os, sys, time
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.dynamics.run import run_pass
from tracktransition.dynamics.setup import PassScenario
meta, objects, passes = sys.argv[1], sys.argv[2], int(sys.argv[3])
sc = PassScenario(load_design("standard"), load_vehicle("P"), 300 / 3.6, "B")
run_pass(sc)  # compiles: every kernel's object is in memory from here
libs = []
for name in ("dynamics._kernels", "dynamics._newmark_kernel", "track.elements", "track.beam",
             "static.newton", "static.equilibrium"):
    module = importlib.import_module("tracktransition." + name)
    for attr, obj in vars(module).items():
        for i, cres in enumerate(getattr(obj, "overloads", {}).values()):
            try:
                data = cres.library._get_compiled_object()
            except Exception:  # a kernel loaded otherwise: none of its samples named
                continue
            path = os.path.join(objects, f"{attr}-{i}.o")
            open(path, "wb").write(data)
            libs.append({"file": path, "symbol": cres.fndesc.llvm_func_name,
                         "address": cres.library.get_pointer_to_function(
                             cres.fndesc.llvm_func_name)})
t, c = time.perf_counter(), time.process_time()
for _ in range(passes):
    run_pass(sc)
json.dump({"pid": os.getpid(), "libs": libs, "passes": passes,
           "wall_per_pass": (time.perf_counter() - t) / passes,
           "cpu_per_pass": (time.process_time() - c) / passes}, open(meta, "w"))
"""


def _name(symbol: str) -> str:
    """``module.function`` of a numba-mangled symbol (``_ZN15tracktransition8dynamics...``)."""
    parts, s = [], symbol.removeprefix("_ZN")
    while m := re.match(r"(\d+)", s):  # length-prefixed names, up to numba's suffix
        start, n = m.end(), int(m.group(1))
        parts.append(s[start : start + n])
        s = s[start + n :]
    return ".".join(parts[-2:]) if parts else symbol


def _symbols(obj: str) -> list[tuple[int, int, str]]:
    """(offset, size, symbol) of the functions of an object file's code sections."""
    out = subprocess.run(["objdump", "-t", obj], capture_output=True, text=True, check=True)
    syms = []
    for line in out.stdout.splitlines():
        p = line.split()
        if len(p) >= 5 and p[-3] in (".text", ".ltext") and "F" in p[1:-3]:
            syms.append((int(p[0], 16), int(p[-2], 16), p[-1]))
    return syms


def _lines(obj: str) -> dict[int, int]:
    """Code offset -> source line of the kernel's file, from the debug information."""
    out = subprocess.run(["objdump", "-d", "-l", "--no-show-raw-insn", obj],
                         capture_output=True, text=True, check=True)  # fmt: skip
    where, table = None, {}
    for line in out.stdout.splitlines():
        m = re.match(r"^(/\S+\.py):(\d+)", line)
        if m:
            where = int(m.group(2)) if m.group(1).endswith(KERNEL.name) else None
            continue
        m = re.match(r"^\s+([0-9a-f]+):\t", line)
        if m and where is not None:
            table[int(m.group(1), 16)] = where
    return table


def profile(passes: int, frequency: int) -> dict:
    """Run the passes under perf; the samples by function and newmark_run's by line."""
    for tool in ("perf", "objdump"):
        if shutil.which(tool) is None:
            raise SystemExit(f"{tool} is not installed: no profile")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "objects").mkdir()
        env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp / "cache"), NUMBA_DEBUGINFO="1",
                   PYTHONPATH=str(ROOT / "src"))  # fmt: skip
        data, meta = tmp / "perf.data", tmp / "meta.json"
        run = subprocess.run(
            ["perf", "record", "-q", "-F", str(frequency), "-o", str(data), sys.executable,
             "-c", CHILD, str(meta), str(tmp / "objects"), str(passes)],
            env=env, capture_output=True, text=True, check=False,
        )  # fmt: skip
        if run.returncode != 0 or not meta.exists():
            raise SystemExit(f"perf record failed:\n{run.stderr[-2000:]}")
        info = json.loads(meta.read_text())
        regions, kernel = [], None
        for lib in info["libs"]:
            syms = _symbols(lib["file"])
            base = next((lib["address"] - o for o, _, s in syms if s == lib["symbol"]), None)
            if base is None:
                continue
            for off, size, sym in syms:
                regions.append((base + off, base + off + size, _name(sym), lib["file"], off))
                if sym == lib["symbol"] and _name(sym).endswith(".newmark_run"):
                    kernel = (base + off, base + off + size, lib["file"], off)
        regions.sort()
        starts = [r[0] for r in regions]
        script = subprocess.run(["perf", "script", "-i", str(data), "-F", "pid,ip,dso"],
                                capture_output=True, text=True, check=True)  # fmt: skip
        by_function: collections.Counter = collections.Counter()
        kernel_ips: collections.Counter = collections.Counter()
        jit = 0
        for line in script.stdout.splitlines():
            p = line.split()
            # compiled code lives in anonymous memory, which perf names "perf-PID.map"
            if len(p) < 3 or int(p[0]) != info["pid"] or "perf-" not in p[2]:
                continue
            ip = int(p[1], 16)
            jit += 1
            i = bisect.bisect_right(starts, ip) - 1
            if i < 0 or ip >= regions[i][1]:
                by_function["(compiled code of no kernel named here)"] += 1
                continue
            by_function[regions[i][2]] += 1
            if kernel and kernel[0] <= ip < kernel[1]:
                kernel_ips[ip - kernel[0] + kernel[3]] += 1
        line_of = _lines(kernel[2]) if kernel else {}
        by_line: collections.Counter = collections.Counter()
        offsets = sorted(line_of)
        for off, n in kernel_ips.items():
            j = bisect.bisect_right(offsets, off) - 1
            by_line[line_of[offsets[j]] if j >= 0 else 0] += n
    source = KERNEL.read_text().splitlines()
    return {
        "date": time.strftime("%Y-%m-%d"),
        "machine": os.uname().nodename,
        "load": os.getloadavg()[0],
        "passes": passes,
        "frequency": frequency,
        "wall_per_pass_s": info["wall_per_pass"],
        "cpu_per_pass_s": info["cpu_per_pass"],
        "samples_compiled": jit,
        "functions": [[name, n / jit] for name, n in by_function.most_common()],
        "kernel_samples": sum(kernel_ips.values()),
        "kernel_lines": [
            [ln, n / jit, source[ln - 1].strip() if 0 < ln <= len(source) else "?"]
            for ln, n in by_line.most_common(12)
        ],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--passes", type=int, default=40)
    ap.add_argument("--frequency", type=int, default=2000, help="samples per second")
    ap.add_argument("--out", type=Path, default=ROOT / "docs/data/pass-profile.json")
    args = ap.parse_args()
    result = profile(args.passes, args.frequency)
    args.out.write_text(json.dumps(result, indent=1) + "\n")
    for name, share in result["functions"][:10]:
        print(f"{100 * share:5.1f} %  {name}")
    print(f"written: {args.out}")


if __name__ == "__main__":
    main()
