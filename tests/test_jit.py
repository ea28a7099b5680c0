"""The kernels' njit: loads from numba's cache without refreshing its target context."""

from __future__ import annotations

import importlib
import json
import os
import subprocess
import sys
import textwrap

import pytest

from tracktransition import _jit

JIT_DISABLED = os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0")

KERNEL_MODULES = [
    "tracktransition.dynamics._kernels",
    "tracktransition.dynamics._newmark_kernel",
    "tracktransition.dynamics._zhai_kernel",
    "tracktransition.settlement._varandas_kernel",
    "tracktransition.track.beam",
    "tracktransition.track.elements",
]

#: a module of one cached kernel that allocates (numba's runtime) and loops
KERNEL = """
import numpy as np
from tracktransition._jit import njit

@njit(cache=True)
def running_sum(x):
    out = np.empty(x.shape[0])
    s = 0.0
    for i in range(x.shape[0]):
        s += x[i]
        out[i] = s
    return out
"""

#: calls the kernel for two signatures (cached after the first run), then compiles a
#: plain numba function that needs numba's implementations (linear algebra)
CHILD = """
import json, sys
import numpy as np
import numba
import cached_kernel
x = np.arange(1.0, 6.0)
first = cached_kernel.running_sum(x).tolist()
refreshed = "numba.np.linalg" in sys.modules
ints = cached_kernel.running_sum(np.arange(1, 6)).tolist()
det = numba.njit(lambda a: np.linalg.det(a))(np.eye(3) * 2.0)
print("RESULT " + json.dumps({"first": first, "ints": ints, "det": det,
                              "refreshed_on_load": refreshed,
                              "hits": sum(cached_kernel.running_sum.stats.cache_hits.values())}))
"""


def _run_child(tmp_path, cache_dir) -> dict:
    path = os.pathsep.join(p for p in (str(tmp_path), os.environ.get("PYTHONPATH")) if p)
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache_dir), PYTHONPATH=path)
    env.pop("NUMBA_DISABLE_JIT", None)
    cmd = [sys.executable, "-c", CHILD]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300, check=False)
    assert out.returncode == 0, out.stderr
    line = next(ln for ln in out.stdout.splitlines() if ln.startswith("RESULT "))
    return json.loads(line.removeprefix("RESULT "))


@pytest.mark.skipif(JIT_DISABLED, reason="no dispatchers with NUMBA_DISABLE_JIT=1")
def test_every_kernel_loads_without_refreshing():
    assert _jit._LOAD_WITHOUT_REFRESH is not None, "numba's caching is not as expected"
    kernels = []
    for name in KERNEL_MODULES:
        module = importlib.import_module(name)
        for obj in vars(module).values():
            if hasattr(obj, "py_func") and getattr(obj.py_func, "__module__", None) == name:
                kernels.append(obj)
    assert len(kernels) >= 30
    for kernel in kernels:
        assert type(kernel._cache) is _jit._LOAD_WITHOUT_REFRESH, kernel.py_func.__qualname__


def test_a_cached_kernel_loads_and_compiles_after_as_numba_does(tmp_path):
    (tmp_path / "cached_kernel.py").write_text(textwrap.dedent(KERNEL))
    cache = tmp_path / "numba-cache"
    cold = _run_child(tmp_path, cache)
    warm = _run_child(tmp_path, cache)
    expected = [1.0, 3.0, 6.0, 10.0, 15.0]
    for run in (cold, warm):
        assert run["first"] == expected
        assert run["ints"] == expected
        assert run["det"] == pytest.approx(8.0, rel=1e-12)
    # the warm run took the float kernel from the cache without numba's implementations
    assert warm["hits"] == 2
    assert cold["hits"] == 0
    assert warm["refreshed_on_load"] is False
    # the cold run compiled: numba refreshed its context for that, as always
    assert cold["refreshed_on_load"] is True
