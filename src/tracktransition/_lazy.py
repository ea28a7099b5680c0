"""Functions and names imported on their first use, so that a command imports only what it runs.

A module of many entry points (:mod:`tracktransition.api`, the command line) names
the functions of the commands it does not always run through :func:`lazy`: the one
that runs imports its own modules, and no other command pays for them. A package whose
public names live in its modules (:mod:`tracktransition`, :mod:`tracktransition.runs`)
gets its module ``__getattr__`` and ``__dir__`` from :func:`lazy_names`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, MutableMapping
from importlib import import_module
from typing import Any

__all__ = ["lazy", "lazy_names"]


def lazy(module: str, name: str) -> Callable[..., Any]:
    """A stand-in for the function ``module.name`` that imports it on its first call.

    Parameters
    ----------
    module : the module's full name, e.g. ``"tracktransition.plots.static"``
    name : the function's name in it

    Returns
    -------
    function : calls ``module.name`` with its arguments (looked up at each call, so
        that a function replaced in its module is the one called)
    """

    def call(*args, **kwargs):
        return getattr(import_module(module), name)(*args, **kwargs)

    call.__name__ = call.__qualname__ = name
    call.__doc__ = f"``{module}.{name}``, imported on its first call."
    return call


def lazy_names(
    namespace: MutableMapping[str, Any], modules: Mapping[str, Iterable[str]]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A package's module ``__getattr__`` and ``__dir__`` for names imported on first use.

    Parameters
    ----------
    namespace : the package's ``globals()``; a name, once imported, is kept there, so
        that the next use is a plain attribute
    modules : the names of each module, by the module's name relative to the package
        (``{"model.design": ("Design", "Pad"), ...}``)

    Returns
    -------
    getattr, dir : to assign to the package's ``__getattr__`` and ``__dir__``; ``dir``
        lists the package's attributes and every lazy name, sorted
    """
    package = namespace["__name__"]
    public = {name: module for module, names in modules.items() for name in names}

    def __getattr__(name: str) -> Any:
        if name in public:
            value = getattr(import_module(f".{public[name]}", package), name)
            namespace[name] = value
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(public))

    return __getattr__, __dir__
