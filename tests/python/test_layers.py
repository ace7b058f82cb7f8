"""The Python package in layers: no import cycle among its modules (imports inside functions
counted: a function-level import does not hide a cycle), every module importable alone in a fresh
interpreter, and no library module choosing matplotlib's backend (only mesocontact.cli does, for
the command line's files)."""
import ast
import os
import subprocess
import sys

import pytest

import mesocontact

PACKAGE = os.path.dirname(mesocontact.__file__)


def _modules():
    """{dotted name: path} of every module of the package."""
    out = {}
    for folder, _, files in os.walk(PACKAGE):
        for f in files:
            if f.endswith(".py"):
                rel = os.path.relpath(os.path.join(folder, f), os.path.dirname(PACKAGE))[:-3].replace(os.sep, ".")
                out[rel.removesuffix(".__init__")] = os.path.join(folder, f)
    return out


MODULES = _modules()


def _imported(name, path, node):
    """The package's modules an import statement of module `name` names."""
    package = name if path.endswith("__init__.py") else name.rsplit(".", 1)[0]
    if isinstance(node, ast.Import):
        return [a.name for a in node.names if a.name in MODULES]
    base = node.module or ""
    if node.level:
        parts = package.split(".")[: len(package.split(".")) - node.level + 1]
        base = ".".join(parts + ([base] if base else []))
    found = []
    for a in node.names:  # `from . import bulk` names a module; `from .bulk import run` a name in one
        found.append(f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base)
    return [m for m in found if m in MODULES]


def import_graph():
    """module -> the package's modules it imports anywhere in its file. Left out: a module's own
    package (`import mesocontact as mc` inside mesocontact.config), which every submodule's import
    runs first anyway, and a package's imports of its own submodules."""
    graph = {}
    for name, path in MODULES.items():
        deps = set()
        for node in ast.walk(ast.parse(open(path).read(), path)):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                deps.update(_imported(name, path, node))
        graph[name] = {d for d in deps if d != name and not name.startswith(d + ".") and not d.startswith(name + ".")}
    return graph


def cycles(graph):
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v), on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_the_cycle_finder_finds_a_cycle():
    # the test below can fail: a made-up graph with one cycle through a function-level import
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_the_package_has_no_import_cycle():
    graph = import_graph()
    assert {"mesocontact.io", "mesocontact.bulk", "mesocontact.cg", "mesocontact.cli"} <= set(graph)
    assert cycles(graph) == []
    # the layers the modules' docstrings state: the readers a leaf, the commands on top
    assert graph["mesocontact.io"] == set()
    above = [name for name, deps in graph.items() if any(m.startswith("mesocontact.cli") for m in deps)]
    assert [n for n in above if not n.startswith("mesocontact.cli")] == ["mesocontact.__main__"]


@pytest.mark.parametrize("name", sorted(MODULES))
def test_every_module_imports_alone(name):
    # a fresh interpreter: no other module of the package imported first by the test session
    env = dict(os.environ, PYTHONPATH=os.path.dirname(PACKAGE) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    if name.endswith("__main__"):
        pytest.skip("runs the command line")
    r = subprocess.run([sys.executable, "-c", f"import {name}"], env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr


def test_no_library_module_chooses_the_plotting_backend():
    # matplotlib.use(...) changes the caller's plotting state: the command line's business only
    setters = []
    for name, path in MODULES.items():
        for node in ast.walk(ast.parse(open(path).read(), path)):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "use"
                    and isinstance(node.func.value, ast.Name) and node.func.value.id in ("matplotlib", "mpl")):
                setters.append(name)
    assert setters == ["mesocontact.cli"]
