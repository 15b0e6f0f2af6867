"""Trained networks as policies: one per training seed, a shipped one by name, and the one loader of
the data-only policy file (a run folder's `policy.npz`, a shipped `<name>.npz`)."""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass import files, nets, pretrained
from jaxclass.compat import read_earlier_format
from jaxclass.settings import to_dict
from jaxclass.sim import EnvParams
from jaxclass.policies.sequential import Sequential, mean_action, network_on_target


@dataclasses.dataclass
class TrainedPolicy:
    """A trained network as saved: its name and config, parameters stacked over training seeds,
    and the environment it was trained on (None where the file predates that record)."""

    network: str
    network_config: object
    params: dict
    env: EnvParams | None = None

    def policies(self) -> list:
        """One policy per training seed (`network_policies`)."""
        return network_policies(self.network, self.params, self.network_config)


def network_policies(network: str, stacked_params, network_config=None) -> list:
    """One policy per training seed (leading axis of every leaf), acting with the mean of its
    Gaussian. A single-target network is run with the sequential extension (paper §VI-A); the
    others see all targets."""
    _, apply = nets.make(network, network_config)
    seeds = jax.tree_util.tree_leaves(stacked_params)[0].shape[0]
    per_seed = [jax.tree_util.tree_map(lambda x, i=i: jnp.asarray(x[i]), stacked_params) for i in range(seeds)]
    if network == "single_target":
        return [Sequential(network_on_target(apply, p), "single_target") for p in per_seed]
    if nets.takes_team(network):
        return [TeamNetworkPolicy(apply, p) for p in per_seed]
    return [NetworkPolicy(network, network_config, apply, p) for p in per_seed]


@dataclasses.dataclass(frozen=True, eq=False)
class TeamNetworkPolicy:
    """A team network as a team policy (`team = True`): `(key, obs, state, params) -> actions (K, 3)`
    from the mean of its Gaussian, with the learner's observation of the whole team
    (`jaxclass.sim.team.learner_observation`); `jaxclass.evaluation.rollout.run_team_episodes` flies it.
    Hashed by identity (a static jit argument)."""

    apply: object
    params: dict
    team = True

    def __call__(self, key, obs, state, env_params):
        mean, _, _ = self.apply(self.params, obs.features, obs.mask)
        return jnp.clip(mean, -1.0, 1.0).reshape(-1, 3)


@dataclasses.dataclass(frozen=True, eq=False)
class NetworkPolicy:
    """A set network (attention, DeepSets, LSTM) as a policy: `(key, obs, state, params) -> action`,
    the mean of its Gaussian, with the network it is (name and config) beside its parameters.
    Hashed by identity (a static jit argument: `jaxclass.cli.evaluate` compiles each training seed with
    its parameters as constants, so its tables reproduce exactly; `jaxclass.evaluation.rollout.
    run_network_episodes` traces them instead, one compilation for many, equal up to float
    rounding)."""

    network: str
    network_config: object
    apply: object
    params: dict

    def __call__(self, key, obs, state, env_params):
        return mean_action(self.apply, self.params, obs.features, obs.mask)


def shipped_network_policy(name: str, what: str = "shipped policy", others: str = ""):
    """Shipped policy `name`'s first training seed as a `NetworkPolicy` acting on the observation alone
    (evaluate's `nearest`, and a distillation teacher: `jaxclass.train.teacher`).

    A shipped single-target network teaches *without* the sequential extension's memory: it works
    on the nearest unclassified target it sees. DAgger labels the student's own states, and a
    teacher that remembers a target chosen earlier on the student's path gives labels the student
    cannot read from its observation (measured: distillation from the sequential teacher diverged,
    bc loss 0.15 -> 1.5 once the student flew; docs/training.md). Memoryless, it is also the better
    policy (99.2 / 87.4 / 52.0% classified at 5 / 10 / 20 targets against 97.6 / 81.4 / 48.5%)."""
    try:
        trained = load_shipped(name, what=what)
    except FileNotFoundError:
        raise ValueError(f"{what} must be {others}a shipped policy ({', '.join(pretrained.available())}), "
                         f"got {name!r}") from None
    _, apply = nets.make(trained.network, trained.network_config)
    return NetworkPolicy(trained.network, trained.network_config, apply,
                         jax.tree_util.tree_map(lambda x: jnp.asarray(x[0]), trained.params))


def save_policy(path, network: str, obs_dim: int, stacked_params, network_config=None, env: EnvParams | None = None) -> None:
    """Write a run's final parameters (leading axis = training seed) as a data-only `.npz`, with
    the network's config and the training environment in its header (`load_policy` rebuilds both)."""
    meta = {"network": network, "obs_dim": obs_dim,
            "network_config": to_dict(network_config or nets.default_config(network))}
    if env is not None:
        meta["env"] = env.to_dict()
    files.save_tree(path, jax.tree_util.tree_map(np.asarray, stacked_params), meta)


def rebuild(meta: dict, where) -> tuple[object, EnvParams | None]:
    """(network config, training environment or None) recorded in a policy's metadata; a one-line
    `ArtifactError` naming `where` if they are not valid settings."""
    try:
        network_config = nets.config_from_dict(meta["network"], meta.get("network_config"))
        env = None if meta.get("env") is None else EnvParams.from_dict(meta["env"])
    except (ValueError, TypeError) as err:
        raise files.ArtifactError(f"{where}: its recorded settings are not valid: {err}") from None
    return network_config, env


def load_policy(path) -> TrainedPolicy:
    """The `TrainedPolicy` of a `save_policy` file, its parameters checked against the network
    built from the recorded config; raises `jaxclass.files.ArtifactError` with one line otherwise."""
    meta, stored = files.read_stored(path)  # the file read once
    meta = meta if isinstance(meta, dict) else {}
    network, obs_dim = meta.get("network"), meta.get("obs_dim")
    if network not in nets.NETWORKS or isinstance(obs_dim, bool) or not isinstance(obs_dim, int) or obs_dim < 1:
        raise files.ArtifactError(f"{path}: names no known network and observation size "
                                  f"(network {network!r}, obs_dim {obs_dim!r})")
    network_config, env = rebuild(meta, path)
    init, _ = nets.make(network, network_config)
    params, _ = files.load_tree(path, init(jax.random.PRNGKey(0), obs_dim), leading_axis=True, stored=stored)
    return TrainedPolicy(network, network_config, jax.tree_util.tree_map(jnp.asarray, params), env)


def load_shipped(name: str, directory=None, what: str = "shipped policy") -> TrainedPolicy:
    """A shipped policy (`jaxclass.pretrained`, or `directory` laid out like it) as a `TrainedPolicy`:
    network config and environment from its policy file's header (files of the earlier shipped
    format: `jaxclass.compat.read_earlier_format`), run at its card's operating point; errors name `what`."""
    path, card = pretrained.entry(name, pretrained.HERE if directory is None else directory, what)
    trained = load_policy(path) if files.has_header(path) else _earlier_format(path, card, f"{what} {name!r}")
    env = None if trained.env is None else trained.env.replace(randomize_beliefs=False)
    return TrainedPolicy(trained.network, trained.network_config, trained.params, operating_env(name, env, card))


def _earlier_format(path, card: dict, where: str) -> TrainedPolicy:
    """A shipped file of the earlier format (`jaxclass.compat.read_earlier_format`): the network, its
    config and the training environment from its card."""
    network = card.get("network")
    if network not in nets.NETWORKS:
        raise files.ArtifactError(f"{where}: its card names no known network ({network!r})")
    config = card.get("config") if isinstance(card.get("config"), dict) else {}
    network_config, env = rebuild({"network": network, "network_config": config.get("network_config"),
                                   "env": config.get("env")}, where)
    init, _ = nets.make(network, network_config)
    template = init(jax.random.PRNGKey(0), card.get("obs_dim", EnvParams().obs_dim))
    return TrainedPolicy(network, network_config, read_earlier_format(path, template, network), env)


def operating_env(name: str, env: EnvParams | None, card: dict) -> EnvParams | None:
    """The environment shipped policy `name` is run with: the one it trained on, with its card's
    `operating_point` (environment fields chosen on held-out episodes after training, e.g. the
    mean pool's `fusion_info_power`, docs/perception.md) set on top; `--env` still overrides it.
    A field the environment does not have, or a value out of its range, is an ArtifactError
    naming the card."""
    point = card.get("operating_point")
    if not point or env is None:
        return env
    if not isinstance(point, dict) or set(point) - set(EnvParams.FLAT_GROUP):
        raise files.ArtifactError(f"shipped policy {name!r}: its card's operating_point must map EnvParams fields to "
                                  f"values, got {point!r}")
    try:
        return env.replace(**point)
    except (TypeError, ValueError) as err:
        raise files.ArtifactError(f"shipped policy {name!r}: its card's operating_point: {err}") from None
