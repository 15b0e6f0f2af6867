"""The one top-down drawing of a scene (matplotlib), used by `python -m jaxclass.render` (animated
episodes) and by the Gymnasium wrappers' `render()` (`jaxclass.wrappers.render`).

Arena walls, drone with its camera's horizontal field of view, targets coloured by belief
(two classes: blue = class 0, red = class 1; more: the most likely class's colour, grey while
uncertain; black ring once classified, a cross if classified wrongly),
a tick toward each target's facing direction, targets hidden from the camera drawn hollow.
"""

from __future__ import annotations

import functools

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass.sim import EnvParams
from jaxclass.sim.camera import camera_centre
from jaxclass.sim.occlusion import line_of_sight

FOV_DRAW_M = 13.0  # m, drawn length of the field-of-view wedge
DRONE_COLOURS = ("gold", "deepskyblue", "violet", "limegreen", "orange", "turquoise")  # a team's drones, in order


@functools.lru_cache(maxsize=8)
def _visibility(params: EnvParams):
    return jax.jit(lambda pos, drone_pos, active: line_of_sight(camera_centre(drone_pos, params), pos, active, params))


def visible_targets(state, params: EnvParams) -> np.ndarray:
    """(M,) bool: each target's centre line is clear of the other cylinders (`line_of_sight`)."""
    return np.asarray(_visibility(params)(jnp.asarray(state["target_pos"]), jnp.asarray(state["drone_pos"]),
                                          jnp.asarray(state["active"])))


def _belief_colour(belief: np.ndarray) -> tuple:
    """Two classes: blue (class 0) to red (class 1). More: the colour of the most likely class
    (matplotlib's tab10), faded to grey while the belief is near uniform."""
    c = belief.shape[-1]
    if c == 2:
        p0 = float(belief[0])
        return (1.0 - p0, 0.2, p0)
    from matplotlib import colormaps

    conf = float((np.max(belief) - 1.0 / c) / (1.0 - 1.0 / c))
    rgb = np.asarray(colormaps["tab10"](int(np.argmax(belief)) % 10)[:3])
    return tuple(conf * rgb + (1.0 - conf) * 0.6)


def draw_top_down(ax, state, params: EnvParams, title: bool = True) -> None:
    """Draw one state (an `EnvState`, a team's `TeamState`, or a dict of its arrays, unbatched) on
    a cleared `ax`; a team's drones each with their field of view in their own colour
    (`DRONE_COLOURS`), targets hollow when no drone sees them."""
    s = {k: np.asarray(state[k]) for k in ("drone_pos", "drone_yaw", "target_pos", "target_heading", "target_class",
                                            "belief", "classified", "active", "time_step")}
    from matplotlib.patches import Circle, Rectangle, Wedge

    L = params.arena_size
    ax.clear()
    ax.set_xlim(0, L)
    ax.set_ylim(0, L)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.add_patch(Rectangle((0, 0), L, L, fill=False, lw=2))
    half_fov = np.degrees(np.arctan(0.5 * params.image_width / params.focal_px))
    drones_pos, drones_yaw = s["drone_pos"].reshape(-1, 2), s["drone_yaw"].reshape(-1)
    visible = np.zeros(s["active"].shape, bool)
    for k, (pos, yaw) in enumerate(zip(drones_pos, drones_yaw)):
        yaw = float(np.degrees(yaw))
        ax.add_patch(Wedge(tuple(pos), FOV_DRAW_M, yaw - half_fov, yaw + half_fov,
                           color=DRONE_COLOURS[k % len(DRONE_COLOURS)], alpha=0.3))
        visible |= visible_targets(dict(s, drone_pos=pos), params)
    r_draw = max(params.target_radius * 1.5, L / 100)  # readable on a 50 m arena
    for j in np.flatnonzero(s["active"]):
        colour = _belief_colour(s["belief"][j])
        ax.add_patch(Circle(tuple(s["target_pos"][j]), r_draw, fill=bool(visible[j]), color=colour,
                            ec="black" if s["classified"][j] else colour, lw=1.5))
        h = s["target_heading"][j]
        tip = s["target_pos"][j] + 3.0 * r_draw * np.array([np.cos(h), np.sin(h)])
        ax.plot([s["target_pos"][j][0], tip[0]], [s["target_pos"][j][1], tip[1]], color="black", lw=1)
        if s["classified"][j] and np.argmax(s["belief"][j]) != s["target_class"][j]:
            ax.plot(*s["target_pos"][j], marker="x", color="black", markersize=10)
    for k, pos in enumerate(drones_pos):
        ax.plot(*pos, marker="o", color="black", markersize=7)
        if len(drones_pos) > 1:
            ax.plot(*pos, marker="o", color=DRONE_COLOURS[k % len(DRONE_COLOURS)], markersize=4)
    if title:
        n = int(s["active"].sum())
        ax.set_title(f"t = {int(s['time_step']) * params.dt:5.1f} s   "
                     f"classified {int((s['classified'] & s['active']).sum())}/{n}")
