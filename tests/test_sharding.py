"""The update sharded over 2 (forced host) devices equals the 1-device update."""

import os
import subprocess
import sys
import textwrap

SCRIPT = textwrap.dedent("""
    import jax, numpy as np
    assert jax.local_device_count() == 2, jax.devices()
    from jaxclass import nets
    from jaxclass.ppo import Phase, PPOConfig, make_trainer
    from jaxclass.ppo.sharding import data_mesh, shard_train_state
    from jaxclass.sim import EnvParams, reset, step_batch
    cfg = PPOConfig(phases=(Phase(1, 1, 3),), num_envs=16, rollout_steps=16, minibatch_size=64, num_epochs=2,
                    updates_per_chunk=2)
    init, apply = nets.make("deepsets")
    tr = make_trainer(cfg, EnvParams(min_targets=1, max_targets=3), reset, apply, init, 9, step_batch=step_batch)
    chunk = jax.jit(jax.vmap(tr.update_chunk))
    ts = jax.jit(jax.vmap(tr.init))(jax.random.split(jax.random.PRNGKey(0), 1))
    one, m1 = chunk(ts)
    sharded = shard_train_state(ts, data_mesh())
    assert len(sharded.env_state.target_pos.sharding.device_set) == 2
    two, m2 = chunk(sharded)
    assert len(two.env_state.target_pos.sharding.device_set) == 2
    for a, b in zip(jax.tree_util.tree_leaves(one.params), jax.tree_util.tree_leaves(two.params)):
        np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(np.asarray(m1["loss"]), np.asarray(m2["loss"]), rtol=1e-5, atol=1e-5)
    print("SHARDED-OK")
""")


def test_two_device_update_equals_one_device():
    env = dict(os.environ, XLA_FLAGS="--xla_force_host_platform_device_count=2", JAX_PLATFORMS="cpu")
    p = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and "SHARDED-OK" in p.stdout, p.stdout[-3000:] + p.stderr[-3000:]
