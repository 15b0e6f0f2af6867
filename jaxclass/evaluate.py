"""Evaluate policies on identical episodes: `python -m jaxclass.evaluate [flags]` (paper §VI-C/D).

    python -m jaxclass.evaluate --policy random,handcrafted,runs/my-run --targets 1,5,10 \\
        --episodes 50 --dynamics constant_velocity,social_forces --drone first_order --out eval/

For every cell (dynamics x target count) all methods fly the same episodes (the same keys).
A trained policy is a shipped one (`jaxclass.pretrained`: attention, deepsets, lstm,
single_target; `single_target_nearest` is the single-target network on the nearest unclassified
target it sees, without the sequential memory: the distillation teacher) or a run folder of
`python -m jaxclass.train` (its policy.npz); it acts with
the mean of its Gaussian, and each training seed is evaluated on its own (mean and standard
deviation across seeds; standard error across episodes). Metrics: % of targets classified at
`--time-s` (75 s), % classified with the *right* label at that time (`pct_correct_at_t`: what
counts wherever the detector can be wrong, as with `--observation-model cnn`) and with a wrong
one (`pct_misclassified_at_t`), % misclassified at the end, targets classified (and classified
right) over time, unclassified targets observed simultaneously over time. Writes results.json,
results.md and figures.

The environment is the one the (first) trained policy was trained on, as its policy file records
it (arena, classes, dynamics, drone model, pose library, ...), with the grid's target counts;
with only rules or older files, the defaults and the paper's two dynamics. `--env FIELD=VALUE`
changes any field (`--env pose_library=` for the synthetic model), `--dynamics` and `--drone`
those two.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import jax
import numpy as np

from jaxclass import settings
from jaxclass.command_line import UsageError, add_episode_arguments, check_drones, drone_model
from jaxclass.files import ArtifactError
from jaxclass.policies.by_name import PolicySpecError, command_line_env, resolve_policies
from jaxclass.policies.sequential import Sequential
from jaxclass.rollout import run_episodes, run_team_episodes
from jaxclass.sim import EnvParams

PAPER_DYNAMICS = "constant_velocity,social_forces"  # paper §VI-C/D: the training dynamics and an unseen one

DEFAULT_TARGETS = "1,5,10,15,20,25,30,35,40"


def _stderr(x: np.ndarray) -> float:
    return float(np.std(x, ddof=1) / np.sqrt(len(x))) if len(x) > 1 else 0.0


def cell_metrics(classified_series, num_targets, num_misclassified, observed_series, t_index: int,
                 misclassified_series) -> dict:
    """Metrics of one method in one cell from per-episode arrays (NumPy; see module docstring).
    Series are (episodes, steps); a right label is a classified target whose label is its class,
    so right = classified - misclassified at every step (labels are final once classified)."""
    frac_t = classified_series[:, t_index] / num_targets
    wrong_t = misclassified_series[:, t_index] / num_targets
    right_t = frac_t - wrong_t
    return {
        "pct_classified_at_t": 100.0 * float(np.mean(frac_t)),
        "pct_classified_at_t_stderr": 100.0 * _stderr(frac_t),
        "pct_correct_at_t": 100.0 * float(np.mean(right_t)),
        "pct_correct_at_t_stderr": 100.0 * _stderr(right_t),
        "pct_misclassified_at_t": 100.0 * float(np.sum(misclassified_series[:, t_index]) / np.sum(num_targets)),
        "pct_misclassified": 100.0 * float(np.sum(num_misclassified) / np.sum(num_targets)),
        "classified_over_time": np.mean(classified_series, axis=0).tolist(),
        "correct_over_time": np.mean(classified_series - misclassified_series, axis=0).tolist(),
        "observed_over_time": np.mean(observed_series, axis=0).tolist(),
    }


def _ints(text: str) -> list[int]:
    try:
        vals = [int(v) for v in text.split(",") if v]
    except ValueError:
        raise UsageError(f"--targets must be comma-separated integers, got {text!r}")
    if not vals or min(vals) < 1:
        raise UsageError(f"--targets must be integers >= 1, got {text!r}")
    return vals


def team_assignment(policy, assign: str = "auto") -> str:
    """How a team's copies of a one-drone policy share the targets (`jaxclass.rollout.assigned_views`):
    "auto" gives sequential methods (handcrafted, single-target networks: one target at a time)
    the nearest-drone split, and set policies (attention, ...) every target."""
    if getattr(policy, "team", False):
        return "none"  # one team policy sees every target and its teammates
    if assign != "auto":
        return assign
    return "nearest" if isinstance(policy, Sequential) else "none"


def evaluate(policies: dict, targets: list[int], dynamics: list[str], drone: str, episodes: int, seed: int,
             time_s: float, log=print, env: EnvParams | None = None, assign: str = "auto") -> dict:
    """Every policy on the same episodes of every (dynamics, target count) cell of `env` (default
    EnvParams()), with `drone`'s model. With `env.num_drones` K > 1 each method flies K drones, one
    copy of its policy per drone on the shared team belief (`team_assignment`)."""
    env = EnvParams() if env is None else env
    results = {"targets": targets, "dynamics": dynamics, "drone": drone, "episodes": episodes, "seed": seed,
               "time_s": time_s, "methods": {}}
    changed = {k: v for k, v in env.changed_fields().items()
               if k not in ("min_targets", "max_targets", "randomize_beliefs", "dynamics", "drone_model")}
    if changed:
        results["env"] = settings.to_dict(env.replace(min_targets=1, max_targets=1))
    cells = [(d, n) for d in dynamics for n in targets]
    t0 = time.perf_counter()
    for ci, (dyn, n) in enumerate(cells):
        try:
            params = env.replace(min_targets=n, max_targets=n, dynamics=dyn, drone_model=drone, randomize_beliefs=False)
        except ValueError as err:
            raise UsageError(str(err))
        t_index = min(params.max_steps, int(round(time_s / params.dt))) - 1
        key = jax.random.fold_in(jax.random.PRNGKey(seed), ci)
        for name, seeds in policies.items():
            per_seed = []
            for pol in seeds:
                if params.num_drones > 1 or getattr(pol, "team", False):
                    out = run_team_episodes(key, pol, params, episodes, True, team_assignment(pol, assign))
                else:
                    out = run_episodes(key, pol, params, episodes, True)
                s = {k: np.asarray(v) for k, v in out.items()}
                per_seed.append(cell_metrics(s["classified_series"], s["num_targets"], s["num_misclassified"],
                                             s["observed_series"], t_index, s["misclassified_series"]))
            pct = [m["pct_classified_at_t"] for m in per_seed]
            right = [m["pct_correct_at_t"] for m in per_seed]
            mean_of = lambda k: float(np.mean([m[k] for m in per_seed]))
            agg = dict(per_seed[0], pct_classified_at_t=float(np.mean(pct)),
                       pct_classified_at_t_seed_std=float(np.std(pct)), seeds=len(per_seed),
                       pct_correct_at_t=float(np.mean(right)), pct_correct_at_t_seed_std=float(np.std(right)),
                       pct_misclassified_at_t=mean_of("pct_misclassified_at_t"),
                       pct_misclassified=mean_of("pct_misclassified"))
            if params.num_drones > 1:
                agg["drones"], agg["assign"] = params.num_drones, team_assignment(seeds[0], assign)
            results["methods"].setdefault(name, {}).setdefault(dyn, {})[str(n)] = agg
        done = ci + 1
        eta = (time.perf_counter() - t0) / done * (len(cells) - done)
        bar = "#" * int(30 * done / len(cells))
        log(f"[{bar:<30}] {done}/{len(cells)} cells ({dyn}, {n} targets)  ETA {eta:5.0f} s", flush=True)
    return results


GRID_KEYS = ("targets", "dynamics", "drone", "episodes", "seed", "time_s", "env")  # "env": absent = defaults


def merge_results(parts: list[dict]) -> dict:
    """One result from evaluations of different methods on the same grid (same episodes: equal
    targets, dynamics, drone, environment, episodes, seed and time)."""
    merged = {k: parts[0].get(k) for k in GRID_KEYS}
    if merged["env"] is None:
        merged.pop("env")
    merged["methods"] = {}
    for part in parts:
        for k in GRID_KEYS:
            if part.get(k) != parts[0].get(k):
                raise UsageError(f"--merge: results differ in {k} ({part[k]!r} vs {merged[k]!r}): not the same episodes")
        for name, cells in part["methods"].items():
            if name in merged["methods"]:
                raise UsageError(f"--merge: method {name!r} appears twice")
            merged["methods"][name] = cells
    return merged


def results_tables(results: dict) -> list[str]:
    """results.md's lines: per dynamics, % classified at t and % classified with the right label
    at t (± standard error across episodes), with % misclassified at t and at the end (mean over
    the cells)."""
    t, targets = results["time_s"], results["targets"]
    lines = [f"{results['episodes']} episodes per cell, {results['drone']} drone; ± standard error across episodes. "
             f"Right = classified with the true label; wrong = classified with another label (final).", ""]
    fmt = lambda c, k: f"{c[k]:.1f} ± {c[k + '_stderr']:.1f}" if k in c else "–"
    mean_over = lambda cells, k: (f"{np.mean([cells[str(n)][k] for n in targets]):.2f}"
                                  if all(k in cells[str(n)] for n in targets) else "–")
    for dyn in results["dynamics"]:
        for key, what in (("pct_classified_at_t", "classified"), ("pct_correct_at_t", "classified right")):
            lines += [f"### {dyn}: % of targets {what} at {t:g} s", "",
                      "| method | " + " | ".join(str(n) for n in targets) + f" | wrong at {t:g} s % | wrong at end % |",
                      "|---" * (len(targets) + 3) + "|"]
            for name, by_dyn in results["methods"].items():
                cells = by_dyn[dyn]
                row = [fmt(cells[str(n)], key) for n in targets]
                lines.append(f"| {name} | " + " | ".join(row) + f" | {mean_over(cells, 'pct_misclassified_at_t')} | "
                             f"{mean_over(cells, 'pct_misclassified')} |")
            lines.append("")
    return lines


def write_outputs(results: dict, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(json.dumps(results, indent=1))
    (out / "results.md").write_text("\n".join(results_tables(results)))
    for key, label in (("pct_classified_at_t", "classified"), ("pct_correct_at_t", "classified right")):
        if not all(key in c for by_dyn in results["methods"].values() for cells in by_dyn.values()
                   for c in cells.values()):
            continue  # a merged result from before the right-label metric
        fig, axes = plt.subplots(1, len(results["dynamics"]), figsize=(5.5 * len(results["dynamics"]), 4),
                                 squeeze=False, constrained_layout=True)
        for ax, dyn in zip(axes[0], results["dynamics"]):
            for name, by_dyn in results["methods"].items():
                y = [by_dyn[dyn][str(n)][key] for n in results["targets"]]
                e = [by_dyn[dyn][str(n)][key + "_stderr"] for n in results["targets"]]
                ax.errorbar(results["targets"], y, yerr=e, marker="o", capsize=3, label=name)
            ax.axvline(12, color="grey", ls=":", lw=1)  # the largest count seen in training (paper preset)
            ax.set_title(dyn)
            ax.set_xlabel("number of targets")
            ax.set_ylabel(f"% {label} at {results['time_s']:g} s")
            ax.set_ylim(0, 100)
            ax.grid(alpha=0.3)
        axes[0][0].legend()
        fig.savefig(out / f"{key.replace('_at_t', '')}_vs_targets.png", dpi=100)
        plt.close(fig)
    n30 = 30 if 30 in results["targets"] else max(results["targets"])
    for key, label, fname in (("observed_over_time", "unclassified targets observed simultaneously",
                               "simultaneous_observations"),
                              ("classified_over_time", "targets classified", "classification_speed"),
                              ("correct_over_time", "targets classified right", "right_label_speed")):
        if not all(key in by_dyn[dyn][str(n30)] for by_dyn in results["methods"].values() for dyn in results["dynamics"]):
            continue
        fig, axes = plt.subplots(1, len(results["dynamics"]), figsize=(5.5 * len(results["dynamics"]), 4),
                                 squeeze=False, constrained_layout=True)
        for ax, dyn in zip(axes[0], results["dynamics"]):
            for name, by_dyn in results["methods"].items():
                y = np.asarray(by_dyn[dyn][str(n30)][key])
                ax.plot(np.arange(1, len(y) + 1) * results.get("env", {}).get("dt", EnvParams().dt), y, label=name)
            ax.set_title(f"{dyn}, {n30} targets")
            ax.set_xlabel("time (s)")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        axes[0][0].legend()
        fig.savefig(out / f"{fname}_{n30}_targets.png", dpi=100)
        plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m jaxclass.evaluate", description=__doc__.split("\n\n")[0])
    ap.add_argument("--policy", default="random,handcrafted", help="built-in names or run folders, comma-separated")
    ap.add_argument("--targets", default=DEFAULT_TARGETS)
    ap.add_argument("--episodes", type=int, default=50)
    add_episode_arguments(ap, dynamics_help="comma-separated (default: the trained policy's dynamics; with none "
                                            f"recorded, {PAPER_DYNAMICS})",
                          env_help="set an EnvParams field of the evaluation environment, e.g. pose_library= "
                                   "(repeatable)",
                          drones_help="a team of K drones on one team belief, each flown by its own copy of the policy "
                                      "(default 1; jaxclass.sim.team, docs/team.md)")
    ap.add_argument("--assign", choices=("auto", "none", "nearest"), default="auto",
                    help="with --drones: how the copies share targets (auto: nearest-drone split for sequential "
                         "methods, every target for set policies)")
    ap.add_argument("--search", action="append", default=[], metavar="FIELD=VALUE",
                    help="a setting of --policy search (jaxclass.policies.search.Search), e.g. samples=32 (repeatable)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--time-s", type=float, default=75.0, help="time at which the classified share is read (s)")
    ap.add_argument("--out", type=Path, default=Path("eval"))
    ap.add_argument("--merge", help="instead of evaluating, merge the results.json of these output folders "
                                    "(comma-separated; same grid and seed) into --out")
    args = ap.parse_args(argv)
    if args.merge:
        try:
            parts = []
            for d in [Path(d) for d in args.merge.split(",") if d]:
                if not (d / "results.json").exists():
                    raise UsageError(f"--merge: {d} has no results.json")
                parts.append(json.loads((d / "results.json").read_text()))
            results = merge_results(parts)
        except UsageError as err:
            ap.error(str(err))
        write_outputs(results, args.out)
        print(f"merged {len(parts)} results into {args.out}/results.json, results.md and figures")
        return 0
    try:
        if args.episodes < 1:
            raise UsageError(f"--episodes must be >= 1, got {args.episodes}")
        if not 0 < args.time_s <= EnvParams().max_steps * EnvParams().dt:
            raise UsageError(f"--time-s must be in (0, {EnvParams().max_steps * EnvParams().dt:g}], got {args.time_s}")
        named = resolve_policies(args.policy, args.search)
        if not named:
            raise UsageError("--policy: give at least one policy")
        targets = _ints(args.targets)
        try:
            env, trained_env = command_line_env(named, args.env, args.observation_model, log=print)
        except ValueError as err:  # ArtifactError included: a pose library or CNN weights file
            raise UsageError(str(err))
        check_drones(args.drones)
        if args.drones is not None:
            env = env.replace(num_drones=args.drones)
        dynamics = [d for d in (args.dynamics or (env.dynamics if trained_env else PAPER_DYNAMICS)).split(",") if d]
        drone = drone_model(args.drone, env.drone_model)
        for p in named:
            if p.fixed_targets is not None and targets != [p.fixed_targets]:
                raise UsageError(f"--policy: {p.name} is a flat network that reads exactly {p.fixed_targets} target "
                                 f"slots; evaluate it with --targets {p.fixed_targets}")
        changed = {k: v for k, v in env.changed_fields().items() if k not in ("min_targets", "max_targets")}
        print(f"environment: {'defaults' if not changed else ', '.join(f'{k}={v!r}' for k, v in changed.items())}"
              f"{' (recorded by the trained policy)' if trained_env else ''}; dynamics {','.join(dynamics)}; {drone} drone")
        results = evaluate({p.name: p.policies for p in named}, targets, dynamics, drone, args.episodes, args.seed,
                           args.time_s, env=env, assign=args.assign)
    except (UsageError, PolicySpecError, ArtifactError) as err:  # ArtifactError: a pose library or CNN weights file
        ap.error(str(err))
    write_outputs(results, args.out)
    print(f"wrote {args.out}/results.json, results.md and figures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
