"""Ship a trained run with the package: `python scripts/export_pretrained.py RUN_DIR [RUN_DIR ...] NAME --note "..."`.

Writes jaxclass/pretrained/NAME.npz (a policy file in the run folder's format: parameters, leading
axis = seed, network config and environment in its header) and NAME.json, its card (network,
TrainConfig, steps, training wall time summed over its updates, machine, the last updates' metrics
and the free-text note: how it was trained, e.g. alongside which other runs).
"""

import argparse
import gzip
import json
import os
import platform
import sys
from pathlib import Path

import jax
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from benchmarks.machine import describe  # noqa: E402
from jaxclass import files, nets, pretrained  # noqa: E402
from jaxclass.files import ArtifactError  # noqa: E402
from jaxclass.policies import load_policy, save_policy  # noqa: E402
from jaxclass.sim import EnvParams  # noqa: E402
from jaxclass.train.config import TrainConfig  # noqa: E402


def metrics_text(run: Path) -> str:
    """A run folder's metrics.jsonl, or metrics.jsonl.gz as committed run folders under docs/results keep it."""
    if (run / "metrics.jsonl").exists() or not (run / "metrics.jsonl.gz").exists():
        return (run / "metrics.jsonl").read_text()
    return gzip.decompress((run / "metrics.jsonl.gz").read_bytes()).decode()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path, nargs="+", help="run folder(s); several are one seed each (or more), "
                                                      "stacked in this order, and must share their config but the seed")
    ap.add_argument("name")
    ap.add_argument("--note", default="")
    ap.add_argument("--command", default="", help="the command that trained it")
    ap.add_argument("--pose-library", help="record this pose library path instead of the run's (e.g. the shipped copy "
                                           "jaxclass:perception/cnn_library.npz); its arrays must equal the run's")
    args = ap.parse_args(argv)
    saved, configs, curves = [], [], []
    for run in args.run:
        try:
            trained = load_policy(run / files.POLICY_FILE)
            network, params = trained.network, trained.params
        except ArtifactError as err:
            ap.error(f"{run}: {err} (has the run finished?)")
        saved.append({"network": network, "params": params, "obs_dim": files.read_meta(run / files.POLICY_FILE)["obs_dim"]})
        # the settings tree (a flat config.json of the earlier format read as one)
        configs.append(TrainConfig.from_dict(json.loads((run / "config.json").read_text())).to_dict())
        curves.append([json.loads(line) for line in metrics_text(run).splitlines()])
    # a run's seed, and which warm start it began from (init_from: a shipped policy or a run folder,
    # init_seed: which of its seeds), may differ
    warm = ("init_seed", "init_from")
    strip = lambda c: dict(c, run=None, network=dict(c["network"], config={
        f: x for f, x in c["network"]["config"].items() if f not in warm}))
    if any(strip(c) != strip(configs[0]) for c in configs) or len({s["network"] for s in saved}) != 1:
        ap.error("the runs differ in more than their seed: not one policy")
    config = dict(configs[0], run=dict(configs[0]["run"], num_seeds=sum(c["run"]["num_seeds"] for c in configs)))
    starts = [{f: c["network"]["config"].get(f) for f in warm} for c in configs]  # seed above: the first run's
    # a warm start from a run folder on this machine is not reproducible elsewhere: blanked (a network
    # without warm starts, e.g. lstm, has no init_from at all; and Path("") is ".", a folder)
    if any(s["init_from"] and Path(str(s["init_from"])).is_dir() for s in starts):
        config["network"] = dict(config["network"], config=dict(config["network"]["config"], init_from="", init_seed=0))
    if args.pose_library is not None:
        from jaxclass.sim.pose_library import load_library

        old = config["env"]["pose_library"]
        try:
            same = old and all(np.array_equal(a, b) for a, b in zip(load_library(old).values(),
                                                                    load_library(args.pose_library).values()))
        except ArtifactError as err:
            ap.error(f"--pose-library: {err}")
        if not same:
            ap.error(f"--pose-library {args.pose_library}: not the same library as the run's ({old!r})")
        config["env"] = dict(config["env"], pose_library=args.pose_library)
    steps_per_update = config["ppo"]["num_envs"] * config["ppo"]["rollout_steps"]
    # runs side by side (one per core) take the longest one's time
    walls = [sum(steps_per_update * c["run"]["num_seeds"] / r["steps_per_s"] for r in rows)
             for c, rows in zip(configs, curves)]
    rows = curves[0]
    k = max(1, len(rows) // 10)
    mean_over = lambda key, rs: [r[key] for r in rs[-k:] if r.get(key) is not None]
    last = {key: float(np.mean([v for rs in curves for v in mean_over(key, rs)]))
            for key in ("episode_return", "classified_fraction", "num_misclassified")
            if any(mean_over(key, rs) for rs in curves)}
    params = jax.tree_util.tree_map(lambda *xs: np.concatenate([np.asarray(x) for x in xs]), *[s["params"] for s in saved])
    meta = {"obs_dim": saved[0]["obs_dim"], "config": config, "env_steps": rows[-1]["total_env_steps"],
            "updates": len(rows), "run_seeds": [c["run"]["seed"] for c in configs],
            "run_init_seeds": [s["init_seed"] for s in starts], "run_init_from": [s["init_from"] for s in starts],
            "train_wall_s": round(max(walls), 1),
            "train_wall_s_per_run": [round(w, 1) for w in walls],
            "machine": describe(), "platform": platform.platform(), "command": args.command, "note": args.note,
            "last_10pct_updates": last}  # per-update histories stay in the run folder, not on the card (<= 20 KB)
    # the policy file's header: the network config and environment of the card's config (a run-folder
    # warm start blanked, the pose library as recorded above), as `load_shipped` rebuilds them
    network = saved[0]["network"]
    network_config = nets.config_from_dict(network, config["network"]["config"])
    env = EnvParams.from_dict(config["env"]).replace(randomize_beliefs=False)
    pretrained.save(args.name, lambda path: save_policy(path, network, saved[0]["obs_dim"], params, network_config, env),
                    dict(meta, network=network))
    size = os.path.getsize(pretrained.HERE / f"{args.name}.npz")
    print(f"wrote jaxclass/pretrained/{args.name}.npz ({size / 1024:.0f} KiB) and .json: {saved[0]['network']}, "
          f"{config['run']['num_seeds']} seed(s), {meta['env_steps']:,} steps, {max(walls) / 60:.1f} min")
    return 0


if __name__ == "__main__":
    sys.exit(main())
