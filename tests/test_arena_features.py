"""EnvParams.features = "arena" (issue 28): the 6 extra columns by hand and against a NumPy
reference, the paper's 9 columns unchanged beside them, and a paper-feature policy warm-starting
a 15-column network exactly (zero weights on the new columns, which still get gradients)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from conftest import make_state
from jaxclass import features as col
from jaxclass import files, nets
from jaxclass.policies import load_policy
from jaxclass.policies.by_name import command_line_env, resolve_policies
from jaxclass.policies.networks import load_shipped, save_policy
from jaxclass.sim import EnvParams, observe, reset, step
from jaxclass.train import warm_started

PAPER = EnvParams(min_targets=5, max_targets=8)
ARENA = PAPER.replace(features="arena")


def test_sizes_and_bad_value():
    assert PAPER.obs_dim == col.NUM_FEATURES == 9 and ARENA.obs_dim == col.NUM_ARENA_FEATURES == 15
    assert EnvParams().features == "paper"  # the paper's observation stays the default
    with pytest.raises(ValueError, match=r"EnvParams.features must be one of \('paper', 'arena'\), got 'walls'"):
        EnvParams(features="walls")


def test_arena_columns_by_hand():
    """Drone at (10, 40) m facing -y (yaw -pi/2) in the 50 m arena; a target at (45, 25) m."""
    s = make_state(ARENA, drone_pos=(10.0, 40.0), drone_yaw=-np.pi / 2, targets=[{"pos": (45.0, 25.0)}])
    f = np.asarray(observe(s, ARENA).features)
    np.testing.assert_allclose(f[0, col.TARGET_ARENA], [0.8, 0.0], atol=1e-6)
    np.testing.assert_allclose(f[0, col.DRONE_ARENA], [-0.6, 0.6], atol=1e-6)
    np.testing.assert_allclose(f[0, col.DRONE_YAW], [0.0, -1.0], atol=1e-6)
    # body frame (x forward = world -y): the target is 15 m ahead, 35 m to the left
    np.testing.assert_allclose(f[0, col.REL_POS], [1.5, 3.5], atol=1e-5)
    assert np.all(f[1:] == 0)  # padded rows stay zero


@pytest.mark.parametrize("seed", range(3))
def test_arena_columns_match_numpy_along_an_episode(seed):
    """Over 12 random steps: columns 0-8 equal the paper observation of the same state, 9-14 a NumPy
    reference, every row of the drone's columns the same, padded rows zero."""
    key = jax.random.PRNGKey(seed)
    _, s = reset(key, ARENA)
    go = jax.jit(lambda k, st, a: step(k, st, a, ARENA))
    for t in range(12):
        f = np.asarray(observe(s, ARENA).features)
        active = np.asarray(s.active)
        np.testing.assert_array_equal(f[:, :col.NUM_FEATURES], np.asarray(observe(s, PAPER).features))
        half = ARENA.arena_size / 2
        pos, drone, yaw = np.asarray(s.target_pos, np.float64), np.asarray(s.drone_pos), float(s.drone_yaw)
        np.testing.assert_allclose(f[active, col.TARGET_ARENA], pos[active] / half - 1, atol=1e-5)
        np.testing.assert_allclose(f[active, col.DRONE_ARENA], np.tile(drone / half - 1, (active.sum(), 1)), atol=1e-5)
        np.testing.assert_allclose(f[active, col.DRONE_YAW], np.tile([np.cos(yaw), np.sin(yaw)], (active.sum(), 1)),
                                   atol=1e-5)
        assert np.all(np.abs(f[active, 9:13]) <= 1 + 1e-5)  # inside the walls
        assert np.all(f[~active] == 0)
        key, k_a, k_s = jax.random.split(key, 3)
        _, s, *_ = go(k_s, s, jax.random.uniform(k_a, (3,), minval=-1, maxval=1))


def _network(init_from):
    config = nets.AttentionConfig(init_from=init_from)
    init, apply = nets.make("attention", config)
    return warm_started(init, config)(jax.random.PRNGKey(3), ARENA.obs_dim), apply


def test_paper_policy_starts_an_arena_network_exactly():
    params, apply = _network("attention")
    base = load_shipped("attention")
    base_params = jax.tree_util.tree_map(lambda x: x[0], base.params)
    for k in ("q", "k", "v"):
        assert params["sab"][k]["w"].shape == (15, 64)
        assert np.all(np.asarray(params["sab"][k]["w"][9:]) == 0)
    _, base_apply = nets.make("attention", base.network_config)
    grads = []
    for seed in range(3):
        _, s = reset(jax.random.PRNGKey(10 + seed), ARENA)
        o = observe(s, ARENA)
        out = apply(params, o.features, o.mask)
        ref = base_apply(base_params, o.features[:, :9], o.mask)
        jax.tree_util.tree_map(lambda a, b: np.testing.assert_allclose(np.asarray(a), np.asarray(b), atol=1e-5),
                               out, ref)
        mean = lambda p: jnp.sum(jax.tree_util.tree_leaves(apply(p, o.features, o.mask))[0])
        grads.append(np.asarray(jax.grad(mean)(params)["sab"]["q"]["w"][9:]))
    assert np.max(np.abs(grads)) > 1e-6  # the new columns are learnable from the first update


def test_arena_policy_file_records_its_environment(tmp_path):
    """A run's policy file says features='arena': evaluate flies it on that observation, and an arena
    policy cannot start a network with fewer columns."""
    params, _ = _network("attention")
    run = tmp_path / "run"
    run.mkdir()
    save_policy(run / files.POLICY_FILE, "attention", ARENA.obs_dim, jax.tree_util.tree_map(lambda x: x[None], params),
                nets.AttentionConfig(), env=ARENA)
    assert load_policy(run / files.POLICY_FILE).env.features == "arena"
    env, recorded = command_line_env(resolve_policies(str(run)), [])
    assert recorded and env.features == "arena" and env.obs_dim == 15
    config = nets.AttentionConfig(init_from=str(run))
    init, _ = nets.make("attention", config)
    with pytest.raises(ValueError, match="reads 15 feature columns, this environment gives 9"):
        warm_started(init, config)(jax.random.PRNGKey(0), PAPER.obs_dim)


def test_policies_of_two_feature_sets_in_one_run_fail_clearly(tmp_path):
    run = tmp_path / "arena_run"
    run.mkdir()
    params, _ = _network("attention")
    save_policy(run / files.POLICY_FILE, "attention", ARENA.obs_dim, jax.tree_util.tree_map(lambda x: x[None], params),
                nets.AttentionConfig(), env=ARENA)
    with pytest.raises(ValueError, match=r"arena_run read EnvParams.features='arena', this run gives 'paper'"):
        command_line_env(resolve_policies(f"attention,{run}"), [])
    with pytest.raises(ValueError, match=r"attention read EnvParams.features='paper', this run gives 'arena'"):
        command_line_env(resolve_policies(f"{run},attention"), [])
    env, _ = command_line_env(resolve_policies(f"handcrafted,{run}"), [])  # built-ins read the state, any set
    assert env.features == "arena"


def test_the_feature_set_leaves_the_episodes_alone_and_results_merge(tmp_path):
    """The same episodes whatever the observation: a rule that reads the state scores the same
    under both sets, and results of the two merge (a paper and an arena policy side by side)."""
    import json

    from jaxclass.cli import evaluate

    args = ["--policy", "handcrafted", "--targets", "3", "--episodes", "2", "--dynamics", "constant_velocity",
            "--time-s", "10"]
    assert evaluate.main(args + ["--out", str(tmp_path / "p")]) == 0
    assert evaluate.main(args + ["--env", "features=arena", "--out", str(tmp_path / "a")]) == 0
    read = lambda d: json.loads((tmp_path / d / "results.json").read_text())["methods"]["handcrafted"]
    assert read("p") == read("a")
    (tmp_path / "a" / "results.json").write_text((tmp_path / "a" / "results.json").read_text().replace(
        '"handcrafted"', '"handcrafted_arena"'))
    assert evaluate.main(["--merge", f"{tmp_path / 'p'},{tmp_path / 'a'}", "--out", str(tmp_path / "m")]) == 0
