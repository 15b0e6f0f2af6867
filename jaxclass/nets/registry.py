"""`make(name, config=None) -> Network`: the networks by name."""

from __future__ import annotations

from jaxclass import settings

from jaxclass.nets.attention_policy import AttentionConfig, make_attention
from jaxclass.nets.attention_team_policy import AttentionTeamConfig, make_attention_team
from jaxclass.nets.deepsets_policy import DeepSetsConfig, make_deepsets
from jaxclass.nets.lstm_policy import LSTMConfig, make_lstm
from jaxclass.nets.mlp_policy import MLPConfig, make_mlp
from jaxclass.nets.single_target_policy import SingleTargetConfig, make_single_target

NETWORKS = {
    "attention": (AttentionConfig, make_attention),
    "attention_team": (AttentionTeamConfig, make_attention_team),  # a team of drones (jaxclass.sim.team)
    "deepsets": (DeepSetsConfig, make_deepsets),
    "lstm": (LSTMConfig, make_lstm),
    "mlp": (MLPConfig, make_mlp),  # flat observation, for comparisons with flat-observation learners
    "single_target": (SingleTargetConfig, make_single_target),
}


# networks that read the team observation (`jaxclass.sim.team.learner_observation`) and act for every drone
TEAM_NETWORKS = ("attention_team",)


def takes_team(name: str) -> bool:
    """Whether network `name` takes a team's observation (what it declares it reads) rather than one drone's."""
    return name in TEAM_NETWORKS


def check_network(name) -> None:
    """`name` (the `TrainConfig.network.name` setting, `--network`) names a network here."""
    if not isinstance(name, str) or name not in NETWORKS:
        raise ValueError(f"network must be one of {sorted(NETWORKS)}, got {name!r}")


def default_config(name: str):
    return _lookup(name)[0]()


def config_from_dict(name: str, data):
    """Network `name`'s config from a saved dict (`jaxclass.settings.to_dict`); None or {} is the
    default. Unknown fields or bad values raise a ValueError naming them."""
    config_cls = _lookup(name)[0]
    return config_cls() if data is None else settings.from_dict(config_cls, data, f"network_config of {name!r}")


def make(name: str, config=None):
    """Network `name` (`jaxclass.nets.Network`: init, apply, its batched form where it has one);
    `config=None` is its documented default. Unpacks as `init, apply = make(name)`.

    `params = init(key, obs_dim)`; `mean, log_std, value = apply(params, features, mask)` for
    one observation (features (M, obs_dim), mask (M,)); batch with `jax.vmap` or
    `jaxclass.ppo.losses.batch_apply`.
    """
    config_cls, factory = _lookup(name)
    config = config_cls() if config is None else config
    if not isinstance(config, config_cls):
        raise TypeError(f"network {name!r} takes a {config_cls.__name__}, got {type(config).__name__}")
    return factory(config)


def _lookup(name: str):
    if name not in NETWORKS:
        raise ValueError(f"unknown network {name!r}; known: {', '.join(sorted(NETWORKS))}")
    return NETWORKS[name]
