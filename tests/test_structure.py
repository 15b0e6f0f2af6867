"""Issue 26's structure bars, read from the source: short modules, no private names across packages."""

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "jaxclass"
MAX_LINES = 300  # complexity (C901 <= 12) is ruff's job: pyproject.toml [tool.ruff.lint.mccabe]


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
