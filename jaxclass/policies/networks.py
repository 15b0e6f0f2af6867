"""Trained networks as policies: one per training seed, a teacher by name for distillation, and
the data-only policy file of a run folder (`policy.npz`)."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass import files, nets, pretrained
from jaxclass.policies.handcrafted import handcrafted
from jaxclass.policies.sequential import Sequential, mean_action, network_on_target


def network_policies(network: str, stacked_params) -> list:
    """One policy per training seed (leading axis of every leaf), acting with the mean of its
    Gaussian. A single-target network is run with the sequential extension (paper §VI-A); the
    others see all targets."""
    _, apply = nets.make(network)
    seeds = jax.tree_util.tree_leaves(stacked_params)[0].shape[0]
    per_seed = [jax.tree_util.tree_map(lambda x, i=i: jnp.asarray(x[i]), stacked_params) for i in range(seeds)]
    if network == "single_target":
        return [Sequential(network_on_target(apply, p), "single_target") for p in per_seed]
    return [_network_policy(apply, p) for p in per_seed]


def _network_policy(apply, params):
    def policy(key, obs, state, env_params):
        return mean_action(apply, params, obs.features, obs.mask)

    return policy


def teacher_policy(name: str):
    """The policy a network is distilled from (`PPOConfig.teacher`): "handcrafted", or a shipped
    policy (`jaxclass.pretrained`; its first training seed) acting on the observation alone.

    A shipped single-target network teaches *without* the sequential extension's memory: it works
    on the nearest unclassified target it sees. DAgger labels the student's own states, and a
    teacher that remembers a target chosen earlier on the student's path gives labels the student
    cannot read from its observation (measured: distillation from the sequential teacher diverged,
    bc loss 0.15 -> 1.5 once the student flew; docs/training.md). Memoryless, it is also the better
    policy (99.2 / 87.4 / 52.0% classified at 5 / 10 / 20 targets against 97.6 / 81.4 / 48.5%)."""
    if name == "handcrafted":
        return handcrafted
    if name not in pretrained.available():
        raise ValueError(f"PPOConfig.teacher must be 'handcrafted' or a shipped policy "
                         f"({', '.join(pretrained.available())}), got {name!r}")
    network, params, _ = pretrained.load(name)
    _, apply = nets.make(network)
    return _network_policy(apply, jax.tree_util.tree_map(lambda x: jnp.asarray(x[0]), params))


def save_policy(path, network: str, obs_dim: int, stacked_params) -> None:
    """Write a run's final parameters (leading axis = training seed) as a data-only `.npz`."""
    files.save_tree(path, jax.tree_util.tree_map(np.asarray, stacked_params), {"network": network, "obs_dim": obs_dim})


def load_policy(path) -> tuple[str, dict]:
    """(network, parameters stacked over seeds) of a `save_policy` file, checked against the
    network's parameter tree; raises `jaxclass.files.ArtifactError` with one line otherwise."""
    meta = files.read_meta(path)
    meta = meta if isinstance(meta, dict) else {}
    network, obs_dim = meta.get("network"), meta.get("obs_dim")
    if network not in nets.NETWORKS or isinstance(obs_dim, bool) or not isinstance(obs_dim, int) or obs_dim < 1:
        raise files.ArtifactError(f"{path}: names no known network and observation size "
                                  f"(network {network!r}, obs_dim {obs_dim!r})")
    init, _ = nets.make(network)
    params, _ = files.load_tree(path, init(jax.random.PRNGKey(0), obs_dim), leading_axis=True)
    return network, jax.tree_util.tree_map(jnp.asarray, params)
