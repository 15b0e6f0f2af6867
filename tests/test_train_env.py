"""The training config owns the environment and the network config end to end: `--env` and `--net`
on the command line, saved in config.json and policy.npz, rebuilt by `--resume`, `evaluate` and
`render` (issue 14, part 2)."""

import json

import jax
import numpy as np
import pytest

from jaxclass import files, nets, train
from jaxclass.cli import train as train_cli
from jaxclass.cli import evaluate
from jaxclass.cli import render
from jaxclass.policies import load_policy
from jaxclass.sim import EnvParams
from scripts.build_pose_library import build_library

TINY = ["--distill-steps", "0", "--phases", "1024:1:2", "--num-envs", "16", "--rollout-steps", "32", "--minibatch-size", "256",
        "--num-epochs", "1", "--updates-per-chunk", "1", "--cpu-devices", "1"]


@pytest.mark.slow
def test_social_forces_and_a_network_config_from_train_to_evaluate_and_render(tmp_path, capsys):
    run = tmp_path / "run"
    assert train_cli.main(TINY + ["--network", "attention", "--env", "dynamics=social_forces", "--env", "social.v0=3.0",
                              "--net", "num_heads=2", "--net", "head_dim=8", "--out", str(run)]) == 0
    assert "environment: dynamics='social_forces'" in capsys.readouterr().out
    saved = json.loads((run / "config.json").read_text())
    assert saved["env"]["dynamics"] == "social_forces" and saved["env"]["social"]["v0"] == 3.0
    assert saved["network"]["config"] == {**saved["network"]["config"], "num_heads": 2, "head_dim": 8}
    assert train.TrainConfig.from_dict(saved).env.social.v0 == 3.0

    trained = load_policy(run / "policy.npz")  # the header rebuilds the network and the environment
    assert trained.network_config == nets.AttentionConfig(num_heads=2, head_dim=8)
    assert trained.env.dynamics == "social_forces" and trained.env.social.v0 == 3.0
    assert not trained.env.randomize_beliefs  # belief randomisation is for training only
    leaf = jax.tree_util.tree_leaves(trained.params)[0]
    assert leaf.shape[0] == 1
    default_init, _ = nets.make("attention")
    with pytest.raises(files.ArtifactError):  # the default network does not fit: the config matters
        files.load_tree(run / "policy.npz", default_init(jax.random.PRNGKey(0), EnvParams().obs_dim), leading_axis=True)

    out = tmp_path / "eval"
    assert evaluate.main(["--policy", str(run), "--targets", "2", "--episodes", "2", "--time-s", "5",
                          "--out", str(out)]) == 0
    assert "(recorded by the trained policy); dynamics social_forces" in capsys.readouterr().out
    res = json.loads((out / "results.json").read_text())
    assert res["dynamics"] == ["social_forces"]  # the saved environment, not the paper's pair
    assert res["env"]["social"]["v0"] == 3.0

    gif = tmp_path / "e.gif"
    assert render.main(["--policy", str(run), "--targets", "2", "--max-steps", "3", "--out", str(gif)]) == 0
    assert gif.exists()


@pytest.mark.slow
def test_pose_library_run_trains_and_evaluates_with_its_library(tmp_path, capsys):
    lib = tmp_path / "lib.npz"
    np.savez(lib, **build_library(EnvParams(), np.linspace(1.0, 15.0, 8), np.radians(np.linspace(-60, 60, 7)),
                                  np.radians(np.linspace(-180, 180, 9))))
    run = tmp_path / "run"
    assert train_cli.main(TINY + ["--network", "deepsets", "--env", f"pose_library={lib}", "--out", str(run),
                              "--stop-after", "2"]) == 0
    assert train_cli.main(["--resume", str(run)]) == 0  # resume rebuilds the same environment from config.json
    rows = [json.loads(x) for x in (run / "metrics.jsonl").read_text().splitlines()]
    assert [r["update"] for r in rows] == [1, 2]
    assert load_policy(run / "policy.npz").env.pose_library == str(lib)
    out = tmp_path / "eval"
    assert evaluate.main(["--policy", str(run), "--targets", "2", "--episodes", "2", "--time-s", "5",
                          "--out", str(out)]) == 0
    assert json.loads((out / "results.json").read_text())["env"]["pose_library"] == str(lib)


@pytest.mark.parametrize("args, needle", [
    (["--env", "max_targets=30"], "--env: max_targets is set by the phases"),
    (["--env", "dynamics=teleport"], "EnvParams.dynamics must be one of"),
    (["--env", "arena=3"], "--env: EnvParams has no field 'arena'"),
    (["--net", "heads=2"], "--net: AttentionConfig has no field 'heads'"),
    (["--network", "mlp"], "network_config.max_targets (12) of the 'mlp' network must equal"),
])
def test_bad_env_and_net_flags_exit_2(args, needle, capsys):
    with pytest.raises(SystemExit) as e:
        train_cli.main(TINY + args)
    assert e.value.code == 2
    assert needle in capsys.readouterr().err


def test_config_file_with_env_and_a_network_change(tmp_path):
    cfg = tmp_path / "c.json"
    cfg.write_text(json.dumps({"network": "deepsets", "env": {"arena_size": 40.0}}))
    ap = train_cli.make_parser()
    c = train_cli.config_from_args(ap.parse_args(["--config", str(cfg), "--env", "num_classes=3"]), ap)
    assert c.network.config == nets.DeepSetsConfig()  # the preset's attention config was dropped
    assert c.env.arena_size == 40.0 and c.env.num_classes == 3
    c2 = train_cli.config_from_args(ap.parse_args(["--config", str(cfg), "--network", "lstm"]), ap)
    assert c2.network.config == nets.LSTMConfig()
    # a file of the settings tree (a config.json as runs write it now): preset < file < flags < --net
    tree = tmp_path / "tree.json"
    tree.write_text(json.dumps({"ppo": {"gamma": 0.9, "num_envs": 32}, "network": {"config": {"num_heads": 2}},
                                "run": {"seed": 8}}))
    c3 = train_cli.config_from_args(ap.parse_args(["--config", str(tree), "--num-envs", "16", "--net", "head_dim=8"]), ap)
    assert (c3.ppo.gamma, c3.ppo.num_envs, c3.run.seed) == (0.9, 16, 8)
    assert c3.network.config == nets.AttentionConfig(num_heads=2, head_dim=8)
    assert c3.distill == train.PRESETS["default"].distill  # what the file leaves out: the preset's


def test_flat_mlp_is_evaluated_only_at_its_target_count(tmp_path, capsys):
    from jaxclass.policies import save_policy

    run = tmp_path / "mlp"
    run.mkdir()
    config = nets.MLPConfig(max_targets=2)
    init, _ = nets.make("mlp", config)
    params = jax.tree_util.tree_map(lambda x: np.asarray(x)[None], init(jax.random.PRNGKey(0), EnvParams().obs_dim))
    save_policy(run / "policy.npz", "mlp", EnvParams().obs_dim, params, config, EnvParams(max_targets=2))
    out = tmp_path / "eval"
    assert evaluate.main(["--policy", str(run), "--targets", "2", "--episodes", "2", "--time-s", "5",
                          "--out", str(out)]) == 0
    with pytest.raises(SystemExit) as e:
        evaluate.main(["--policy", str(run), "--targets", "1,2", "--episodes", "2", "--out", str(out)])
    assert e.value.code == 2 and "reads exactly 2 target slots" in capsys.readouterr().err


@pytest.mark.parametrize("header, needle", [
    ({"network_config": {"num_heads": 2, "head_dim": 8}}, "this configuration wants"),  # params of another size
    ({"network_config": {"heads": 2}}, "its recorded settings are not valid: unknown network_config"),
    ({"env": {"dynamics": "teleport"}}, "its recorded settings are not valid: EnvParams.dynamics must be one of"),
])
def test_policy_with_mismatched_settings_exits_2(tmp_path, capsys, header, needle):
    run = tmp_path / "run"
    run.mkdir()
    init, _ = nets.make("attention")
    params = jax.tree_util.tree_map(lambda x: np.asarray(x)[None], init(jax.random.PRNGKey(0), EnvParams().obs_dim))
    meta = {"network": "attention", "obs_dim": EnvParams().obs_dim, **header}
    files.save_tree(run / "policy.npz", params, meta)
    for main, extra in ((evaluate.main, ["--targets", "1", "--out", str(tmp_path / "e")]),
                        (render.main, ["--out", str(tmp_path / "r.gif")])):
        with pytest.raises(SystemExit) as e:
            main(["--policy", str(run)] + extra)
        err = capsys.readouterr().err
        assert e.value.code == 2 and needle in err and "Traceback" not in err, err
