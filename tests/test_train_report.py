"""The progress line and the closing summary when episodes all end together (most updates finish none)."""

from jaxclass.train import report


def _rows(n, every):
    """n updates; episodes end in every `every`-th one, their classified fraction rising with the update."""
    return [{"update": i + 1, "episode_return": float(i) if (i + 1) % every == 0 else None,
             "classified_fraction": (i + 1) / n if (i + 1) % every == 0 else None,
             "episode_length": 100.0 if (i + 1) % every == 0 else None} for i in range(n)]


def test_latest_episodes_carry_over_updates_that_finished_none():
    rows = _rows(12, 4)
    assert report.latest_episodes(rows[:3], {}) == {}
    got = report.latest_episodes(rows[:9], {})
    assert got["classified_fraction"] == 8 / 12 and got["episode_return"] == 7.0
    assert report.latest_episodes(rows[9:11], got) == got  # none ended in updates 10-11: the latest stands


def test_summary_compares_updates_with_finished_episodes():
    rows = _rows(200, 8)  # 25 updates with episodes
    s = report.summarise(rows)
    have = [r["classified_fraction"] for r in rows if r["classified_fraction"] is not None]
    assert s["first"]["classified_fraction"] == sum(have[:2]) / 2 and s["last"]["classified_fraction"] == sum(have[-2:]) / 2
    assert "n/a" not in s["text"]
