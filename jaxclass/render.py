"""Animate one episode top-down: `python -m jaxclass.render [--policy handcrafted] [--out episode.gif]`.

Arena, drone with its camera's field of view, targets coloured by belief (blue = class 0, red =
class 1; black ring once classified, a cross if classified wrongly), the occluded ones drawn
hollow, and time / classified count in the corner. Writes a GIF (Pillow through matplotlib), or
an MP4 when the name ends in .mp4 and ffmpeg is installed.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass.policies.by_name import PolicySpecError, policies_by_name
from jaxclass.policies.sequential import as_stateful
from jaxclass.sim import EnvParams, reset, transition
from jaxclass.sim.camera import camera_centre
from jaxclass.sim.classifier import draw_noise
from jaxclass.sim.observation import observe
from jaxclass.sim.occlusion import line_of_sight


class UsageError(ValueError):
    pass


def episode_states(policy, params: EnvParams, seed: int) -> list:
    """Host copies of every state of one episode (the reset state first)."""
    key = jax.random.PRNGKey(seed)
    k_reset, key = jax.random.split(key)
    obs, state = reset(k_reset, params)
    init, act = as_stateful(policy)
    memory = init(obs, state, params)

    @jax.jit
    def one(state, obs, memory, k):
        k_act, k_noise = jax.random.split(k)
        action, memory = act(k_act, obs, state, params, memory)
        nxt, _, term, trunc, _ = transition(state, action, draw_noise(k_noise, params), params)
        return nxt, observe(nxt, params), memory, term | trunc

    states = [jax.tree_util.tree_map(np.asarray, state)]
    for _ in range(params.max_steps):
        key, k = jax.random.split(key)
        state, obs, memory, done = one(state, obs, memory, k)
        states.append(jax.tree_util.tree_map(np.asarray, state))
        if bool(done):
            break
    return states


def animate(states: list, params: EnvParams, out: Path, fps: int = 8, stride: int = 1, dpi: int = 100) -> int:
    """Write the animation of every `stride`-th state (the last one always included) at `dpi`;
    returns the number of frames."""
    states = states[::stride] + ([states[-1]] if (len(states) - 1) % stride else [])
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter
    from matplotlib.patches import Circle, Wedge

    fig, ax = plt.subplots(figsize=(6, 6))
    half_fov = np.degrees(np.arctan(0.5 * params.image_width / params.focal_px))
    visible_fn = jax.jit(lambda s: line_of_sight(camera_centre(s.drone_pos, params), s.target_pos, s.active, params))

    def draw(i):
        s = states[i]
        ax.clear()
        ax.set_xlim(0, params.arena_size)
        ax.set_ylim(0, params.arena_size)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        yaw = float(np.degrees(s.drone_yaw))
        ax.add_patch(Wedge(tuple(s.drone_pos), 13.0, yaw - half_fov, yaw + half_fov, color="gold", alpha=0.3))
        visible = np.asarray(visible_fn(jax.tree_util.tree_map(jnp.asarray, s)))
        for j in np.flatnonzero(s.active):
            p0 = float(s.belief[j, 0])
            colour = (1.0 - p0, 0.2, p0)
            ax.add_patch(Circle(tuple(s.target_pos[j]), params.target_radius * 1.5, fill=bool(visible[j]),
                                color=colour, ec="black" if s.classified[j] else colour, lw=1.5))
            h = s.target_heading[j]
            tip = s.target_pos[j] + 1.8 * np.array([np.cos(h), np.sin(h)])
            ax.plot([s.target_pos[j][0], tip[0]], [s.target_pos[j][1], tip[1]], color="black", lw=1)
            if s.classified[j] and np.argmax(s.belief[j]) != s.target_class[j]:
                ax.plot(*s.target_pos[j], marker="x", color="black", markersize=10)
        ax.plot(*s.drone_pos, marker="o", color="black", markersize=7)
        n = int(s.active.sum())
        ax.set_title(f"t = {int(s.time_step) * params.dt:5.1f} s   classified {int((s.classified & s.active).sum())}/{n}")

    anim = FuncAnimation(fig, draw, frames=len(states))
    if out.suffix == ".mp4":
        if shutil.which("ffmpeg") is None:
            raise UsageError("--out .mp4 needs ffmpeg; use a .gif name")
        anim.save(out, writer=FFMpegWriter(fps=fps), dpi=dpi)
    else:
        anim.save(out, writer=PillowWriter(fps=fps), dpi=dpi)
    plt.close(fig)
    return len(states)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m jaxclass.render", description=__doc__.split("\n\n")[0])
    ap.add_argument("--policy", default="handcrafted", help="a built-in or shipped name, or a run folder")
    ap.add_argument("--targets", type=int, default=10)
    ap.add_argument("--dynamics", default="constant_velocity")
    ap.add_argument("--drone", choices=("first_order", "mpc"), default="first_order")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--max-steps", type=int, default=400)
    ap.add_argument("--out", type=Path, default=Path("episode.gif"))
    ap.add_argument("--stride", type=int, default=1, help="draw every N-th step (smaller files)")
    ap.add_argument("--fps", type=int, default=8)
    ap.add_argument("--dpi", type=int, default=100)
    args = ap.parse_args(argv)
    try:
        for name, lo, hi in (("stride", 1, 1000), ("fps", 1, 120), ("dpi", 20, 600)):
            if not lo <= getattr(args, name) <= hi:
                raise UsageError(f"--{name} must be in [{lo}, {hi}], got {getattr(args, name)}")
        policies = policies_by_name(args.policy)
        if len(policies) != 1:
            raise UsageError("--policy: give exactly one policy")
        policy = next(iter(policies.values()))[0]
        try:
            params = EnvParams(min_targets=args.targets, max_targets=args.targets, dynamics=args.dynamics,
                               drone_model="quadrotor" if args.drone == "mpc" else "first_order",
                               max_steps=args.max_steps)
        except ValueError as err:
            raise UsageError(str(err))
        states = episode_states(policy, params, args.seed)
        frames = animate(states, params, args.out, args.fps, args.stride, args.dpi)
    except (UsageError, PolicySpecError) as err:
        ap.error(str(err))
    print(f"wrote {args.out} ({frames} frames, {len(states) - 1} steps)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
