"""A griffe extension for the API reference (mkdocs.yml): the package's docstrings as
mkdocstrings should read them.

The docstrings follow numpydoc's layout with one habit of their own: the text after
``name :`` is the description (``folder : a result folder``), the types being in the
signature. Griffe's numpy parser reads that text as a type, so the Parameters tables
showed every description in the Type column. This extension rewrites each such item
before parsing into numpydoc's name-only form (``folder`` and the text indented below
it), so the type comes from the annotation and the text lands in Description. It also
turns Sphinx roles (``:class:`~a.b.C```) into code spans and reST's literal-block
marker ``::`` into a colon (the indented block below is a Markdown code block anyway).

Used as ``extensions: [scripts/griffe_numpydoc_prose.py]`` in mkdocs.yml.
"""

from __future__ import annotations

import re

import griffe

__all__ = ["NumpydocProse", "rewrite"]

#: Sections whose items are ``name : text`` (name-only items stay as they are).
_NAMED = {"Parameters", "Other Parameters", "Attributes"}
#: Sections whose items are ``name : type`` in numpydoc; a name with a colon alone
#: tells griffe that the line holds no type.
_RETURNED = {"Returns", "Yields", "Receives"}
_ITEM = re.compile(r"^(?P<names>\*{0,2}\w+(?:, \*{0,2}\w+)*) : (?P<text>.+)$")
_ROLE = re.compile(r":(?:py:)?(?:mod|class|func|meth|attr|data|obj|exc|const|ref):`~?([^`]+)`")
_DASHES = re.compile(r"^-{3,}\s*$")


def _role(m: re.Match) -> str:
    target = m.group(1)
    whole = m.group(0)
    shown = target.rsplit(".", 1)[-1] if ":`~" in whole else target.lstrip(".")
    return f"`{shown}`"


def rewrite(text: str) -> str:
    """The docstring with its ``name : text`` items, roles and ``::`` in Markdown form.

    Parameters
    ----------
    text : a cleaned docstring (as ``inspect.cleandoc`` returns it)

    Returns
    -------
    text : the docstring as griffe's numpy parser and Markdown read it as meant
    """
    lines = text.splitlines()
    out, section = [], None
    for i, line in enumerate(lines):
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        if line.strip() and _DASHES.match(nxt) and not line.startswith(" "):
            section = line.strip()
        line = _ROLE.sub(_role, line)
        m = _ITEM.match(line) if section in _NAMED | _RETURNED else None
        if m:
            out.append(m.group("names") + (" :" if section in _RETURNED else ""))
            out.append("    " + m.group("text"))
            continue
        if line.rstrip().endswith("::"):
            line = line.rstrip()[:-1] if line.strip() != "::" else ""
        out.append(line)
    return "\n".join(out)


class NumpydocProse(griffe.Extension):
    """Rewrite each object's docstring (:func:`rewrite`) before it is parsed."""

    def on_instance(self, *, obj: griffe.Object, **kwargs) -> None:
        """Rewrite the docstring of ``obj``.

        Parameters
        ----------
        obj : the module, class, function or attribute just loaded
        **kwargs
            The other arguments of the hook (the node, the agent).
        """
        if obj.docstring is not None:
            obj.docstring.value = rewrite(obj.docstring.value)
