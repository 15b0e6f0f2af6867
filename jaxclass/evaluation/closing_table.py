"""The closing table of a training run (issue 27): how this run's policy compares with the
handcrafted rule and the shipped `attention` policy, on evaluation episodes fixed in advance.

% of targets classified at 75 s at 3, 5 and 10 targets, `EPISODES` episodes per count, keyed by
(`SEED`, target count) so that every run meets the same episodes whatever else it sets; in the
run's own environment (dynamics, observation model), trained policies acting with the mean of
their Gaussian, averaged over training seeds. `python -m jaxclass.train` prints it at the end of
a run and writes it to the run folder as `summary.json`:
`{"this_run" | "handcrafted" | "attention": {"3": pct, "5": pct, "10": pct}}`.
"""

from __future__ import annotations

import json
from pathlib import Path

import jax
import numpy as np

from jaxclass import files
from jaxclass.policies.handcrafted import handcrafted
from jaxclass.policies.networks import TrainedPolicy, load_shipped
from jaxclass.evaluation.rollout import run_episodes, run_network_episodes
from jaxclass.sim import EnvParams

COUNTS = (3, 5, 10)
EPISODES = 16
SEED = 7300  # decided before any run was looked at; not a seed of the docs' tables
TIME_S = 75.0
SUMMARY_FILE = "summary.json"
SHIPPED = "attention"


def _pct(out: dict, t_index: int) -> float:
    s = {k: np.asarray(v) for k, v in out.items()}
    return 100.0 * float(np.mean(s["classified_series"][:, t_index] / s["num_targets"]))


def _network_pct(trained: TrainedPolicy, key, params: EnvParams, episodes: int, t_index: int) -> float:
    seeds = jax.tree_util.tree_leaves(trained.params)[0].shape[0]
    return float(np.mean([_pct(run_network_episodes(key, trained.network, jax.tree_util.tree_map(lambda x: x[i], trained.params),
                                                    params, episodes, network_config=trained.network_config), t_index)
                          for i in range(seeds)]))


def closing_table(trained: TrainedPolicy, env: EnvParams, episodes: int = EPISODES, counts=None,
                  seed: int = SEED) -> dict:
    """{"this_run" | "handcrafted" | "attention": {str(count): % classified at 75 s}} (module
    docstring); `counts` default `COUNTS`."""
    shipped = load_shipped(SHIPPED)
    table = {"this_run": {}, "handcrafted": {}, "attention": {}}
    for n in COUNTS if counts is None else counts:
        params = env.replace(min_targets=n, max_targets=n, randomize_beliefs=False)
        t_index = min(params.max_steps, int(round(TIME_S / params.dt))) - 1
        key = jax.random.fold_in(jax.random.PRNGKey(seed), n)
        table["this_run"][str(n)] = _network_pct(trained, key, params, episodes, t_index)
        table["handcrafted"][str(n)] = _pct(run_episodes(key, handcrafted, params, episodes, series=True), t_index)
        table["attention"][str(n)] = _network_pct(shipped, key, params, episodes, t_index)
    return table


def format_table(table: dict, env: EnvParams, episodes: int = EPISODES, seed: int = SEED) -> str:
    counts = list(next(iter(table.values())))
    head = f"{'% classified at 75 s':<22}" + "".join(f"{n + ' targets':>12}" for n in counts)
    rows = [f"{name:<22}" + "".join(f"{v:>12.1f}" for v in vals.values()) for name, vals in
            (("this run", table["this_run"]), ("handcrafted", table["handcrafted"]),
             ("attention (shipped)", table["attention"]))]
    return "\n".join([f"closing table: {episodes} fixed episodes per count (seed {seed}), {env.dynamics}, "
                      f"{env.observation_model} observation model; mean over training seeds", head, *rows])


def write_summary(table: dict, out: Path) -> None:
    files.write_text(Path(out) / SUMMARY_FILE, json.dumps(table, indent=2))
