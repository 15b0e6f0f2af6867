"""Static settings of the learner (frozen, hashable): PPO and the distillation before it.

Numbers from the paper's Table I are marked; the others are RLlib defaults or choices explained
in docs/training.md.
"""

from __future__ import annotations

import dataclasses
import math

from jaxclass import settings
from jaxclass.validate import check_choice, check_float, check_int

LR_SCHEDULES = ("constant", "linear", "cosine")
LAST_CHUNKS = ("exact", "whole")  # PPOConfig.last_chunk


@dataclasses.dataclass(frozen=True)
class Phase:
    """One curriculum phase (paper §V-C): `steps` environment steps with a target count drawn
    uniformly in [min_targets, max_targets] (max_targets is also the padding size)."""

    steps: int
    min_targets: int
    max_targets: int

    def __post_init__(self):
        check_int(self, "steps", 1, 10**13)
        check_int(self, "max_targets", 1, 1000)
        check_int(self, "min_targets", 1, self.max_targets, "max_targets")


@dataclasses.dataclass(frozen=True)
class PPOConfig:
    """The learner's settings: its curriculum (`phases`), batch shape, optimiser and PPO loss. What
    network it trains, on which environment, from which seeds and after which distillation are
    the other branches of `jaxclass.train.config.TrainConfig`."""

    phases: tuple = (Phase(96_000_000, 1, 12), Phase(32_000_000, 1, 6))  # paper §V-C
    num_envs: int = 250  # x rollout_steps = 16000 environment steps per update (Table I)
    rollout_steps: int = 64
    minibatch_size: int = 256  # Table I
    num_epochs: int = 4
    learning_rate: float = 3e-4  # Table I
    # learning rate over the PPO phases (not in the paper, docs/training.md "Learning-rate schedule"):
    # "constant", or from learning_rate down to lr_end_factor * learning_rate at the last update
    lr_schedule: str = "constant"
    lr_end_factor: float = 0.0
    ent_coef: float = 0.001  # Table I
    max_grad_norm: float = 0.1  # Table I
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_eps: float = 0.3  # RLlib clip_param
    vf_coef: float = 1.0  # RLlib vf_loss_coeff
    vf_clip: float = 1000.0  # bound on each sample's squared value error (RLlib: vf_clip_param)
    kl_coef_init: float = 0.2  # RLlib kl_coeff
    kl_target: float = 0.01  # RLlib kl_target
    updates_per_chunk: int = 5  # updates compiled as one lax.scan between host reports
    # a stage's last chunk: "exact" runs only the updates the stage has left (one more compilation);
    # "whole" runs all updates_per_chunk and keeps the state past the stage's count, as every run before
    # 2026-12-23 did (docs/training.md "The last chunk of a stage"); only for reproducing those runs
    last_chunk: str = "exact"

    def __post_init__(self):
        if not isinstance(self.phases, tuple) or not self.phases or not all(isinstance(p, Phase) for p in self.phases):
            raise ValueError(f"PPOConfig.phases must be a non-empty tuple of Phase, got {self.phases!r}")
        check_int(self, "num_envs", 1, 10**7)
        check_int(self, "rollout_steps", 1, 10**6)
        check_int(self, "minibatch_size", 1, self.num_envs * self.rollout_steps, hi_name="num_envs * rollout_steps")
        check_int(self, "num_epochs", 1, 1000)
        check_int(self, "updates_per_chunk", 1, 10**6)
        for name in ("learning_rate", "max_grad_norm", "vf_clip", "kl_target"):
            check_float(self, name, 0.0, math.inf, open_lo=True)
        for name in ("ent_coef", "vf_coef", "kl_coef_init"):
            check_float(self, name, 0.0, math.inf)
        for name in ("gamma", "gae_lambda"):
            check_float(self, name, 0.0, 1.0)
        check_float(self, "clip_eps", 0.0, 1.0, open_lo=True)
        check_choice(self, "lr_schedule", LR_SCHEDULES)
        check_choice(self, "last_chunk", LAST_CHUNKS)
        check_float(self, "lr_end_factor", 0.0, 1.0)

    @property
    def steps_per_update(self) -> int:
        return self.num_envs * self.rollout_steps

    @property
    def num_minibatches(self) -> int:
        """Minibatches per epoch; the remainder of a shuffled batch is left out that epoch."""
        return self.steps_per_update // self.minibatch_size

    def per_device(self, num_shards: int) -> tuple[int, int, int]:
        """(environments, minibatch samples, samples per update) of one device's share of the batch
        split over `num_shards` devices (`jaxclass.ppo.trainer.check_shards`: they divide evenly)."""
        return self.num_envs // num_shards, self.minibatch_size // num_shards, self.steps_per_update // num_shards

    def updates_in(self, phase: Phase) -> int:
        """Updates that `phase` takes: its steps rounded up to whole updates."""
        return max(1, math.ceil(phase.steps / self.steps_per_update))

    @property
    def ppo_updates(self) -> int:
        """PPO updates over all phases (the learning-rate schedule's length)."""
        return sum(self.updates_in(p) for p in self.phases)

    def replace(self, **changes) -> "PPOConfig":
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """Every field, the phases as a list of dicts (`jaxclass.settings.to_dict`)."""
        return settings.to_dict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "PPOConfig":
        """From a `to_dict` result (`jaxclass.settings.from_dict`: absent fields keep their
        defaults, unknown ones raise naming them)."""
        return settings.from_dict(cls, d)


GAIN_WEIGHT_CAP = 10.0
"""Largest weight of one label under `label_weight="search_gain"` (the weights' minibatch mean is 1): no
handful of states may carry a whole minibatch."""


@dataclasses.dataclass(frozen=True)
class DistillConfig:
    """DAgger from a teacher before the PPO phases (jaxclass/ppo/distill.py; not in the paper,
    docs/training.md): `steps` environment steps on the first phase's target counts, the teacher's
    share of actions going from 1 to 0 over the first half."""

    teacher: str = ""  # "" (none), "handcrafted", "search" or a shipped policy name (jaxclass.pretrained)
    steps: int = 0  # 0: no distillation
    learning_rate: float = 1e-3
    # FIELD=VALUE settings of the "search" teacher (jaxclass.policies.search.Search, e.g. "samples=8"):
    # a cheaper search labels more steps per second (docs/search.md, "What it costs")
    teacher_settings: tuple = ()
    # the "search" teacher's prior: "shipped" (the shipped attention policy, fixed) or "student" (the
    # network being distilled, as it is at each update: expert iteration proper, docs/search.md)
    teacher_prior: str = "shipped"
    # each label's weight in the imitation loss: "uniform" (every visited step alike) or "search_gain" (the
    # "search" teacher's gain at that step, its best plan's score minus its prior's, normalised to mean 1 over
    # the minibatch and capped at GAIN_WEIGHT_CAP: the steps where the search found most teach most; docs/search.md)
    label_weight: str = "uniform"
    # Polyak (exponential moving) average of the student's parameters over the stage, this decay per update:
    # 0 (off) or in (0, 1). On, the averaged parameters are what the PPO phases start from (and ship); the
    # live student still flies and learns as without it (docs/journal.md, "Averaging the student's weights")
    weight_average: float = 0.0
    # where the value loss's gradient goes: "all" (the shared trunk and the value head, as PPO) or "head" (the value
    # head only, the trunk's features stopped for it): the heads share one trunk, so with "all" the critic's error
    # moves the mean too, beside the imitation (docs/journal.md, "Which term of the loss moves the mean")
    value_grad: str = "all"

    def __post_init__(self):
        check_int(self, "steps", 0, 10**13)
        if self.value_grad not in ("all", "head"):
            raise ValueError(f"DistillConfig.value_grad must be 'all' or 'head' (--value-grad), got {self.value_grad!r}")
        check_float(self, "weight_average", 0.0, 1.0, open_hi=True)  # 0: off
        if self.label_weight not in ("uniform", "search_gain"):
            raise ValueError(f"DistillConfig.label_weight must be 'uniform' or 'search_gain' (--label-weight), "
                             f"got {self.label_weight!r}")
        if self.label_weight == "search_gain" and self.teacher != "search":
            raise ValueError(f"DistillConfig.label_weight='search_gain' weighs the 'search' teacher's labels by its "
                             f"gain; the teacher is {self.teacher!r}")
        if self.teacher_prior not in ("shipped", "student"):
            raise ValueError(f"DistillConfig.teacher_prior must be 'shipped' or 'student' (--teacher-prior), "
                             f"got {self.teacher_prior!r}")
        if self.teacher_prior == "student" and self.teacher != "search":
            raise ValueError(f"DistillConfig.teacher_prior='student' is the 'search' teacher's (a search around the "
                             f"student); the teacher is {self.teacher!r}")
        if not isinstance(self.teacher, str):
            raise ValueError(f"DistillConfig.teacher must be a string, got {self.teacher!r}")
        if not isinstance(self.teacher_settings, tuple) or not all(isinstance(t, str) for t in self.teacher_settings):
            raise ValueError(f"DistillConfig.teacher_settings must be a tuple of FIELD=VALUE strings, "
                             f"got {self.teacher_settings!r}")
        if self.teacher_settings and self.teacher != "search":
            raise ValueError(f"DistillConfig.teacher_settings set the 'search' teacher's fields "
                             f"(--teacher-setting); the teacher is {self.teacher!r}")
        if self.steps > 0 and not self.teacher:
            raise ValueError("DistillConfig.teacher must name a policy when steps > 0 (--teacher with --distill-steps)")
        check_float(self, "learning_rate", 0.0, math.inf, open_lo=True)

    def to_dict(self) -> dict:
        return settings.to_dict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "DistillConfig":
        return settings.from_dict(cls, d)
