"""`python -m jaxclass.render`: a non-empty animation with one frame per state."""

import pytest
from PIL import Image

from jaxclass import render


def test_render_writes_gif_with_expected_frames(tmp_path, capsys):
    out = tmp_path / "ep.gif"
    assert render.main(["--policy", "random", "--targets", "3", "--max-steps", "6", "--out", str(out)]) == 0
    assert out.stat().st_size > 1000
    with Image.open(out) as im:
        assert im.n_frames == 7  # the reset state and 6 steps (random rarely ends an episode early)
    assert "7 frames" in capsys.readouterr().out


def test_render_bad_policy_exits_2(tmp_path):
    with pytest.raises(SystemExit) as e:
        render.main(["--policy", "nosuch", "--out", str(tmp_path / "x.gif")])
    assert e.value.code == 2
