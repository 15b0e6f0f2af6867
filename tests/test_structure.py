"""Issue 26's structure bars, read from the source: short modules, no private names across packages."""

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "jaxclass"
MAX_LINES = 300  # complexity (C901 <= 10) is ruff's job: pyproject.toml [tool.ruff.lint.mccabe]


def _package(path: Path) -> str:
    """'jaxclass.sim' for jaxclass/sim/x.py, 'jaxclass' for jaxclass/x.py."""
    return ".".join(("jaxclass",) + path.relative_to(PKG).parts[:-1])


def test_no_module_over_the_line_limit():
    long = {str(p.relative_to(PKG)): n for p in PKG.rglob("*.py") if (n := len(p.read_text().splitlines())) > MAX_LINES}
    assert not long, long


def test_no_private_name_imported_from_another_package():
    crossings = []
    for path in PKG.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").startswith("jaxclass"):
                home = node.module if (PKG.parent / node.module.replace(".", "/")).is_dir() else \
                    node.module.rpartition(".")[0]
                private = [a.name for a in node.names if a.name.startswith("_") and a.name != "__version__"]
                if private and home != _package(path):
                    crossings.append(f"{path.relative_to(PKG)}: from {node.module} import {', '.join(private)}")
    assert not crossings, crossings


def test_the_checks_see_the_package():
    assert len(list(PKG.rglob("*.py"))) > 40 and _package(PKG / "sim" / "env.py") == "jaxclass.sim"


def test_every_test_file_has_a_weight_for_the_schedule():
    """conftest.FILE_SECONDS orders the files for the two workers: a new file gets an entry, a gone one loses it."""
    from conftest import FILE_SECONDS

    files = {p.name for p in Path(__file__).parent.glob("test_*.py")}
    assert not files - set(FILE_SECONDS), sorted(files - set(FILE_SECONDS))
    assert not set(FILE_SECONDS) - files, sorted(set(FILE_SECONDS) - files)


# The layers, lowest first (docs/architecture.md): a module may import its own package and any lower
# layer, never a higher one; lazy imports inside functions count. `__main__` modules are entry points
# (nothing imports them), and `from jaxclass import __version__` reads a constant.
LAYERS = [("features", "validate", "settings", "files", "compat"), ("mpc",), ("sim",), ("perception", "nets"), ("pretrained",),
          ("policies",), ("evaluation", "ppo"), ("train",), ("viz",), ("wrappers",), ("cli",),
          ("evaluate", "render", "demo", "")]


def _unit(module: str) -> tuple[str, int]:
    """(package or root module, its layer) of a dotted module name under jaxclass."""
    rest = module.split(".")[1:]
    head = rest[0] if rest else ""
    for rank, names in enumerate(LAYERS):
        if head in names:
            return head, rank
    raise AssertionError(f"{module}: in no layer of tests/test_structure.py LAYERS")


def _imports() -> list[tuple[str, str, str]]:
    """(importing module, imported module, where) for every import of jaxclass inside jaxclass, lazy ones too."""
    mods = {".".join(("jaxclass",) + p.relative_to(PKG).with_suffix("").parts).removesuffix(".__init__"): p
            for p in PKG.rglob("*.py")}
    out = []
    for name, path in mods.items():
        if path.stem == "__main__":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            targets = []
            if isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").startswith("jaxclass"):
                targets = [f"{node.module}.{a.name}" if f"{node.module}.{a.name}" in mods else node.module
                           for a in node.names if not (node.module == "jaxclass" and a.name == "__version__")]
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names if a.name.startswith("jaxclass")]
            out += [(name, t, f"{path.relative_to(PKG.parent)}:{node.lineno}") for t in targets if t != name]
    return out


def test_imports_flow_down_the_layers():
    upward = [f"{where} imports {b}" for a, b, where in _imports() if _unit(b)[1] > _unit(a)[1]]
    assert not upward, upward


def test_no_import_circle_between_packages():
    """The graph of packages (a root module counts as its own) has no circle."""
    import graphlib

    graph = {}
    for a, b, _ in _imports():
        ua, ub = _unit(a)[0], _unit(b)[0]
        if ua != ub:
            graph.setdefault(ua, set()).add(ub)
    graphlib.TopologicalSorter(graph).prepare()  # CycleError names the circle


def test_at_most_eight_modules_at_the_package_root():
    root = sorted(p.name for p in PKG.glob("*.py") if p.name not in ("__init__.py", "__main__.py"))
    assert len(root) <= 8, root
