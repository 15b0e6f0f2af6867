"""Every script in examples/ runs, at small sizes; the PureJaxRL-style PPO learns visibly."""

import importlib.util
from pathlib import Path

import jax
import numpy as np
import pytest

from conftest import OPTIMISED

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_purejaxrl_ppo_improves_its_return():
    """200 updates on one target: the reward per step of the last tenth of training is, averaged
    over seeds 0-2, at least 0.3 above the first tenth's. One seed's gain depends on the CPU
    (seeds 0-3 gained 0.65-1.5 on an AMD EPYC; seeds 0 / 1 / 2 gained 0.21 / 0.53 / 0.89 on an
    Intel Xeon, where seed 0 alone failed the bar), so the bar is on the mean of three."""
    pytest.importorskip("gymnax")
    ex = _load("purejaxrl_ppo")
    from jaxclass.sim import EnvParams

    train = jax.jit(ex.make_train(ex.CONFIG, EnvParams(max_targets=1, min_targets=1)), compiler_options=OPTIMISED)
    gains = []
    for seed in range(3):
        _, metrics = train(jax.random.PRNGKey(seed))
        per_step = [float(np.mean(p)) for p in np.array_split(np.asarray(metrics["reward_per_step"]), 10)]
        gains.append(per_step[-1] - per_step[0])
    assert np.mean(gains) >= 0.3, gains
    tenths = ex.returns_by_tenth(metrics)
    assert np.isfinite(tenths[-1]) and tenths[-1] > tenths[1], tenths


def test_own_loop_classifies_with_its_rule_and_not_without():
    """One target, 30 s: flying to it classifies it in most episodes; hovering in place (a zero
    action) classifies only the targets that happen to pass in front of the camera."""
    ex = _load("own_loop")
    import jax.numpy as jnp
    from jaxclass.sim import EnvParams

    params = EnvParams(max_targets=1, min_targets=1)
    flown = ex.classified_share(params, 16, 120, seed=1)
    hover = ex.classified_share(params, 16, 120, seed=1, policy=lambda k, o, s, p: jnp.zeros(3))
    assert flown >= 0.75 and flown > hover + 0.3, (flown, hover)
    assert ex.main(["--episodes", "2", "--targets", "2"]) == 0


@pytest.mark.slow
def test_custom_env_training_and_evaluating_the_run(tmp_path):
    train_ex, eval_ex = _load("custom_env_training"), _load("evaluate_run")
    config = train_ex.config_for(4096)
    assert config.env.arena_size == 30.0 and config.env.dynamics == "social_forces"
    from jaxclass import train

    small = config.with_flags(num_envs=16, rollout_steps=32, minibatch_size=256, num_epochs=1, updates_per_chunk=1,
                              network="deepsets")  # a small compile

    train.run(small, tmp_path / "run", log=lambda *a, **k: None)
    assert (tmp_path / "run" / "policy.npz").exists()
    assert eval_ex.main([str(tmp_path / "run"), "--targets", "2", "--episodes", "1", "--against", "handcrafted",
                         "--out", str(tmp_path / "e")]) == 0  # the default compares with the shipped attention too
    text = (tmp_path / "e" / "results.md").read_text()
    assert "run" in text and "handcrafted" in text
