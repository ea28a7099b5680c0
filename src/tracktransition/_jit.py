"""numba options shared by the kernels of every stage (dynamics, settlement), and the
``njit`` they are compiled with.

:func:`njit` is numba's, with one change to how a kernel is loaded from numba's cache:
numba refreshes its target context before every cache load (``Cache.load_overload``),
which imports and registers all of numba's implementations (strings, typed containers,
linear algebra, random generators, jitclass, ...), a tenth of a second or more that a
warm ``tracktransition pass`` spent before its first step. Loading compiled code needs
none of it, only numba's runtime (NRT), which the load here initialises; a compilation
refreshes the context itself (``numba.core.compiler``), so a kernel that misses the
cache compiles as before. Only our kernels load this way: other numba code in the same
process is left alone. Where numba's caching classes are not as this expects (another
numba version), :func:`njit` is numba's unchanged.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numba

__all__ = ["KERNEL_HELPER", "njit"]

#: njit's options for a helper that only kernels call: cached, and without the CPython
#: wrapper that a cold start would otherwise build for it (no Python code calls it
#: compiled; tests reach its Python body through ``py_func``)
KERNEL_HELPER: dict[str, Any] = {"cache": True, "no_cpython_wrapper": True}


def _cache_class() -> type | None:
    """numba's FunctionCache with a load that does not refresh the target context, or
    None where this numba's caching is not the one this was written against."""
    try:
        from numba.core.caching import FunctionCache
        from numba.core.runtime.nrt import rtsys
    except ImportError:  # pragma: no cover - another numba
        return None
    if not all(
        hasattr(FunctionCache, name)
        for name in ("load_overload", "_load_overload", "_guard_against_spurious_io_errors")
    ):  # pragma: no cover - another numba
        return None

    class LoadWithoutRefresh(FunctionCache):
        """A kernel's cache whose loads initialise numba's runtime, not its whole
        target context (see the module's docstring)."""

        def load_overload(self, sig, target_context):
            rtsys.initialize(target_context)
            with self._guard_against_spurious_io_errors():
                return self._load_overload(sig, target_context)

    return LoadWithoutRefresh


_LOAD_WITHOUT_REFRESH = _cache_class()


def njit(**options: Any) -> Callable[[Callable], Any]:
    """``numba.njit(**options)`` whose cache loads do not refresh numba's target
    context (see the module's docstring).

    Parameters
    ----------
    **options : numba.njit's options, e.g. ``cache=True`` or :data:`KERNEL_HELPER`

    Returns
    -------
    decorator : makes a function numba's dispatcher, its cache loading as above (with
        ``NUMBA_DISABLE_JIT=1`` the function itself, as numba gives it)
    """

    def decorate(fn: Callable) -> Any:
        dispatcher = numba.njit(**options)(fn)
        cache = getattr(dispatcher, "_cache", None)
        if (
            _LOAD_WITHOUT_REFRESH is not None
            and cache is not None
            and type(cache) is _LOAD_WITHOUT_REFRESH.__base__
        ):
            cache.__class__ = _LOAD_WITHOUT_REFRESH
        return dispatcher

    return decorate
