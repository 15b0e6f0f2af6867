"""`python -m jaxclass.evaluate`: identical episodes per method, metrics by hand, outputs, errors."""

import json

import jax
import numpy as np
import pytest

from jaxclass.cli import evaluate
from jaxclass.policies import handcrafted, random_policy
from jaxclass.evaluation.rollout import run_episodes
from jaxclass.sim import EnvParams


def test_cell_metrics_by_hand():
    classified = np.array([[0, 1, 2, 2], [0, 0, 1, 3]])  # 2 episodes x 4 steps
    observed = np.array([[1, 2, 0, 0], [0, 1, 1, 2]])
    wrong = np.array([[0, 1, 1, 1], [0, 0, 0, 1]])  # episode 1's first label is wrong; episode 2's 3rd
    m = evaluate.cell_metrics(classified, np.array([2, 4]), np.array([1, 1]), observed, t_index=2,
                              misclassified_series=wrong)
    # at step index 2: 2/2 and 1/4 classified -> mean 62.5%; stderr = std([1, .25], ddof=1)/sqrt(2)
    assert m["pct_classified_at_t"] == pytest.approx(62.5)
    assert m["pct_classified_at_t_stderr"] == pytest.approx(100 * np.std([1, 0.25], ddof=1) / np.sqrt(2))
    # right at index 2: (2 - 1)/2 and (1 - 0)/4 -> mean 37.5%; wrong at index 2: 1 of 6 targets
    assert m["pct_correct_at_t"] == pytest.approx(37.5)
    assert m["pct_correct_at_t_stderr"] == pytest.approx(100 * np.std([0.5, 0.25], ddof=1) / np.sqrt(2))
    assert m["pct_misclassified_at_t"] == pytest.approx(100 * 1 / 6)
    assert m["pct_misclassified"] == pytest.approx(100 * 2 / 6)
    assert m["classified_over_time"] == [0.0, 0.5, 1.5, 2.5]
    assert m["correct_over_time"] == [0.0, 0.0, 1.0, 1.5]
    assert m["observed_over_time"] == [0.5, 1.5, 0.5, 1.0]


@pytest.mark.parametrize("error_rate", [pytest.param(0.0, marks=pytest.mark.slow), 1.0])  # 10 s each to compile
def test_right_labels_on_episodes_whose_readings_are_all_right_or_all_wrong(error_rate):
    """Two classes: with error_rate 1 every reading points to the other class, so every target
    classified is classified wrong (0% right); with 0 none is."""
    p = EnvParams(min_targets=3, max_targets=3, max_steps=80, error_rate=error_rate)
    s = {k: np.asarray(v) for k, v in run_episodes(jax.random.PRNGKey(7), handcrafted, p, 6, True).items()}
    assert s["classified_series"][:, -1].sum() >= 6  # the check means something: targets were classified
    m = evaluate.cell_metrics(s["classified_series"], s["num_targets"], s["num_misclassified"], s["observed_series"],
                              p.max_steps - 1, s["misclassified_series"])
    np.testing.assert_array_equal(s["misclassified_series"][:, -1], s["num_misclassified"])
    assert np.all(np.diff(s["misclassified_series"], axis=1) >= 0)
    if error_rate == 1.0:
        np.testing.assert_array_equal(s["misclassified_series"], s["classified_series"])
        assert m["pct_correct_at_t"] == 0.0 and m["pct_misclassified_at_t"] == m["pct_classified_at_t"] > 0
    else:
        assert s["misclassified_series"].max() == 0
        assert m["pct_correct_at_t"] == m["pct_classified_at_t"] > 0


def test_methods_share_episodes():
    p = EnvParams(min_targets=3, max_targets=3, max_steps=60)
    key = jax.random.PRNGKey(4)
    a = run_episodes(key, random_policy, p, 8, True)
    b = run_episodes(key, handcrafted, p, 8, True)
    np.testing.assert_array_equal(a["initial_target_pos"], b["initial_target_pos"])
    s = np.asarray(b["classified_series"])
    assert np.all(np.diff(s, axis=1) >= 0) and np.all(s <= 3)
    np.testing.assert_array_equal(s[:, -1], np.asarray(b["num_classified"]))


@pytest.mark.slow
def test_cli_with_builtin_and_trained_policies(tmp_path):
    # a run folder as `python -m jaxclass.train` leaves it (policy.npz; the trainer has its own tests)
    from jaxclass import nets
    from jaxclass.policies import save_policy
    run = tmp_path / "run"
    run.mkdir()
    init, _ = nets.make("deepsets")
    params = jax.tree_util.tree_map(lambda x: np.asarray(x)[None], init(jax.random.PRNGKey(0), EnvParams().obs_dim))
    save_policy(run / "policy.npz", "deepsets", EnvParams().obs_dim, params)
    out = tmp_path / "eval"
    assert evaluate.main(["--policy", f"random,handcrafted,{run}", "--targets", "1,2", "--episodes", "3",
                          "--dynamics", "constant_velocity", "--time-s", "10", "--out", str(out)]) == 0
    res = json.loads((out / "results.json").read_text())
    assert set(res["methods"]) == {"random", "handcrafted", "run"}
    cell = res["methods"]["handcrafted"]["constant_velocity"]["1"]
    assert len(cell["classified_over_time"]) == EnvParams().max_steps
    assert len(cell["correct_over_time"]) == EnvParams().max_steps and "pct_correct_at_t_stderr" in cell
    assert "% of targets classified right at 10 s" in (out / "results.md").read_text()
    for name in ("results.md", "pct_classified_vs_targets.png", "pct_correct_vs_targets.png",
                 "simultaneous_observations_2_targets.png", "classification_speed_2_targets.png",
                 "right_label_speed_2_targets.png"):
        assert (out / name).exists(), name


@pytest.mark.parametrize("args, needle", [
    (["--policy", "nosuch"], "neither a built-in"),
    (["--targets", "0"], "--targets must be integers >= 1"),
    (["--episodes", "0"], "--episodes must be >= 1"),
    (["--dynamics", "teleport"], "EnvParams.dynamics must be one of"),
])
def test_bad_arguments_exit_2(args, needle, capsys):
    with pytest.raises(SystemExit) as e:
        evaluate.main(args + ["--targets", "1"] if "--targets" not in args else args)
    assert e.value.code == 2
    assert needle in capsys.readouterr().err


def test_run_folder_without_policy_exits_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        evaluate.main(["--policy", str(tmp_path), "--targets", "1"])
    assert e.value.code == 2 and "policy.npz: no such file" in capsys.readouterr().err


def test_single_target_network_runs_sequentially():
    """A single_target run is wrapped in the sequential extension; its action equals the network's
    on the committed target's features alone."""
    from jaxclass import nets
    from jaxclass.policies import Sequential
    from jaxclass.sim import reset

    net = nets.make("single_target")
    init = net.init
    p = EnvParams(min_targets=4, max_targets=4)
    params = init(jax.random.PRNGKey(0), p.obs_dim)
    stacked = jax.tree_util.tree_map(lambda x: x[None], params)
    from jaxclass.policies import network_policies

    [pol] = network_policies("single_target", stacked)
    assert isinstance(pol, Sequential)
    obs, state = reset(jax.random.PRNGKey(1), p)
    a, j = pol(jax.random.PRNGKey(2), obs, state, p, jax.numpy.int32(3))
    assert int(j) == 3
    mean, _, _ = net.apply_one(params, obs.features[3])
    np.testing.assert_allclose(np.asarray(a), np.clip(np.asarray(mean), -1, 1), rtol=1e-5, atol=1e-6)


@pytest.mark.slow
def test_merge_joins_methods_of_the_same_grid_and_refuses_others(tmp_path, capsys):
    args = ["--targets", "1", "--episodes", "2", "--dynamics", "constant_velocity", "--time-s", "5"]
    assert evaluate.main(["--policy", "random", "--out", str(tmp_path / "a")] + args) == 0
    assert evaluate.main(["--policy", "handcrafted", "--out", str(tmp_path / "b")] + args) == 0
    assert evaluate.main(["--merge", f"{tmp_path / 'a'},{tmp_path / 'b'}", "--out", str(tmp_path / "m")]) == 0
    m = json.loads((tmp_path / "m" / "results.json").read_text())
    a = json.loads((tmp_path / "a" / "results.json").read_text())
    assert set(m["methods"]) == {"random", "handcrafted"}
    assert m["methods"]["random"] == a["methods"]["random"]
    assert "| handcrafted |" in (tmp_path / "m" / "results.md").read_text()
    assert evaluate.main(["--policy", "random", "--seed", "1", "--out", str(tmp_path / "c")] + args) == 0
    with pytest.raises(SystemExit) as e:
        evaluate.main(["--merge", f"{tmp_path / 'a'},{tmp_path / 'c'}", "--out", str(tmp_path / "n")])
    assert e.value.code == 2 and "differ in seed" in capsys.readouterr().err
    old = dict(a)  # a results.json from before content keys (episodes keyed by grid index)
    old.pop("cell_keys")
    (tmp_path / "old").mkdir()
    (tmp_path / "old" / "results.json").write_text(json.dumps(old))
    with pytest.raises(SystemExit) as e:
        evaluate.main(["--merge", f"{tmp_path / 'old'},{tmp_path / 'b'}", "--out", str(tmp_path / "o")])
    assert e.value.code == 2 and "differ in cell_keys" in capsys.readouterr().err


@pytest.mark.slow  # three grids of evaluations (about 50 s on a slow CPU)
def test_cells_are_keyed_by_content_not_by_their_place_in_the_grid():
    env = EnvParams(max_steps=24)
    run = lambda targets, dynamics: evaluate.evaluate({"handcrafted": [handcrafted]}, targets, dynamics, "first_order",
                                                      3, 5, 5.0, log=lambda *a, **k: None, env=env)
    alone = run([4], ["constant_velocity"])["methods"]["handcrafted"]
    grid = run([2, 4], ["social_forces", "constant_velocity"])["methods"]["handcrafted"]
    assert grid["constant_velocity"]["4"] == alone["constant_velocity"]["4"]
    # and the key does depend on each part of the content
    keys = [evaluate.cell_key(*c) for c in [(5, "constant_velocity", 4), (6, "constant_velocity", 4),
                                             (5, "social_forces", 4), (5, "constant_velocity", 3)]]
    assert len({tuple(np.asarray(jax.random.key_data(k)).ravel()) for k in keys}) == 4


def test_a_two_seed_method_reports_the_seeds_mean_curves_and_standard_error():
    """A method of two "seeds" (here two rules) on the same episodes: its %, curves and standard error are
    those of each episode's mean over the seeds, cross-checked against the two run alone."""
    env = EnvParams(max_steps=60)
    r = evaluate.evaluate({"both": [handcrafted, random_policy], "h": [handcrafted], "r": [random_policy]}, [3],
                          ["constant_velocity"], "first_order", 6, 11, 10.0, log=lambda *a, **k: None, env=env)
    both, h, rnd = (r["methods"][m]["constant_velocity"]["3"] for m in ("both", "h", "r"))
    assert h["pct_classified_at_t"] != rnd["pct_classified_at_t"]  # the check means something
    assert both["seeds"] == 2
    assert both["pct_classified_at_t"] == pytest.approx((h["pct_classified_at_t"] + rnd["pct_classified_at_t"]) / 2)
    for k in ("classified_over_time", "correct_over_time", "observed_over_time"):
        np.testing.assert_allclose(both[k], (np.array(h[k]) + np.array(rnd[k])) / 2)
    assert both["pct_classified_at_t_seed_std"] == pytest.approx(
        abs(h["pct_classified_at_t"] - rnd["pct_classified_at_t"]) / 2)
    params = env.replace(min_targets=3, max_targets=3, randomize_beliefs=False)
    key = evaluate.cell_key(11, "constant_velocity", 3)
    t = int(round(10.0 / params.dt)) - 1
    frac = [np.asarray(run_episodes(key, p, params, 6, True)["classified_series"])[:, t] / 3
            for p in (handcrafted, random_policy)]
    mean = (frac[0] + frac[1]) / 2
    assert both["pct_classified_at_t_stderr"] == pytest.approx(100 * np.std(mean, ddof=1) / np.sqrt(6))


def test_run_folders_of_the_same_name_are_told_apart_and_one_listed_twice_is_an_error(tmp_path):
    """runs/ft40/s0 and runs/sd/s0 are two methods (results are keyed by name: one silently replaced the other
    before), named by the shortest path tails that differ (of the path as written: a link is named by its own name); a policy
    listed twice is a clear error."""
    from jaxclass import nets
    from jaxclass.policies import save_policy
    from jaxclass.policies.by_name import PolicySpecError, resolve_policies

    init, _ = nets.make("deepsets")
    params = jax.tree_util.tree_map(lambda x: np.asarray(x)[None], init(jax.random.PRNGKey(0), EnvParams().obs_dim))
    runs = [tmp_path / "a" / "s0", tmp_path / "b" / "s0", tmp_path / "b" / "s1", tmp_path / "x" / "a" / "s9",
            tmp_path / "y" / "a" / "s9"]
    for run in runs:
        run.mkdir(parents=True)
        save_policy(run / "policy.npz", "deepsets", EnvParams().obs_dim, params)
    names = [p.name for p in resolve_policies(",".join(["handcrafted"] + [str(r) for r in runs]))]
    assert names == ["handcrafted", "a/s0", "b/s0", "s1", "x/a/s9", "y/a/s9"]
    # a link names the run it is (a symlink renames a run folder), and a link beside its target is one policy twice
    (tmp_path / "best").symlink_to(runs[1])
    assert [p.name for p in resolve_policies(f"{tmp_path}/best,{runs[0]}")] == ["best", "s0"]
    for spec, twice in ((f"{runs[0]},{tmp_path}/b/../a/s0", "'s0' twice"), ("handcrafted,handcrafted", "'handcrafted'"),
                        (f"{runs[1]},{tmp_path}/best", "'best' twice")):
        with pytest.raises(PolicySpecError, match=twice):
            resolve_policies(spec)
