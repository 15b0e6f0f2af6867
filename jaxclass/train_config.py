"""The one config of a training run: learner settings (`PPOConfig`), the environment (a full
`EnvParams`) and the network (name in `PPOConfig.network`, its config here).

Saved as the run folder's config.json and in every exported policy (`policy.npz`'s header), and
rebuilt from there by `--resume`, `jaxclass.evaluate` and `jaxclass.render`. The phases set only
the target counts (and padding) of the environment, and `PPOConfig.randomize_beliefs` its
initial-belief randomisation; every other environment field comes from `env`.
"""

from __future__ import annotations

import dataclasses

from jaxclass import nets, settings
from jaxclass.ppo.config import Phase, PPOConfig
from jaxclass.sim import EnvParams

PHASE_FIELDS = ("min_targets", "max_targets", "randomize_beliefs")  # of env, set per phase by the run


@dataclasses.dataclass(frozen=True)
class TrainConfig(PPOConfig):
    env: EnvParams = EnvParams()
    network_config: object = None  # the network's config dataclass; None: its documented default

    def __post_init__(self):
        super().__post_init__()
        nets.check_network(self.network)
        config_cls = nets.NETWORKS[self.network][0]
        if self.network_config is None:
            object.__setattr__(self, "network_config", config_cls())
        elif isinstance(self.network_config, dict):
            object.__setattr__(self, "network_config", nets.config_from_dict(self.network, self.network_config))
        if not isinstance(self.network_config, config_cls):
            raise ValueError(f"TrainConfig.network_config must be a {config_cls.__name__} for network "
                             f"{self.network!r}, got {type(self.network_config).__name__}")
        if isinstance(self.env, dict):
            object.__setattr__(self, "env", EnvParams.from_dict(self.env))
        if not isinstance(self.env, EnvParams):
            raise ValueError(f"TrainConfig.env must be an EnvParams, got {type(self.env).__name__}")
        for i, phase in enumerate(self.phases):
            try:
                self.env_for(phase)
            except ValueError as err:
                raise ValueError(f"phase {i + 1} ({phase.min_targets}-{phase.max_targets} targets) does not fit "
                                 f"the environment: {err}") from None
            fixed = getattr(self.network_config, "max_targets", None)  # a network tied to one observation size
            if fixed is not None and phase.max_targets != fixed:
                raise ValueError(f"network_config.max_targets ({fixed}) of the {self.network!r} network must equal "
                                 f"every phase's max_targets (phase {i + 1} has {phase.max_targets})")
        team = self.network == "attention_team"
        if (self.env.num_drones > 1) != team:
            raise ValueError(f"TrainConfig: a team (env num_drones = {self.env.num_drones}) trains the 'attention_team' "
                             f"network and that network trains a team (num_drones >= 2), got network "
                             f"{self.network!r}; e.g. --network attention_team --env num_drones=2")
        if team and self.distill_steps:
            raise ValueError("TrainConfig: distillation is for one drone; start a team from the shipped attention "
                             "policy with --net init_from=attention (and distill_steps 0)")
        # the saved environment is that of the first phase (target counts and belief randomisation)
        object.__setattr__(self, "env", self.env_for(self.phases[0]))

    def env_for(self, phase: Phase) -> EnvParams:
        """The environment of one phase: `env` with the phase's target counts."""
        return self.env.replace(min_targets=phase.min_targets, max_targets=phase.max_targets,
                                randomize_beliefs=self.randomize_beliefs)

    def to_dict(self) -> dict:
        return settings.to_dict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "TrainConfig":
        """From a config.json (older ones without env / network_config get the defaults)."""
        if not isinstance(d, dict):
            raise ValueError(f"a training config must be a JSON object, got {d!r}")
        d = dict(d)
        env = EnvParams.from_dict(d.pop("env", {}))
        network = d.get("network", cls.network)
        nets.check_network(network)
        network_config = nets.config_from_dict(network, d.pop("network_config", None))
        ppo = PPOConfig.from_dict(d)
        return cls.from_ppo(ppo, env=env, network_config=network_config)

    @classmethod
    def from_ppo(cls, config: PPOConfig, **more) -> "TrainConfig":
        """A TrainConfig of `config`'s learner settings (a TrainConfig keeps its env and network
        config unless `more` replaces them)."""
        fields = {f.name: getattr(config, f.name) for f in dataclasses.fields(config)}
        if not isinstance(config, TrainConfig):
            fields.setdefault("env", EnvParams())
        return cls(**{**fields, **more})


def as_train_config(config: PPOConfig) -> TrainConfig:
    """`config` itself if it is a TrainConfig, else one with the default environment and network config."""
    return config if isinstance(config, TrainConfig) else TrainConfig.from_ppo(config)


def assign_env(env: EnvParams, text: str) -> EnvParams:
    """`--env FIELD=VALUE` applied to `env` (nested: `--env social.v0=3`)."""
    path, _ = settings.parse_assignment(text, "--env")
    if path[0] in PHASE_FIELDS:
        raise ValueError(f"--env: {path[0]} is set by the phases and --randomize-beliefs, not by --env "
                         f"(e.g. --phases 1000000:1:12)")
    return settings.assign(env, text, "--env")


def assign_net(network_config, text: str):
    """`--net FIELD=VALUE` applied to a network config (e.g. `--net num_heads=8`)."""
    return settings.assign(network_config, text, "--net")
