"""Run whole episodes of a policy under `jit` + `vmap` and summarise them.

One episode per environment: after its end an environment is frozen (no auto-reset), so every
episode is counted once, with the statistics of its final step.
"""

from __future__ import annotations

import functools
from typing import Callable

import jax
import jax.numpy as jnp

from jaxclass import nets
from jaxclass.policies.sequential import Sequential, as_stateful, network_on_target
from jaxclass.sim import EnvParams, observe, reset, step_no_reset
from jaxclass.sim.state import EnvState
from jaxclass.sim.team import TeamState, drone_views, learner_observation, team_reset, team_step_no_reset

Policy = Callable  # (key, obs, state, params) -> action (3,), or a stateful one (jaxclass.policies.sequential)


@functools.partial(jax.jit, static_argnums=(1, 2, 3, 4))
def run_episodes(key: jax.Array, policy: Policy, params: EnvParams, num_episodes: int, series: bool = False) -> dict:
    """Final statistics (compiled once per policy, params and count) of `num_episodes` episodes,
    each an array of shape (num_episodes,).

    Keys: num_targets, num_classified, num_misclassified, episode_length (steps),
    episode_return, terminated, max_simultaneous (most unclassified targets observed in one step).
    With `series`, also per step (num_episodes, max_steps): `classified_series` (classified so far,
    held after the end), `observed_series` (unclassified targets observed that step, 0 after the
    end), `misclassified_series` (classified with a wrong label so far, held after the end; a
    classified label is final, so it never decreases) and `initial_target_pos` (num_episodes, M, 2)
    to check that methods share episodes.
    """

    init, act = as_stateful(policy)
    return _episodes(key, init, act, params, num_episodes, series)


@functools.partial(jax.jit, static_argnames=("network", "params", "num_episodes", "stochastic", "network_config"))
def run_network_episodes(key: jax.Array, network: str, net_params, params: EnvParams, num_episodes: int,
                         stochastic: bool = False, network_config=None) -> dict:
    """`run_episodes(..., series=True)` of network `network` (its `network_config`, None: the default) with parameters
    `net_params` as a traced argument, so evaluating many parameter values (a learning curve,
    several seeds) compiles once. Acts with the mean of the Gaussian, or a sample of it with
    `stochastic`; a single-target network is run sequentially (as `jaxclass.cli.evaluate` does)."""
    _, apply = nets.make(network, network_config)
    if network == "single_target":
        init, act = as_stateful(Sequential(network_on_target(apply, net_params)))
        if stochastic:
            raise ValueError("run_network_episodes: a single-target network is evaluated with its mean action only")
    else:
        def act(k, obs, state, p, carry):
            mean, log_std, _ = apply(net_params, obs.features, obs.mask)
            a = mean + jnp.exp(log_std) * jax.random.normal(k, mean.shape) if stochastic else mean
            return jnp.clip(a, -1.0, 1.0), carry

        init = lambda obs, state, p: jnp.int32(0)
    return _episodes(key, init, act, params, num_episodes, True)


def _stats0(state) -> dict:
    """An episode's statistics before its first step."""
    return {
        "num_targets": jnp.sum(state.active).astype(jnp.int32),
        "num_classified": jnp.int32(0),
        "num_misclassified": jnp.int32(0),
        "episode_length": jnp.int32(0),
        "episode_return": jnp.float32(0.0),
        "terminated": jnp.bool_(False),
        "max_simultaneous": jnp.int32(0),
    }


def _record(done, state, nxt, stats, term, info, series: bool):
    """(state, stats, per-step series) after one step: frozen where the episode had already ended
    (`done`), so each episode counts once with its final step's statistics."""
    keep = lambda old, new: jax.tree_util.tree_map(lambda a, b: jnp.where(done, a, b), old, new)
    new_stats = {
        "num_targets": info["num_targets"],
        "num_classified": info["num_classified"],
        "num_misclassified": info["num_misclassified"],
        "episode_length": info["episode_length"],
        "episode_return": info["episode_return"],
        "terminated": term,
        "max_simultaneous": jnp.maximum(stats["max_simultaneous"], info["num_observed_unclassified"]),
    }
    state, stats = keep(state, nxt), keep(stats, new_stats)
    step_out = None
    if series:
        step_out = (stats["num_classified"], jnp.where(done, 0, info["num_observed_unclassified"]),
                    stats["num_misclassified"])
    return state, stats, step_out


def _episodes(key, init, act, params: EnvParams, num_episodes: int, series: bool) -> dict:
    def one(k):
        k_reset, k_run = jax.random.split(k)
        obs, state = reset(k_reset, params)

        def body(carry, k_step):
            state, obs, done, stats, memory = carry
            k_act, k_noise = jax.random.split(k_step)
            action, memory = act(k_act, obs, state, params, memory)
            nxt_obs, nxt, r, term, trunc, info = step_no_reset(k_noise, state, action, params)
            state, stats, step_out = _record(done, state, nxt, stats, term, info, series)
            # after the end the state is frozen and the policy's actions no longer count
            return (state, nxt_obs, done | term | trunc, stats, memory), step_out

        stats0 = _stats0(state)
        carry = (state, obs, jnp.bool_(False), stats0, init(obs, state, params))
        (_, _, _, stats, _), per_step = jax.lax.scan(body, carry, jax.random.split(k_run, params.max_steps))
        if series:
            stats = dict(stats, classified_series=per_step[0], observed_series=per_step[1],
                         misclassified_series=per_step[2], initial_target_pos=state.target_pos)
        return stats

    return jax.vmap(one)(jax.random.split(key, num_episodes))


ASSIGNMENTS = ("none", "nearest")


def assigned_views(state: TeamState, assign: str) -> EnvState:
    """Every drone's single-drone view (`jaxclass.sim.team.drone_views`, K first). With "nearest",
    drone k sees only the targets nearer to it than to any other drone (ties to the lower index),
    so K copies of a one-drone method split the targets; with "none", every target."""
    views = drone_views(state)
    if assign == "nearest":
        d = jnp.sum(jnp.square(state.target_pos[None] - state.drone_pos[:, None]), -1)  # (K, M)
        mine = jnp.argmin(d, axis=0)[None] == jnp.arange(d.shape[0])[:, None]
        views = views.replace(active=views.active & mine)
    return views


def team_actor(policy: Policy, params: EnvParams, assign: str = "none"):
    """(init(state) -> memory, act(key, state, memory) -> (actions (K, 3), memory)) of a team: a
    team policy (`team = True`) on the learner's observation, or one copy of a one-drone policy
    (plain or with memory) per drone on its `assigned_views`."""
    if assign not in ASSIGNMENTS:
        raise ValueError(f"assign must be one of {ASSIGNMENTS}, got {assign!r}")
    k_drones = params.num_drones
    if getattr(policy, "team", False):
        return (lambda state: jnp.int32(0)), \
            (lambda k, state, memory: (policy(k, learner_observation(state, params), state, params), memory))
    init, act = as_stateful(policy)

    def views_obs(state):
        views = assigned_views(state, assign)
        return views, jax.vmap(observe, in_axes=(0, None))(views, params)

    def team_init(state):
        views, obs = views_obs(state)
        return jax.vmap(init, in_axes=(0, 0, None))(obs, views, params)

    def team_act(k, state, memory):
        views, obs = views_obs(state)
        return jax.vmap(act, in_axes=(0, 0, 0, None, 0))(jax.random.split(k, k_drones), obs, views, params, memory)

    return team_init, team_act


@functools.partial(jax.jit, static_argnums=(1, 2, 3, 4, 5))
def run_team_episodes(key: jax.Array, policy: Policy, params: EnvParams, num_episodes: int, series: bool = False,
                      assign: str = "none") -> dict:
    """`run_episodes` for a team of `params.num_drones` drones, each flown by its own copy of the
    single-drone `policy` on its `assigned_views` (its own pose, the shared team belief; `assign`
    in ASSIGNMENTS). The statistics are the team's, with the same keys as `run_episodes`."""
    if assign not in ASSIGNMENTS:
        raise ValueError(f"run_team_episodes: assign must be one of {ASSIGNMENTS}, got {assign!r}")
    init, team_act = team_actor(policy, params, assign)

    def one(k):
        k_reset, k_run = jax.random.split(k)
        _, state = team_reset(k_reset, params)
        memory = init(state)

        def body(carry, k_step):
            state, done, stats, memory = carry
            k_act, k_noise = jax.random.split(k_step)
            actions, memory = team_act(k_act, state, memory)
            _, nxt, r, term, trunc, info = team_step_no_reset(k_noise, state, actions, params)
            state, stats, step_out = _record(done, state, nxt, stats, term, info, series)
            return (state, done | term | trunc, stats, memory), step_out

        stats0 = _stats0(state)
        (_, _, stats, _), per_step = jax.lax.scan(body, (state, jnp.bool_(False), stats0, memory),
                                                  jax.random.split(k_run, params.max_steps))
        if series:
            stats = dict(stats, classified_series=per_step[0], observed_series=per_step[1],
                         misclassified_series=per_step[2], initial_target_pos=state.target_pos)
        return stats

    return jax.vmap(one)(jax.random.split(key, num_episodes))
