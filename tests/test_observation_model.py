"""Observation models as plug-ins (`jaxclass.sim.observation_model`): one's own model drives the
step, names are checked, and the simulator never imports the modules that implement a model."""

import ast
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass.features import BELIEF_ENTROPY, CLASSIFIED
from jaxclass.sim import EnvParams, observation_model, reset, step
from jaxclass.sim.observation_model import ObservationModel

SIM = Path(__file__).resolve().parents[1] / "jaxclass" / "sim"


@pytest.fixture
def oracle():
    """A model that reads every active target's true class at 0.9, whatever the drone sees."""
    def classify(x, params):
        c = params.num_classes
        probs = jnp.where(x.active[:, None], 0.1 / (c - 1) + (0.9 - 0.1 / (c - 1)) * jax.nn.one_hot(x.target_class, c),
                          1.0 / c)
        return probs, x.active

    def check_params(params):
        if params.num_classes > 5:
            raise ValueError(f"EnvParams.num_classes must be in [2, 5] for the oracle, got {params.num_classes}")

    model = observation_model.register(ObservationModel("test_oracle", classify, check_params=check_params))
    yield model
    observation_model._MODELS.pop("test_oracle")


def test_a_registered_model_drives_the_step(oracle):
    p = EnvParams(min_targets=3, max_targets=3, observation_model="test_oracle", num_classes=4)
    obs, s = reset(jax.random.PRNGKey(0), p)
    obs, s2, r, term, trunc, info = jax.jit(step, static_argnums=3)(jax.random.PRNGKey(1), s, jnp.zeros(3), p)
    # one oracle reading conflated into the uniform prior: the belief is the reading itself
    want = np.full((3, 4), 0.1 / 3)
    want[np.arange(3), np.asarray(s.target_class)] = 0.9
    np.testing.assert_allclose(np.asarray(s2.belief), want, rtol=1e-5)
    assert not bool(jnp.any(s2.classified))  # 0.9 < b_max = 0.95
    # a second reading: conflation gives 0.81 / (0.81 + 3 (0.1/3)^2) = 0.99588 on the true class
    # (over b_max: every target classified, the episode ends and the step auto-resets; its final
    # observation shows the belief's normalised entropy)
    _, _, _, term, _, info = jax.jit(step, static_argnums=3)(jax.random.PRNGKey(2), s2, jnp.zeros(3), p)
    b = np.array([0.81, (0.1 / 3) ** 2, (0.1 / 3) ** 2, (0.1 / 3) ** 2]) / (0.81 + 3 * (0.1 / 3) ** 2)
    entropy = -np.sum(b * np.log(b)) / np.log(4)
    final = np.asarray(info["final_obs"].features)
    assert bool(term)
    np.testing.assert_allclose(final[:, BELIEF_ENTROPY], entropy, rtol=1e-4)
    np.testing.assert_array_equal(final[:, CLASSIFIED], 1.0)
    with pytest.raises(ValueError, match="num_classes must be in \\[2, 5\\] for the oracle"):
        EnvParams(observation_model="test_oracle", num_classes=6)


def test_names_are_checked(oracle):
    assert {"synthetic", "cnn", "test_oracle"} <= set(observation_model.names())
    with pytest.raises(ValueError, match="observation_model must be one of .*'synthetic'.*got 'nope'"):
        EnvParams(observation_model="nope")
    with pytest.raises(ValueError, match="registered already"):
        observation_model.register(ObservationModel("test_oracle", oracle.classify))
    with pytest.raises(TypeError):
        observation_model.register("synthetic")


def test_the_simulator_does_not_import_perception():
    """Imports flow one way: perception depends on sim, never the reverse (issue 26 item 4)."""
    for path in SIM.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            assert not any(n.startswith("jaxclass.perception") for n in names), path.name


def test_the_command_lines_offer_every_registered_model(oracle, tmp_path, capsys):
    """`--observation-model` takes its choices from the registry: one's own model, registered before the
    command line is built, is named there and reaches the environment evaluate runs; the printed
    environment says it came from the flag, not from the policy's record."""
    from jaxclass.cli import evaluate

    assert "test_oracle" in evaluate._parser().format_help()
    code = evaluate.main(["--policy", "handcrafted", "--observation-model", "test_oracle", "--env", "num_classes=3",
                          "--targets", "2", "--episodes", "2", "--dynamics", "constant_velocity",
                          "--out", str(tmp_path / "eval")])
    out = capsys.readouterr().out
    assert code == 0 and "observation_model='test_oracle'" in out
    assert "(the defaults, --env and --observation-model on top)" in out
