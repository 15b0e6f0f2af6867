"""`jaxclass.train.stages`: the order of a run's stages, the keys each starts from (those every
recorded run used, so the shipped recipes reproduce), the checkpoint's stage index both ways."""

import jax
import numpy as np
import pytest

from jaxclass.ppo import DistillConfig, Phase, PPOConfig
from jaxclass.train import RunSettings, TrainConfig, stages

TWO = (Phase(1000, 1, 3), Phase(2000, 2, 5))
PLAIN = TrainConfig(ppo=PPOConfig(phases=TWO))
DISTILLED = PLAIN.replace(distill=DistillConfig(teacher="single_target", steps=500))


def test_stages_in_training_order_with_and_without_distillation():
    plain = stages.stages_of(PLAIN)
    assert [(s.kind, s.index, s.phase) for s in plain] == [("ppo", 0, TWO[0]), ("ppo", 1, TWO[1])]
    distilled = stages.stages_of(DISTILLED)
    assert distilled[0].is_distill and distilled[0].phase == Phase(500, 1, 3)  # the first phase's counts
    assert distilled[1:] == plain
    assert [s.label(2) for s in distilled] == ["distill", "phase 1/2", "phase 2/2"]


def test_stage_keys_are_the_recorded_runs_keys():
    """fold_in(PRNGKey(seed), tag) split over the seeds; tag = phase index, 999 for distillation
    (the earlier code's -1 + 1000; written out here by hand, independently of the module)."""
    config = DISTILLED.replace(run=RunSettings(seed=7, num_seeds=3))
    for stage, tag in zip(stages.stages_of(config), (999, 0, 1)):
        want = jax.random.split(jax.random.fold_in(jax.random.PRNGKey(7), tag), 3)
        np.testing.assert_array_equal(np.asarray(stages.stage_keys(config, stage)), np.asarray(want))
        np.testing.assert_array_equal(np.asarray(stages.seed_keys(config, stage.checkpoint_index)), np.asarray(want))
    keys = [np.asarray(stages.stage_keys(config, s)).tobytes() for s in stages.stages_of(config)]
    assert len(set(keys)) == 3  # every stage starts from its own keys


def test_checkpoint_index_round_trip_and_unknown_stage():
    config = DISTILLED
    for stage in stages.stages_of(config):
        assert stages.stage_at(config, stage.checkpoint_index) == stage
    assert [s.checkpoint_index for s in stages.stages_of(config)] == [-1, 0, 1]
    with pytest.raises(ValueError, match="distillation off"):
        stages.stage_at(PLAIN, -1)  # a distillation checkpoint, a config without it
    with pytest.raises(ValueError, match="2 phase"):
        stages.stage_at(config, 2)
