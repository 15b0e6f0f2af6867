"""The team's learner view, network and rollout (issue 25): the teammate rows, a warm-started
`attention_team` acting exactly as independent copies of the shipped attention policy, the team
rollout at K = 1 equal to the single-drone one, and `evaluate --drones`."""

import json

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass import nets
from jaxclass.nets.attention_team_policy import MATE_DIM as NET_MATE_DIM
from jaxclass.policies import handcrafted
from jaxclass.policies.by_name import resolve_policies
from jaxclass.policies.networks import TeamNetworkPolicy
from jaxclass.evaluation.rollout import assigned_views, run_episodes, run_team_episodes
from jaxclass.sim import EnvParams
from jaxclass.sim import observe as _observe
from jaxclass.sim.team import MATE_DIM, learner_step, team_reset
from jaxclass.sim.team import drone_view as _drone_view
from jaxclass.sim.team import learner_reset as _learner_reset
from jaxclass.train import warm_started
from jaxclass.cli import train as train_cli

TEAM = EnvParams(num_drones=2, min_targets=6, max_targets=6)
# compiled once: run eagerly, each of these dispatches op by op (a minute of the file's time)
learner_reset = jax.jit(_learner_reset, static_argnums=1)
observe = jax.jit(_observe, static_argnums=1)
drone_view = jax.jit(_drone_view, static_argnums=1)


def test_learner_observation_rows():
    obs, s = learner_reset(jax.random.PRNGKey(0), TEAM)
    f = TEAM.obs_dim
    assert obs.features.shape == (2, 7, f + 1) and obs.mask.shape == (2, 7)
    assert NET_MATE_DIM == MATE_DIM
    for k in range(2):
        np.testing.assert_array_equal(np.asarray(obs.features[k, :6, :f]),
                                      np.asarray(observe(drone_view(s, k), TEAM).features))
        assert np.all(np.asarray(obs.features[k, :6, f]) == 0) and float(obs.features[k, 6, f]) == 1.0
    # drone 1's teammate row is drone 0 in drone 1's frame
    rel = np.asarray(s.drone_pos[0] - s.drone_pos[1])
    c, sn = np.cos(-float(s.drone_yaw[1])), np.sin(-float(s.drone_yaw[1]))
    np.testing.assert_allclose(np.asarray(obs.features[1, 6, :2]),
                               np.array([c * rel[0] - sn * rel[1], sn * rel[0] + c * rel[1]]) / TEAM.obs_pos_scale,
                               atol=1e-5)
    obs2, s2, r, term, trunc, info = jax.jit(learner_step, static_argnums=3)(jax.random.PRNGKey(1), s,
                                                                              jnp.zeros(6), TEAM)
    assert obs2.features.shape == obs.features.shape and info["final_obs"].features.shape == obs.features.shape
    assert np.isfinite(float(r))


def test_warm_started_team_network_acts_as_independent_attention_copies():
    """Teammate attention starts at zero: the joint action is each drone's shipped-attention action."""
    config = nets.AttentionTeamConfig(init_from="attention")
    init, apply = nets.make("attention_team", config)
    params = warm_started(init, config)(jax.random.PRNGKey(0), TEAM.obs_dim)
    team_policy = TeamNetworkPolicy(apply, params)
    [single] = [p for p in resolve_policies("attention")[0].policies][:1]
    for seed in range(3):
        obs, s = learner_reset(jax.random.PRNGKey(seed), TEAM)
        joint = np.asarray(team_policy(jax.random.PRNGKey(0), obs, s, TEAM))
        for k in range(2):
            v = drone_view(s, k)
            np.testing.assert_allclose(joint[k], np.asarray(single(jax.random.PRNGKey(0), observe(v, TEAM), v, TEAM)),
                                       atol=2e-5)
    # a random start differs from it, and the mates' rows do reach the output once trained weights are not zero
    p2 = jax.tree_util.tree_map(lambda x: x, params)
    p2["mates"]["out"]["w"] = jnp.ones_like(p2["mates"]["out"]["w"]) * 0.1
    moved = np.asarray(TeamNetworkPolicy(apply, p2)(jax.random.PRNGKey(0), obs, s, TEAM))
    assert not np.allclose(moved, joint)
    with pytest.raises(ValueError, match="init_from must name an attention or attention_team policy"):
        warm_started(init, nets.AttentionTeamConfig(init_from="lstm"))


def test_pooled_critic_starts_as_the_mean_of_the_drones_values_and_sees_every_drone():
    """critic="pooled": the same actor, a value that starts equal to the mean of the drones' values (its
    output layer is zero) and, once trained, depends on the drones' codes jointly, not only on their mean."""
    mean_cfg, pooled_cfg = nets.AttentionTeamConfig(), nets.AttentionTeamConfig(critic="pooled")
    init_m, apply_m = nets.make("attention_team", mean_cfg)
    init_p, apply_p = nets.make("attention_team", pooled_cfg)
    pm, pp = init_m(jax.random.PRNGKey(3), TEAM.obs_dim), init_p(jax.random.PRNGKey(3), TEAM.obs_dim)
    jax.tree_util.tree_map(np.testing.assert_array_equal, pm, {k: v for k, v in pp.items() if k != "critic"})
    obs, _ = learner_reset(jax.random.PRNGKey(4), TEAM)
    out_m, out_p = apply_m(pm, obs.features, obs.mask), apply_p(pp, obs.features, obs.mask)
    for a, b in zip(out_m, out_p):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    # with a trained (non-zero) output layer the value moves, the actor does not, and the critic is a
    # function of the set of drones (the same value for the drones in another order)
    pp["critic"]["out"]["w"] = jnp.full_like(pp["critic"]["out"]["w"], 0.05)
    mean, log_std, v = apply_p(pp, obs.features, obs.mask)
    np.testing.assert_array_equal(np.asarray(mean), np.asarray(out_m[0]))
    np.testing.assert_array_equal(np.asarray(log_std), np.asarray(out_m[1]))
    assert abs(float(v) - float(out_m[2])) > 1e-3
    np.testing.assert_allclose(float(apply_p(pp, obs.features[::-1], obs.mask[::-1])[2]), float(v), rtol=1e-5)
    grad = jax.grad(lambda q: apply_p(q, obs.features, obs.mask)[2])(pp)
    assert float(jnp.abs(grad["critic"]["hidden"]["w"]).sum()) > 0
    with pytest.raises(ValueError, match="critic"):
        nets.AttentionTeamConfig(critic="centralised")


def test_a_team_warm_starts_from_a_trained_team_and_not_a_single_drone_network():
    """init_from=attention_team copies every block, the teammate block included (fine-tuning a team)."""
    from jaxclass.policies.networks import load_shipped

    config = nets.AttentionTeamConfig(init_from="attention_team", init_seed=1)
    init, _ = nets.make("attention_team", config)
    params = warm_started(init, config)(jax.random.PRNGKey(0), TEAM.obs_dim)
    shipped = jax.tree_util.tree_map(lambda x: np.asarray(x[1]), load_shipped("attention_team").params)
    jax.tree_util.tree_map(np.testing.assert_array_equal, params, shipped)
    single = nets.AttentionConfig(init_from="attention_team")
    init1, _ = nets.make("attention", single)
    with pytest.raises(ValueError, match="starts a team network only"):
        warm_started(init1, single)(jax.random.PRNGKey(0), TEAM.obs_dim)


def test_team_rollout_with_one_drone_equals_the_single_rollout():
    p1 = EnvParams(min_targets=5, max_targets=5)
    a = run_episodes(jax.random.PRNGKey(4), handcrafted, p1, 3, True)
    b = run_team_episodes(jax.random.PRNGKey(4), handcrafted, p1, 3, True)
    for k in ("num_classified", "classified_series", "misclassified_series", "episode_length"):
        np.testing.assert_array_equal(np.asarray(a[k]), np.asarray(b[k]))


def test_nearest_assignment_splits_the_targets():
    _, s = team_reset(jax.random.PRNGKey(2), TEAM.replace(num_drones=3))
    v = assigned_views(s, "nearest")
    act = np.asarray(v.active)
    assert act.shape == (3, 6)
    np.testing.assert_array_equal(act.sum(0), np.asarray(s.active).astype(int))  # each target to exactly one drone
    d = np.linalg.norm(np.asarray(s.target_pos)[None] - np.asarray(s.drone_pos)[:, None], axis=-1)
    np.testing.assert_array_equal(np.argmax(act, 0), np.argmin(d, 0))
    assert np.all(np.asarray(assigned_views(s, "none").active) == np.asarray(s.active)[None])


def test_team_assignment_and_the_drones_flag(tmp_path):
    """Sequential methods get the nearest-drone split, set policies and team policies every target;
    `--drones 0` is refused (the team rollout itself runs in test_train_a_team_then_evaluate_it)."""
    from jaxclass.cli.evaluate import main, team_assignment
    from jaxclass.policies import random_policy
    assert team_assignment(handcrafted) == "nearest" and team_assignment(random_policy) == "none"
    assert team_assignment(handcrafted, "none") == "none"
    assert team_assignment(TeamNetworkPolicy(None, {}), "nearest") == "none"
    with pytest.raises(SystemExit):
        main(["--policy", "random", "--targets", "3", "--drones", "0", "--out", str(tmp_path)])


TINY = ["--distill-steps", "0", "--phases", "512:2:3", "--num-envs", "8", "--rollout-steps", "32", "--minibatch-size", "128",
        "--num-epochs", "1", "--updates-per-chunk", "1", "--cpu-devices", "1"]


@pytest.mark.slow
def test_train_a_team_then_evaluate_it(tmp_path, capsys):
    """`python -m jaxclass.train --network attention_team --env num_drones=2`: trains from the
    shipped attention policy, writes a policy that `evaluate` flies as a team; the wrong pairings
    are refused with the fix named."""
    from jaxclass.cli import evaluate
    run = tmp_path / "team"
    assert train_cli.main(TINY + ["--network", "attention_team", "--env", "num_drones=2", "--net", "init_from=attention",
                              "--teacher", "", "--distill-steps", "0", "--out", str(run)]) == 0
    [named] = resolve_policies(str(run))
    assert isinstance(named.policies[0], TeamNetworkPolicy) and named.env.num_drones == 2
    out = tmp_path / "eval"
    assert evaluate.main(["--policy", f"{run},attention", "--drones", "2", "--targets", "4", "--episodes", "2",
                          "--time-s", "5", "--out", str(out)]) == 0
    res = json.loads((out / "results.json").read_text())
    assert res["env"]["num_drones"] == 2 and set(res["methods"]) == {"team", "attention"}
    cell = res["methods"]["attention"]["constant_velocity"]["4"]
    assert cell["drones"] == 2 and cell["assign"] == "none"
    capsys.readouterr()
    for args in (["--env", "num_drones=2"], ["--network", "attention_team"]):
        with pytest.raises(SystemExit):
            train_cli.main(TINY + args + ["--out", str(tmp_path / "bad")])
        assert "attention_team" in capsys.readouterr().err


@pytest.mark.slow
def test_render_a_team(tmp_path):
    """`render --drones 2` writes a GIF; a team's state is drawn with both drones' fields of view."""
    from jaxclass.cli import render
    out = tmp_path / "team.gif"
    assert render.main(["--policy", "handcrafted", "--drones", "2", "--targets", "3", "--max-steps", "3",
                        "--out", str(out)]) == 0
    assert out.exists() and out.stat().st_size > 0
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from jaxclass.viz.top_down import draw_top_down
    _, s = team_reset(jax.random.PRNGKey(0), TEAM)
    fig, ax = plt.subplots()
    draw_top_down(ax, s, TEAM)
    assert len(ax.patches) == 1 + 2 + 6  # walls, two fields of view, six targets
    plt.close(fig)
