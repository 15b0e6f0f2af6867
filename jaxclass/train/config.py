"""The one settings tree of a training run, and the presets.

`TrainConfig` is composed of five branches, each a frozen settings dataclass:
- `ppo`: the learner (`PPOConfig`: curriculum phases, batch shape, optimiser, loss);
- `env`: the environment (a full `EnvParams`; the phases set its target counts);
- `network`: which network and its config (`NetworkSettings`);
- `distill`: DAgger from a teacher before PPO (`DistillConfig`);
- `run`: the training seeds (`RunSettings`).

Saved as the run folder's config.json (`to_dict`, nested by branch) and rebuilt by `--resume`,
`jaxclass.cli.evaluate` and `jaxclass.cli.render` (`from_dict`, which also reads the flat config.json that
runs wrote before the tree: `FLAT_NAMES`). The command line's flags keep their flat names
(`--num-envs`, `--teacher`, `--seed`, `--randomize-beliefs`); `FLAT_NAMES` says where each goes.
"""

from __future__ import annotations

import dataclasses

from jaxclass import nets, settings
from jaxclass.ppo.config import DistillConfig, Phase, PPOConfig
from jaxclass.sim import EnvParams
from jaxclass.validate import check_int

PHASE_FIELDS = ("min_targets", "max_targets")  # of env, set per phase by the run
SECTIONS = ("ppo", "env", "network", "distill", "run")


@dataclasses.dataclass(frozen=True)
class NetworkSettings:
    """The network a run trains: its name (`jaxclass.nets.NETWORKS`) and its config (None: the
    network's documented default; a dict is read as that network's config fields)."""

    name: str = "attention"
    config: object = None

    def __post_init__(self):
        nets.check_network(self.name)
        config_cls = nets.NETWORKS[self.name][0]
        if self.config is None or isinstance(self.config, dict):
            object.__setattr__(self, "config", nets.config_from_dict(self.name, self.config))
        if not isinstance(self.config, config_cls):
            raise ValueError(f"network config must be a {config_cls.__name__} for network {self.name!r}, "
                             f"got {type(self.config).__name__}")


@dataclasses.dataclass(frozen=True)
class RunSettings:
    """Which training seeds: `num_seeds` independent learners vmapped in one program, their keys
    drawn from `seed` (`jaxclass.train.stages.stage_keys`)."""

    seed: int = 0
    num_seeds: int = 1

    def __post_init__(self):
        check_int(self, "seed", 0, 2**31 - 1)
        check_int(self, "num_seeds", 1, 1000)


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """Everything a training run is (see the module's docstring). The saved `env` is that of the
    first phase; `env_for(phase)` gives any phase's. Training draws random initial beliefs
    (`env.randomize_beliefs`, paper §V-C) unless told otherwise."""

    ppo: PPOConfig = PPOConfig()
    env: EnvParams = EnvParams(randomize_beliefs=True)
    network: NetworkSettings = NetworkSettings()
    distill: DistillConfig = DistillConfig()
    run: RunSettings = RunSettings()

    def __post_init__(self):
        for name, cls in (("ppo", PPOConfig), ("env", EnvParams), ("network", NetworkSettings),
                          ("distill", DistillConfig), ("run", RunSettings)):
            if not isinstance(getattr(self, name), cls):
                raise ValueError(f"TrainConfig.{name} must be a {cls.__name__}, got {type(getattr(self, name)).__name__}"
                                 f" (TrainConfig.from_dict reads dicts)")
        for i, phase in enumerate(self.ppo.phases):
            try:
                self.env_for(phase)
            except ValueError as err:
                raise ValueError(f"phase {i + 1} ({phase.min_targets}-{phase.max_targets} targets) does not fit "
                                 f"the environment: {err}") from None
            fixed = getattr(self.network.config, "max_targets", None)  # a network tied to one observation size
            if fixed is not None and phase.max_targets != fixed:
                raise ValueError(f"network_config.max_targets ({fixed}) of the {self.network.name!r} network must "
                                 f"equal every phase's max_targets (phase {i + 1} has {phase.max_targets})")
        team = nets.takes_team(self.network.name)
        if (self.env.num_drones > 1) != team:
            raise ValueError(f"TrainConfig: a team (env num_drones = {self.env.num_drones}) trains the 'attention_team' "
                             f"network and that network trains a team (num_drones >= 2), got network "
                             f"{self.network.name!r}; e.g. --network attention_team --env num_drones=2")
        if team and self.distill.steps:
            raise ValueError("TrainConfig: distillation is for one drone; start a team from the shipped attention "
                             "policy with --net init_from=attention (and distill_steps 0)")
        object.__setattr__(self, "env", self.env_for(self.ppo.phases[0]))  # saved: the first phase's

    def env_for(self, phase: Phase) -> EnvParams:
        """The environment of one phase: `env` with the phase's target counts."""
        return self.env.replace(min_targets=phase.min_targets, max_targets=phase.max_targets)

    def replace(self, **branches) -> "TrainConfig":
        """A copy with whole branches replaced (`config.replace(distill=DistillConfig())`)."""
        return dataclasses.replace(self, **branches)

    def with_flags(self, **flat) -> "TrainConfig":
        """A copy with settings changed by their flag names (`FLAT_NAMES`: `num_envs=16`,
        `teacher="handcrafted"`, `network="deepsets"`), as the command line changes them."""
        return TrainConfig.from_dict(merge(self.to_dict(), nest(flat)))

    def to_dict(self) -> dict:
        """The tree as JSON-ready dicts, one per branch (config.json)."""
        return settings.to_dict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "TrainConfig":
        """From a `to_dict` result or a flat config.json of the earlier format; fields left out keep
        `TrainConfig()`'s defaults, unknown ones raise naming them."""
        if not isinstance(d, dict):
            raise ValueError(f"a training config must be a JSON object, got {d!r}")
        return settings.from_dict(cls, merge(cls().to_dict(), nest(d)), "TrainConfig")


def _flat_names() -> dict:
    names = {f.name: ("ppo", f.name) for f in dataclasses.fields(PPOConfig)}
    names.update(network=("network", "name"), network_config=("network", "config"), teacher=("distill", "teacher"),
                 distill_steps=("distill", "steps"), distill_learning_rate=("distill", "learning_rate"),
                 teacher_setting=("distill", "teacher_settings"), teacher_prior=("distill", "teacher_prior"),
                 label_weight=("distill", "label_weight"), weight_average=("distill", "weight_average"),
                 value_grad=("distill", "value_grad"),
                 seed=("run", "seed"), num_seeds=("run", "num_seeds"), randomize_beliefs=("env", "randomize_beliefs"))
    return names


FLAT_NAMES = _flat_names()
"""The flat names of the settings (the command line's flags, the fields of an earlier flat
config.json) and the (branch, field) each sets."""


def nest(d: dict) -> dict:
    """`d` as a dict of branches: branch dicts as they are, flat names (`FLAT_NAMES`) moved into their
    branch (over the branch dicts: a flag beats a file's section). Settings objects become dicts."""
    is_branch = lambda key, value: key in SECTIONS and not (key == "network" and isinstance(value, str))
    out: dict = {}
    for key, value in d.items():
        if is_branch(key, value):
            out[key] = merge(out.get(key, {}), settings.to_dict(value))
        elif key not in FLAT_NAMES:
            raise ValueError(f"unknown TrainConfig field {key!r}; branches: {', '.join(SECTIONS)}; "
                             f"flat names: {', '.join(sorted(FLAT_NAMES))}")
    for key, value in d.items():
        if not is_branch(key, value):  # a flat name ("network" as a string: the network's name)
            branch, field = FLAT_NAMES[key]
            out.setdefault(branch, {})[field] = settings.to_dict(value)
    return out


def merge(base: dict, change: dict) -> dict:
    """`base` with `change` applied branch by branch and field by field (nested settings merge; lists
    and values replace). A change of network replaces the old network's config: by the one `change`
    gives, or by the new network's default."""
    if not isinstance(base, dict) or not isinstance(change, dict):
        return change
    out = dict(base)
    for key, value in change.items():
        out[key] = merge(base[key], value) if key in base and isinstance(value, dict) else value
    net_base, net_change = base.get("network"), change.get("network")
    if isinstance(net_base, dict) and isinstance(net_change, dict) \
            and net_change.get("name", net_base.get("name")) != net_base.get("name"):
        out["network"] = {k: v for k, v in out["network"].items() if k != "config"}
        if "config" in net_change:
            out["network"]["config"] = net_change["config"]
    return out


def as_train_config(config) -> TrainConfig:
    """`config` itself if it is a TrainConfig; a `PPOConfig` becomes the learner of a default one."""
    if isinstance(config, TrainConfig):
        return config
    if isinstance(config, PPOConfig):
        return TrainConfig(ppo=config)
    raise ValueError(f"expected a TrainConfig (or a PPOConfig), got {type(config).__name__}")


def assign_env(env: EnvParams, text: str) -> EnvParams:
    """`--env FIELD=VALUE` applied to `env` (nested: `--env social.v0=3`)."""
    path, _ = settings.parse_assignment(text, "--env")
    if path[0] in PHASE_FIELDS:
        raise ValueError(f"--env: {path[0]} is set by the phases, not by --env (e.g. --phases 1000000:1:12)")
    return settings.assign(env, text, "--env")


def assign_net(network_config, text: str):
    """`--net FIELD=VALUE` applied to a network config (e.g. `--net num_heads=8`)."""
    return settings.assign(network_config, text, "--net")


def _preset(phases, distill_steps: int = 0, **learner) -> TrainConfig:
    """A preset on the small batch the recipes use (64 envs x 64 steps, 4 epochs, 10 updates a chunk)."""
    ppo = PPOConfig(phases=phases, **{**dict(num_envs=64, rollout_steps=64, num_epochs=4, updates_per_chunk=10),
                                      **learner})
    distill = DistillConfig(teacher="single_target", steps=distill_steps) if distill_steps else DistillConfig()
    return TrainConfig(ppo=ppo, distill=distill)


PRESETS = {
    # the README's main job (issue 27): the recipe below, short. 1M steps of DAgger from the shipped
    # single-target network, then 0.5M of PPO, on 1-10 targets: about 3 minutes on a 2-core CPU,
    # and a policy that beats the handcrafted rule at 5 and 10 targets (the closing table says so)
    "default": _preset((Phase(500_000, 1, 10),), 1_000_000, vf_coef=0.05, lr_schedule="linear"),
    # PPO alone on 1-3 targets, 3M steps (the previous default: it learns visibly, slowly)
    "ppo": _preset((Phase(3_000_000, 1, 3),)),
    "paper": TrainConfig(),
    # the recipe (docs/training.md, "Recipe"): DAgger from the shipped single-target network, then PPO
    # with a light value loss and a linearly decaying learning rate; about 30 minutes per seed on one
    # CPU core (an Intel Xeon, two seeds side by side)
    "distill": _preset((Phase(8_000_000, 1, 12),), 3_000_000, vf_coef=0.05, lr_schedule="linear"),
}
