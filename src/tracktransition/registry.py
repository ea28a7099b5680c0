"""Registries: named choices (section and component types, integrators, settlement laws).

A registry maps a name to an object (usually a class) and answers an unknown name
with a message that lists the known ones, so that a typo in an input file names the
field and the choices. Registering is one line beside the new class::

    @COMPONENTS.register
    @dataclass(frozen=True)
    class MyComponent(Component): ...

Listeners (for example the design schema, which must learn new component types) are
told of every registration.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Generic, TypeVar

from .errors import TrackTransitionError

__all__ = ["Registry", "RegistryError"]

T = TypeVar("T")


class RegistryError(TrackTransitionError, KeyError):
    """An unknown name; the message lists the known ones."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class Registry(Generic[T]):
    """Names to objects, in registration order.

    Parameters
    ----------
    what : what the entries are, for messages ("settlement law")
    key : how to read an entry's name when it is registered without one (for
        example the default of a class's ``type`` field)
    """

    def __init__(self, what: str, key: Callable[[T], str] | None = None):
        self.what = what
        self._key = key
        self._entries: dict[str, T] = {}
        self._listeners: list[Callable[[], None]] = []

    def register(self, entry: T | None = None, *, name: str | None = None):
        """Register ``entry`` under ``name`` (or its own key); usable as a decorator.

        Parameters
        ----------
        entry : the object to register; None: return a decorator that registers
        name : the name; None: the registry's ``key`` of the entry

        Returns
        -------
        entry : the entry (or, with ``entry`` None, the decorator)

        Raises
        ------
        ValueError
            When the entry ends up without a name.
        """

        def add(obj: T) -> T:
            n = name if name is not None else (self._key(obj) if self._key else None)
            if not isinstance(n, str) or not n:
                raise ValueError(f"{self.what}: an entry needs a name")
            self._entries[n] = obj
            for listener in self._listeners:
                listener()
            return obj

        return add if entry is None else add(entry)

    def on_change(self, listener: Callable[[], None]) -> None:
        """Call ``listener`` after every registration.

        Parameters
        ----------
        listener : called without arguments
        """
        self._listeners.append(listener)

    def get(self, name: str) -> T:
        """The entry called ``name``.

        Parameters
        ----------
        name : the entry's name

        Raises
        ------
        RegistryError
            For an unknown name; the message lists the known ones.
        """
        try:
            return self._entries[name]
        except (KeyError, TypeError):
            raise RegistryError(
                f"unknown {self.what} {name!r}; known: {', '.join(self._entries) or 'none'}"
            ) from None

    def names(self) -> list[str]:
        """The registered names, in registration order."""
        return list(self._entries)

    def items(self) -> list[tuple[str, T]]:
        """The (name, entry) pairs, in registration order."""
        return list(self._entries.items())

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)
