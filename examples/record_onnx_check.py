"""Record simulator states and what JAX answers on them, for `examples/onnx_policy.py --check`.

    python examples/record_onnx_check.py --policy attention --out onnx_check.npz

Episodes of 1-40 targets under both dynamics, flown by the policy (its first training seed, as
`python -m jaxclass export` exports it, the action `evaluate` flies); every few steps the state
(what a drone would know: the drone's pose and the tracked targets in the world frame), the
simulator's observation and the policy's action are kept. Then `--crops` crops rendered by the
simulator's camera (digits of the held-out set, 1.5-15 m, facing -80..80 degrees, sensor noise)
with the shipped CNN's calibrated probabilities. The episodes are fixed by `--seed`.
"""

from __future__ import annotations

import argparse
import collections
import math
import sys
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass.perception.cnn import cnn_logits, load_cnn
from jaxclass.perception.crop import render_crops
from jaxclass.perception.digits import test_images
from jaxclass.policies.by_name import resolve_policies
from jaxclass.policies.networks import load_shipped
from jaxclass.sim import EnvParams, reset, step

_Obs = collections.namedtuple("_Obs", "features mask")
STATE = {"drone_pos": "drone_pos", "drone_vel": "drone_vel", "drone_yaw": "drone_yaw", "target_pos": "target_pos",
         "target_vel": "target_vel", "target_heading": "target_heading", "target_belief": "belief",
         "target_measurement": "measurement", "target_classified": "classified", "target_active": "active"}


def states(policy_name: str, episodes: int, steps: int, every: int, seed: int) -> dict:
    """Recorded states, observations and actions of `episodes` per dynamics, every `every` steps."""
    env = load_shipped(policy_name).env or EnvParams()
    (named,) = resolve_policies(policy_name)
    policy = named.policies[0]
    act = jax.vmap(lambda f, m: policy(None, _Obs(f, m), None, None))
    out = collections.defaultdict(list)
    for d, dynamics in enumerate(("constant_velocity", "social_forces")):
        params = env.replace(min_targets=1, max_targets=env.max_targets, dynamics=dynamics)
        keys = jax.random.split(jax.random.PRNGKey(seed + d), episodes)
        v_step = jax.jit(jax.vmap(step, in_axes=(0, 0, 0, None)), static_argnums=3)
        obs, state = jax.vmap(reset, in_axes=(0, None))(keys, params)
        for t in range(steps):
            action = act(obs.features, obs.mask)
            if t % every == every - 1:
                for name, field in STATE.items():
                    out[name].append(np.asarray(getattr(state, field)))
                out["features"].append(np.asarray(obs.features))
                out["mask"].append(np.asarray(obs.mask))
                out["action"].append(np.asarray(action))
            obs, state, *_ = v_step(jax.random.split(jax.random.fold_in(keys[0], t), episodes), state, action, params)
    return {k: np.concatenate(v) for k, v in out.items()}


def crops(n: int, seed: int) -> dict:
    """`n` crops (n, S, S) of held-out digits rendered by the simulator's camera, and the shipped CNN's
    calibrated probabilities (n, 11) on them."""
    weights, config = load_cnn()
    env = EnvParams(max_targets=1, observation_model="cnn", num_classes=10)
    k = jax.random.split(jax.random.PRNGKey(seed), 4)
    images = jnp.asarray(test_images())
    cls = jax.random.randint(k[0], (n,), 0, images.shape[0])
    img = images[cls, jax.random.randint(k[1], (n,), 0, images.shape[1])]
    dist = jax.random.uniform(k[2], (n,), minval=1.5, maxval=15.0)
    facing = jnp.radians(jax.random.uniform(k[3], (n,), minval=-80.0, maxval=80.0))
    noise = jax.random.normal(jax.random.fold_in(k[3], 1), (n, 1, config.crop_px, config.crop_px))
    pos = jnp.stack([dist, jnp.zeros(n)], -1)[:, None]
    rendered, _ = jax.vmap(render_crops, in_axes=(None, None, 0, 0, 0, None, 0, None))(
        jnp.zeros(2), jnp.asarray(0.0), pos, (math.pi + facing)[:, None], img[:, None], jnp.ones(1, bool), noise, env)
    rendered = rendered[:, 0]
    probs = jax.nn.softmax(cnn_logits(weights, rendered) / config.temperature, axis=-1)
    return {"crops": np.asarray(rendered), "probs": np.asarray(probs)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--policy", default="attention", help="a shipped policy (default attention)")
    ap.add_argument("--out", type=Path, required=True, help="the .npz to write")
    ap.add_argument("--episodes", type=int, default=64, help="episodes per dynamics (default 64)")
    ap.add_argument("--steps", type=int, default=64, help="steps per episode (default 64)")
    ap.add_argument("--every", type=int, default=8, help="keep every this many steps (default 8)")
    ap.add_argument("--crops", type=int, default=1000, help="detector crops (default 1000)")
    ap.add_argument("--seed", type=int, default=20261225)
    args = ap.parse_args(argv)
    record = states(args.policy, args.episodes, args.steps, args.every, args.seed)
    if args.crops:
        record.update(crops(args.crops, args.seed))
    np.savez_compressed(args.out, **record)
    print(f"wrote {args.out}: {len(record['features'])} states, {args.crops} crops")
    return 0


if __name__ == "__main__":
    sys.exit(main())
