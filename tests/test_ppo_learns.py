"""PPO on the simulator: a short run (1 target, ~0.5M steps, under a minute) learns.

Evaluated on identical episodes (uniform initial beliefs) against the random policy.
"""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass import nets
from jaxclass.policies import random_policy
from jaxclass.ppo import PPOConfig, make_trainer
from jaxclass.evaluation.rollout import run_episodes
from jaxclass.sim import EnvParams, reset, step_batch
from jaxclass.features import NUM_FEATURES
from conftest import OPTIMISED


@pytest.mark.slow
def test_attention_policy_beats_random_after_a_short_run():
    config = PPOConfig(num_envs=64, rollout_steps=64, num_epochs=4, updates_per_chunk=25)
    net = nets.make("attention")  # the Network: the learner uses its batched form, as jaxclass.train does
    tr = make_trainer(config, EnvParams(min_targets=1, max_targets=1, randomize_beliefs=True), reset, net, net.init,
                      NUM_FEATURES,
                      step_batch=step_batch)
    ts = jax.jit(tr.init)(jax.random.PRNGKey(0))
    chunk = jax.jit(tr.update_chunk, compiler_options=OPTIMISED)  # runs ~40 s: XLA's full optimisation
    for _ in range(5):  # 5 x 25 updates x 4096 steps = 0.51M steps
        ts, metrics = chunk(ts)
    assert np.all(np.isfinite(np.asarray(metrics["loss"])))
    params = ts.params

    def learned(key, obs, state, p):
        mean, log_std, _ = net.apply(params, obs.features, obs.mask)
        return jnp.clip(mean + jnp.exp(log_std) * jax.random.normal(key, (3,)), -1.0, 1.0)

    eval_params = EnvParams(min_targets=1, max_targets=1)
    key = jax.random.PRNGKey(123)
    ours = run_episodes(key, learned, eval_params, 256)
    rand = run_episodes(key, random_policy, eval_params, 256)
    frac = lambda s: float(np.sum(s["num_classified"]) / np.sum(s["num_targets"]))
    print("classified", frac(ours), frac(rand), "return", float(np.mean(ours["episode_return"])),
          float(np.mean(rand["episode_return"])))
    assert frac(ours) > frac(rand) + 0.1, (frac(ours), frac(rand))  # measured: 0.49 vs 0.11 (0.53 after 0.72M steps)
    assert float(np.mean(ours["episode_return"])) > float(np.mean(rand["episode_return"])) + 20.0
