"""The public step: jit + vmap, determinism, one trace, auto-reset, reward, NaN safety, padding."""

import chex
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from conftest import OPTIMISED, make_state, reset_batch
from jaxclass.sim import EnvParams, StepNoise, conflate, draw_noise, normalized_entropy, observe, reset, step, transition

P = EnvParams()
jstep = jax.jit(step)
jreset = jax.jit(reset)  # eager reset dispatches op by op: seconds per call
jtransition = jax.jit(transition)


def _rollout(key, params, n_envs, n_steps):
    """Random-action rollout; actions are sometimes NaN / inf / far out of range."""
    k0, key = jax.random.split(key)
    obs, state = reset_batch(jax.random.split(k0, n_envs), params)

    def body(carry, k):
        state = carry
        ka, kb, ks = jax.random.split(k, 3)
        a = jax.random.uniform(ka, (n_envs, 3), minval=-3.0, maxval=3.0)
        bad = jax.random.uniform(kb, (n_envs, 3))
        a = jnp.where(bad < 0.02, jnp.nan, jnp.where(bad > 0.98, jnp.inf, a))
        obs, state, r, term, trunc, info = jax.vmap(step, in_axes=(0, 0, 0, None))(
            jax.random.split(ks, n_envs), state, a, params)
        finite = jnp.all(jnp.stack([jnp.all(jnp.isfinite(x)) for x in jax.tree_util.tree_leaves((obs, state, r))]))
        return state, (finite, r, term, trunc, info)

    return jax.lax.scan(body, state, jax.random.split(key, n_steps))


rollout = jax.jit(_rollout, static_argnums=(1, 2, 3), compiler_options=OPTIMISED)  # 1024 x 450 steps: runtime-bound
small_rollout = jax.jit(_rollout, static_argnums=(1, 2, 3))  # small shapes are compile-bound: the tests' level 0


@pytest.fixture(scope="module")
def long_rollout():
    return rollout(jax.random.PRNGKey(0), P, 1024, 450)


# the 1024 x 450-step rollout is runtime-bound (about 45 s on a slow CPU): its two checks run in the slow run (CI
# runs it); non-finite actions at small shapes stay in the default run (test_quadrotor_env, test_team)
@pytest.mark.slow
def test_jit_vmap_1024_episodes_no_nan(long_rollout):
    state, (finite, r, term, trunc, info) = long_rollout
    assert bool(jnp.all(finite))
    b = np.asarray(state.belief)
    np.testing.assert_allclose(b.sum(-1), 1.0, rtol=1e-5)
    # 450 > max_steps: every episode ended at least once, by time limit or by success
    ended = np.asarray(term | trunc).any(0)
    assert ended.all()
    assert np.asarray(trunc).any()
    assert int(np.asarray(info["num_classified"]).max()) > 0


@pytest.mark.slow
def test_info_statistics_are_consistent(long_rollout):
    _, (_, r, term, trunc, info) = long_rollout
    info = jax.tree_util.tree_map(np.asarray, info)
    for key in ("num_classified", "num_misclassified", "num_observed_unclassified", "time_s", "done"):
        assert key in info
    assert np.all(info["num_misclassified"] <= info["num_classified"])
    assert np.all(info["num_classified"] <= info["num_targets"])
    np.testing.assert_allclose(info["time_s"], info["episode_length"] * P.dt)
    assert np.all(info["done"] == (np.asarray(term) | np.asarray(trunc)))
    # episodes that ended by time limit lasted exactly max_steps
    assert np.all(info["episode_length"][np.asarray(trunc)] == P.max_steps)
    assert np.all(info["classified_fraction"][np.asarray(term)] == 1.0)


def test_same_key_same_result():
    a = small_rollout(jax.random.PRNGKey(7), P, 8, 30)
    b = small_rollout(jax.random.PRNGKey(7), P, 8, 30)
    c = small_rollout(jax.random.PRNGKey(8), P, 8, 30)
    chex.assert_trees_all_equal(a, b)
    assert not np.array_equal(np.asarray(a[0].drone_pos), np.asarray(c[0].drone_pos))


def test_one_trace_per_params():
    @chex.assert_max_traces(n=2)
    def fn(key, state, action, params):
        return step(key, state, action, params)

    jitted = jax.jit(fn)
    _, s = jreset(jax.random.PRNGKey(0), P)
    for i in range(3):  # equal params, even a fresh but equal instance, reuse the compilation
        jitted(jax.random.PRNGKey(i), s, jnp.zeros(3), EnvParams())
    q = EnvParams(max_targets=5)
    _, s5 = jreset(jax.random.PRNGKey(0), q)
    jitted(jax.random.PRNGKey(0), s5, jnp.zeros(3), q)  # second params: one more trace
    with pytest.raises(AssertionError):
        jitted(jax.random.PRNGKey(0), s5, jnp.zeros(3), q.replace(dt=0.5))


def test_truncation_auto_resets():
    _, s = jreset(jax.random.PRNGKey(1), P)
    s = s.replace(time_step=jnp.asarray(P.max_steps - 1, jnp.int32), episode_return=jnp.asarray(-7.0))
    obs, s2, r, term, trunc, info = jstep(jax.random.PRNGKey(2), s, jnp.zeros(3), P)
    assert bool(trunc) and not bool(term) and bool(info["done"])
    assert int(s2.time_step) == 0 and float(s2.episode_return) == 0.0
    assert int(info["episode_length"]) == P.max_steps
    np.testing.assert_allclose(float(info["episode_return"]), -7.0 + float(r), rtol=1e-6)
    assert not bool(jnp.any(s2.classified))
    # final_obs is the observation of the reached (truncated) state, not of the fresh one
    k_noise, _ = jax.random.split(jax.random.PRNGKey(2))
    reached = jtransition(s, jnp.zeros(3), draw_noise(k_noise, P), P)[0]
    np.testing.assert_allclose(info["final_obs"].features, observe(reached, P).features, atol=1e-5)
    np.testing.assert_allclose(obs.features, observe(s2, P).features, atol=1e-5)
    assert not np.allclose(obs.features, info["final_obs"].features)


def _one_target_state(belief0, params=P):
    b = np.full((params.max_targets, params.num_classes), 0.5, np.float32)
    b[0] = belief0
    return make_state(params, drone_pos=(20.0, 25.0), targets=[{"pos": (24.0, 25.0), "heading": np.pi, "cls": 1}],
                      belief=b)


def test_reward_eq5_by_hand_and_termination():
    s = _one_target_state([0.06, 0.94])
    action = jnp.array([0.5, -0.25, 0.1])
    noise = StepNoise(wrong_u=jnp.full((P.max_targets,), 0.9))
    s2, r, term, trunc, info = jtransition(s, action, noise, P)
    assert bool(term) and not bool(trunc)
    assert bool(s2.classified[0]) and int(info["num_classified"]) == 1 and int(info["num_misclassified"]) == 0
    # by hand: R_H + R_l + R_J - R_t - R_a (eq. 5), entropies in bits for C = 2
    def h2(p):
        return float(-(p * np.log2(p)).sum())
    b1 = np.asarray(s2.belief[0], np.float64)
    dx, dy, dyaw = 0.5 * P.v_max * P.dt, -0.25 * P.v_max * P.dt, 0.1 * P.yaw_rate_max * P.dt
    expected = (P.w_H * (h2(np.array([0.06, 0.94])) - h2(b1)) + P.w_l + P.w_J - P.w_t
                - P.w_a * (np.hypot(dx, dy) + abs(dyaw)))
    np.testing.assert_allclose(float(r), expected, rtol=1e-4)
    # the fused belief is the conflation of prior and reading
    np.testing.assert_allclose(s2.belief[0], conflate(jnp.array([0.06, 0.94]), s2.measurement[0]), rtol=1e-5)
    # through `step`, the terminal step resets the episode
    _, s3, _, term3, _, info3 = jstep(jax.random.PRNGKey(0), s, action, P)
    assert bool(info3["done"]) and int(s3.time_step) == 0


def test_classified_beliefs_are_frozen():
    b = np.full((P.max_targets, 2), 0.5, np.float32)
    b[0] = [0.02, 0.98]
    s = make_state(P, targets=[{"pos": (29.0, 25.0), "heading": np.pi}, {"pos": (40.0, 40.0)}], belief=b,
                   classified=np.arange(P.max_targets) == 0)
    s2, r, term, _, info = jtransition(s, jnp.zeros(3), StepNoise(wrong_u=jnp.full((P.max_targets,), 0.9)), P)
    np.testing.assert_array_equal(s2.belief[0], s.belief[0])
    assert not bool(term) and int(info["num_misclassified"]) == 1  # true class 0, belief says 1


@pytest.mark.parametrize("bad", [jnp.nan, jnp.inf, -jnp.inf])
def test_non_finite_action_means_stay(bad):
    s = _one_target_state([0.5, 0.5])
    s2, r, *_ = jtransition(s, jnp.array([bad, 0.3, bad]), StepNoise(wrong_u=jnp.full((P.max_targets,), 0.9)), P)
    assert np.isfinite(float(r))
    np.testing.assert_allclose(s2.drone_pos, [20.0, 25.0 + 0.3 * P.v_max * P.dt], atol=1e-6)
    assert float(s2.drone_yaw) == 0.0


def test_drone_clipped_to_arena():
    s = make_state(P, drone_pos=(49.9, 0.1), drone_yaw=0.0, targets=[{"pos": (10.0, 10.0)}])
    s2, *_ = jtransition(s, jnp.array([1.0, -1.0, 0.0]), StepNoise(wrong_u=jnp.ones(P.max_targets)), P)
    np.testing.assert_allclose(s2.drone_pos, [50.0, 0.0], atol=1e-6)


def test_padding_does_not_change_what_active_targets_see():
    targets = [{"pos": (24.0, 25.0), "heading": np.pi, "cls": 1},
               {"pos": (26.0, 22.0), "vel": (0.5, 1.0)},
               {"pos": (27.0, 25.2), "vel": (-1.0, 0.0), "cls": 1}]
    outs = []
    for m in (3, 9):
        p = EnvParams(max_targets=m)
        s = make_state(p, drone_pos=(20.0, 25.0), targets=targets)
        obs, s0 = None, s
        key = jax.random.PRNGKey(5)
        rewards = []
        for i in range(6):
            key, k = jax.random.split(key)
            obs, s0, r, *_ = jstep(k, s0, jnp.array([0.3, 0.0, 0.05]), p)
            rewards.append(float(r))
        outs.append((np.asarray(obs.features[:3]), np.asarray(s0.belief[:3]), rewards, np.asarray(obs.mask)))
    np.testing.assert_allclose(outs[0][0], outs[1][0], atol=1e-6)
    np.testing.assert_allclose(outs[0][1], outs[1][1], atol=1e-6)
    np.testing.assert_allclose(outs[0][2], outs[1][2], atol=1e-5)
    assert outs[1][3].tolist() == [True] * 3 + [False] * 6
    assert not np.allclose(outs[0][1], 0.5)  # the scenario produced evidence


def test_observation_features_by_hand():
    s = make_state(P, drone_pos=(20.0, 25.0), drone_yaw=np.pi / 2,
                   targets=[{"pos": (20.0, 30.0), "vel": (1.0, 0.0)}])
    o = observe(s, P)
    f = np.asarray(o.features[0])
    from jaxclass import features as col  # the named columns the networks read
    assert f.shape == (col.NUM_FEATURES,) == (P.obs_dim,)
    # 5 m straight ahead in the body frame; moving to the drone's right (-y); facing right
    np.testing.assert_allclose(f[col.REL_POS], [0.5, 0.0], atol=1e-6)
    np.testing.assert_allclose(f[col.REL_VEL], [0.0, -0.5], atol=1e-6)
    np.testing.assert_allclose(f[col.FACING], [0.0, -1.0], atol=1e-6)
    np.testing.assert_allclose(f[[col.BELIEF_ENTROPY, col.MEASUREMENT_ENTROPY, col.CLASSIFIED]], [1.0, 1.0, 0.0],
                               atol=1e-6)
    assert np.all(np.asarray(o.features[1:]) == 0) and o.mask.tolist() == [True] + [False] * (P.max_targets - 1)
    np.testing.assert_allclose(float(normalized_entropy(jnp.array([0.5, 0.5]))), 1.0)


def test_state_types_are_stable_so_a_step_loop_traces_once():
    """reset and step return identical dtypes and weak types: no retrace after the first step."""
    def sig(tree):
        return jax.tree_util.tree_map(lambda a: (a.shape, a.dtype, a.weak_type), tree)

    for params in (P, P.replace(randomize_beliefs=True, num_classes=3)):
        obs, s = jreset(jax.random.PRNGKey(0), params)
        obs2, s2, *_ = jstep(jax.random.PRNGKey(1), s, jnp.zeros(3), params)
        assert sig(s) == sig(s2) and sig(obs) == sig(obs2)

    @jax.jit
    @chex.assert_max_traces(n=1)
    def loop_step(key, state):
        return step(key, state, jnp.zeros(3), P)[1]

    _, s = jreset(jax.random.PRNGKey(0), P)
    for i in range(3):
        s = loop_step(jax.random.PRNGKey(i), s)
