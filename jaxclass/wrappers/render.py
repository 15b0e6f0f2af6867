"""Top-down RGB frame of one episode state for the Gymnasium wrappers' `render()`: the drawing of
`jaxclass.viz.top_down` (the same as `python -m jaxclass.render`) as an image array."""

from __future__ import annotations

import numpy as np

from jaxclass.sim.params import EnvParams
from jaxclass.viz.top_down import draw_top_down


def render_frame(state, params: EnvParams, size_px: int = 400) -> np.ndarray:
    """(size_px, size_px, 3) uint8 image of one unbatched state (`jaxclass.viz.top_down.draw_top_down`)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(size_px / 100, size_px / 100), dpi=100)
    ax = fig.add_axes([0, 0, 1, 1])
    draw_top_down(ax, state, params, title=False)
    ax.axis("off")
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
    plt.close(fig)
    return img
