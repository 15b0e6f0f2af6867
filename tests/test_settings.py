"""Settings to and from dicts, `FIELD=VALUE` assignments and the training config that owns the
environment and the network config (`jaxclass.settings`, `jaxclass.train.config`)."""

import dataclasses
import json
import math

import jax
import numpy as np
import pytest

from jaxclass import nets, settings
from jaxclass.mpc.params import MPCParams, QuadrotorParams
from jaxclass.ppo import DistillConfig, Phase, PPOConfig
from jaxclass.sim import EnvParams
from jaxclass.sim.social_forces import SocialForceParams
from jaxclass.train.config import (FLAT_NAMES, PRESETS, NetworkSettings, RunSettings, TrainConfig, assign_env, assign_net,
                                   merge, nest)


def test_env_params_round_trip_through_json_with_nested_settings():
    env = EnvParams(dynamics="social_forces", arena_size=40.0, num_classes=3, b_max=0.9, p_max=0.7,
                    social=SocialForceParams(v0=3.0), quad=QuadrotorParams(drag_x=0.3), mpc=MPCParams(horizon=10),
                    drone_model="quadrotor", pose_library="lib.npz")
    back = EnvParams.from_dict(json.loads(json.dumps(env.to_dict())))
    assert back == env and hash(back) == hash(env)
    assert back.social.v0 == 3.0 and back.mpc.horizon == 10  # nested settings rebuilt as their classes
    assert EnvParams.from_dict({}) == EnvParams()  # absent fields keep their defaults


@pytest.mark.parametrize("name", sorted(nets.NETWORKS))
def test_every_network_config_round_trips(name):
    config = nets.default_config(name)
    back = nets.config_from_dict(name, json.loads(json.dumps(settings.to_dict(config))))
    assert back == config and type(back) is type(config)
    assert nets.config_from_dict(name, None) == config


def test_unknown_fields_are_named():
    with pytest.raises(ValueError, match=r"unknown EnvParams field\(s\) \['arena'\]; known: .*arena_size"):
        EnvParams.from_dict({"arena": 3})
    with pytest.raises(ValueError, match=r"unknown EnvParams.social field\(s\) \['vv'\]"):
        EnvParams.from_dict({"social": {"vv": 1}})
    with pytest.raises(ValueError, match="network_config of 'attention'"):
        nets.config_from_dict("attention", {"heads": 4})


def test_assign_reads_each_type_and_nests():
    env = EnvParams()
    assert settings.assign(env, "dynamics=social_forces", "--env").dynamics == "social_forces"
    assert settings.assign(env, "arena_size=40", "--env").arena_size == 40.0
    assert settings.assign(env, "num_classes=3", "--env").num_classes == 3
    assert settings.assign(env, "randomize_beliefs=true", "--env").randomize_beliefs is True
    assert settings.assign(env, "camera_pitch=0.5", "--env").camera_pitch == 0.5
    assert settings.assign(env, "social.v0=3.5", "--env").social.v0 == 3.5
    assert settings.assign(env, "mpc.horizon=10", "--env").mpc.horizon == 10
    assert settings.assign(env, 'social={"v0": 4}', "--env").social == SocialForceParams(v0=4.0)
    assert settings.assign(env, "pose_library=", "--env").pose_library == ""
    mlp = nets.MLPConfig()
    assert settings.assign(mlp, "hidden=32,16", "--net").hidden == (32, 16)
    assert settings.assign(mlp, "hidden=[8]", "--net").hidden == (8,)


@pytest.mark.parametrize("text, needle", [
    ("dynamic=x", "--env: EnvParams has no field 'dynamic'; known: .*dynamics"),
    ("social.vv=1", "--env: EnvParams.social has no field 'vv'"),
    ("arena_size.x=1", "--env: EnvParams.arena_size has no fields"),
    ("arena_size=big", "--env: EnvParams.arena_size must be float-valued, got 'big'"),
    ("num_classes=2.5", "--env: EnvParams.num_classes must be int-valued"),
    ("randomize_beliefs=maybe", "must be bool-valued"),
    ("dynamics", "--env takes FIELD=VALUE"),
    ("arena_size=-1", r"EnvParams.arena_size must be finite and in \(0.0, inf\]"),  # the class's own check
    ("dynamics=flying", "EnvParams.dynamics must be one of"),
])
def test_assign_errors_name_the_field(text, needle):
    with pytest.raises(ValueError, match=needle):
        settings.assign(EnvParams(), text, "--env")


def test_env_target_counts_come_from_the_phases():
    with pytest.raises(ValueError, match="--env: max_targets is set by the phases"):
        assign_env(EnvParams(), "max_targets=30")
    config = TrainConfig(ppo=PPOConfig(phases=(Phase(1000, 2, 5), Phase(1000, 1, 9))),
                         env=EnvParams(dynamics="social_forces", randomize_beliefs=True))
    assert (config.env.min_targets, config.env.max_targets) == (2, 5)  # saved: the first phase's
    e2 = config.env_for(config.ppo.phases[1])
    assert (e2.min_targets, e2.max_targets, e2.dynamics, e2.randomize_beliefs) == (1, 9, "social_forces", True)
    assert TrainConfig().env.randomize_beliefs  # training draws random initial beliefs by default (paper §V-C)


def test_train_config_is_one_tree_of_settings_round_trip():
    config = PRESETS["distill"].replace(env=EnvParams(dynamics="goal_walkers", arena_size=40.0),
                                        network=NetworkSettings("attention", nets.AttentionConfig(num_heads=2, head_dim=8)))
    d = json.loads(json.dumps(config.to_dict()))
    assert list(d) == ["ppo", "env", "network", "distill", "run"]
    assert d["env"]["dynamics"] == "goal_walkers" and d["network"]["config"]["num_heads"] == 2
    assert d["distill"] == {"teacher": "single_target", "steps": 3_000_000, "learning_rate": 1e-3, "teacher_settings": [],
                            "teacher_prior": "shipped", "label_weight": "uniform",
                            "weight_average": 0.0, "value_grad": "all"}
    assert "network" not in d["ppo"] and "seed" not in d["ppo"] and "teacher" not in d["ppo"]  # the learner only
    back = TrainConfig.from_dict(d)
    assert back == config and hash(back) == hash(config)
    assert TrainConfig.from_dict({"run": {"seed": 4}}) == TrainConfig(run=RunSettings(seed=4))  # absent: defaults
    assert TrainConfig().network.config == nets.AttentionConfig()  # None: the network's default


def test_flat_names_go_to_their_branch():
    """The flags' flat names (and the earlier flat config.json) land in the branch FLAT_NAMES says;
    every field of every branch but the environment has one, and no two share a name."""
    c = TrainConfig().with_flags(num_envs=16, teacher="handcrafted", distill_steps=512, seed=3, num_seeds=2,
                                 network="deepsets", randomize_beliefs=False, distill_learning_rate=0.5)
    assert (c.ppo.num_envs, c.distill, c.run) == (16, DistillConfig("handcrafted", 512, 0.5), RunSettings(3, 2))
    assert c.network == NetworkSettings("deepsets") and not c.env.randomize_beliefs
    named = {v for v in FLAT_NAMES.values()}
    for branch in ("ppo", "network", "distill", "run"):
        for f in dataclasses.fields(getattr(c, branch)):
            assert (branch, f.name) in named, (branch, f.name)
    assert len(named) == len(FLAT_NAMES)
    with pytest.raises(ValueError, match="unknown TrainConfig field 'num_env'; branches: ppo, env"):
        TrainConfig.from_dict({"num_env": 3})
    with pytest.raises(ValueError, match=r"unknown TrainConfig.ppo field\(s\) \['seed'\]"):
        TrainConfig.from_dict({"ppo": {"seed": 3}})


def test_a_change_of_network_drops_the_old_networks_config():
    base = TrainConfig(network=NetworkSettings("attention", nets.AttentionConfig(num_heads=2))).to_dict()
    assert TrainConfig.from_dict(merge(base, nest({"network": "deepsets"}))).network == NetworkSettings("deepsets")
    same = TrainConfig.from_dict(merge(base, nest({"network": "attention", "gamma": 0.9})))
    assert same.network.config.num_heads == 2 and same.ppo.gamma == 0.9  # same network: its config kept
    env = merge(base, {"env": {"arena_size": 30.0}})["env"]
    assert env["arena_size"] == 30.0 and env["dynamics"] == base["env"]["dynamics"]  # merged field by field


def test_train_config_errors():
    with pytest.raises(ValueError, match="network config must be a DeepSetsConfig for network 'deepsets'"):
        NetworkSettings("deepsets", nets.AttentionConfig())
    with pytest.raises(ValueError, match="network must be one of"):
        NetworkSettings("transformer")
    mlp3 = PPOConfig(phases=(Phase(1000, 1, 3),))
    with pytest.raises(ValueError, match=r"network_config.max_targets \(12\) of the 'mlp' network must equal every "
                                         r"phase's max_targets \(phase 1 has 3\)"):
        TrainConfig(ppo=mlp3, network=NetworkSettings("mlp"))
    assert TrainConfig(ppo=mlp3, network=NetworkSettings("mlp", nets.MLPConfig(max_targets=3)))
    with pytest.raises(ValueError, match="phase 1 .* does not fit the environment: EnvParams.max_targets must be in"):
        TrainConfig(ppo=PPOConfig(phases=(Phase(1000, 1, 30),)), env=EnvParams(arena_size=5.0, max_targets=4))
    with pytest.raises(ValueError, match="TrainConfig.env must be a EnvParams, got dict"):
        TrainConfig(env={})
    with pytest.raises(ValueError, match=r"RunSettings.num_seeds must be in \[1, 1000\]"):
        RunSettings(num_seeds=0)
    with pytest.raises(ValueError, match="--net: AttentionConfig has no field 'heads'"):
        assign_net(nets.AttentionConfig(), "heads=2")


def test_every_env_field_is_settable_from_text():
    """Each EnvParams field can be written back as FIELD=VALUE text (what --env takes), by its flat name and as
    GROUP.FIELD, and both land on the same group."""
    env = EnvParams()
    for name, group in EnvParams.FLAT_GROUP.items():
        v = getattr(env, name)
        if dataclasses.is_dataclass(v) or name in ("min_targets", "max_targets"):
            continue
        text = str(v).lower() if isinstance(v, bool) else repr(v) if isinstance(v, float) and not math.isfinite(v) \
            else str(v)
        assert getattr(settings.assign(env, f"{name}={text}", "--env"), name) == v, name
        assert getattr(getattr(settings.assign(env, f"{group}.{name}={text}", "--env"), group), name) == v, name


def test_env_params_groups_and_flat_names_are_one_setting():
    """EnvParams holds at most 12 groups; a field set by its flat name, by its group, from a flat record (every
    file written before the groups) or from one of groups gives equal settings, equal hashes (one compilation)
    and the same flat record."""
    from jaxclass.sim.param_groups import GROUPS, CameraParams

    assert len(dataclasses.fields(EnvParams)) == len(GROUPS) <= 12
    a = EnvParams(focal_px=500.0, num_drones=2, dynamics="social_forces")
    b = EnvParams(camera=CameraParams(focal_px=500.0)).replace(num_drones=2, dynamics="social_forces")
    c = EnvParams.from_dict(a.to_dict())
    d = EnvParams.from_dict({"camera": {"focal_px": 500.0}, "team": {"num_drones": 2}, "world": {"dynamics": "social_forces"}})
    assert a == b == c == d and len({hash(x) for x in (a, b, c, d)}) == 1
    assert list(a.to_dict()) == list(EnvParams().to_dict()) and len(a.to_dict()) == len(EnvParams.FLAT_GROUP)
    assert a.camera.focal_px == a.focal_px == 500.0 and a.team.num_drones == 2
    with pytest.raises(TypeError, match="unknown field"):
        EnvParams(focal=1.0)
    with pytest.raises(ValueError, match="EnvParams.focal_px must be finite"):
        EnvParams(camera=CameraParams(focal_px=-1.0))


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_presets_round_trip_through_the_one_settings_path(name):
    """Every preset (a TrainConfig; its tuple of Phase dataclasses included) goes through
    `jaxclass.settings` like every other settings class."""
    config = PRESETS[name]
    data = json.loads(json.dumps(config.to_dict()))
    assert data == settings.to_dict(config) and isinstance(data["ppo"]["phases"][0], dict)
    back = TrainConfig.from_dict(data)
    assert back == config and all(isinstance(p, Phase) for p in back.ppo.phases)
    assert PPOConfig.from_dict(data["ppo"]) == config.ppo
    with pytest.raises(ValueError, match=r"Phase.min_targets must be in \[1, max_targets=2\]"):
        PPOConfig.from_dict(dict(data["ppo"], phases=[{"steps": 10, "min_targets": 3, "max_targets": 2}]))
    with pytest.raises(ValueError, match=r"unknown PPOConfig.phases\[0\] field\(s\) \['targets'\]"):
        PPOConfig.from_dict(dict(data["ppo"], phases=[{"steps": 10, "targets": 3}]))


def test_files_of_todays_format_still_load():
    """A run folder's config.json and a policy.npz as written on 2026-12-17 (tests/data/), so that a
    change of the settings classes that stops reading them fails here."""
    from pathlib import Path

    from jaxclass.policies import load_policy

    data = Path(__file__).parent / "data"
    raw = json.loads((data / "config_2026-12-17.json").read_text())
    config = TrainConfig.from_dict(raw)  # the flat format runs wrote before the settings tree
    assert config.network.name == "attention" and config.run.num_seeds == 1
    assert config.ppo.phases == (Phase(1015808, 5, 40),) and config.run.seed == raw["seed"]
    assert config.env.observation_model == "cnn" and config.env.fusion_pool == "mean"
    assert config.network.config.init_from == "attention" and config.ppo.learning_rate == 1e-4
    assert config.distill == DistillConfig(raw["teacher"], raw["distill_steps"], raw["distill_learning_rate"])
    env = config.env.to_dict()
    assert config.env.randomize_beliefs == raw["randomize_beliefs"] and {k: env[k] for k in raw["env"]} == raw["env"]
    assert {k: v for k, v in env.items() if k not in raw["env"]} == {"features": "paper"}  # added since, at its default
    # every flat field found its branch: flattened back by FLAT_NAMES, the tree gives the file again
    tree = json.loads(json.dumps(config.to_dict()))
    flat = {name: tree[branch][field] for name, (branch, field) in FLAT_NAMES.items()}
    # fields added since keep their defaults
    assert dict(flat, env=tree["env"]) == dict(raw, teacher_setting=[], teacher_prior="shipped", label_weight="uniform",
                                         weight_average=0.0, value_grad="all", last_chunk="exact",
                                         env=dict(raw["env"], features="paper"),
                                         network_config=dict(raw["network_config"], mlp_layers=0, mlp_width=256))
    assert TrainConfig.from_dict(tree) == config
    from jaxclass.train.resume import saved_run_config
    assert saved_run_config(raw).ppo.last_chunk == "whole"  # the run itself resumes as it was trained
    trained = load_policy(data / "policy_2026-12-17.npz")
    assert trained.network == "deepsets" and trained.env.fusion_info_power == 4.0
    assert np.shape(jax.tree_util.tree_leaves(trained.params)[0])[0] == 2  # two seeds
