"""Cost of the search around the policy (`jaxclass.policies.search.Search`) per decision, one run.

    python benchmarks/search_cost.py [--targets 20,40] [--episodes 8] [--settings "samples=16;samples=32"]

Times what `python -m jaxclass.evaluate --policy search` runs (`jaxclass.evaluation.rollout.run_episodes`
over a batch of episodes, compiled first and excluded) for the default settings and each
`;`-separated variation of them, beside the shipped attention policy itself in the same run:
ms per decision (one policy step of one episode, episodes batched as the evaluation batches them)
and the ratio to the policy. Prints a table, writes `benchmarks/results/search_cost-<backend>.json`.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import jax

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from benchmarks import machine  # noqa: E402
from jaxclass import settings  # noqa: E402
from jaxclass.policies.by_name import search_policies  # noqa: E402
from jaxclass.policies.networks import load_shipped  # noqa: E402
from jaxclass.evaluation.rollout import run_episodes  # noqa: E402


def _ms_per_decision(policy, params, episodes: int) -> float:
    key = jax.random.PRNGKey(0)
    jax.block_until_ready(run_episodes(key, policy, params, episodes))  # compile
    t = time.perf_counter()
    jax.block_until_ready(run_episodes(jax.random.PRNGKey(1), policy, params, episodes))
    return 1000.0 * (time.perf_counter() - t) / (episodes * params.max_steps)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", default="20,40")
    ap.add_argument("--episodes", type=int, default=8)
    ap.add_argument("--settings", default="samples=8;samples=32;horizon=12;horizon=40;replan=4",
                    help="';'-separated variations of the default settings, each FIELD=VALUE[,FIELD=VALUE]")
    args = ap.parse_args(argv)
    info = machine.describe()
    base = search_policies().policies[0]
    variants = [("default", base)]
    for text in [t for t in args.settings.split(";") if t]:
        s = base
        for assignment in text.split(","):
            s = settings.assign(s, assignment, "--settings")
        variants.append((text, s))
    prior = load_shipped("attention").policies()[0]
    rows = []
    lines = [f"search cost per decision (ms, {args.episodes} episodes batched, episodes of max_steps steps; "
             f"{machine.headline(info)})", f"{'targets':>7}  {'settings':<22} {'ms/decision':>12} {'x policy':>9}"]
    for n in [int(t) for t in args.targets.split(",")]:
        params = load_shipped("attention").env.replace(min_targets=n, max_targets=n)
        policy_ms = _ms_per_decision(prior, params, args.episodes)
        rows.append({"targets": n, "settings": "attention policy", "ms_per_decision": policy_ms})
        lines.append(f"{n:>7}  {'attention policy':<22} {policy_ms:>12.3f} {1.0:>9.0f}")
        for name, s in variants:
            ms = _ms_per_decision(s, params, args.episodes)
            fields = {f.name: getattr(s, f.name) for f in dataclasses.fields(s) if f.name not in ("apply", "net_params")}
            rows.append({"targets": n, "settings": name, "fields": fields, "ms_per_decision": ms,
                         "ratio_to_policy": ms / policy_ms})
            lines.append(f"{n:>7}  {name:<22} {ms:>12.3f} {ms / policy_ms:>9.0f}")
        print("\n".join(lines[-len(variants) - 1:]), flush=True)
    text = "\n".join(lines)
    path = machine.write_result(Path(__file__).resolve().parent / "results", "search_cost", info,
                                {"episodes": args.episodes, "rows": rows}, text)
    print(text)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
