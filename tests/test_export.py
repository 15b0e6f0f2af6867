"""ONNX export (`python -m jaxclass export`): on observations drawn from the simulator (1-40 targets, both
dynamics) onnxruntime's action equals the JAX policy's as evaluate flies it; the contract names the source
file's sha256; what cannot be exported answers with one line."""

import collections
import hashlib
import json
import subprocess
import sys

import jax
import jax.numpy as jnp
import numpy as np
import pytest

ort = pytest.importorskip("onnxruntime")
pytest.importorskip("jax2onnx")

from jaxclass import pretrained  # noqa: E402
from jaxclass.cli import export  # noqa: E402
from jaxclass.policies.by_name import resolve_policies  # noqa: E402
from jaxclass.sim import EnvParams, reset, step  # noqa: E402

COUNTS = (1, 3, 8, 12, 20, 40)
_Obs = collections.namedtuple("_Obs", "features mask")


def _observations(dynamics: str, n: int, per_count: int, seed: int):
    """`per_count` observations at each of COUNTS targets after a few random steps: [(features, mask)]."""
    out = []
    for count in COUNTS:
        params = EnvParams(min_targets=count, max_targets=count, dynamics=dynamics)
        keys = jax.random.split(jax.random.PRNGKey(seed + count), per_count)
        obs, state = jax.vmap(reset, in_axes=(0, None))(keys, params)
        v_step = jax.jit(jax.vmap(step, in_axes=(0, 0, 0, None)), static_argnums=3)
        for t in range(n):
            a = jax.random.uniform(jax.random.PRNGKey(1000 * seed + t), (per_count, 3), minval=-1, maxval=1)
            obs, state, *_ = v_step(keys, state, a, params)
        out.append((np.asarray(obs.features, np.float32), np.asarray(obs.mask)))
    return out


def _padded(features, mask, targets):
    """Rows padded to a static target axis (an int in the contract), as a flight stack pads them."""
    if targets == "targets":
        return features, mask
    extra = targets - features.shape[1]
    return (np.pad(features, ((0, 0), (0, extra), (0, 0))), np.pad(mask, ((0, 0), (0, extra))))


@pytest.fixture(scope="module", params=["attention", "deepsets", "lstm"])
def exported(request, tmp_path_factory):
    out = tmp_path_factory.mktemp(request.param)
    terms = export.export(request.param, out)
    return request.param, out, terms


@pytest.mark.slow
def test_onnx_action_equals_the_jax_policy_on_simulator_observations(exported):
    name, out, terms = exported
    session = ort.InferenceSession(str(out / export.ONNX_FILE), providers=["CPUExecutionProvider"])
    assert [i.name for i in session.get_inputs()] == ["features", "mask"]
    assert [o.name for o in session.get_outputs()] == ["action", "value"]
    (named,) = resolve_policies(name)
    policy = named.policies[0]  # seed 0, as exported
    act = jax.jit(jax.vmap(lambda f, m: policy(None, _Obs(f, m), None, None)))  # what evaluate flies
    seen, worst = 0, 0.0
    for dynamics in ("constant_velocity", "social_forces"):
        for features, mask in _observations(dynamics, 4, 90, seed=7):
            padded, padded_mask = _padded(features, mask, terms["inputs"]["features"]["shape"][1])
            got_action, got_value = session.run(None, {"features": padded, "mask": padded_mask})
            want = np.asarray(act(jnp.asarray(features), jnp.asarray(mask)))
            assert got_action.shape == want.shape == (len(features), 3) and got_value.shape == (len(features),)
            worst = max(worst, float(np.abs(got_action - want).max()))
            seen += len(features)
    assert seen >= 1000
    assert worst <= 1e-5, worst


@pytest.mark.slow
def test_the_contract_says_what_to_feed(exported):
    name, out, terms = exported
    assert json.loads((out / export.CONTRACT_FILE).read_text()) == terms
    src = pretrained.policy_path(name)
    assert terms["source"]["sha256"] == hashlib.sha256(src.read_bytes()).hexdigest()
    cols = terms["inputs"]["features"]["columns"]
    assert len(cols) == terms["inputs"]["features"]["shape"][2] and cols[8]["name"] == "classified"
    assert terms["outputs"]["action"]["bounds"] == [-1.0, 1.0] and terms["environment"]["arena_size"] > 0


@pytest.mark.parametrize("policy, says", [("single_target", "cannot be exported yet"),
                                          ("attention_exit", "retired in 0.2.0"), ("nosuch", "must be a shipped"),
                                          ("search", "not a network")])
def test_what_cannot_be_exported_is_one_line(policy, says, tmp_path):
    with pytest.raises(export.ExportError, match=says):
        export.export(policy, tmp_path)
    p = subprocess.run([sys.executable, "-m", "jaxclass", "export", "--policy", policy, "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr


@pytest.fixture(scope="module")
def deployed(tmp_path_factory):
    """The recommended policy and the shipped detector exported into one folder."""
    out = tmp_path_factory.mktemp("deployed")
    export.export("attention", out)
    export.export_detector(out)
    return out


def _example(name):
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location(name, Path(__file__).resolve().parents[1] / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_the_exported_detector_equals_the_cnn_on_rendered_crops(deployed):
    """1,000 crops rendered by the simulator's camera: onnxruntime's probabilities equal the shipped CNN's
    (calibrated) within 1e-5, and the contract names the crop size and the weights' sha256."""
    from jaxclass.perception import cnn

    record = _example("record_onnx_check").crops(1000, seed=3)
    session = ort.InferenceSession(str(deployed / export.DETECTOR_FILE), providers=["CPUExecutionProvider"])
    got = session.run(None, {"crops": record["crops"]})[0]
    assert got.shape == (1000, 11)
    np.testing.assert_allclose(got, record["probs"], atol=1e-5, rtol=0)
    assert len(set(record["probs"].argmax(1).tolist())) == 11  # every digit and "no digit" among the answers
    terms = json.loads((deployed / export.DETECTOR_CONTRACT_FILE).read_text())
    assert terms["inputs"]["crops"]["shape"] == ["batch", 16, 16]
    assert terms["source"]["sha256"] == hashlib.sha256(cnn.WEIGHTS_FILE.read_bytes()).hexdigest()


def test_pooling_by_reshape_equals_the_cnns_pooling():
    """The exported detector's 2x2 max-pooling gives the simulator's values exactly."""
    from jaxclass.perception import cnn

    x = jax.random.normal(jax.random.PRNGKey(0), (5, 16, 16, 7))
    np.testing.assert_array_equal(np.asarray(cnn.pool_by_reshape(x)), np.asarray(cnn._pool(x)))


@pytest.mark.slow  # ~22 s; .ci/run runs the slow tests and checks the observation again without JAX
def test_the_numpy_observation_equals_the_simulators():
    """examples/onnx_policy.py's `observe` (numpy only) builds the simulator's observation from what a
    drone knows, on states of episodes with 1-40 targets: paper features under constant velocity, arena
    features under social forces."""
    ex = _example("onnx_policy")
    for features, dynamics in (("paper", "constant_velocity"), ("arena", "social_forces")):
        params = EnvParams(min_targets=1, max_targets=40, dynamics=dynamics, features=features)
        keys = jax.random.split(jax.random.PRNGKey(len(features)), 24)
        obs, state = jax.vmap(reset, in_axes=(0, None))(keys, params)
        a = jax.random.uniform(jax.random.PRNGKey(2), (24, 3), minval=-1, maxval=1)
        obs, state, *_ = jax.jit(jax.vmap(step, in_axes=(0, 0, 0, None)), static_argnums=3)(keys, state, a, params)
        s = jax.tree_util.tree_map(np.asarray, state)
        for i in range(24):
            f, m = ex.observe({"pos": s.drone_pos[i], "vel": s.drone_vel[i], "yaw": s.drone_yaw[i]},
                              {"pos": s.target_pos[i], "vel": s.target_vel[i], "heading": s.target_heading[i],
                               "belief": s.belief[i], "measurement": s.measurement[i],
                               "classified": s.classified[i], "active": s.active[i]}, params.to_dict())
            np.testing.assert_array_equal(m, np.asarray(obs.mask[i]))
            np.testing.assert_allclose(f, np.asarray(obs.features[i]), atol=2e-6, rtol=0)
        assert obs.features.shape[-1] == params.obs_dim


@pytest.mark.slow
def test_recorded_states_check_passes_from_the_command_line(deployed, tmp_path):
    """The two example scripts end to end: record with JAX, check with the numpy + onnxruntime runtime."""
    rec = _example("record_onnx_check")
    path = tmp_path / "check.npz"
    assert rec.main(["--out", str(path), "--episodes", "8", "--steps", "16", "--crops", "50"]) == 0
    result = _example("onnx_policy").check(deployed, path)
    assert result["states"] == 2 * 8 * 2 and result["mask_equal"] and result["crops"] == 50
    assert max(result["observation"], result["action"], result["detector"]) <= 1e-4, result


def _fly(env, act, episodes: int, seed: int):
    """Per-episode (classified, misclassified, steps until all classified or the end) of `episodes` fixed
    episodes flown by `act(features, mask) -> action` from a host loop; and the actions flown."""
    from jaxclass.sim import step_no_reset

    keys = jax.random.split(jax.random.PRNGKey(seed), episodes)
    obs, state = jax.vmap(reset, in_axes=(0, None))(keys, env)
    v_step = jax.jit(jax.vmap(step_no_reset, in_axes=(0, 0, 0, None)), static_argnums=3)
    done_at = np.full(episodes, env.max_steps)
    actions = []
    for t in range(env.max_steps):
        a = np.asarray(act(np.asarray(obs.features), np.asarray(obs.mask)), np.float32)
        actions.append(a)
        obs, state, _, terminated, truncated, info = v_step(jax.random.split(jax.random.fold_in(keys[0], t), episodes),
                                                            state, jnp.asarray(a), env)
        done_at = np.where((np.asarray(terminated) | np.asarray(truncated)) & (done_at == env.max_steps), t + 1, done_at)
        if (done_at < env.max_steps).all():
            break
    return (np.asarray(info["num_classified"]), np.asarray(info["num_misclassified"]), done_at), np.stack(actions)


@pytest.mark.slow
def test_closed_loop_the_exported_policy_classifies_what_jax_classifies(deployed):
    """16 fixed episodes (20 targets, constant velocity) flown from a host loop, once by onnxruntime and once
    by the JAX policy: the same targets classified (and wrong) per episode, and the same episode lengths."""
    from jaxclass.policies.networks import load_shipped

    env = load_shipped("attention").env.replace(min_targets=20, max_targets=20)
    session = ort.InferenceSession(str(deployed / export.ONNX_FILE), providers=["CPUExecutionProvider"])
    (named,) = resolve_policies("attention")
    policy = named.policies[0]
    jax_act = jax.jit(jax.vmap(lambda f, m: policy(None, _Obs(f, m), None, None)))
    onnx_counts, onnx_actions = _fly(env, lambda f, m: session.run(None, {"features": f, "mask": m})[0], 16, seed=11)
    jax_counts, jax_actions = _fly(env, lambda f, m: jax_act(jnp.asarray(f), jnp.asarray(m)), 16, seed=11)
    for got, want in zip(onnx_counts, jax_counts):
        np.testing.assert_array_equal(got, want)
    assert jax_counts[0].sum() > 0.5 * 16 * 20  # the policy does classify (not a vacuous match)
    steps = min(len(onnx_actions), len(jax_actions))
    drift = np.abs(onnx_actions[:steps] - jax_actions[:steps]).max(axis=(1, 2))
    print("largest action difference by step 1/10/100/last:", drift[0], drift[9], drift[99], drift[-1])
    assert drift[:10].max() <= 1e-4, drift[:10]  # float rounding at the start, the loop's small drift later


@pytest.mark.slow
def test_the_team_policy_exports_with_one_observation_per_drone(tmp_path):
    """attention_team: 1,024 team observations (2 drones, 5-40 targets, after random steps): onnxruntime's joint
    action (batch, drones, 3) equals the JAX team policy's within 5e-5 (the worst 1.1e-5 on an AMD EPYC: a
    deeper network than the single drone's, so float rounding adds up a little more)."""
    from jaxclass.policies.networks import load_shipped
    from jaxclass.sim.team import learner_reset, learner_step

    terms = export.export("attention_team", tmp_path)
    k = terms["environment"]["num_drones"]
    assert terms["inputs"]["features"]["shape"][1] == k and terms["outputs"]["action"]["shape"] == ["batch", k, 3]
    session = ort.InferenceSession(str(tmp_path / export.ONNX_FILE), providers=["CPUExecutionProvider"])
    (named,) = resolve_policies("attention_team")
    policy = named.policies[0]
    act = jax.jit(jax.vmap(lambda f, m: policy(None, _Obs(f, m), None, None)))
    env0, seen, worst = load_shipped("attention_team").env, 0, 0.0
    for count in (5, 12, 20, 40):
        for dynamics in ("constant_velocity", "social_forces"):
            env = env0.replace(min_targets=count, max_targets=count, dynamics=dynamics)
            keys = jax.random.split(jax.random.PRNGKey(count), 128)
            obs, state = jax.vmap(learner_reset, in_axes=(0, None))(keys, env)
            a = jax.random.uniform(jax.random.PRNGKey(5), (128, 3 * k), minval=-1, maxval=1)
            obs, *_ = jax.jit(jax.vmap(learner_step, in_axes=(0, 0, 0, None)), static_argnums=3)(keys, state, a, env)
            f, m = np.asarray(obs.features), np.asarray(obs.mask)
            got = session.run(None, {"features": f, "mask": m})[0]
            worst = max(worst, float(np.abs(got - np.asarray(act(jnp.asarray(f), jnp.asarray(m)))).max()))
            seen += len(f)
    assert seen >= 1000 and worst <= 5e-5, (seen, worst)
