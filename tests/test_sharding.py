"""Data parallelism (jaxclass.ppo.sharding): the maths of a split minibatch, the sharded stage on
2 devices, and the same run as 2 local processes (jax.distributed), resumed."""

import os
import subprocess
import sys
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass.ppo.losses import Batch, ppo_loss


def test_split_minibatch_gradient_equals_the_whole_minibatch():
    """Two devices' halves, advantages standardised with the global moments and gradients
    averaged (pmean), give the gradient and loss of the whole minibatch on one device."""
    def apply(p, features, mask):  # a small network: the loss and its reductions are under test
        h = jnp.tanh(jnp.sum(jnp.where(mask[:, None], features @ p["w"], 0.0), axis=0))
        return h[:3], p["log_std"], jnp.sum(h * p["v"])

    kp = jax.random.split(jax.random.PRNGKey(0), 2)
    params = {"w": jax.random.normal(kp[0], (9, 4)), "log_std": jnp.full((3,), -0.5), "v": jax.random.normal(kp[1], (4,))}
    ks = jax.random.split(jax.random.PRNGKey(1), 6)
    b = 16
    batch = Batch(features=jax.random.normal(ks[0], (b, 3, 9)), mask=jnp.arange(3)[None] < jnp.array([1, 2, 3, 3] * 4)[:, None],
                  action=jax.random.normal(ks[1], (b, 3)), log_prob=jax.random.normal(ks[2], (b,)) - 3.0,
                  old_mean=0.1 * jax.random.normal(ks[3], (b, 3)), old_log_std=jnp.full((b, 3), -0.5),
                  advantage=3.0 + 2.0 * jax.random.normal(ks[4], (b,)), target=jax.random.normal(ks[5], (b,)))
    loss = lambda p, bt, axis=None: ppo_loss(p, apply, bt, 0.2, 0.3, 1.0, 1000.0, 0.001, axis)
    (whole, _), g_whole = jax.value_and_grad(loss, has_aux=True)(params, batch)
    halves = jax.tree_util.tree_map(lambda x: x.reshape((2, b // 2) + x.shape[1:]), batch)

    def per_device(bt):
        (value, _), g = jax.value_and_grad(loss, has_aux=True)(params, bt, "data")
        return jax.lax.pmean((value, g), "data")

    split, g_split = jax.vmap(per_device, axis_name="data")(halves)
    np.testing.assert_allclose(np.asarray(split), float(whole), rtol=1e-5)
    for a, c in zip(jax.tree_util.tree_leaves(g_whole), jax.tree_util.tree_leaves(g_split)):
        np.testing.assert_allclose(np.asarray(c)[0], np.asarray(c)[1])  # replicated
        np.testing.assert_allclose(np.asarray(c)[0], np.asarray(a), rtol=1e-4, atol=1e-6)


TINY = ["--distill-steps", "0", "--network", "single_target", "--phases", "128:1:2", "--num-envs", "4", "--rollout-steps", "8",
        "--minibatch-size", "8", "--num-epochs", "1", "--updates-per-chunk", "2"]


def _train(args, devices=1, timeout=400):
    env = dict(os.environ, JAX_PLATFORMS="cpu")
    if devices > 1:
        env["XLA_FLAGS"] = f"{env.get('XLA_FLAGS', '')} --xla_force_host_platform_device_count={devices}".strip()
    p = subprocess.run([sys.executable, "-m", "jaxclass.train", *args], env=env, capture_output=True, text=True,
                       timeout=timeout)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    return p.stdout


def _params(run: Path):
    from jaxclass.policies import load_policy  # the loader users call

    return load_policy(run / "policy.npz").params


def test_one_devices_share_of_the_batch_is_computed_in_one_place():
    """`PPOConfig.per_device`: what each of D devices steps and learns from; D shares make the whole."""
    from jaxclass.ppo import PPOConfig
    from jaxclass.ppo.trainer import check_shards

    config = PPOConfig(num_envs=48, rollout_steps=16, minibatch_size=96)
    for d in (1, 2, 3, 4, 6, 8, 12, 16, 24, 48):
        check_shards(config, d)
        envs, minibatch, samples = config.per_device(d)
        assert (envs * d, minibatch * d, samples * d) == (48, 96, 48 * 16) and samples == envs * 16
    with pytest.raises(ValueError, match="multiple of the number of devices"):
        check_shards(config, 5)


@pytest.mark.slow
def test_two_local_processes_equal_one_process_with_two_devices_and_resume(tmp_path):
    one = _train(TINY + ["--out", str(tmp_path / "one")], devices=2)
    assert "2 device(s)" in one
    first = _train(TINY + ["--out", str(tmp_path / "two"), "--local-processes", "2", "--stop-after", "2"])
    assert "2 device(s), 2 processes" in first and "stopped after 2 updates" in first
    assert not (tmp_path / "two" / "policy.npz").exists()
    second = _train(["--resume", str(tmp_path / "two"), "--local-processes", "2"])
    assert "resuming" in second
    a, b = _params(tmp_path / "one"), _params(tmp_path / "two")
    leaves_a, leaves_b = jax.tree_util.tree_leaves(a), jax.tree_util.tree_leaves(b)
    assert len(leaves_a) == len(leaves_b) > 0
    for x, y in zip(leaves_a, leaves_b):
        np.testing.assert_allclose(np.asarray(x), np.asarray(y), rtol=1e-5, atol=1e-6)
    rows = (tmp_path / "two" / "metrics.jsonl").read_text().splitlines()
    assert len(rows) == 4 == len((tmp_path / "one" / "metrics.jsonl").read_text().splitlines())
