"""Numbers come from data: every generated table of README.md and docs/, and the shipped cards' held-out
figures, equal what docs/scripts/tables.py makes from the committed results JSON; a drifted one is caught."""

import importlib.util
import json
import shutil
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _tables():
    spec = importlib.util.spec_from_file_location("tables", ROOT / "docs" / "scripts" / "tables.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_committed_tables_and_cards_are_what_the_json_says():
    tables = _tables()
    assert tables.stale(ROOT) == []
    readme = (ROOT / "README.md").read_text()
    for block in ("closing", "front", "zoo_short"):
        assert f"<!-- generated: {block} -->" in readme, block
    assert "<!-- generated: zoo -->" in (ROOT / "docs" / "results.md").read_text()


def test_a_hand_edited_cell_is_caught(tmp_path):
    tables = _tables()
    (tmp_path / "docs" / "results").mkdir(parents=True)
    shutil.copytree(ROOT / "docs" / "results" / "zoo", tmp_path / "docs" / "results" / "zoo")
    text = (ROOT / "README.md").read_text()
    (tmp_path / "README.md").write_text(text)
    assert tables.stale(tmp_path) == []
    sources = tables.load(tmp_path)
    cell = sources["one_drone"]["methods"]["attention"]["constant_velocity"]["40"]["pct_correct_at_t"]
    typed = text.replace(f"| {cell:.1f} |", f"| {cell + 0.1:.1f} |", 1)
    assert typed != text
    (tmp_path / "README.md").write_text(typed)
    assert tables.stale(tmp_path) == ["README.md"]
    assert tables.main(["--check", "--root", str(tmp_path)]) == 1
    tables.main(["--root", str(tmp_path)])  # regenerated from the JSON
    assert (tmp_path / "README.md").read_text() == text


def test_slim_keeps_the_table_figures_only():
    tables = _tables()
    full = {"targets": [5], "dynamics": ["constant_velocity"], "drone": "first_order", "episodes": 3, "seed": 1,
            "time_s": 75.0, "methods": {"a": {"constant_velocity": {"5": {
                "pct_classified_at_t": 60.0, "pct_classified_at_t_stderr": 2.0, "classified_over_time": [0.1] * 500}}}}}
    slim = tables.slim(full, "python -m jaxclass.evaluate ...")
    assert slim["methods"]["a"]["constant_velocity"]["5"] == {"pct_classified_at_t": 60.0,
                                                              "pct_classified_at_t_stderr": 2.0}
    assert slim["command"] == "python -m jaxclass.evaluate ..." and slim["seed"] == 1
    assert "classified_over_time" not in json.dumps(slim)
