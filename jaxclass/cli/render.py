"""Animate one episode top-down: `python -m jaxclass.render [--policy attention] [--out episode.gif]`.

Arena, drone with its camera's field of view, targets coloured by belief (blue = class 0, red =
class 1; black ring once classified, a cross if classified wrongly), the occluded ones drawn
hollow, and time / classified count above (`jaxclass.viz.top_down`, also the Gymnasium wrappers'
drawing). Writes a GIF (Pillow through matplotlib), or
an MP4 when the name ends in .mp4 and ffmpeg is installed.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import jax
import numpy as np

from jaxclass.cli.arguments import (ArgumentParser, UsageError, add_episode_arguments, check_drones, drone_model,
                                   write_failed)
from jaxclass import files
from jaxclass.files import ArtifactError
from jaxclass.policies.by_name import PolicySpecError, command_line_env, resolve_policies
from jaxclass.policies.sequential import as_stateful
from jaxclass.evaluation.rollout import team_actor
from jaxclass.sim import EnvParams, reset, step_no_reset
from jaxclass.sim.team import drone_view, team_reset, team_step_no_reset
from jaxclass.viz.top_down import draw_top_down


OUT_SUFFIXES = (".gif", ".mp4")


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
        obs, nxt, _, term, trunc, _ = step_no_reset(k_noise, state, action, params)
        return nxt, obs, memory, term | trunc

    states = [jax.tree_util.tree_map(np.asarray, state)]
    for _ in range(params.max_steps):
        key, k = jax.random.split(key)
        state, obs, memory, done = one(state, obs, memory, k)
        states.append(jax.tree_util.tree_map(np.asarray, state))
        if bool(done):
            break
    return states


def team_episode_states(policy, params: EnvParams, seed: int, assign: str = "none") -> list:
    """`episode_states` of a team (`params.num_drones` drones): a team policy, or one copy of a
    one-drone policy per drone (`jaxclass.evaluation.rollout.team_actor`)."""
    key = jax.random.PRNGKey(seed)
    k_reset, key = jax.random.split(key)
    _, state = team_reset(k_reset, params)
    init, act = team_actor(policy, params, assign)
    memory = init(state)

    @jax.jit
    def one(state, memory, k):
        k_act, k_noise = jax.random.split(k)
        actions, memory = act(k_act, state, memory)
        _, nxt, _, term, trunc, _ = team_step_no_reset(k_noise, state, actions, params)
        return nxt, memory, term | trunc

    states = [jax.tree_util.tree_map(np.asarray, state)]
    for _ in range(params.max_steps):
        key, k = jax.random.split(key)
        state, memory, done = one(state, memory, k)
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

    if params.observation_model == "cnn":  # the map and, beside it, what the CNN reads
        from jaxclass.viz.drone_view import VIEW_SLOTS, draw_drone_view

        fig = plt.figure(figsize=(10, 6))
        grid = fig.add_gridspec(4, 4, width_ratios=(3, 3, 1, 1), left=0.03, right=0.98, wspace=0.3, hspace=0.5)
        ax = fig.add_subplot(grid[:, :2])
        views = [fig.add_subplot(grid[i // 2, 2 + i % 2]) for i in range(VIEW_SLOTS)]

        def draw(i):
            draw_top_down(ax, states[i], params)
            s = states[i] if params.num_drones == 1 else drone_view(states[i], 0)  # drone 0's camera
            draw_drone_view(views, s, params, jax.random.PRNGKey(i))
    else:
        fig, ax = plt.subplots(figsize=(6, 6))
        draw = lambda i: draw_top_down(ax, states[i], params)

    anim = FuncAnimation(fig, draw, frames=len(states))
    if out.suffix.lower() == ".mp4" and shutil.which("ffmpeg") is None:
        raise UsageError("--out .mp4 needs ffmpeg; use a .gif name")
    writer = FFMpegWriter(fps=fps) if out.suffix.lower() == ".mp4" else PillowWriter(fps=fps)
    try:  # a full disk leaves no half-written file beside the previous one
        files.atomic_save(out, lambda tmp: anim.save(tmp, writer=writer, dpi=dpi))
    finally:
        plt.close(fig)
    return len(states)


def _check_output_flags(args) -> None:
    """--out's format, --stride, --fps, --dpi in range (UsageError naming the flag)."""
    if args.out.suffix.lower() not in OUT_SUFFIXES:
        raise UsageError(f"--out must name a {' or '.join(OUT_SUFFIXES)} file, got {str(args.out)!r}")
    if args.out.suffix.lower() == ".mp4" and shutil.which("ffmpeg") is None:
        raise UsageError("--out .mp4 needs ffmpeg; use a .gif name")
    for name, lo, hi in (("stride", 1, 1000), ("fps", 1, 120), ("dpi", 20, 600)):
        if not lo <= getattr(args, name) <= hi:
            raise UsageError(f"--{name} must be in [{lo}, {hi}], got {getattr(args, name)}")


def main(argv: list[str] | None = None) -> int:
    ap = ArgumentParser(prog="python -m jaxclass.render", description=__doc__.split("\n\n")[0])
    ap.add_argument("--policy", default="attention",
                    help="a built-in or shipped name (python -m jaxclass policies), or a run folder (default: the "
                         "recommended one-drone policy)")
    ap.add_argument("--targets", type=int, default=10)
    add_episode_arguments(ap, dynamics_help="default: the trained policy's (constant_velocity with none recorded)",
                          env_help="set an EnvParams field of the episode's environment (repeatable)",
                          drones_help="a team of K drones, each flown by its own copy of a one-drone policy (or a "
                                      "team policy), every field of view in its drone's colour")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--max-steps", type=int, default=400)
    ap.add_argument("--out", type=Path, default=Path("episode.gif"))
    ap.add_argument("--stride", type=int, default=1, help="draw every N-th step (smaller files)")
    ap.add_argument("--fps", type=int, default=8)
    ap.add_argument("--dpi", type=int, default=100)
    args = ap.parse_args(argv)
    try:
        _check_output_flags(args)
        named = resolve_policies(args.policy)
        if len(named) != 1:
            raise UsageError("--policy: give exactly one policy")
        policy = named[0].policies[0]
        try:
            params, _ = command_line_env(named, args.env, args.observation_model)
            changes = {"min_targets": args.targets, "max_targets": args.targets, "max_steps": args.max_steps}
            if args.dynamics is not None:
                changes["dynamics"] = args.dynamics
            if args.drone is not None:
                changes["drone_model"] = drone_model(args.drone, params.drone_model)
            check_drones(args.drones)
            if args.drones is not None:
                changes["num_drones"] = args.drones
            params = params.replace(**changes)
        except ValueError as err:
            raise UsageError(str(err))
        if params.num_drones > 1 or getattr(policy, "team", False):
            from jaxclass.cli.evaluate import team_assignment
            states = team_episode_states(policy, params, args.seed, team_assignment(policy))
        else:
            states = episode_states(policy, params, args.seed)
        frames = animate(states, params, args.out, args.fps, args.stride, args.dpi)
    except (UsageError, PolicySpecError, ArtifactError) as err:  # ArtifactError: a pose library or CNN weights file
        ap.error(str(err))
    except OSError as err:  # a full or read-only disk: one line, no temporary file left (jaxclass.files)
        return write_failed(ap.prog, err, args.out)
    print(f"wrote {args.out} ({frames} frames, {len(states) - 1} steps)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
