"""The registry of time integrators, and how a factory declares its own options.

Kept apart from :mod:`.contract` so that
:class:`~tracktransition.dynamics.setup.PassOptions` can find an integrator's options
class without importing the integrators (which import the set-up).

A factory in :data:`INTEGRATORS` is a callable that builds the integrator. One that
declares an options class (:func:`takes`: a frozen dataclass that validates itself,
naming the field) is called with an instance of it; one that declares none is called
with the whole :class:`~tracktransition.dynamics.setup.PassOptions`, as every factory
was before integrators owned their options.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ..registry import Registry, RegistryError

__all__ = ["BUILT_IN_INTEGRATORS", "INTEGRATORS", "takes", "options_type"]

#: The built-in integrators: algorithm -> ``"module:factory"``, as ``pyproject.toml``
#: declares them in the group ``tracktransition.integrators`` (a test holds the two
#: equal); loaded as plug-ins are, on the first lookup of :data:`INTEGRATORS`.
BUILT_IN_INTEGRATORS = {
    "newmark": "tracktransition.dynamics.newmark:Newmark.from_options",
    "zhai": "tracktransition.dynamics.zhai:Zhai.from_options",
}

#: Integrator factories by algorithm name: ``INTEGRATORS.get(name)(its options)``.
INTEGRATORS: Registry[Callable[[Any], Any]] = Registry("algorithm", builtins=BUILT_IN_INTEGRATORS)


def takes(options: type) -> Callable[[Callable], Callable]:
    """Declare the options class of an integrator factory::

        @takes(ToyOptions)
        def toy(options: ToyOptions) -> Integrator: ...

    (under ``@classmethod`` for a factory method).

    Parameters
    ----------
    options : a frozen dataclass whose fields all have defaults
    """

    def mark(factory: Callable) -> Callable:
        setattr(factory, "options", options)  # noqa: B010 (a function's attribute)
        return factory

    return mark


def options_type(algorithm: str) -> type | None:
    """The options class the factory of ``algorithm`` declares (:func:`takes`); None
    when it declares none.

    Parameters
    ----------
    algorithm : a name in :data:`INTEGRATORS`

    Raises
    ------
    RegistryError
        For an unknown name (the message lists the known ones).
    """
    return getattr(INTEGRATORS.get(algorithm), "options", None)


def owners(name: str) -> list[str]:
    """The algorithms whose options class has a field ``name``."""
    out = []
    for algorithm in INTEGRATORS.names():
        try:
            cls = options_type(algorithm)
        except RegistryError:  # pragma: no cover - a name just listed
            continue
        if cls is not None and name in getattr(cls, "__dataclass_fields__", {}):
            out.append(algorithm)
    return out
