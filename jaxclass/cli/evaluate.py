"""Evaluate policies on identical episodes: `python -m jaxclass.evaluate [flags]` (paper §VI-C/D).

    python -m jaxclass.evaluate --policy random,handcrafted,runs/my-run --targets 1,5,10 \\
        --episodes 50 --dynamics constant_velocity,social_forces --drone first_order --out eval/

For every cell (dynamics x target count) all methods fly the same episodes (the same keys).
A trained policy is a shipped one (`jaxclass.pretrained`: attention, deepsets, lstm,
single_target; `single_target_nearest` is the single-target network on the nearest unclassified
target it sees, without the sequential memory: the distillation teacher) or a run folder of
`python -m jaxclass.train` (its policy.npz); it acts with
the mean of its Gaussian, and each training seed is evaluated on its own on the same episodes:
a method's figures, curves over time included, are of each episode's mean over its seeds
(standard error across episodes of that mean; standard deviation across seeds beside it;
results written before 2026-12-17 kept the first seed's standard error and curves). Metrics: % of targets classified at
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

import json
import sys
import time
import zlib
from pathlib import Path

import jax
import numpy as np

from jaxclass import settings
from jaxclass.cli import host_heap
from jaxclass.cli.arguments import (ArgumentParser, UsageError, add_episode_arguments, check_drones, drone_model,
                                   write_failed)
from jaxclass.viz.eval_report import GRID_KEYS, MergeError, merge_results, results_tables, write_outputs  # noqa: F401 (public here)
from jaxclass.files import ArtifactError
from jaxclass.policies.by_name import PolicySpecError, command_line_env, resolve_policies
from jaxclass.policies.sequential import Sequential
from jaxclass.evaluation.rollout import run_episodes, run_team_episodes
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


CELL_KEYS = "content"  # results.json's record of how a cell's episodes are keyed (older files: by grid index)


def cell_key(seed: int, dynamics: str, num_targets: int) -> jax.Array:
    """The key of one cell's episodes, from its content (seed, dynamics, target count) and not its
    place in the grid, so `--targets 10` and `--targets 5,10` fly the same 10-target episodes. The
    dynamics' name enters by CRC-32 (stable across processes, unlike `hash`)."""
    name_id = zlib.crc32(dynamics.encode()) & 0x7FFFFFFF
    return jax.random.fold_in(jax.random.fold_in(jax.random.PRNGKey(seed), name_id), num_targets)


def team_assignment(policy, assign: str = "auto") -> str:
    """How a team's copies of a one-drone policy share the targets (`jaxclass.evaluation.rollout.assigned_views`):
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
               "time_s": time_s, "cell_keys": CELL_KEYS, "methods": {}}
    changed = {k: v for k, v in env.changed_fields().items()
               if k not in ("min_targets", "max_targets", "randomize_beliefs", "dynamics", "drone_model", "features")}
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
        key = cell_key(seed, dyn, n)
        for name, seeds in policies.items():
            runs = []  # one per training seed, on the same episodes
            for pol in seeds:
                if params.num_drones > 1 or getattr(pol, "team", False):
                    out = run_team_episodes(key, pol, params, episodes, True, team_assignment(pol, assign))
                else:
                    out = run_episodes(key, pol, params, episodes, True)
                runs.append({k: np.asarray(v) for k, v in out.items()})
            per_seed = [cell_metrics(s["classified_series"], s["num_targets"], s["num_misclassified"],
                                     s["observed_series"], t_index, s["misclassified_series"]) for s in runs]
            # the method's figures: each episode's mean over the seeds (the episodes are the same), so the
            # curves and standard errors are of the seeds' mean, as the % figures are
            seed_mean = lambda k: np.mean([s[k] for s in runs], axis=0)
            agg = cell_metrics(seed_mean("classified_series"), runs[0]["num_targets"], seed_mean("num_misclassified"),
                               seed_mean("observed_series"), t_index, seed_mean("misclassified_series"))
            agg.update(pct_classified_at_t_seed_std=float(np.std([m["pct_classified_at_t"] for m in per_seed])),
                       seeds=len(per_seed),
                       pct_correct_at_t_seed_std=float(np.std([m["pct_correct_at_t"] for m in per_seed])))
            if params.num_drones > 1:
                agg["drones"], agg["assign"] = params.num_drones, team_assignment(seeds[0], assign)
            results["methods"].setdefault(name, {}).setdefault(dyn, {})[str(n)] = agg
        done = ci + 1
        eta = (time.perf_counter() - t0) / done * (len(cells) - done)
        bar = "#" * int(30 * done / len(cells))
        log(f"[{bar:<30}] {done}/{len(cells)} cells ({dyn}, {n} targets)  ETA {eta:5.0f} s", flush=True)
    return results


def _parser() -> ArgumentParser:
    ap = ArgumentParser(prog="python -m jaxclass.evaluate", description=__doc__.split("\n\n")[0])
    ap.add_argument("--policy", default="attention,handcrafted",
                    help="built-in or shipped names (python -m jaxclass policies) or run folders, comma-separated "
                    "(default: the recommended one-drone policy against the paper's rule; a run folder is named by "
                    "its folder name, or as many path parts as tell it from the others: a symlink names a run)")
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
    ap.add_argument("--search-prior", metavar="NAME",
                    help="the shipped policy --policy search is built around (default attention; another is "
                         "reported as search_NAME), e.g. deepsets")
    ap.add_argument("--seed", type=int, default=0, help="episodes of a cell: keyed by (seed, dynamics, target count)")
    ap.add_argument("--time-s", type=float, default=75.0, help="time at which the classified share is read (s)")
    ap.add_argument("--out", type=Path, default=Path("eval"))
    ap.add_argument("--merge", help="instead of evaluating, merge the results.json of these output folders "
                                    "(comma-separated; same grid and seed) into --out")
    return ap


def _env_source(trained_env: bool, args) -> str:
    """Where the printed environment came from: the trained policy's record, the flags on top, or neither."""
    flags = " and ".join(f for f, v in (("--env", args.env), ("--observation-model", args.observation_model)) if v)
    if trained_env:
        return f" (the trained policy's, {flags} on top)" if flags else " (recorded by the trained policy)"
    return f" (the defaults, {flags} on top)" if flags else ""


def _merged(folders: str) -> tuple[dict, int]:
    """`--merge`: the results of these output folders as one (UsageError where they are not the same episodes)."""
    parts = []
    for d in [Path(d) for d in folders.split(",") if d]:
        if not (d / "results.json").exists():
            raise UsageError(f"--merge: {d} has no results.json")
        parts.append(json.loads((d / "results.json").read_text()))
    try:
        return merge_results(parts), len(parts)
    except MergeError as err:
        raise UsageError(str(err)) from None


def _evaluated(args) -> dict:
    """The evaluation the flags ask for (UsageError, PolicySpecError or ArtifactError on bad input)."""
    if args.episodes < 1:
        raise UsageError(f"--episodes must be >= 1, got {args.episodes}")
    if not 0 < args.time_s <= EnvParams().max_steps * EnvParams().dt:
        raise UsageError(f"--time-s must be in (0, {EnvParams().max_steps * EnvParams().dt:g}], got {args.time_s}")
    named = resolve_policies(args.policy, args.search, args.search_prior)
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
          f"{_env_source(trained_env, args)}; dynamics {','.join(dynamics)}; {drone} drone")
    return evaluate({p.name: p.policies for p in named}, targets, dynamics, drone, args.episodes, args.seed,
                    args.time_s, env=env, assign=args.assign)


def main(argv: list[str] | None = None) -> int:
    host_heap.keep_heap()  # before XLA allocates: freed buffers stay in the heap (jaxclass/cli/host_heap.py)
    ap = _parser()
    args = ap.parse_args(argv)
    try:
        if args.merge:
            results, count = _merged(args.merge)
        else:
            results = _evaluated(args)
    except (UsageError, PolicySpecError, ArtifactError) as err:  # ArtifactError: a pose library or CNN weights file
        ap.error(str(err))
    try:
        write_outputs(results, args.out)
    except OSError as err:  # a full or read-only disk: one line, no temporary file left (jaxclass.files)
        return write_failed(ap.prog, err, args.out)
    print(f"merged {count} results into {args.out}/results.json, results.md and figures" if args.merge
          else f"wrote {args.out}/results.json, results.md and figures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
