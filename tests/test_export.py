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

from jaxclass import export, pretrained  # noqa: E402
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


@pytest.fixture(scope="module", params=["attention", "deepsets"])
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
            got_action, got_value = session.run(None, {"features": features, "mask": mask})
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


@pytest.mark.parametrize("policy, says", [("lstm", "cannot be exported yet"), ("attention_team", "cannot be exported"),
                                          ("attention_exit", "retired in 0.2.0"), ("nosuch", "must be a shipped")])
def test_what_cannot_be_exported_is_one_line(policy, says, tmp_path):
    with pytest.raises(export.ExportError, match=says):
        export.export(policy, tmp_path)
    p = subprocess.run([sys.executable, "-m", "jaxclass", "export", "--policy", policy, "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
