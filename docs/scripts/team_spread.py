"""What a team does: the distance between two drones over an episode, and one episode's tracks,
for a team policy and for two independent copies of the shipped attention policy
(docs/team.md, "What the team learns").

    python docs/scripts/team_spread.py RUN_DIR [RUN_DIR ...] [--targets 20] [--episodes 16] [--seed 7300]

Prints, per method, the mean distance between the drones over all steps of all episodes (m),
its share of steps closer than 10 m, and % classified at 75 s; draws both drones' tracks of
the first episode of each method into docs/figures/team_tracks.png.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

from jaxclass.policies.by_name import resolve_policies
from jaxclass.cli.render import team_episode_states
from jaxclass.sim import EnvParams
from jaxclass.viz.top_down import DRONE_COLOURS


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--targets", type=int, default=20)
    ap.add_argument("--episodes", type=int, default=16)
    ap.add_argument("--seed", type=int, default=7300)
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "figures" / "team_tracks.png")
    args = ap.parse_args(argv)
    params = EnvParams(num_drones=2, min_targets=args.targets, max_targets=args.targets)
    methods = [("attention (independent)", resolve_policies("attention")[0].policies[0])]
    methods += [(f"team {Path(r).name}", resolve_policies(r)[0].policies[0]) for r in args.runs]
    t_index = int(round(75.0 / params.dt))
    tracks = {}
    print(f"{'method':<28} {'mean drone distance m':>22} {'< 10 m %':>9} {'classified @75 s %':>19}")
    for name, pol in methods:
        dists, frac = [], []
        for e in range(args.episodes):
            states = team_episode_states(pol, params, args.seed + e)
            pos = np.stack([s.drone_pos for s in states])  # (T, 2, 2)
            dists.append(np.linalg.norm(pos[:, 0] - pos[:, 1], axis=-1))
            s75 = states[min(t_index, len(states) - 1)]
            frac.append(np.sum(s75.classified & s75.active) / np.sum(s75.active))
            if e == 0:
                tracks[name] = pos
        d = np.concatenate(dists)
        print(f"{name:<28} {d.mean():>22.1f} {100 * np.mean(d < 10):>9.1f} {100 * np.mean(frac):>19.1f}")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(tracks), figsize=(4.5 * len(tracks), 4.5), squeeze=False, constrained_layout=True)
    for ax, (name, pos) in zip(axes[0], tracks.items()):
        for k in range(2):
            ax.plot(pos[:, k, 0], pos[:, k, 1], color=DRONE_COLOURS[k], lw=1.5, label=f"drone {k}")
            ax.plot(*pos[0, k], marker="o", color=DRONE_COLOURS[k])
        ax.set_xlim(0, params.arena_size)
        ax.set_ylim(0, params.arena_size)
        ax.set_aspect("equal")
        ax.set_title(f"{name}\n{args.targets} targets, episode seed {args.seed}", fontsize=9)
    axes[0][0].legend(fontsize=8)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=90)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
