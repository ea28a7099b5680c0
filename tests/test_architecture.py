"""The shape of the package: layers that point one way, short functions.

The layers, lowest first (a module may import its own layer and those below, never
one above; the stages of the pipeline, then the edges):

0. foundation: version, units, errors, registries, catalogue, atomic writes, result checks,
   content digests, the result files' names, the names a user chooses among (for the
   command line's help), imports on first call (a
   ``lazy("tracktransition.x", ...)`` counts as an import of ``x``)
1. model: input dataclasses; messages (their validation errors in engineers' words); the
   run-kind contract and its registry
2. track, vehicle, geometry, inputs (designs from data, laid out)
3. static (Module I)
4. dynamics (Module II)
5. settlement (Module III laws)
6. evaluation (Module IV, typed summaries)
7. longterm (the loop of Modules I-IV), calibration, design rules
8. studies, assimilation (calibration to measurements over time)
9. io (result files)
10. plots, report
11. api, validation, the built-in run kinds
12. cli, the package itself
"""

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "tracktransition"

LAYERS = [
    {
        "_version",
        "_startup",
        "_jit",
        "_atomic",
        "_lazy",
        "errors",
        "units",
        "registry",
        "catalog",
        "plausibility",
        "digest",
        "filenames",
        "choices",
    },
    {"model", "messages", "runkind"},
    {"track", "vehicle", "geometry", "inputs"},
    {"static"},
    {"dynamics"},
    {"settlement"},
    {"evaluation"},
    {"longterm", "calibration", "design_rules", "lcc"},
    {"studies", "assimilation"},
    {"io"},
    {"plots", "report"},
    {"api", "validation", "runs"},
    {"cli", "__init__", "__main__"},
]
LAYER = {name: i for i, names in enumerate(LAYERS) for name in names}
#: Functions may be longer than this (lines from ``def`` to the end, docstring excluded).
MAX_LINES = 80


def _module(path: Path) -> str:
    rel = path.relative_to(SRC).with_suffix("")
    return ".".join(rel.parts).removesuffix(".__init__") or "__init__"


def _imports(path: Path, module: str) -> set[str]:
    """The tracktransition modules a file imports, as dotted names below the package."""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".") if package and package != "__init__" else []
                base = base[: len(base) - (node.level - 1)] if node.level > 1 else base
                target = ".".join(base + ([node.module] if node.module else []))
            elif node.module and node.module.startswith("tracktransition"):
                target = node.module.removeprefix("tracktransition").lstrip(".")
            else:
                continue
            # "from pkg import name": name may be a submodule
            names = [target] if node.module else []
            names += [f"{target}.{a.name}".strip(".") for a in node.names]
            out.update(n for n in names if n)
        elif isinstance(node, ast.Import):
            out.update(a.name.removeprefix("tracktransition.") for a in node.names
                       if a.name.startswith("tracktransition."))  # fmt: skip
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
              and node.func.id == "lazy" and node.args
              and isinstance(node.args[0], ast.Constant)
              and str(node.args[0].value).startswith("tracktransition.")):  # fmt: skip
            out.add(node.args[0].value.removeprefix("tracktransition."))  # imported on first call
    return out


def _top(module: str) -> str:
    return module.split(".")[0]


FILES = sorted(SRC.rglob("*.py"))
GRAPH = {_module(p): _imports(p, _module(p)) for p in FILES}


def test_every_module_has_a_layer():
    assert {_top(m) for m in GRAPH} <= set(LAYER), {_top(m) for m in GRAPH} - set(LAYER)


@pytest.mark.parametrize("module", sorted(GRAPH))
def test_no_upward_import(module):
    up = [t for t in GRAPH[module] if LAYER.get(_top(t), -1) > LAYER[_top(module)]]
    assert not up, f"{module} (layer {LAYER[_top(module)]}) imports {up}"


def test_no_import_cycle():
    modules = set(GRAPH)

    def resolve(t):  # "pkg.name" may be a module or a name in package "pkg"
        while t and t not in modules:
            t = t.rpartition(".")[0]
        return t or None

    edges = {m: {r for r in map(resolve, ts) if r and r != m} for m, ts in GRAPH.items()}
    # a package's __init__ importing its own submodules is not a cycle of the pipeline
    for m in edges:
        edges[m] = {t for t in edges[m] if not t.startswith(m + ".") and m != "__init__"}
    state: dict[str, int] = {}

    def visit(m, path):
        state[m] = 1
        for t in edges.get(m, ()):
            if state.get(t) == 1:
                raise AssertionError("import cycle: " + " -> ".join([*path, m, t]))
            if t not in state:
                visit(t, [*path, m])
        state[m] = 2

    for m in sorted(edges):
        if m not in state:
            visit(m, [])


def _functions():
    for path in FILES:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                yield path, node


def _length(node) -> int:
    n = node.end_lineno - node.lineno + 1
    first = node.body[0]
    if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant):
        n -= first.end_lineno - first.lineno + 1
    return n


def test_functions_are_short_apart_from_the_numba_kernels():
    long = [f"{p.relative_to(SRC)}:{node.lineno} {node.name} ({_length(node)} lines)"
            for p, node in _functions()
            if _length(node) >= MAX_LINES
            and not any("njit" in ast.unparse(d) for d in node.decorator_list)]  # fmt: skip
    assert not long, long


def test_the_graph_sees_the_imports():
    """The checks above would pass vacuously if the parser missed imports."""
    assert "dynamics.run" in GRAPH["longterm.loop"]
    assert any(t.startswith("track") for t in GRAPH["static.newton"])
    assert "model.design" in GRAPH["track.components"]
