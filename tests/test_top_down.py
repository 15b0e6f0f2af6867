"""The one top-down drawing (`jaxclass.viz.top_down`): occluded targets hollow, wrong labels crossed,
classified ones ringed; the Gymnasium frame and the CLI animation draw the same scene."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from conftest import make_state  # noqa: E402
from jaxclass.sim import EnvParams  # noqa: E402
from jaxclass.viz.top_down import draw_top_down, visible_targets  # noqa: E402
from jaxclass.wrappers.render import render_frame  # noqa: E402

P = EnvParams(max_targets=4)


def _scene():
    # drone at (10, 25) looking along +x; target 1 sits right behind target 0; target 2 off to the side
    targets = [{"pos": (20.0, 25.0), "cls": 0}, {"pos": (22.0, 25.0), "cls": 1}, {"pos": (16.0, 32.0), "cls": 1}]
    belief = np.full((4, 2), 0.5, np.float32)
    belief[0] = (0.02, 0.98)  # classified, and wrongly (true class 0)
    belief[2] = (0.03, 0.97)  # classified rightly
    return make_state(P, drone_pos=(10.0, 25.0), targets=targets, belief=belief,
                      classified=np.array([True, False, True, False]))


def test_occluded_hollow_wrong_crossed_classified_ringed():
    s = _scene()
    assert visible_targets(s, P).tolist()[:3] == [True, False, True]
    fig, ax = plt.subplots()
    draw_top_down(ax, s, P)
    circles = [p for p in ax.patches if isinstance(p, Circle)]
    assert len(circles) == 3  # active targets only
    by_x = {tuple(np.round(c.center, 1)): c for c in circles}
    assert by_x[(20.0, 25.0)].get_fill() and not by_x[(22.0, 25.0)].get_fill() and by_x[(16.0, 32.0)].get_fill()
    black = (0.0, 0.0, 0.0, 1.0)
    assert by_x[(20.0, 25.0)].get_edgecolor() == black and by_x[(16.0, 32.0)].get_edgecolor() == black
    assert by_x[(22.0, 25.0)].get_edgecolor() != black
    crosses = [ln for ln in ax.lines if ln.get_marker() == "x"]
    assert len(crosses) == 1 and tuple(np.ravel(crosses[0].get_xydata())) == (20.0, 25.0)
    assert "classified 2/3" in ax.get_title()
    plt.close(fig)


def test_gym_frame_is_the_same_drawing():
    s = _scene()
    img = render_frame(s, P, size_px=200)
    assert img.shape == (200, 200, 3) and img.dtype == np.uint8
    fig = plt.figure(figsize=(2, 2), dpi=100)
    ax = fig.add_axes([0, 0, 1, 1])
    draw_top_down(ax, s, P, title=False)
    ax.axis("off")
    fig.canvas.draw()
    ref = np.asarray(fig.canvas.buffer_rgba())[..., :3]
    plt.close(fig)
    np.testing.assert_array_equal(img, ref)
