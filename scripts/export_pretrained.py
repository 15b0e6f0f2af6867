"""Ship a trained run with the package: `python scripts/export_pretrained.py RUN_DIR NAME --note "..."`.

Writes jaxclass/pretrained/NAME.npz (parameters, leading axis = seed) and NAME.json (network,
PPOConfig, steps, training wall time summed over its updates, machine, the last updates' metrics
and the free-text note: how it was trained, e.g. alongside which other runs).
"""

import argparse
import json
import os
import pickle
import platform
import sys
from pathlib import Path

import jax
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from benchmarks.machine import describe  # noqa: E402
from jaxclass import pretrained  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("name")
    ap.add_argument("--note", default="")
    ap.add_argument("--command", default="", help="the command that trained it")
    args = ap.parse_args(argv)
    policy_path = args.run / "policy.pkl"
    if not policy_path.exists():
        ap.error(f"{args.run}: no policy.pkl (the run has not finished)")
    saved = pickle.loads(policy_path.read_bytes())
    config = json.loads((args.run / "config.json").read_text())
    rows = [json.loads(line) for line in (args.run / "metrics.jsonl").read_text().splitlines()]
    steps_per_update = config["num_envs"] * config["rollout_steps"]
    wall = sum(steps_per_update * config["num_seeds"] / r["steps_per_s"] for r in rows)
    k = max(1, len(rows) // 10)
    last = {key: float(np.mean([r[key] for r in rows[-k:] if r.get(key) is not None]))
            for key in ("episode_return", "classified_fraction", "num_misclassified")
            if any(r.get(key) is not None for r in rows[-k:])}
    meta = {"obs_dim": saved["obs_dim"], "config": config, "env_steps": rows[-1]["total_env_steps"],
            "updates": len(rows), "train_wall_s": round(wall, 1), "machine": describe(),
            "platform": platform.platform(), "command": args.command, "note": args.note,
            "last_10pct_updates": last,
            # learning curve, one row per update: env steps, mean return and classified fraction of
            # the episodes that ended in it (None where none did)
            "curve": [[r["total_env_steps"], r.get("episode_return"), r.get("classified_fraction")] for r in rows]}
    pretrained.save(args.name, saved["network"], jax.tree_util.tree_map(np.asarray, saved["params"]), meta)
    size = os.path.getsize(pretrained.HERE / f"{args.name}.npz")
    print(f"wrote jaxclass/pretrained/{args.name}.npz ({size / 1024:.0f} KiB) and .json: {saved['network']}, "
          f"{meta['env_steps']:,} steps, {wall / 60:.1f} min")
    return 0


if __name__ == "__main__":
    sys.exit(main())
