"""The package's import graph points one way, and the public surface behaves like functions, not modules.

Every ``from .x import y`` / ``import softridge.x`` statement of every module is read with ``ast`` (the ones
inside functions too: a lazy import that closes a loop is still a loop), and so is every lazy
``"softridge.x:attr"`` registry string.  An import of a package means an import of what its ``__init__``
re-exports; a package ``__init__`` is not itself a node of the graph.
"""

import ast
import importlib
import math
import re
from pathlib import Path

import numpy as np

import softridge

ROOT = Path(softridge.__file__).resolve().parent
PKG = "softridge"
CLI_MODULES = re.compile(r"^softridge\.(cli|commands|__main__)(\.|$)")
LAZY_STRING = re.compile(r"^(softridge(?:\.\w+)+):\w+$")


def _modules():
    """{dotted name: path} of every module of the package (packages under their own name)."""
    out = {}
    for path in ROOT.rglob("*.py"):
        parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


MODULES = _modules()
PACKAGES = {name for name, path in MODULES.items() if path.name == "__init__.py"}


def _resolve(module, node):
    """Dotted targets of one import node of ``module`` (only those inside the package)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names if a.name.split(".")[0] == PKG]
    base = module if module in PACKAGES else module.rpartition(".")[0]
    for _ in range(max(node.level - 1, 0)):
        base = base.rpartition(".")[0]
    stem = (f"{base}.{node.module}" if node.module else base) if node.level else (node.module or "")
    if stem.split(".")[0] != PKG:
        return []
    return [f"{stem}.{a.name}" if f"{stem}.{a.name}" in MODULES else stem for a in node.names]


def _raw_edges():
    edges = {}
    for name, path in MODULES.items():
        targets = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                targets.update(_resolve(name, node))
            elif isinstance(node, ast.Constant) and isinstance(node.value, str):
                m = LAZY_STRING.match(node.value)
                if m:
                    targets.add(m.group(1))
        # a dotted target that is not a module (an attribute path) means its deepest module
        fixed = set()
        for t in targets:
            while t not in MODULES and "." in t:
                t = t.rpartition(".")[0]
            if t in MODULES and t != name:
                fixed.add(t)
        edges[name] = fixed
    return edges


def _graph():
    """Edges between non-package modules, an import of a package expanded into what its __init__ imports."""
    raw = _raw_edges()

    def expand(target, seen=()):
        if target not in PACKAGES:
            return {target}
        out = set()
        for t in raw[target]:
            if t not in seen:
                out |= expand(t, seen + (target,))
        return out

    return {name: set().union(*(expand(t) for t in targets)) - {name} if targets else set()
            for name, targets in raw.items() if name not in PACKAGES}


def _cycles(graph):
    """Every elementary cycle found by depth-first search (one representative per back edge)."""
    cycles, state, stack = [], {}, []

    def visit(v):
        state[v] = 1
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if state.get(w) == 1:
                cycles.append(stack[stack.index(w):] + [w])
            elif w not in state:
                visit(w)
        stack.pop()
        state[v] = 2

    for v in sorted(graph):
        if v not in state:
            visit(v)
    return cycles


def test_graph_sees_lazy_imports():
    """Self-check of the walker: a function-level import and a registry string are edges."""
    graph = _graph()
    assert "softridge.fem.solve" in graph["softridge.inverse"] or any(
        t.startswith("softridge.fem") for t in graph["softridge.inverse"])  # the lazy "fem" model


def test_no_import_cycle():
    """No module reaches itself through imports (module level, inside functions, or registry strings)."""
    assert _cycles(_graph()) == []


def test_library_never_imports_the_cli():
    """Only the CLI (softridge.cli, softridge.commands.*, the entry point __main__) imports the CLI; commands never
    import cli.py."""
    graph = _graph()
    bad = [(m, t) for m, ts in graph.items() for t in ts
           if CLI_MODULES.match(t) and not CLI_MODULES.match(m)]
    assert bad == []
    assert [m for m, ts in graph.items() if m.startswith("softridge.commands") and "softridge.cli" in ts] == []


def test_package_init_only_re_exports():
    """softridge/__init__.py holds imports, __all__ and __version__ only (no logic to shadow or hide)."""
    tree = ast.parse((ROOT / "__init__.py").read_text())
    for node in tree.body:
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            continue
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant):
            continue  # docstring
        assert isinstance(node, ast.Assign) and node.targets[0].id in ("__all__", "__version__"), ast.dump(node)


# Arguments for every public function: validity is the function's own business; here each is called twice.
_SCENE = softridge.PAPER_SCENE.replace(stretch=1.2)
_CALLS = {
    "parse_quantity": ("41mN/m", "tension"),
    "g_inf": (1.3,),
    "biot_stretch": (),
    "profile": (_SCENE, [0.0, _SCENE.drop_radius]),
    "ridge_height": (_SCENE,),
    "prestress": (_SCENE,),
    "eshelby_force_z": (_SCENE, math.radians(100.0)),
    "apparent_tension": (_SCENE,),
    "opening_angle": (_SCENE,),
    "linear_angle": (_SCENE,),
    "neumann_angle": (_SCENE,),
    "zero_tension_stretch": (_SCENE,),
    "surface_energy_from_angle": (math.radians(91.2), 41e-3),
    "surface_energy_from_height": (12.3e-6, 48e-3),
    "sweep": (_SCENE, {"stretch": [1.0, 1.2]}, "linear"),
}


def test_every_public_function_called_twice_gives_the_same_answer():
    """Each public function works on a second call, returns the same value, and is still the same object
    afterwards (no lazily imported submodule may replace a public name of the package)."""
    functions = {n: getattr(softridge, n) for n in softridge.__all__
                 if callable(getattr(softridge, n)) and not isinstance(getattr(softridge, n), type)}
    assert set(functions) <= set(_CALLS), "add the new public function to _CALLS"
    for name, fn in functions.items():
        first, second = fn(*_CALLS[name]), fn(*_CALLS[name])
        if name == "sweep":  # an iterator of rows (their wall times differ)
            first, second = ([r["theta_linear"] for r in run] for run in (first, second))
        a, b = (getattr(first, "zeta", first), getattr(second, "zeta", second))
        assert np.array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float)), name
        assert getattr(softridge, name) is fn, name


def test_every_module_imports():
    """Each module of the package imports on its own (Numba and scipy included)."""
    for name in MODULES:
        if name != "softridge.__main__":  # runs the CLI
            importlib.import_module(name)
