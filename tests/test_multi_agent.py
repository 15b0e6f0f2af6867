"""The team's multi-agent interfaces (issue 25): the JaxMARL-style `TeamEnv` (per-agent dicts,
pure and jittable, equal to `team_step`) and the PettingZoo `ParallelEnv` (PettingZoo's own
`parallel_api_test`, and the same episode as the functional API for the same keys)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass.wrappers.multi_agent import TeamEnv
from jaxclass.sim import EnvParams
from jaxclass.sim.team import team_reset, team_step

PARAMS = EnvParams(num_drones=2, min_targets=3, max_targets=3, max_steps=12)
_reset = jax.jit(team_reset, static_argnums=1)
_step = jax.jit(team_step, static_argnums=3)


@pytest.mark.slow
def test_team_env_dicts_equal_the_team_step():
    env = TeamEnv(PARAMS)
    assert env.agents == ["drone_0", "drone_1"] and env.num_agents == 2
    key = jax.random.PRNGKey(0)
    obs, state = jax.jit(env.reset)(key)
    _, ref = _reset(key, PARAMS)
    np.testing.assert_array_equal(np.asarray(state.drone_pos), np.asarray(ref.drone_pos))
    assert obs["drone_1"]["features"].shape == (3, PARAMS.obs_dim) and obs["drone_1"]["mates"].shape == (1, 6)
    step = jax.jit(env.step)
    for i in range(15):  # past max_steps: the auto-reset runs
        k = jax.random.PRNGKey(10 + i)
        acts = {"drone_0": jnp.array([0.5, 0.0, 0.1]), "drone_1": jnp.array([-0.3, 0.2, 0.0])}
        o_ref, s_ref, r_ref, term, trunc, _ = _step(k, state, env.joint_action(acts), PARAMS)
        obs, state, rewards, dones, infos = step(k, state, acts)
        np.testing.assert_array_equal(np.asarray(state.belief), np.asarray(s_ref.belief))
        np.testing.assert_array_equal(np.asarray(obs["drone_1"]["features"]), np.asarray(o_ref.features[1]))
        assert float(rewards["drone_0"]) == float(rewards["drone_1"]) == float(r_ref)
        assert bool(dones["__all__"]) == bool(term | trunc) == bool(dones["drone_0"])
        if bool(infos["truncated"]):
            assert i == PARAMS.max_steps - 1
    with pytest.raises(KeyError, match="drone_1"):
        env.step(key, state, {"drone_0": jnp.zeros(3)})


def test_pettingzoo_parallel_api():
    pytest.importorskip("pettingzoo")
    from pettingzoo.test import parallel_api_test
    from jaxclass.wrappers.pettingzoo_env import TeamParallelEnv, flat_agent_obs

    env = TeamParallelEnv(PARAMS)
    parallel_api_test(env, num_cycles=30)
    # the same episode as the functional API with the documented keys
    obs, _ = env.reset(seed=5)
    k_reset, key = jax.random.split(jax.random.PRNGKey(5))
    tobs, state = _reset(k_reset, PARAMS)
    np.testing.assert_array_equal(obs["drone_1"], flat_agent_obs(tobs, 1))
    act = {"drone_0": np.array([0.2, 0.1, 0.0], np.float32), "drone_1": np.array([0.0, -0.4, 0.3], np.float32)}
    obs, rewards, *_ = env.step(act)
    key, k = jax.random.split(key)
    tobs, state, r, *_ = _step(k, state, jnp.stack([act["drone_0"], act["drone_1"]]), PARAMS)
    np.testing.assert_array_equal(obs["drone_0"], flat_agent_obs(tobs, 0))
    assert rewards["drone_0"] == pytest.approx(float(r))
    assert env.observation_space("drone_0").shape == obs["drone_0"].shape
