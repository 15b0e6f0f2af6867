"""Top-down RGB frame of one episode state (arena, drone and camera field of view, targets)."""

from __future__ import annotations

import numpy as np

from jaxclass.sim.params import EnvParams


def render_frame(state, params: EnvParams, size_px: int = 400) -> np.ndarray:
    """(size_px, size_px, 3) uint8 image. Targets: circle coloured by the belief in class 0
    (blue) vs the others (red), a tick toward their facing direction, black ring once classified."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Wedge

    s = {k: np.asarray(v) for k, v in state.items()}
    fig = plt.figure(figsize=(size_px / 100, size_px / 100), dpi=100)
    ax = fig.add_axes([0, 0, 1, 1])
    L = params.arena_size
    ax.set_xlim(0, L)
    ax.set_ylim(0, L)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.add_patch(plt.Rectangle((0, 0), L, L, fill=False, lw=2))
    half_fov = np.degrees(np.arctan(0.5 * params.image_width / params.focal_px))
    yaw = float(np.degrees(s["drone_yaw"]))
    ax.add_patch(Wedge(tuple(s["drone_pos"]), 13.0, yaw - half_fov, yaw + half_fov, color="gold", alpha=0.3))
    for j in np.flatnonzero(s["active"]):
        p0 = float(s["belief"][j, 0])
        colour = (1.0 - p0, 0.2, p0)
        ax.add_patch(Circle(tuple(s["target_pos"][j]), params.target_radius, color=colour,
                            ec="black" if s["classified"][j] else colour, lw=1.5))
        h = s["target_heading"][j]
        ax.plot(*np.stack([s["target_pos"][j], s["target_pos"][j] + 1.2 * np.array([np.cos(h), np.sin(h)])]).T,
                color="black", lw=1)
    ax.plot(*s["drone_pos"], marker="o", color="black", markersize=6)
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
    plt.close(fig)
    return img
