"""Registries: named choices (section and component types, integrators, settlement laws,
the outputs of searches, run kinds, the long-term loop's re-evaluation rules).

A registry maps a name to an object (usually a class) and answers an unknown name
with a message that lists the known ones, so that a typo in an input file names the
field and the choices. Registering is one line beside the new class::

    @COMPONENTS.register
    @dataclass(frozen=True)
    class MyComponent(Component): ...

A name is registered once: a second, different entry under a taken name is refused
unless the call says ``replace=True``, so that a plug-in cannot replace a built-in
unseen. :func:`scoped_registrations` undoes, at the end of a block, whatever was
registered in it (tests use it, so that their toy types do not stay registered).

Plug-ins are packages that name their entries in an entry-point group of their
``pyproject.toml`` (:data:`GROUPS`)::

    [project.entry-points."tracktransition.laws"]
    linear = "my_package.laws:LinearLaw"

Each entry point is loaded once, the first time its registry is looked up after
:func:`load_plugins` (which ``import tracktransition`` calls); the loaded object is
registered under its own name (the registry's key of it, else the entry point's
name), or, where the entry point names a module, importing it registers what it
defines. Listeners (for example the design schema, which must learn new component
types) are told of every change.

A registry's built-in entries may come the same way: the package declares them in its
own ``pyproject.toml`` and the registry holds the same table (``builtins``). They are
loaded first, in the table's order, from the installed metadata's entry points, and
from the table where the metadata has none of that name (an editable install made
before they were declared, or the sources on ``PYTHONPATH``), so that a plug-in taking
a built-in's name is refused either way.
"""

from __future__ import annotations

import logging
import os
import sys
from collections.abc import Callable, Iterator
from contextlib import ExitStack, contextmanager
from importlib import metadata
from types import ModuleType
from typing import ClassVar, Generic, TypeVar

from .errors import TrackTransitionError

__all__ = [
    "PACKAGE",
    "Registry",
    "RegistryError",
    "GROUPS",
    "held_changes",
    "load_plugins",
    "scoped_registrations",
]

log = logging.getLogger(__name__)

T = TypeVar("T")

#: The entry-point groups of plug-ins, by what their entries are.
GROUPS = {
    "section type": "tracktransition.sections",
    "component type": "tracktransition.components",
    "settlement law": "tracktransition.laws",
    "algorithm": "tracktransition.integrators",
    "output": "tracktransition.outputs",
    "run kind": "tracktransition.run_kinds",
    "re-evaluation rule": "tracktransition.reevaluation_rules",
}

#: The distribution whose entry points are the built-ins (:attr:`Registry.builtins`).
PACKAGE = "tracktransition"

#: Every registry, in creation order (for :func:`scoped_registrations`).
_ALL: list[Registry] = []


class RegistryError(TrackTransitionError, KeyError):
    """An unknown name (the message lists the known ones), a name taken by another
    entry, or a plug-in that cannot be loaded."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class Registry(Generic[T]):
    """Names to objects, in registration order.

    Parameters
    ----------
    what : what the entries are, for messages ("settlement law")
    key : how to read an entry's name when it is registered without one (for
        example the default of a class's ``type`` field)
    group : the entry-point group of its plug-ins; None: the one :data:`GROUPS` gives
        for ``what``, if any
    builtins : the built-in entries, loaded as plug-ins are and before them: entry-point
        name -> ``"module:attribute"``, as this package's ``pyproject.toml`` declares
        them in ``group``; None: none (the built-ins register themselves on import)
    """

    #: Whether registries load their plug-ins on lookup (set by :func:`load_plugins`).
    plugins_enabled: ClassVar[bool] = False
    #: Depth of :func:`held_changes` blocks, and the listeners they have still to tell.
    _holding: ClassVar[int] = 0
    _pending: ClassVar[dict[Callable[[], None], None]] = {}

    def __init__(
        self,
        what: str,
        key: Callable[[T], str] | None = None,
        group: str | None = None,
        builtins: dict[str, str] | None = None,
    ):
        self.what = what
        self._key = key
        self.group = group if group is not None else GROUPS.get(what)
        self.builtins = dict(builtins or {})
        self._entries: dict[str, T] = {}
        self._listeners: list[Callable[[], None]] = []
        self._plugins_loaded = False
        _ALL.append(self)

    def register(self, entry: T | None = None, *, name: str | None = None, replace: bool = False):
        """Register ``entry`` under ``name`` (or its own key); usable as a decorator.

        Parameters
        ----------
        entry : the object to register; None: return a decorator that registers
        name : the name; None: the registry's ``key`` of the entry
        replace : whether an entry registered under the same name may be replaced

        Returns
        -------
        entry : the entry (or, with ``entry`` None, the decorator)

        Raises
        ------
        RegistryError
            When the entry ends up without a name, or its name is another entry's and
            ``replace`` is not set. Registering the same object again is a no-op.
        """

        def add(obj: T) -> T:
            n = name if name is not None else (self._key(obj) if self._key else None)
            if not isinstance(n, str) or not n:
                raise RegistryError(f"{self.what}: an entry needs a name")
            old = self._entries.get(n)
            if old is obj:
                return obj
            if old is not None and not replace:
                raise RegistryError(
                    f"{self.what} {n!r} is already registered ({_origin(old)}); "
                    "register with replace=True to replace it"
                )
            if old is not None:
                log.info("%s %r: %s replaces %s", self.what, n, _origin(obj), _origin(old))
            self._entries[n] = obj
            self._changed()
            return obj

        return add if entry is None else add(entry)

    def on_change(self, listener: Callable[[], None]) -> None:
        """Call ``listener`` after every change of the entries.

        Parameters
        ----------
        listener : called without arguments
        """
        self._listeners.append(listener)

    def _changed(self) -> None:
        for listener in self._listeners:
            if Registry._holding:
                Registry._pending[listener] = None  # told once, at the end of the block
            else:
                listener()

    @contextmanager
    def scoped(self):
        """Within the block, registrations as usual; afterwards, the entries as they
        were before it (listeners are told)."""
        before, loaded = dict(self._entries), self._plugins_loaded
        try:
            yield self
        finally:
            self._plugins_loaded = loaded
            if list(self._entries.items()) != list(before.items()):
                self._entries = before
                self._changed()

    def load_plugins(self) -> None:
        """Load the plug-ins of this registry's entry-point group (once).

        Raises
        ------
        RegistryError
            For a plug-in that cannot be imported or whose entry cannot be
            registered (the message names the plug-in and its package).
        """
        if self._plugins_loaded or self.group is None:
            return
        self._plugins_loaded = True  # first: a plug-in's own lookups must not recurse
        for ep in self.entry_points():
            own = ep.name in self.builtins and _dist(ep) in (None, PACKAGE)
            where = f"{'built-in' if own else 'plug-in'} {ep.name!r} ({ep.value}) of {self.group}"
            if ep.dist is not None:
                where += f", from the package {ep.dist.name}"
            try:
                obj = ep.load()
                if not isinstance(obj, ModuleType) and obj not in self._entries.values():
                    self.register(obj, name=None if self._key else ep.name)
            except Exception as exc:
                raise RegistryError(f"{where}: {exc}") from exc
            log.debug("loaded %s", where)

    def entry_points(self) -> list[metadata.EntryPoint]:
        """The entry points :meth:`load_plugins` loads, in its order: the built-ins in
        the order of :attr:`builtins` (the installed metadata's, else made from the
        table), then the plug-ins' as the metadata lists them."""
        if self.group is None:
            return []
        eps = _installed_entry_points(self.group)
        declared = {ep.name: ep for ep in eps if _dist(ep) == PACKAGE and ep.name in self.builtins}
        first = [declared.get(n) or metadata.EntryPoint(n, v, self.group)
                 for n, v in self.builtins.items()]  # fmt: skip
        return first + [ep for ep in eps if ep not in declared.values()]

    def _lookup(self) -> dict[str, T]:
        if Registry.plugins_enabled and not self._plugins_loaded:
            self.load_plugins()
        return self._entries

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
        entries = self._lookup()
        try:
            return entries[name]
        except (KeyError, TypeError):
            raise RegistryError(
                f"unknown {self.what} {name!r}; known: {', '.join(entries) or 'none'}"
            ) from None

    def names(self) -> list[str]:
        """The registered names, in registration order."""
        return list(self._lookup())

    def items(self) -> list[tuple[str, T]]:
        """The (name, entry) pairs, in registration order."""
        return list(self._lookup().items())

    def __contains__(self, name: object) -> bool:
        return name in self._lookup()

    def __iter__(self) -> Iterator[str]:
        return iter(list(self._lookup()))

    def __len__(self) -> int:
        return len(self._lookup())


#: The installed entry points of every group, and what they were read for: the
#: function that read them and the path with the folders' modification times.
_SCANNED: dict = {}


def _installed_entry_points(group: str) -> list[metadata.EntryPoint]:
    """The installed entry points of ``group``, in the metadata's order.

    The metadata of every installed distribution is read once for all the registries
    (a process of the command line looks up half a dozen groups), and again when the
    path changes or a folder on it does (a distribution installed or removed since).
    """
    key = (metadata.entry_points, tuple((p, _mtime(p)) for p in sys.path))
    if _SCANNED.get("key") != key:
        _SCANNED.update(key=key, found=metadata.entry_points())
    found = _SCANNED["found"]
    if hasattr(found, "select"):  # all groups (Python 3.11 groups them in a dict)
        return list(found.select(group=group))
    return [ep for ep in found if ep.group == group]  # a plain list (a stand-in's)


def _mtime(path: str) -> int | None:
    try:
        return os.stat(path or ".").st_mtime_ns
    except OSError:
        return None


def _dist(ep: metadata.EntryPoint) -> str | None:
    """The (normalised) name of the distribution that declares ``ep``; None: none (made
    from a built-in table)."""
    dist = ep.dist
    return None if dist is None else dist.name.lower().replace("_", "-")


def _origin(obj) -> str:
    """Where an entry comes from, for messages: its module and name."""
    module = getattr(obj, "__module__", None) or type(obj).__module__
    name = getattr(obj, "__qualname__", None) or type(obj).__qualname__
    return f"{module}.{name}"


def load_plugins() -> None:
    """Load the plug-ins of every registry now, and those of a registry created later
    on its first lookup.

    Raises
    ------
    RegistryError
        For a plug-in that cannot be loaded (named with its package).
    """
    Registry.plugins_enabled = True
    for registry in list(_ALL):
        registry.load_plugins()


@contextmanager
def held_changes():
    """Within the block, registrations as usual, and each listener told of them once,
    at its end (the design schema is rebuilt once for all the built-in types, not once
    for each of them)."""
    Registry._holding += 1
    try:
        yield
    finally:
        Registry._holding -= 1
        if not Registry._holding:
            pending = list(Registry._pending)
            Registry._pending.clear()
            for listener in pending:
                listener()


@contextmanager
def scoped_registrations(*registries: Registry):
    """Within the block, registrations as usual; afterwards, the entries of
    ``registries`` (default: every registry) as they were before it.

    Parameters
    ----------
    *registries : the registries to restore; none: all of them
    """
    with ExitStack() as stack:
        for registry in registries or list(_ALL):
            stack.enter_context(registry.scoped())
        yield
