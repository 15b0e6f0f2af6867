"""`python -m jaxclass.render`: a non-empty animation with one frame per state."""

import pytest
from PIL import Image

from jaxclass.cli import render


def test_render_writes_gif_with_expected_frames(tmp_path, capsys):
    out = tmp_path / "ep.gif"
    assert render.main(["--policy", "random", "--targets", "3", "--max-steps", "6", "--out", str(out)]) == 0
    assert out.stat().st_size > 1000
    with Image.open(out) as im:
        assert im.n_frames == 7  # the reset state and 6 steps (random rarely ends an episode early)
    assert "7 frames" in capsys.readouterr().out


def test_render_stride_keeps_first_and_last_state(tmp_path):
    out = tmp_path / "ep.gif"
    assert render.main(["--policy", "random", "--targets", "2", "--max-steps", "6", "--stride", "4", "--dpi", "30",
                        "--out", str(out)]) == 0
    with Image.open(out) as im:
        assert im.n_frames == 3  # states 0 and 4, and the last (6)
        assert im.size[0] < 300  # 6 in at 30 dpi


def test_render_bad_policy_exits_2(tmp_path):
    with pytest.raises(SystemExit) as e:
        render.main(["--policy", "nosuch", "--out", str(tmp_path / "x.gif")])
    assert e.value.code == 2


def test_render_bad_stride_exits_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        render.main(["--stride", "0", "--out", str(tmp_path / "x.gif")])
    assert e.value.code == 2 and "--stride must be in [1, 1000]" in capsys.readouterr().err
