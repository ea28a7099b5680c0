"""Every public function and class has a numpydoc docstring.

Walks the package (``tracktransition.dynamics`` and ``tracktransition.cli`` excepted)
and checks, for each name in a module's ``__all__`` that is a function or class
defined in that module: a docstring that is not empty, and, for a function that
takes arguments (other than self/cls), a ``Parameters`` section.
"""

import importlib
import inspect
import pkgutil
import re
from dataclasses import is_dataclass

import pytest

import tracktransition

#: Subpackages left out: documented by their own owners (typer reads the CLI's help).
EXCLUDED = ("tracktransition.dynamics", "tracktransition.cli")
#: Not imported: running the module starts the command line.
NOT_IMPORTED = ("tracktransition.__main__",)

PARAMETERS = re.compile(r"^Parameters\n-{10}\s*$", re.MULTILINE)


def _excluded(name: str) -> bool:
    return name in NOT_IMPORTED or any(name == p or name.startswith(p + ".") for p in EXCLUDED)


def _module_names(path=tracktransition.__path__, prefix="tracktransition.") -> list[str]:
    """Module names under the package, without descending into excluded packages."""
    out = []
    for info in pkgutil.iter_modules(path, prefix):
        if _excluded(info.name):
            continue
        out.append(info.name)
        if info.ispkg:
            sub = importlib.import_module(info.name)
            out += _module_names(sub.__path__, info.name + ".")
    return out


MODULES = ["tracktransition", *_module_names()]


def _public_objects(module):
    """(name, object) of the functions and classes in ``__all__`` defined in ``module``."""
    for name in getattr(module, "__all__", ()):
        obj = getattr(module, name)
        obj = getattr(obj, "py_func", obj)  # a numba dispatcher: the Python function
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        if getattr(obj, "__module__", None) != module.__name__:
            continue
        yield name, obj


def _docstring(obj) -> str:
    """The object's own docstring ("" if none; a dataclass's generated one counts as none)."""
    doc = obj.__doc__ if not inspect.isclass(obj) else obj.__dict__.get("__doc__")
    doc = inspect.cleandoc(doc or "")
    if inspect.isclass(obj) and (is_dataclass(obj) or issubclass(obj, tuple)):
        if doc.startswith(f"{obj.__name__}("):  # written by dataclass / namedtuple
            return ""
    return doc


def _takes_arguments(func) -> bool:
    params = inspect.signature(func).parameters
    return any(p not in ("self", "cls") for p in params)


def test_the_walk_finds_the_package():
    assert "tracktransition.track.ballast" in MODULES
    assert not any(_excluded(m) for m in MODULES)


@pytest.mark.parametrize("module_name", MODULES)
def test_public_names_have_numpydoc_docstrings(module_name):
    module = importlib.import_module(module_name)
    missing, no_parameters = [], []
    for name, obj in _public_objects(module):
        doc = _docstring(obj)
        if not doc.strip():
            missing.append(name)
        elif inspect.isfunction(obj) and _takes_arguments(obj) and not PARAMETERS.search(doc):
            no_parameters.append(name)
    assert not missing, f"{module_name}: no docstring: {', '.join(missing)}"
    assert not no_parameters, f"{module_name}: no 'Parameters' section: {', '.join(no_parameters)}"
