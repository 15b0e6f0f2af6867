"""Does flying the mean of several students' actions classify more than the students do (issue 28)?

The distilled students are trained on search labels that are about 95% noise (experiments/label_noise.py); two seeds of
one recipe are two students of the same teacher. If each seed's mean carries its own share of that noise, the mean
of the seeds' deterministic actions keeps their shared part and averages the rest, at no training cost (one network
pass per member and step). This probe flies

- `E2`: the mean of `attention`'s two seeds' actions (each clip(mean, -1, 1), as `NetworkPolicy` acts);
- `E4`: the same over `attention`'s two seeds and `--more`'s (default round 4 + stage, both seeds);

beside their members, every method on the same episodes of each cell (`jaxclass.cli.evaluate.evaluate`; a stacked
policy's figures are the mean over its seeds, so `E2 - attention` is paired).

    python experiments/ensemble_probe.py --episodes 120 --seed 6829 --targets 20,40 --out DIR

Writes DIR/results.json (evaluate's results, methods `attention`, `more`, `E2`, `E4`) and prints the % classified
at 75 s of each cell with the differences the pre-registered rule reads (docs/results/ensemble_probe/run.sh). A probe,
not a shipped policy: no artifact format for an ensemble exists.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import platform
from pathlib import Path

import jax
import jax.numpy as jnp

from jaxclass.cli.evaluate import evaluate
from jaxclass.policies.by_name import command_line_env, resolve_policies

MORE = "docs/results/round4/r4_140_s0,docs/results/round4/r4_140_s1"


@dataclasses.dataclass(frozen=True, eq=False)
class MeanOfActions:
    """A policy that flies the mean of its members' actions, `(key, obs, state, params) -> action`: every member
    is called on the same key and observation. Hashed by identity (a static jit argument, as `NetworkPolicy`)."""

    members: tuple

    def __call__(self, key, obs, state, env_params):
        return jnp.mean(jnp.stack([m(key, obs, state, env_params) for m in self.members]), axis=0)


def members(spec: str) -> tuple[list, list]:
    """The per-seed policies of every name in `spec` (comma-separated, as `--policy`), and the resolved names."""
    named = resolve_policies(spec)
    return [p for n in named for p in n.policies], named


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--base", default="attention", help="the policy whose seeds make E2")
    ap.add_argument("--more", default=MORE, help="comma-separated policies whose seeds join E2's in E4")
    ap.add_argument("--targets", default="20,40")
    ap.add_argument("--dynamics", default="constant_velocity,social_forces")
    ap.add_argument("--episodes", type=int, default=120)
    ap.add_argument("--seed", type=int, default=6829)
    ap.add_argument("--time-s", type=float, default=75.0)
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    if args.episodes < 1:
        raise SystemExit(f"--episodes must be >= 1, got {args.episodes}")
    base, named_base = members(args.base)
    more, named_more = members(args.more)
    if len(base) < 2:
        raise SystemExit(f"--base {args.base} has {len(base)} seed(s); an ensemble needs at least 2")
    env, _ = command_line_env(named_base + named_more, [], None, log=print)
    methods = {"attention": base, "more": more, "E2": [MeanOfActions(tuple(base))],
               "E4": [MeanOfActions(tuple(base + more))]}
    targets = [int(t) for t in args.targets.split(",")]
    dynamics = args.dynamics.split(",")
    print(f"ensemble probe: base {args.base} ({len(base)} seeds), more {args.more} ({len(more)}); "
          f"JAX {jax.__version__} on {platform.platform()}", flush=True)
    res = evaluate(methods, targets, dynamics, env.drone_model, args.episodes, args.seed, args.time_s, env=env)
    res["probe"] = {"base": args.base, "more": args.more}
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(json.dumps(res, indent=1))
    pct = lambda m, d, n: res["methods"][m][d][str(n)]["pct_classified_at_t"]
    se = lambda m, d, n: res["methods"][m][d][str(n)]["pct_classified_at_t_stderr"]
    for d in dynamics:
        print(d)
        for m in methods:
            print(f"  {m:16s}", " / ".join(f"{pct(m, d, n):.2f} +- {se(m, d, n):.2f}" for n in targets))
        print("  E2 - attention:", " / ".join(f"{pct('E2', d, n) - pct('attention', d, n):+.2f}"
                                                   for n in targets))
        members_mean = lambda n: (len(base) * pct("attention", d, n) + len(more) * pct("more", d, n)) \
            / (len(base) + len(more))
        print("  E4 - its members' mean:", " / ".join(f"{pct('E4', d, n) - members_mean(n):+.2f}" for n in targets))
    print(f"wrote {out / 'results.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
