"""The house rules that a reader of the source can check without running it (issue 19).

* The library raises its own errors (``hingeless.errors``; each also a built-in), never a
  bare ``ValueError``, ``RuntimeError`` or ``TypeError``: a caller can catch
  :class:`hingeless.errors.HingelessError` and know it is hingeless speaking.
* Every exception class a user can meet is defined in ``src/hingeless/errors.py``.
* No module imports from a layer above its own (bottom to top: ``errors.py``,
  ``validation.py``, ``_version.py``, ``resources.py``; ``model``; ``analyses``;
  ``studies``; ``interfaces``; the package's ``__init__``), and no modules import each
  other in a circle (imports inside functions count: they hide a circle, not remove it).
* The command-line modules import in one direction: options and output below the commands,
  the commands below ``cli.py``, which assembles the one ``app``.

The places that still break a rule are listed below, each with its reason; an entry that
no longer matches anything fails, so the list only shrinks.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[1] / "src" / "hingeless"
BARE = ("ValueError", "RuntimeError", "TypeError")

#: Bare built-in raises that remain, by (exception, start of the message): the message
#: survives a move to another module, a line number does not. An internal invariant (a
#: programming error, never a user's input) may stay a bare built-in; the others are owed
#: to errors.py by the redesign of their module (issue 19, items 1-2).
KNOWN_BARE_RAISES = {
    ("ValueError", "internal: only equations of one structure stack"):
        "internal invariant of the declared stacking (model/stacking.py)",
    ("ValueError", "internal: equations of one structure with other attributes: "):
        "internal invariant of the declared stacking (model/stacking.py)",
    ("ValueError", "internal: {...} differs between points of one "):
        "internal invariant of the declared stacking (model/stacking.py)",
    ("ValueError", "internal: unknown stacking rule {...}, not one of {...}"):
        "internal invariant of the declared stacking: a field declares a rule that does "
        "not exist (model/stacking.py)",
    ("ValueError", "internal: the field {...} declares no stacking rule "):
        "internal invariant of the declared stacking: a constant without its declaration "
        "(model/stacking.py)",
    ("ValueError", "internal: the shared constant {...} differs between "):
        "internal invariant of the declared stacking (model/stacking.py)",
    ("ValueError", "internal: the constant {...} is set at some points of one "):
        "internal invariant of the declared stacking (model/stacking.py)",
    ("RuntimeError", "attempt to step on a finished or failed solver"):
        "internal invariant of the Radau IIA stepper (integrator.py), as scipy's OdeSolver",
    ("ValueError", "no component with frequency >= {...}"):
        "DampedSinusoids.dominant (response.py), a fit helper of the tests and docs: owed "
        "to errors.py",
    ("ValueError", "time and signal must be 1-D arrays of the same length >= 8"):
        "fit_damped_sinusoids (response.py): owed to errors.py (ParameterError)",
    ("ValueError", "time must be uniformly spaced"):
        "fit_damped_sinusoids (response.py): owed to errors.py (ParameterError)",
    ("ValueError", "quantity must be one of {...}, got {...}"):
        "plot_equilibrium (plots/curves.py): owed to errors.py (ParameterError)",
}

#: Exception classes defined outside errors.py, by (file, class): private control flow
#: may stay in its module; the others are owed to errors.py (issue 19, item 2).
KNOWN_OUTSIDE_ERRORS = {
    ("analyses/response.py", "_Interrupted"):
        "private control flow of simulate (an interrupt carried out of the integrator)",
}


def _modules():
    for path in sorted(SOURCE.rglob("*.py")):
        yield path.relative_to(SOURCE).as_posix(), ast.parse(path.read_text(encoding="utf-8"))


def _message(call: ast.expr) -> str:
    """The leading text of a raise's message, f-string fields as ``{...}``."""
    if not isinstance(call, ast.Call) or not call.args:
        return ""
    first = call.args[0]
    if isinstance(first, ast.Constant) and isinstance(first.value, str):
        return first.value
    if isinstance(first, ast.JoinedStr):
        return "".join(part.value if isinstance(part, ast.Constant) else "{...}"
                       for part in first.values)
    return ""


def _bare_raises():
    for name, tree in _modules():
        if name == "errors.py":
            continue
        for node in ast.walk(tree):
            if not isinstance(node, ast.Raise) or node.exc is None:
                continue
            target = node.exc.func if isinstance(node.exc, ast.Call) else node.exc
            if isinstance(target, ast.Name) and target.id in BARE:
                yield (target.id, _message(node.exc)), f"{name}:{node.lineno}"


def test_the_library_raises_its_own_errors():
    found = {}
    for key, where in _bare_raises():
        found.setdefault(key, []).append(where)
    unknown = {key: places for key, places in found.items()
               if not any(key[1].startswith(known[1]) and key[0] == known[0]
                          for known in KNOWN_BARE_RAISES)}
    assert not unknown, (
        "raise one of hingeless.errors (ParameterError, ConvergenceError, ...) instead of a "
        f"bare built-in: {unknown}")
    stale = [known for known in KNOWN_BARE_RAISES
             if not any(key[0] == known[0] and key[1].startswith(known[1]) for key in found)]
    assert not stale, f"these are no longer raised: remove them from KNOWN_BARE_RAISES: {stale}"


def test_every_exception_class_lives_in_errors_py():
    found = set()
    for name, tree in _modules():
        if name == "errors.py":
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.ClassDef) and any(
                    _is_exception_base(base) for base in node.bases):
                found.add((name, node.name))
    unknown = found - set(KNOWN_OUTSIDE_ERRORS)
    assert not unknown, f"define these in src/hingeless/errors.py: {sorted(unknown)}"
    stale = set(KNOWN_OUTSIDE_ERRORS) - found
    assert not stale, f"remove from KNOWN_OUTSIDE_ERRORS: {sorted(stale)}"


def _is_exception_base(base: ast.expr) -> bool:
    name = base.id if isinstance(base, ast.Name) else getattr(base, "attr", "")
    return name.endswith(("Error", "Exception", "Warning")) or name in {"Exception",
                                                                      "BaseException"}


CLI_LAYERS = [
    {"cli_output"},
    {"cli_options", "shape_options", "cli_resume"},
    {"cli_stability", "cli_campbell", "cli_response", "cli_sweep"},
    {"cli"},
]


@pytest.mark.parametrize("level", range(len(CLI_LAYERS)))
def test_the_command_line_modules_import_downward(level):
    below = set().union(*CLI_LAYERS[:level])
    for module in CLI_LAYERS[level]:
        tree = ast.parse((SOURCE / "interfaces" / f"{module}.py").read_text(encoding="utf-8"))
        imported = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module:
                parts = node.module.split(".")
                if parts[:2] == ["hingeless", "interfaces"] and len(parts) == 3:
                    imported.add(parts[2])
                elif parts[:2] == ["hingeless", "interfaces"]:
                    imported.update(alias.name for alias in node.names)
        others = {m for m in imported if m in set().union(*CLI_LAYERS)}
        assert others <= below, f"{module} imports {sorted(others - below)}, not below it"


LAYERS = {"errors": 0, "validation": 0, "_version": 0, "resources": 0, "jsonable": 0,
          "rootfinding": 0, "blas_threads": 0, "heap": 0,
          "model": 1, "analyses": 2, "plots": 3, "studies": 4, "interfaces": 5}
TOP = 6  # hingeless/__init__.py and __main__.py

#: Imports up a layer that remain, by (importer, imported), each with its reason.
KNOWN_UPWARD: dict = {}

#: Import circles that remain, each as the set of its modules, with its reason.
KNOWN_CIRCLES: dict = {}


def _module_paths() -> dict[str, Path]:
    """Dotted module name -> path, for every module of the package."""
    out = {}
    for path in SOURCE.rglob("*.py"):
        parts = list(path.relative_to(SOURCE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _import_graph() -> dict[str, set[str]]:
    """Each module's imports of the package's modules (relative paths, e.g. model/modes.py),
    at module level or inside functions."""
    modules = _module_paths()
    rel = {name: path.relative_to(SOURCE).as_posix() for name, path in modules.items()}
    graph = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        imported = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[:len(package.split(".")) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                for alias in node.names:
                    module = f"{target}.{alias.name}"
                    imported.add(module if module in modules else target)
            elif isinstance(node, ast.Import):
                imported.update(alias.name for alias in node.names)
        graph[rel[name]] = {rel[m] for m in imported if m in modules and m != name}
    return graph


def _layer(module: str) -> int:
    first = module.split("/")[0].removesuffix(".py")
    return LAYERS.get(first, TOP)


def test_no_import_up_a_layer():
    found = {(module, other) for module, imported in _import_graph().items()
             for other in imported if _layer(other) > _layer(module)}
    unknown = found - set(KNOWN_UPWARD)
    assert not unknown, f"imports up a layer: {sorted(unknown)}"
    stale = set(KNOWN_UPWARD) - found
    assert not stale, f"remove from KNOWN_UPWARD: {sorted(stale)}"


def _circles(graph: dict[str, set[str]]) -> set[frozenset]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), set()

    def visit(node):
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for other in sorted(graph.get(node, ())):
            if other not in index:
                visit(other)
                low[node] = min(low[node], low[other])
            elif other in on_stack:
                low[node] = min(low[node], index[other])
        if low[node] == index[node]:
            component = set()
            while True:
                other = stack.pop()
                on_stack.discard(other)
                component.add(other)
                if other == node:
                    break
            if len(component) > 1:
                out.add(frozenset(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return out


def test_no_import_circle():
    found = _circles(_import_graph())
    unknown = found - set(KNOWN_CIRCLES)
    assert not unknown, f"import circles: {[sorted(c) for c in unknown]}"
    stale = set(KNOWN_CIRCLES) - found
    assert not stale, f"remove from KNOWN_CIRCLES: {[sorted(c) for c in stale]}"


#: The modules that hold physics: the residual's terms are written there and assembled once,
#: in ``BladeEquations._rows`` (model/equations.py).
PHYSICS = {"model/physics.py", "model/aerodynamics.py", "model/inflow.py", "model/constants.py"}


def test_the_jet_derivatives_write_no_physics():
    """model/linearization.py reads every derivative off jet passes of ``_rows``: it may not
    import a module that holds physics (a second copy of a term would start there)."""
    imported = _import_graph()["model/linearization.py"]
    assert not imported & PHYSICS, f"model/linearization.py imports {sorted(imported & PHYSICS)}"
