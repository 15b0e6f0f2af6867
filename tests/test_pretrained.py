"""Shipped policies: files round-trip, mismatches fail loudly, and each still does its job."""

import json

import jax
import numpy as np
import pytest

from jaxclass import nets, pretrained
from jaxclass.policies.by_name import resolve_policies
from jaxclass.rollout import run_episodes, run_team_episodes
from jaxclass.sim import EnvParams
from jaxclass.features import NUM_FEATURES

# % of targets classified by the end (100 s) of the fixed episodes below, a little under what each
# shipped policy reaches today (docs/results.md); a change that breaks a policy or the simulator
# under it drops below.
THRESHOLDS = {"attention": 95.0, "deepsets": 77.0, "deepsets_distill": 95.0, "lstm": 17.0, "single_target": 92.0,
              "attention_cnn": 92.0, "attention_team": 95.0}
# today: attention 100.0, deepsets 82.5, deepsets_distill 99.2, lstm 22.5, single_target 95.8, attention_cnn 95.8,
# attention_team 100.0 (its 2 drones)
# (attention_cnn on the environment it records: the CNN in the loop with the mean pool, ten classes; 2.5% wrong)
EPISODES = EnvParams(min_targets=5, max_targets=5)


def test_save_load_round_trip(tmp_path):
    init, apply = nets.make("deepsets")
    params = jax.tree_util.tree_map(lambda x: np.stack([x, x + 1]), init(jax.random.PRNGKey(0), NUM_FEATURES))
    pretrained.save("x", "deepsets", params, {"obs_dim": NUM_FEATURES, "note": "test"}, tmp_path)
    network, loaded, meta = pretrained.load("x", tmp_path)
    assert network == "deepsets" and meta["note"] == "test"
    jax.tree_util.tree_map(np.testing.assert_array_equal, loaded, params)
    assert not list(tmp_path.glob(".*tmp"))


def test_load_refuses_parameters_of_another_shape(tmp_path):
    init, _ = nets.make("deepsets")
    params = jax.tree_util.tree_map(lambda x: x[None], init(jax.random.PRNGKey(0), NUM_FEATURES))
    pretrained.save("x", "deepsets", params, {"obs_dim": 9}, tmp_path)
    meta = json.loads((tmp_path / "x.json").read_text())
    (tmp_path / "x.json").write_text(json.dumps(dict(meta, obs_dim=7)))
    with pytest.raises(ValueError, match="has shape"):
        pretrained.load("x", tmp_path)
    with pytest.raises(FileNotFoundError, match="no shipped policy 'nosuch'"):
        pretrained.load("nosuch", tmp_path)


def test_every_shipped_policy_has_a_threshold():
    assert set(pretrained.available()) <= {k for k, v in THRESHOLDS.items() if v is not None}


@pytest.mark.parametrize("name", pretrained.available())
def test_shipped_policy_still_classifies(name):
    """On the fixed episodes of the environment it records (its pose library, class count, ...),
    the defaults where it records none."""
    [named] = resolve_policies(name)
    env = EPISODES if named.env is None else named.env.replace(min_targets=5, max_targets=5)
    if getattr(named.policies[0], "team", False):  # a team policy flies its team (attention_team: 2 drones)
        s = run_team_episodes(jax.random.PRNGKey(2026), named.policies[0], env, 24)
    else:
        s = run_episodes(jax.random.PRNGKey(2026), named.policies[0], env, 24)
    pct = 100.0 * float(np.sum(s["num_classified"]) / np.sum(s["num_targets"]))
    wrong = 100.0 * float(np.sum(s["num_misclassified"]) / np.sum(s["num_targets"]))
    print(f"{name}: {pct:.1f}% classified, {wrong:.1f}% wrong")
    assert pct >= THRESHOLDS[name], f"{name}: {pct:.1f}% classified, below {THRESHOLDS[name]}%"
    assert wrong < 5.0
