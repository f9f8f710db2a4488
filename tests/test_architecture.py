"""The shape of the house, read from the source with :mod:`ast` (nothing is imported).

* no import circle between the repository's modules (tests and bench included), counting
  imports at module level and inside functions;
* no module imports another module's underscore names;
* functions the size of a screen in core/, processing/, plugin/ and cli.py.

Every .py file is a module named by its path under the package (``core/io/las.py`` is
``urban_ground.core.io.las``, ``tests/bad_inputs.py`` is ``urban_ground.tests.bad_inputs``).
An import is an edge to the module it names: ``from P import n`` to ``P.n`` when that is a
module, else to ``P``; no edges to the parent packages Python also initialises. In tests/,
bench/ and scripts/ (folders without ``__init__.py``) a bare ``import sibling`` is the
sibling file; any other bare name (QGIS's own ``processing``) is outside the house.
"""
import ast
import itertools
import os
from pathlib import Path

import networkx as nx

ROOT = Path(__file__).resolve().parents[1]
#: the package name the repository is imported under
PACKAGE = "urban_ground"
#: folders that are not the house's source
SKIP_DIRS = {".venv", ".qgis-profile", "build", "demo_output", "dist", "__pycache__", ".git"}
#: where the function-size rule applies (paths relative to the repository)
SIZED = ("core/", "processing/", "plugin/", "cli.py")
#: lines a function may have, def line to last line
MAX_FUNCTION_LINES = 80
#: "path:qualname" -> why that function may be longer
EXCEPTIONS = {}


def _source_files():
    """Every .py file of the repository, relative paths in a stable order."""
    out = []
    for folder, dirs, files in os.walk(ROOT):
        dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS and not d.startswith("."))
        out.extend(Path(folder, f).relative_to(ROOT) for f in sorted(files) if f.endswith(".py"))
    return out


def _module_name(rel):
    """Dotted module name of a repository file (``core/io/__init__.py`` -> ``urban_ground.core.io``)."""
    parts = list(rel.with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join([PACKAGE, *parts])


class House:
    """The repository's modules: file -> module name, module -> file, parsed trees."""

    def __init__(self):
        self.files = _source_files()
        self.module_of = {rel: _module_name(rel) for rel in self.files}
        self.file_of = {m: rel for rel, m in self.module_of.items()}
        self.trees = {rel: ast.parse((ROOT / rel).read_text(encoding="utf-8"), filename=str(rel))
                      for rel in self.files}

    def is_package(self, rel):
        """Whether *rel* is a package's ``__init__.py``."""
        return rel.name == "__init__.py"

    def in_script_dir(self, rel):
        """A file of a folder without ``__init__.py`` (tests/, bench/, scripts/): its siblings
        are imported by their bare names."""
        return len(rel.parts) > 1 and not (ROOT / rel.parent / "__init__.py").exists()

    def base_module(self, rel, node):
        """The module an ``ImportFrom`` names (absolute or relative), or None outside the house."""
        if node.level:
            package = self.module_of[rel].split(".")
            if not self.is_package(rel):
                package = package[:-1]
            if node.level > 1:
                package = package[:-(node.level - 1)]
            return ".".join(package + ([node.module] if node.module else []))
        return self.absolute(rel, node.module)

    def absolute(self, rel, name):
        """The house module an absolute import of *name* means, or None (a module of
        another distribution, such as QGIS's own ``processing``)."""
        if name == PACKAGE or name.startswith(PACKAGE + "."):
            return name
        if self.in_script_dir(rel):
            sibling = ".".join([PACKAGE, *rel.parent.parts, name])
            if ".".join([PACKAGE, *rel.parent.parts, name.split(".")[0]]) in self.file_of:
                return sibling
        return None

    def existing(self, name):
        """The longest prefix of dotted *name* that is a house module, or None."""
        parts = name.split(".")
        for k in range(len(parts), 0, -1):
            candidate = ".".join(parts[:k])
            if candidate in self.file_of:
                return candidate
        return None

    def imports(self, rel):
        """``(line, target module, imported name or None)`` for every import of a file
        that resolves to a house module, at any depth (module level and inside functions)."""
        out = []
        for node in ast.walk(self.trees[rel]):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    name = self.absolute(rel, alias.name)
                    target = self.existing(name) if name else None
                    if target:
                        out.append((node.lineno, target, None))
            elif isinstance(node, ast.ImportFrom):
                base = self.base_module(rel, node)
                if base is None or base not in self.file_of:
                    continue
                for alias in node.names:
                    sub = f"{base}.{alias.name}"
                    if sub in self.file_of:
                        out.append((node.lineno, sub, None))
                    else:
                        out.append((node.lineno, base, alias.name))
        return out


HOUSE = House()


def _import_graph():
    """The import graph: module -> module, each edge with the first place it is imported."""
    graph = nx.DiGraph()
    graph.add_nodes_from(HOUSE.file_of)
    for rel in HOUSE.files:
        here = HOUSE.module_of[rel]
        for line, target, _ in HOUSE.imports(rel):
            if target != here:
                graph.add_edge(here, target)
                graph.edges[here, target].setdefault("where", f"{rel}:{line}")
    return graph


def _cycles_text(graph, component, most=10):
    """The shortest import cycles (at most *most*) through the strongly connected *component*,
    each edge with the file and line of its import."""
    sub = graph.subgraph(component)
    cycles = sorted(itertools.islice(nx.simple_cycles(sub), 200), key=lambda c: (len(c), c))[:most]
    lines = []
    for cycle in cycles:
        edges = list(zip(cycle, cycle[1:] + cycle[:1]))
        lines.append(" -> ".join(f"{a} ({sub.edges[a, b]['where']})" for a, b in edges) + f" -> {cycle[0]}")
    return "\n    ".join(lines)


def test_no_import_cycles():
    """No import circle between the house's modules (strongly connected components of the graph)."""
    graph = _import_graph()
    components = sorted(sorted(c) for c in nx.strongly_connected_components(graph) if len(c) > 1)
    assert not components, f"{len(components)} import circles:\n" + "\n".join(
        f"- {len(c)} modules {c}:\n    {_cycles_text(graph, c)}" for c in components)


def _private(name):
    """An underscore name that is not a dunder."""
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _module_bindings(rel):
    """Names bound to house modules in a file (``import M``, ``import M as m``,
    ``from P import module``), anywhere in it: name -> module."""
    bound = {}
    for node in ast.walk(HOUSE.trees[rel]):
        if isinstance(node, ast.Import):
            for alias in node.names:
                name = HOUSE.absolute(rel, alias.name)
                if not name:
                    continue
                if alias.asname:
                    target = HOUSE.existing(name)
                else:  # ``import a.b.c`` binds ``a``
                    target = HOUSE.existing(HOUSE.absolute(rel, alias.name.split(".")[0]))
                if target:
                    bound[alias.asname or alias.name.split(".")[0]] = target
        elif isinstance(node, ast.ImportFrom):
            base = HOUSE.base_module(rel, node)
            for alias in node.names:
                sub = f"{base}.{alias.name}" if base else None
                if sub in HOUSE.file_of:
                    bound[alias.asname or alias.name] = sub
    return bound


def _attribute_chain(node):
    """``a.b.c`` -> ("a", ["b", "c"]), or None when the chain does not start at a name."""
    attrs = []
    while isinstance(node, ast.Attribute):
        attrs.append(node.attr)
        node = node.value
    return (node.id, attrs[::-1]) if isinstance(node, ast.Name) else None


def _private_uses(rel):
    """``(line, text)`` of every use of another house module's underscore name in a file."""
    here = HOUSE.module_of[rel]
    out = []
    tree = HOUSE.trees[rel]
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            base = HOUSE.base_module(rel, node)
            if base is None or base not in HOUSE.file_of or base == here:
                continue
            for alias in node.names:
                if _private(alias.name):
                    out.append((node.lineno, f"from {base} import {alias.name}"))
    bound = _module_bindings(rel)
    outermost = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and id(node) not in outermost:
            chain = _attribute_chain(node)
            inner = node.value
            while isinstance(inner, ast.Attribute):
                outermost.add(id(inner))
                inner = inner.value
            if chain is None or chain[0] not in bound:
                continue
            module = bound[chain[0]]
            for attr in chain[1]:
                if f"{module}.{attr}" in HOUSE.file_of:
                    module = f"{module}.{attr}"
                    continue
                if _private(attr) and module != here:
                    out.append((node.lineno, f"{module}.{attr}"))
                break
    return out


def test_no_private_cross_imports():
    """No module imports, or reads through a module name, another module's underscore names."""
    found = [f"{rel}:{line}: {text}" for rel in HOUSE.files for line, text in sorted(set(_private_uses(rel)))]
    assert not found, f"{len(found)} uses of another module's underscore names:\n" + "\n".join(found)


def _functions(tree):
    """``(qualname, lines)`` of every function and method in *tree* (nested ones too)."""
    out = []

    def visit(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                name = f"{prefix}{child.name}"
                out.append((name, child.end_lineno - child.lineno + 1))
                visit(child, name + ".")
            elif isinstance(child, ast.ClassDef):
                visit(child, f"{prefix}{child.name}.")
            else:
                visit(child, prefix)

    visit(tree, "")
    return out


def _sized_functions():
    """``"path:qualname" -> lines`` of every function where the size rule applies."""
    out = {}
    for rel in HOUSE.files:
        path = rel.as_posix()
        if path.startswith(SIZED):
            for name, lines in _functions(HOUSE.trees[rel]):
                out[f"{path}:{name}"] = lines
    return out


def test_functions_fit_on_a_screen():
    """Every function at most MAX_FUNCTION_LINES long, or named with a reason in EXCEPTIONS;
    an exception that is gone or already short fails too, so the list cannot rot."""
    sizes = _sized_functions()
    long = {k: n for k, n in sizes.items() if n > MAX_FUNCTION_LINES and k not in EXCEPTIONS}
    stale = {k: sizes.get(k) for k in EXCEPTIONS if sizes.get(k, 0) <= MAX_FUNCTION_LINES}
    problems = [f"{k}: {n} lines" for k, n in sorted(long.items(), key=lambda kv: -kv[1])]
    problems += [f"{k}: listed in EXCEPTIONS but " + ("gone" if n is None else f"only {n} lines")
                 for k, n in sorted(stale.items())]
    assert not problems, (f"{len(long)} functions over {MAX_FUNCTION_LINES} lines (split them along their "
                          f"steps or name a reason in EXCEPTIONS), {len(stale)} stale exceptions:\n"
                          + "\n".join(problems))
