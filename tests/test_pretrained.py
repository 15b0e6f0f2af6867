"""Shipped policies: files round-trip, mismatches fail loudly, and each still does its job."""

import jax
import numpy as np
import pytest

from jaxclass import files, nets, pretrained
from jaxclass.policies.by_name import resolve_policies
from jaxclass.evaluation.rollout import run_episodes, run_team_episodes
from jaxclass.sim import EnvParams
from jaxclass.features import NUM_FEATURES

# % of targets classified by the end (100 s) of the fixed episodes below, a little under what each
# shipped policy reaches today (docs/results.md); a change that breaks a policy or the simulator
# under it drops below.
THRESHOLDS = {"attention": 95.0, "deepsets": 92.0, "lstm": 95.0, "single_target": 92.0, "attention_cnn": 92.0,
              "attention_team": 95.0}
# today: attention 100.0, deepsets 96.7, lstm 100.0, single_target 95.8, attention_cnn 99.2,
# attention_team 100.0 (its 2 drones); before 0.2.0 the same weights were named attention_exit, deepsets_recipe,
# lstm_distill (CHANGELOG.md)
# (attention_cnn on the environment it records at its operating point, power 9: the CNN in the loop with the mean
# pool, ten classes; 3.3% wrong, 4 of these 120 targets; the previous release 98.3 / 3.3 at power 9, 96.7 / 1.7 at 6)
EPISODES = EnvParams(min_targets=5, max_targets=5)


def _deepsets_file(tmp_path, params, env=None):
    from jaxclass.policies import save_policy

    pretrained.save("x", lambda path: save_policy(path, "deepsets", NUM_FEATURES, params, None, env),
                    {"network": "deepsets", "obs_dim": NUM_FEATURES, "note": "test"}, tmp_path)


def test_save_load_round_trip_in_the_run_folders_format(tmp_path):
    from jaxclass.policies import load_policy

    init, _ = nets.make("deepsets")
    params = jax.tree_util.tree_map(lambda x: np.stack([x, x + 1]), init(jax.random.PRNGKey(0), NUM_FEATURES))
    _deepsets_file(tmp_path, params, EnvParams(num_classes=3))
    from jaxclass.policies import load_shipped

    shipped = load_shipped("x", tmp_path)
    assert shipped.network == "deepsets" and pretrained.card("x", tmp_path)["note"] == "test"
    jax.tree_util.tree_map(np.testing.assert_array_equal, shipped.params, params)
    assert not list(tmp_path.glob(".*tmp"))
    assert files.has_header(tmp_path / "x.npz")
    same = load_policy(tmp_path / "x.npz")  # one format: the run folder's loader reads a shipped file
    assert same.network == "deepsets" and same.env.num_classes == 3
    jax.tree_util.tree_map(np.testing.assert_array_equal, same.params, params)


def test_load_refuses_parameters_of_another_network(tmp_path):
    from jaxclass.files import ArtifactError

    init, _ = nets.make("deepsets")
    params = jax.tree_util.tree_map(lambda x: x[None], init(jax.random.PRNGKey(0), NUM_FEATURES))
    _deepsets_file(tmp_path, params)
    from jaxclass.policies import save_policy

    lstm = jax.tree_util.tree_map(lambda x: x[None], nets.make("lstm").init(jax.random.PRNGKey(0), NUM_FEATURES))
    save_policy(tmp_path / "x.npz", "deepsets", NUM_FEATURES, lstm)  # deepsets named, lstm's parameters
    from jaxclass.policies import load_shipped

    with pytest.raises(ArtifactError):
        load_shipped("x", tmp_path)


def test_every_shipped_policy_has_a_threshold():
    assert set(pretrained.available()) <= {k for k, v in THRESHOLDS.items() if v is not None}


# the default run checks one policy per observation model; every other shipped policy is checked in the slow run
# (CI runs both): each check compiles its own rollout, 12-30 s on a slow CPU
DEFAULT_RUN = {"attention", "attention_cnn"}


@pytest.mark.parametrize("name", [n if n in DEFAULT_RUN else pytest.param(n, marks=pytest.mark.slow)
                                  for n in pretrained.available()])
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


def test_a_cards_operating_point_is_set_on_top_of_the_training_environment():
    """`operating_point` (environment fields chosen after training) reaches the environment a shipped
    policy is run with; a field EnvParams lacks, or a value out of range, is an error naming the card."""
    from jaxclass.files import ArtifactError
    from jaxclass.policies.networks import load_policy, load_shipped, operating_env

    for name in pretrained.available():
        point = pretrained.card(name).get("operating_point", {})
        recorded = load_policy(pretrained.policy_path(name)).env
        loaded = load_shipped(name).env
        for field in set(EnvParams.FLAT_GROUP) - {"randomize_beliefs"}:
            want = point.get(field, getattr(recorded, field)) if recorded is not None else None
            assert recorded is None or getattr(loaded, field) == want, (name, field)
    assert load_shipped("attention_cnn").env.fusion_info_power == 9.0  # the shipped one's (trained with 4)
    env = EnvParams(fusion_pool="mean")
    for point, match in (({"fusion_info_power": 6.0}, None), ({"no_such_field": 1}, "operating_point must map"),
                         ({"fusion_info_power": -1.0}, "fusion_info_power")):
        if match is None:
            assert operating_env("x", env, {"operating_point": point}) == env.replace(fusion_info_power=6.0)
        else:
            with pytest.raises(ArtifactError, match=match):
                operating_env("x", env, {"operating_point": point})
