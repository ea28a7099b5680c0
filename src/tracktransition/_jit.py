"""numba options shared by the kernels of every stage (dynamics, settlement)."""

from __future__ import annotations

from typing import Any

__all__ = ["KERNEL_HELPER"]

#: njit's options for a helper that only kernels call: cached, and without the CPython
#: wrapper that a cold start would otherwise build for it (no Python code calls it
#: compiled; tests reach its Python body through ``py_func``)
KERNEL_HELPER: dict[str, Any] = {"cache": True, "no_cpython_wrapper": True}
