"""Why targets are left unclassified at the end of an episode (issue 24): per target, whether a
reading was ever fused (the detector read it at least once) and how many distinct views were, for
the classified, the right, the wrong and the unclassified, from the final states of whole episodes.

    python docs/scripts/unclassified_why.py [--policy attention_cnn] [--targets 40] [--episodes 24]
        [--seed 4242] [--dynamics constant_velocity] [--time-s 75] [--env FIELD=VALUE ...]

Unclassified targets never read are a coverage question (where the drone flies in 75 s); those
read but under b_max are a fusion or detector one (readings too few, too weak or disagreeing).
"""

import argparse
import json

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass.policies.by_name import command_line_env, resolve_policies
from jaxclass.policies.sequential import as_stateful
from jaxclass.sim import reset, step_no_reset


def states_at(key, policy, params, episodes, steps):
    """The states after `steps` steps (frozen from an episode's end on) of `episodes` episodes."""
    init, act = as_stateful(policy)

    def one(k):
        k_reset, k_run = jax.random.split(k)
        obs, state = reset(k_reset, params)

        def body(carry, k_step):
            state, obs, done, memory = carry
            k_act, k_noise = jax.random.split(k_step)
            action, memory = act(k_act, obs, state, params, memory)
            nxt_obs, nxt, _, term, trunc, _ = step_no_reset(k_noise, state, action, params)
            state = jax.tree_util.tree_map(lambda a, b: jnp.where(done, a, b), state, nxt)
            return (state, nxt_obs, done | term | trunc, memory), None

        (state, *_), _ = jax.lax.scan(body, (state, obs, jnp.bool_(False), init(obs, state, params)),
                                      jax.random.split(k_run, steps))
        return state

    return jax.jit(jax.vmap(one))(jax.random.split(key, episodes))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default="attention_cnn")
    ap.add_argument("--targets", type=int, default=40)
    ap.add_argument("--episodes", type=int, default=24)
    ap.add_argument("--seed", type=int, default=4242)
    ap.add_argument("--dynamics", default="constant_velocity")
    ap.add_argument("--time-s", type=float, default=75.0)
    ap.add_argument("--env", action="append", default=[])
    args = ap.parse_args(argv)
    named = resolve_policies(args.policy)
    env, _ = command_line_env(named, args.env)
    params = env.replace(min_targets=args.targets, max_targets=args.targets, dynamics=args.dynamics,
                         randomize_beliefs=False)
    out = {}
    for i, policy in enumerate(named[0].policies):
        steps = min(params.max_steps, int(round(args.time_s / params.dt)))
        s = states_at(jax.random.fold_in(jax.random.PRNGKey(args.seed), i), policy, params, args.episodes, steps)
        active, classified, seen = (np.asarray(x) for x in (s.active, s.classified, s.view_seen))
        right = classified & (np.asarray(s.belief).argmax(-1) == np.asarray(s.target_class))
        views, top = np.asarray(s.views), np.asarray(s.belief).max(-1)
        n = active.sum()
        groups = {"right": right & active, "wrong": classified & ~right & active,
                  "unclassified, never read": ~classified & ~seen & active,
                  "unclassified, read": ~classified & seen & active}
        out[f"seed {i}"] = {g: {"pct_of_targets": 100.0 * m.sum() / n,
                                "mean_views": float(views[m].mean()) if m.any() else None,
                                "mean_top_belief": float(top[m].mean()) if m.any() else None}
                            for g, m in groups.items()}
    print(f"{args.policy}, {args.targets} targets, {args.dynamics}, {args.episodes} episodes, seed {args.seed}, "
          f"at {args.time_s:g} s; "
          f"environment {' '.join(args.env) or '(recorded)'}")
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
