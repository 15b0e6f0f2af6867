"""One rollout, shared by the PPO trainer and the distiller (PureJaxRL's env-step scan).

`collect` flies `n` environments for `t_len` steps from `(env_state, obs)`: at each step the
network's `(mean, log_std, value)` of the observation, the stage's own choice of action (`act`:
PPO samples the Gaussian, DAgger mixes the teacher's label in), one `step_batch`, the value of the
final observation where an episode was truncated (to bootstrap it; computed only when one was),
and the sums over the episodes that ended (`EPISODE_KEYS`). Then GAE over the whole rollout
(`bootstrap_gae`). Everything a stage records beside the common fields comes from `act`.
"""

from __future__ import annotations

from typing import Callable, NamedTuple

import jax
import jax.numpy as jnp

from jaxclass.ppo.losses import gae
from jaxclass.ppo.sharding import psum, rollout_keys

EPISODE_KEYS = ("episode_return", "episode_length", "classified_fraction", "num_misclassified")


class Rollout(NamedTuple):
    env_state: object  # after the last step
    obs: object
    carry: object  # the stage's per-environment memory (the teacher's), after the last step
    key: jax.Array  # the state's next key
    traj: dict  # time-major (t_len, n, ...): features, mask, value, reward, term, trunc, final_value + act's
    advantages: jax.Array  # (t_len, n)
    targets: jax.Array  # (t_len, n) value targets, TD(lambda)
    episode: dict  # sums over the episodes that ended (all devices), "episodes" their count


def bootstrap_gae(traj: dict, last_value, config):
    """(advantages, value targets) of a rollout (time-major `reward`, `value`, `term`, `trunc`,
    `final_value`): the next value is the following step's, the value of the final observation
    where the episode was truncated, and `last_value` after the last step."""
    next_values = jnp.concatenate([traj["value"][1:], last_value[None]], axis=0)
    next_values = jnp.where(traj["trunc"], traj["final_value"], next_values)
    return gae(traj["reward"], traj["value"], next_values, traj["term"], traj["trunc"], config.gamma,
               config.gae_lambda)


def collect(params, env_state, obs, key, carry, *, v_apply: Callable, act: Callable, num_act_keys: int,
            step_batch: Callable, env_params, n: int, t_len: int, config, axis_name=None,
            reset_carry: Callable | None = None) -> Rollout:
    """One rollout (module docstring). `act(keys (num_act_keys, 2), obs, env_state, mean, log_std,
    carry) -> (action (n, 3), record dict, carry)`; `reset_carry(obs, env_state, done (n,), carry)
    -> carry` after each step (None: the carry is kept as it is)."""

    def body(c, _):
        env_state, obs, carry, key = c
        ks = jax.random.split(key, 2 + num_act_keys)
        key, k_act, k_env = ks[0], ks[1:-1], ks[-1]
        mean, log_std, value = v_apply(params, obs.features, obs.mask)
        action, record, carry = act(k_act, obs, env_state, mean, log_std, carry)
        obs2, env_state2, reward, term, trunc, info = step_batch(
            jax.random.split(k_env, n), env_state, jnp.clip(action, -1.0, 1.0), env_params)
        done = term | trunc
        if reset_carry is not None:
            carry = reset_carry(obs2, env_state2, done, carry)
        final = info["final_obs"]
        final_value = jax.lax.cond(jnp.any(trunc), lambda: v_apply(params, final.features, final.mask)[2],
                                   lambda: jnp.zeros_like(value))
        d = done.astype(jnp.float32)
        episode = {k: jnp.sum(d * info[k]) for k in EPISODE_KEYS if k in info}
        episode["episodes"] = jnp.sum(d)
        out = dict(features=obs.features, mask=obs.mask, value=value, reward=reward, term=term, trunc=trunc,
                   final_value=final_value, **record)
        return (env_state2, obs2, carry, key), (out, episode)

    key0, next_key = rollout_keys(key, axis_name)
    (env_state, obs, carry, key), (traj, episode) = jax.lax.scan(body, (env_state, obs, carry, key0), None,
                                                                 length=t_len)
    adv, target = bootstrap_gae(traj, v_apply(params, obs.features, obs.mask)[2], config)
    episode = psum(jax.tree_util.tree_map(jnp.sum, episode), axis_name)
    return Rollout(env_state, obs, carry, key if next_key is None else next_key, traj, adv, target, episode)


def flatten(x: jax.Array, n: int, t_len: int) -> jax.Array:
    """(t_len, n, ...) -> (n * t_len, ...): a rollout's steps as one batch."""
    return x.reshape((n * t_len,) + x.shape[2:])


def episode_means(episode: dict) -> dict:
    """Per-episode means of a rollout's episode sums (NaN when no episode ended during it) and the
    count of episodes."""
    out = {"episodes": episode["episodes"]}
    episodes = jnp.maximum(episode["episodes"], 1.0)
    for k in EPISODE_KEYS:
        if k in episode:
            out[k] = jnp.where(episode["episodes"] > 0, episode[k] / episodes, jnp.nan)
    return out
