"""docs/scripts/pool_results.py: cells of disjoint episode sets pooled by hand-worked numbers."""

import importlib.util
import json
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[1] / "docs" / "scripts" / "pool_results.py"


def _module():
    spec = importlib.util.spec_from_file_location("pool_results", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _write(path, seed, episodes, right, right_se, wrong):
    cell = {"pct_correct_at_t": right, "pct_correct_at_t_stderr": right_se, "pct_misclassified_at_t": wrong,
            "pct_classified_at_t": right + wrong, "pct_classified_at_t_stderr": right_se}
    path.write_text(json.dumps({"seed": seed, "episodes": episodes, "dynamics": ["constant_velocity"],
                                "methods": {"m": {"constant_velocity": {"40": cell}}}}))
    return path


def test_pooled_mean_stderr_and_range_by_hand(tmp_path):
    a = _write(tmp_path / "a.json", 1, 40, 80.0, 1.0, 2.0)
    b = _write(tmp_path / "b.json", 2, 120, 78.0, 0.5, 1.0)
    cell = _module().pool("m", [a, b])["constant_velocity"][40]
    assert cell["episodes"] == 160 and cell["sets"] == 2
    right = cell["pct_correct_at_t"]
    assert right["mean"] == pytest.approx((40 * 80 + 120 * 78) / 160)  # 78.5
    assert right["stderr"] == pytest.approx((40 ** 2 * 1.0 + 120 ** 2 * 0.25) ** 0.5 / 160)  # 0.4507
    assert (right["min"], right["max"]) == (78.0, 80.0)
    wrong = cell["pct_misclassified_at_t"]  # no stderr recorded: binomial over 160 x 40 targets
    assert wrong["mean"] == pytest.approx(1.25)
    assert wrong["stderr"] == pytest.approx(100 * (0.0125 * 0.9875 / 6400) ** 0.5)


def test_the_same_set_twice_or_a_missing_method_is_refused(tmp_path):
    a = _write(tmp_path / "a.json", 1, 40, 80.0, 1.0, 2.0)
    b = _write(tmp_path / "b.json", 1, 120, 78.0, 0.5, 1.0)
    with pytest.raises(SystemExit, match="seed 1 appears twice"):
        _module().pool("m", [a, b])
    with pytest.raises(SystemExit, match="no method 'x'"):
        _module().pool("x", [a])
