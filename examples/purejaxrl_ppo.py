"""A single-file PPO in the PureJaxRL style on the gymnax adapter: copy it and change it.

    pip install -e '.[gymnax]'
    python examples/purejaxrl_ppo.py [--targets 1] [--updates 200] [--seed 0]

The whole training run is one jitted function (`make_train(config)(key)`): environment steps,
GAE, epochs and minibatches are each one `lax.scan`, over `num_envs` environments vmapped.
The environment is `jaxclass.wrappers.GymnaxEnv` (observation "array", flattened by gymnax's
`FlattenObservationWrapper`, episode returns from its `LogWrapper`), so the same script runs any
gymnax environment. The network is a plain-JAX MLP actor-critic (a Gaussian policy with a learned
state-independent std); `jaxclass.nets` has the set networks the project trains with
(`python -m jaxclass.train`). Prints the mean return of the episodes that ended in each tenth of
the updates.
"""

from __future__ import annotations

import argparse
import sys
import time

import jax
import jax.numpy as jnp
import numpy as np
import optax
from gymnax.wrappers.purerl import FlattenObservationWrapper, LogWrapper

from jaxclass.sim import EnvParams
from jaxclass.wrappers.gymnax_env import GymnaxEnv

CONFIG = dict(num_envs=32, num_steps=64, num_updates=200, update_epochs=4, num_minibatches=4, lr=3e-4, gamma=0.99,
              gae_lambda=0.95, clip_eps=0.2, ent_coef=0.0, vf_coef=0.5, max_grad_norm=0.5, hidden=64)


def init_mlp(key, sizes):
    keys = jax.random.split(key, len(sizes) - 1)
    return [{"w": jax.random.normal(k, (a, b)) * jnp.sqrt(2.0 / a), "b": jnp.zeros(b)}
            for k, a, b in zip(keys, sizes[:-1], sizes[1:])]


def mlp(layers, x):
    for layer in layers[:-1]:
        x = jnp.tanh(x @ layer["w"] + layer["b"])
    return x @ layers[-1]["w"] + layers[-1]["b"]


def init_network(key, obs_dim, act_dim, hidden):
    ka, kc = jax.random.split(key)
    actor = init_mlp(ka, [obs_dim, hidden, hidden, act_dim])
    actor[-1]["w"] = actor[-1]["w"] * 0.01  # small initial actions
    return {"actor": actor, "critic": init_mlp(kc, [obs_dim, hidden, hidden, 1]), "log_std": jnp.full(act_dim, -0.5)}


def log_prob(mean, log_std, a):
    return jnp.sum(-0.5 * jnp.square((a - mean) / jnp.exp(log_std)) - log_std - 0.5 * jnp.log(2 * jnp.pi), -1)


def make_train(config, env_params: EnvParams):
    env = LogWrapper(FlattenObservationWrapper(GymnaxEnv(env_params, observation="array")))
    gp = env.default_params
    obs_dim = int(np.prod(env.observation_space(gp).shape))
    n_envs, n_steps = config["num_envs"], config["num_steps"]
    minibatch = n_envs * n_steps // config["num_minibatches"]
    tx = optax.chain(optax.clip_by_global_norm(config["max_grad_norm"]), optax.adam(config["lr"], eps=1e-5))

    def policy(params, obs):
        return mlp(params["actor"], obs), params["log_std"], mlp(params["critic"], obs)[..., 0]

    def train(key):
        key, k_net, k_env = jax.random.split(key, 3)
        params = init_network(k_net, obs_dim, 3, config["hidden"])
        opt_state = tx.init(params)
        obs, env_state = jax.vmap(env.reset, in_axes=(0, None))(jax.random.split(k_env, n_envs), gp)

        def update(runner, _):
            params, opt_state, env_state, obs, key = runner

            def env_step(carry, _):  # one step of every environment
                env_state, obs, key = carry
                key, k_act, k_step = jax.random.split(key, 3)
                mean, log_std, value = policy(params, obs)
                action = mean + jnp.exp(log_std) * jax.random.normal(k_act, mean.shape)
                next_obs, env_state, reward, term, trunc, info = jax.vmap(env.step, in_axes=(0, 0, 0, None))(
                    jax.random.split(k_step, n_envs), env_state, jnp.clip(action, -1.0, 1.0), gp)
                # bootstrap through a time limit from the last observation of the episode, not the reset's
                final_value = policy(params, info["final_observation"])[2]
                step = dict(obs=obs, action=action, logp=log_prob(mean, log_std, action), value=value, reward=reward,
                            term=term, done=term | trunc, final_value=final_value, ret=info["returned_episode_returns"],
                            ended=info["returned_episode"])
                return (env_state, next_obs, key), step

            (env_state, obs, key), traj = jax.lax.scan(env_step, (env_state, obs, key), None, n_steps)
            last_value = policy(params, obs)[2]

            def gae(carry, t):  # generalised advantage estimation, backwards in time
                adv, next_value = carry
                target = t["reward"] + config["gamma"] * jnp.where(t["term"], 0.0, jnp.where(
                    t["done"], t["final_value"], next_value))
                delta = target - t["value"]
                adv = delta + config["gamma"] * config["gae_lambda"] * jnp.where(t["done"], 0.0, adv)
                return (adv, t["value"]), adv

            _, advantages = jax.lax.scan(gae, (jnp.zeros(n_envs), last_value), traj, reverse=True)
            returns = advantages + traj["value"]

            def epoch(carry, _):
                params, opt_state, key = carry
                key, k_perm = jax.random.split(key)
                flat = jax.tree_util.tree_map(lambda x: x.reshape((n_envs * n_steps,) + x.shape[2:]),
                                              dict(traj, adv=advantages, returns=returns))
                perm = jax.random.permutation(k_perm, n_envs * n_steps)
                batches = jax.tree_util.tree_map(lambda x: x[perm].reshape((-1, minibatch) + x.shape[1:]), flat)

                def minibatch_step(carry, b):  # the PPO clipped loss on one minibatch
                    params, opt_state = carry

                    def loss_fn(params):
                        mean, log_std, value = policy(params, b["obs"])
                        ratio = jnp.exp(log_prob(mean, log_std, b["action"]) - b["logp"])
                        adv = (b["adv"] - b["adv"].mean()) / (b["adv"].std() + 1e-8)
                        pg = -jnp.minimum(ratio * adv, jnp.clip(ratio, 1 - config["clip_eps"],
                                                                1 + config["clip_eps"]) * adv).mean()
                        vf = 0.5 * jnp.square(value - b["returns"]).mean()
                        ent = jnp.sum(log_std + 0.5 * jnp.log(2 * jnp.pi * jnp.e))
                        return pg + config["vf_coef"] * vf - config["ent_coef"] * ent

                    grads = jax.grad(loss_fn)(params)
                    updates, opt_state = tx.update(grads, opt_state)
                    return (optax.apply_updates(params, updates), opt_state), None

                (params, opt_state), _ = jax.lax.scan(minibatch_step, (params, opt_state), batches)
                return (params, opt_state, key), None

            (params, opt_state, key), _ = jax.lax.scan(epoch, (params, opt_state, key), None, config["update_epochs"])
            ended = traj["ended"].sum()
            mean_return = jnp.where(ended > 0, (traj["ret"] * traj["ended"]).sum() / jnp.maximum(ended, 1), jnp.nan)
            return (params, opt_state, env_state, obs, key), {"mean_return": mean_return, "episodes": ended,
                                                              "reward_per_step": traj["reward"].mean()}

        runner = (params, opt_state, env_state, obs, key)
        runner, metrics = jax.lax.scan(update, runner, None, config["num_updates"])
        return runner[0], metrics

    return train


def returns_by_tenth(metrics) -> list[float]:
    """Mean return of the episodes that ended in each tenth of the updates (NaN where none did)."""
    r, n = np.asarray(metrics["mean_return"]), np.asarray(metrics["episodes"])
    parts = np.array_split(np.arange(len(r)), 10)
    return [float(np.nansum(r[p] * n[p]) / n[p].sum()) if n[p].sum() else float("nan") for p in parts]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", type=int, default=1)
    ap.add_argument("--updates", type=int, default=CONFIG["num_updates"])
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    config = dict(CONFIG, num_updates=args.updates)
    env_params = EnvParams(max_targets=args.targets, min_targets=args.targets)
    t = time.perf_counter()
    _, metrics = jax.jit(make_train(config, env_params))(jax.random.PRNGKey(args.seed))
    tenths = returns_by_tenth(metrics)
    print(f"PPO on GymnaxEnv ({args.targets} target(s)), {args.updates} updates x {config['num_envs']} envs x "
          f"{config['num_steps']} steps in {time.perf_counter() - t:.0f} s (compilation included)")
    print("mean return by tenth of training: " + " ".join(f"{x:.1f}" for x in tenths))
    per_step = [float(np.mean(p)) for p in np.array_split(np.asarray(metrics["reward_per_step"]), 10)]
    print("mean reward per step by tenth:    " + " ".join(f"{x:.3f}" for x in per_step))
    return 0


if __name__ == "__main__":
    sys.exit(main())
