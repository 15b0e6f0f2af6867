"""Sequential extension of single-target methods (paper §VI-A), as a policy with memory.

The unclassified targets are ordered by distance to the drone; the drone works on the first until
it is classified (or leaves the episode), then on the nearest one left, and so on. Readings of the
other targets still fuse into their beliefs (that happens in the simulator, whatever the policy
looks at). Without the memory of which target is being worked on, a nearer target walking past
would steal the drone; `Sequential` keeps that index as its carry.

A policy with memory is an object with `stateful = True`,
    `init(obs, state, params) -> carry` and `__call__(key, obs, state, params, carry) -> (action, carry)`;
`jaxclass.evaluation.rollout.run_episodes`, `evaluate` and `render` accept it beside the plain
`policy(key, obs, state, params) -> action`.
"""

from __future__ import annotations

import dataclasses
from typing import Callable

import jax
import jax.numpy as jnp

from jaxclass.sim.params import EnvParams
from jaxclass.sim.state import EnvState, Observation


def nearest_todo(state: EnvState) -> tuple[jax.Array, jax.Array]:
    """Index of the nearest active unclassified target (true positions) and whether there is one."""
    todo = state.active & ~state.classified
    rel = state.target_pos - state.drone_pos
    dist2 = jnp.where(todo, jnp.sum(rel * rel, axis=-1), jnp.inf)
    return jnp.argmin(dist2).astype(jnp.int32), jnp.any(todo)


@dataclasses.dataclass(frozen=True, eq=False)
class Sequential:
    """Works on one target at a time. `act(key, obs, state, params, j) -> action` is the
    single-target method aimed at target j. Hashed by identity, so it can be a static jit argument
    (one compilation per instance)."""

    act: Callable
    name: str = "sequential"
    stateful = True

    def init(self, obs: Observation, state: EnvState, params: EnvParams) -> jax.Array:
        """No target chosen yet (-1): the first call picks the nearest."""
        return jnp.int32(-1)

    def choose(self, state: EnvState, carry: jax.Array) -> tuple[jax.Array, jax.Array]:
        """(target index, whether any is left): keep `carry` while it is unclassified, else the nearest."""
        todo = state.active & ~state.classified
        keep = (carry >= 0) & todo[jnp.maximum(carry, 0)]
        nearest, any_left = nearest_todo(state)
        return jnp.where(keep, carry, nearest), any_left

    def __call__(self, key, obs: Observation, state: EnvState, params: EnvParams, carry: jax.Array):
        j, any_left = self.choose(state, carry)
        action = jnp.where(any_left, self.act(key, obs, state, params, j), 0.0)
        return action, jnp.where(any_left, j, -1).astype(jnp.int32)


def as_stateful(policy) -> tuple[Callable, Callable]:
    """(init, step) of any policy; a plain one gets a dummy carry."""
    if getattr(policy, "stateful", False):
        return policy.init, policy
    return (lambda obs, state, params: jnp.int32(0)), (lambda k, o, s, p, c: (policy(k, o, s, p), c))


def mean_action(apply, params_net, features, mask) -> jax.Array:
    """A network's deterministic action: the mean of its Gaussian, clipped to [-1, 1]."""
    mean, _, _ = apply(params_net, features, mask)
    return jnp.clip(mean, -1.0, 1.0)


def network_on_target(apply, params_net) -> Callable:
    """`act` for `Sequential` from a single-target network: it sees only target j (mask), acts
    with the mean of its Gaussian."""

    def act(key, obs: Observation, state: EnvState, env_params: EnvParams, j):
        return mean_action(apply, params_net, obs.features, obs.mask & (jnp.arange(obs.mask.shape[0]) == j))

    return act
