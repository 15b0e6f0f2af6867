"""The README a newcomer reads: at most 1,500 words, no paragraph over 150, and every Python block runs
as written (so none can go stale)."""

import re
from pathlib import Path

import pytest

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()


def _blocks(text: str, lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", text, re.S)


def test_the_front_page_is_short():
    assert len(README.split()) <= 1500
    prose = re.sub(r"```.*?```", "", README, flags=re.S)
    paragraphs = [p for p in prose.split("\n\n") if p.strip() and not p.lstrip().startswith(("|", "<!--"))]
    assert max(len(p.split()) for p in paragraphs) <= 150
    assert any(line.startswith("|---") for line in README.splitlines())  # at least one Markdown table


@pytest.mark.slow
def test_every_python_block_of_the_readme_runs():
    blocks = _blocks(README, "python")
    assert len(blocks) >= 2
    namespace = {}
    for block in blocks:  # in order: a later block may use an earlier one's names, as a reader's session would
        exec(compile(block, "README.md", "exec"), namespace)
    assert namespace["obs"].features.shape[0] == 4096
    assert namespace["out"]["num_classified"].shape == (8,)
