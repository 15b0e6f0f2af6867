"""Learning efficiency of a training config: env steps (and wall time) -> % of targets classified.

    python benchmarks/learning_efficiency.py --name vf005 --num-seeds 2 --phases 2000000:1:6 --vf-coef 0.05
    python benchmarks/learning_efficiency.py --table      # every variant measured so far: table + figure

Trains with `jaxclass.train.run` itself (the program `python -m jaxclass.train` runs; every
`PPOConfig` flag of the CLI is accepted here), with several seeds in one program (`--num-seeds`),
and at the given step counts evaluates every seed on fixed episodes: `--episodes` per target count
in `--eval-targets`, constant-velocity targets, first-order drone, % classified at 75 s, with the
mean action and with the stochastic policy. The evaluation episodes come from `--eval-seed`
(default 777), decided before any variant was run and different from `jaxclass.cli.evaluate`'s
default seed 0, so choosing a recipe here does not tune it to the final evaluation's episodes.
Wall time counts training only (evaluation time is subtracted). Writes
benchmarks/results/learning_efficiency/<name>.json (machine named); `--table` prints the markdown
table of all of them and draws learning_efficiency.png beside them.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import jax
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from benchmarks.machine import describe, headline, write_result  # noqa: E402
from jaxclass import train  # noqa: E402
from jaxclass.cli import train as train_cli  # noqa: E402
from jaxclass.files import ArtifactError  # noqa: E402
from jaxclass.policies import load_policy  # noqa: E402
from jaxclass.evaluation.rollout import run_network_episodes  # noqa: E402
from jaxclass.sim import EnvParams  # noqa: E402

RESULTS = Path(__file__).parent / "results" / "learning_efficiency"
T_INDEX = 299  # step whose end is 75 s at dt = 0.25 s


def evaluate_params(network: str, stacked_params, targets: list[int], episodes: int, seed: int,
                    network_config=None, env: EnvParams | None = None) -> dict:
    """{"mean"|"stochastic": {n: [% classified at 75 s per seed]}} and misclassified %, on fixed
    episodes of `env` (default EnvParams()) with n targets."""
    seeds = jax.tree_util.tree_leaves(stacked_params)[0].shape[0]
    out = {"mean": {}, "stochastic": {}, "misclassified_pct": {}}
    modes = ("mean",) if network == "single_target" else ("mean", "stochastic")
    for n in targets:
        cell = (env or EnvParams()).replace(min_targets=n, max_targets=n, randomize_beliefs=False)
        key = jax.random.fold_in(jax.random.PRNGKey(seed), n)
        for mode in modes:
            pct, mis = [], []
            for i in range(seeds):
                p = jax.tree_util.tree_map(lambda x, i=i: x[i], stacked_params)
                s = run_network_episodes(key, network, p, cell, episodes, stochastic=(mode == "stochastic"),
                                         network_config=network_config)
                pct.append(100.0 * float(np.mean(np.asarray(s["classified_series"])[:, T_INDEX] / n)))
                mis.append(100.0 * float(np.sum(s["num_misclassified"]) / np.sum(s["num_targets"])))
            out[mode][str(n)] = pct
            if mode == "mean":
                out["misclassified_pct"][str(n)] = mis
    return out


def measure(config, name: str, eval_at: list[int], targets: list[int], episodes: int, eval_seed: int,
            out_dir: Path, command: str) -> dict:
    points, eval_s = [], [0.0]
    t0 = time.perf_counter()
    todo = sorted(eval_at)

    def on_chunk(ts, phase_i, total_steps):
        if not todo or total_steps < todo[0]:
            return
        while todo and total_steps >= todo[0]:
            todo.pop(0)
        t_eval = time.perf_counter()
        wall = t_eval - t0 - eval_s[0]
        res = evaluate_params(config.network.name, ts.params, targets, episodes, eval_seed, config.network.config,
                              config.env)
        eval_s[0] += time.perf_counter() - t_eval
        points.append({"env_steps": total_steps, "stage": "distill" if phase_i < 0 else f"phase {phase_i + 1}",
                       "train_wall_s": round(wall, 1), **res})
        means = {n: np.mean(v) for n, v in res["mean"].items()}
        print(f"  eval at {total_steps:,} steps ({wall:.0f} s): mean action " +
              ", ".join(f"{n}: {m:.1f}%" for n, m in means.items()), flush=True)

    train.run(config, out_dir, on_chunk=on_chunk)
    info = describe()
    result = {"name": name, "command": command, "config": config.to_dict(), "eval_targets": targets,
              "episodes": episodes, "eval_seed": eval_seed, "points": points,
              "train_wall_s": round(time.perf_counter() - t0 - eval_s[0], 1)}
    path = write_result(RESULTS, f"{name}-seed{config.run.seed}", info, result)
    print(f"{name}: {headline(info)}; wrote {path}")
    return json.loads(path.read_text())


def _spread(vals: list[float]) -> str:
    return f"{np.mean(vals):.1f} ± {np.std(vals):.1f}" if len(vals) > 1 else f"{vals[0]:.1f}"


def _seeds(config: dict) -> dict:
    """The dict holding `num_seeds` in a result's config: its `run` branch, or the config itself
    (the flat format of results written before the settings tree)."""
    return config["run"] if "run" in config else config


def by_variant(results: list[dict]) -> list[dict]:
    """Join the results of one variant run as separate processes (one file per --seed): their
    per-seed lists are concatenated at equal evaluation points."""
    joined = {}
    for r in results:
        if r["name"] not in joined:
            joined[r["name"]] = json.loads(json.dumps(r))
            continue
        j = joined[r["name"]]
        _seeds(j["config"])["num_seeds"] += _seeds(r["config"])["num_seeds"]
        j["train_wall_s"] = max(j["train_wall_s"], r["train_wall_s"])
        for pj, pr in zip(j["points"], r["points"]):
            if pj["env_steps"] != pr["env_steps"]:
                raise ValueError(f"{r['name']}: seeds evaluated at different steps")
            pj["train_wall_s"] = max(pj["train_wall_s"], pr["train_wall_s"])
            for mode in ("mean", "stochastic", "misclassified_pct"):
                for n, vals in pr[mode].items():
                    pj[mode][n] = pj[mode].get(n, []) + vals
    return list(joined.values())


def table(results: list[dict]) -> str:
    """Markdown: one row per variant and evaluation point; mean ± std across seeds."""
    targets = sorted({int(n) for r in results for n in r["eval_targets"]})
    head = ("| variant | seeds | env steps | train wall s | " + " | ".join(f"{n} tg mean" for n in targets) + " | " +
            " | ".join(f"{n} tg stoch." for n in targets) + " |")
    lines = [head, "|---" * (4 + 2 * len(targets)) + "|"]
    for r in results:
        for p in r["points"]:
            cells = [_spread(p["mean"][str(n)]) if str(n) in p["mean"] else "" for n in targets]
            cells += [_spread(p["stochastic"][str(n)]) if str(n) in p["stochastic"] else "" for n in targets]
            lines.append(f"| {r['name']} | {_seeds(r['config'])['num_seeds']} | {p['env_steps']:,} | {p['train_wall_s']:.0f} | "
                         + " | ".join(cells) + " |")
    return "\n".join(lines)


def plot(results: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    targets = sorted({int(n) for r in results for n in r["eval_targets"]})
    fig, axes = plt.subplots(1, len(targets), figsize=(4.5 * len(targets), 4), squeeze=False, constrained_layout=True)
    for ax, n in zip(axes[0], targets):
        for r in results:
            pts = [p for p in r["points"] if str(n) in p["mean"]]
            if not pts:
                continue
            x = [p["env_steps"] for p in pts]
            y = np.array([p["mean"][str(n)] for p in pts])
            line, = ax.plot(x, y.mean(1), marker="o", label=r["name"])
            ax.fill_between(x, y.min(1), y.max(1), color=line.get_color(), alpha=0.2)
        ax.set_title(f"{n} targets (mean action; band: seed range)")
        ax.set_xlabel("environment steps")
        ax.set_ylabel("% classified at 75 s")
        ax.set_ylim(0, 100)
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def evaluate_run(args, ap) -> int:
    run = args.evaluate_run
    try:
        trained = load_policy(run / train.POLICY)
    except ArtifactError as err:
        ap.error(f"--evaluate-run: {err}")
    config = train.TrainConfig.from_dict(json.loads((run / "config.json").read_text()))
    rows = [json.loads(line) for line in (run / "metrics.jsonl").read_text().splitlines()]
    wall = sum(config.ppo.steps_per_update * config.run.num_seeds / r["steps_per_s"] for r in rows)
    targets = [int(x) for x in args.eval_targets.split(",") if x]
    res = evaluate_params(trained.network, trained.params, targets, args.episodes, args.eval_seed,
                          trained.network_config, trained.env)
    info = describe()
    name = args.name or run.name
    result = {"name": name, "command": f"python -m jaxclass.train (run folder {run}), then --evaluate-run",
              "config": config.to_dict(), "eval_targets": targets, "episodes": args.episodes,
              "eval_seed": args.eval_seed, "train_wall_s": round(wall, 1),
              "points": [{"env_steps": rows[-1]["total_env_steps"], "stage": "end", "train_wall_s": round(wall, 1), **res}]}
    path = write_result(RESULTS, f"{name}-seed{config.run.seed}", info, result)
    print(table([json.loads(path.read_text())]))
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = train_cli.make_parser()
    ap.prog = "python benchmarks/learning_efficiency.py"
    ap.description = __doc__.split("\n\n")[0]
    ap.add_argument("--name", help="variant name (file name of its result)")
    ap.add_argument("--eval-at", default="", help="env steps at which to evaluate, comma-separated "
                                                  "(default: 4 evenly spaced points; the end always)")
    ap.add_argument("--eval-targets", default="5,10,20")
    ap.add_argument("--episodes", type=int, default=50)
    ap.add_argument("--eval-seed", type=int, default=777)
    ap.add_argument("--table", action="store_true", help="print the table of all results and draw the figure")
    ap.add_argument("--evaluate-run", type=Path, help="instead of training, evaluate the finished run folder's "
                                                      "policy.npz (one point, wall time from its metrics)")
    args = ap.parse_args(argv)
    if args.evaluate_run is not None:
        return evaluate_run(args, ap)
    if args.table:
        results = by_variant([json.loads(p.read_text()) for p in sorted(RESULTS.glob("*.json"))])
        if not results:
            ap.error(f"no results in {RESULTS}")
        print(table(results))
        plot(results, RESULTS / "learning_efficiency.png")
        print(f"\nfigure: {RESULTS / 'learning_efficiency.png'}")
        return 0
    if not args.name:
        ap.error("--name is required (or --table)")
    if args.episodes < 1:
        ap.error(f"--episodes must be >= 1, got {args.episodes}")
    config = train_cli.config_from_args(args, ap)
    total = sum(config.ppo.updates_in(p) * config.ppo.steps_per_update for p in
                ((train.distill_phase(config),) if config.distill.steps else ()) + config.ppo.phases)
    try:
        eval_at = [int(float(x)) for x in args.eval_at.split(",") if x] or [total * k // 4 for k in (1, 2, 3)]
        targets = [int(x) for x in args.eval_targets.split(",") if x]
    except ValueError as err:
        ap.error(f"--eval-at / --eval-targets: {err}")
    out_dir = args.out or Path("runs") / f"learning-efficiency-{args.name}"
    result = measure(config, args.name, eval_at + [total], targets, args.episodes, args.eval_seed, out_dir,
            "python benchmarks/learning_efficiency.py " + " ".join(sys.argv[1:] if argv is None else argv))
    print(table([result]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
