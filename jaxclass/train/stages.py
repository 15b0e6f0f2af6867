"""The stages of a training run, in order: an optional distillation (DAgger from a teacher,
`TrainConfig.distill.steps` > 0) and then the PPO phases (`TrainConfig.ppo.phases`).

Each stage starts its learners and episodes from its own keys, `fold_in(PRNGKey(seed), tag)`
split over the seeds. The tags are those every recorded run used, so the shipped policies'
commands reproduce exactly: PPO phase i has tag i, distillation `jaxclass.compat.DISTILL_KEY_TAG`
(999). A checkpoint
records its stage as `Stage.checkpoint_index` (-1 for distillation, the phase index otherwise),
as it always has.
"""

from __future__ import annotations

import dataclasses

import jax

from jaxclass.compat import DISTILL_KEY_TAG
from jaxclass.ppo.config import Phase

DISTILL, PPO = "distill", "ppo"


@dataclasses.dataclass(frozen=True)
class Stage:
    """One stage: `kind` (DISTILL or PPO), `index` (the PPO phase's position in
    `TrainConfig.ppo.phases`; 0 for distillation), `phase` (its env steps and target counts)."""
    kind: str
    index: int
    phase: Phase

    @property
    def is_distill(self) -> bool:
        return self.kind == DISTILL

    @property
    def key_tag(self) -> int:
        return DISTILL_KEY_TAG if self.is_distill else self.index

    @property
    def checkpoint_index(self) -> int:
        return -1 if self.is_distill else self.index

    def label(self, num_phases: int) -> str:
        """How progress lines name the stage: "distill" or "phase i/n"."""
        return DISTILL if self.is_distill else f"phase {self.index + 1}/{num_phases}"


def distill_phase(config) -> Phase:
    """The distillation stage as a phase: `distill.steps` on the first phase's target counts."""
    first = config.ppo.phases[0]
    return Phase(config.distill.steps, first.min_targets, first.max_targets)


def stages_of(config) -> tuple[Stage, ...]:
    """Every stage of `config`'s run, in the order they train."""
    first = (Stage(DISTILL, 0, distill_phase(config)),) if config.distill.steps else ()
    return first + tuple(Stage(PPO, i, p) for i, p in enumerate(config.ppo.phases))


def stage_at(config, checkpoint_index: int) -> Stage:
    """The stage a checkpoint's `phase` entry names (-1: distillation)."""
    for stage in stages_of(config):
        if stage.checkpoint_index == checkpoint_index:
            return stage
    raise ValueError(f"the checkpoint names stage {checkpoint_index}, which this config does not have "
                     f"({len(config.ppo.phases)} phase(s), distillation {'on' if config.distill.steps else 'off'})")


def stage_keys(config, stage: Stage) -> jax.Array:
    """The keys that start `stage`, one per training seed (`config.run.num_seeds`)."""
    base = jax.random.fold_in(jax.random.PRNGKey(config.run.seed), stage.key_tag)
    return jax.random.split(base, config.run.num_seeds)


def seed_keys(config, phase_index: int) -> jax.Array:
    """`stage_keys` by checkpoint index (-1: distillation, else the PPO phase index)."""
    if phase_index < 0:
        return stage_keys(config, Stage(DISTILL, 0, distill_phase(config)))
    return stage_keys(config, Stage(PPO, phase_index, config.ppo.phases[phase_index]))
