"""scripts/export_pretrained.py: run folders become one shipped policy whose card can be loaded again."""

import dataclasses
import gzip
import json
from pathlib import Path

import jax
import numpy as np
import pytest

from jaxclass import files, nets, pretrained
from jaxclass.features import NUM_FEATURES
from jaxclass.policies import save_policy
from jaxclass.train.config import NetworkSettings, RunSettings, TrainConfig
from scripts import export_pretrained


def _run_folder(path: Path, network: str, seed: int, network_config=None) -> None:
    """A finished one-seed run folder: policy file, config.json, two metrics rows."""
    path.mkdir()
    init, _ = nets.make(network)
    params = jax.tree_util.tree_map(lambda x: np.asarray(x)[None], init(jax.random.PRNGKey(seed), NUM_FEATURES))
    save_policy(path / files.POLICY_FILE, network, NUM_FEATURES, params, network_config)
    config = TrainConfig(network=NetworkSettings(network, network_config), run=RunSettings(seed=seed))
    (path / "config.json").write_text(json.dumps(config.to_dict()))
    per_update = config.ppo.num_envs * config.ppo.rollout_steps
    rows = [{"total_env_steps": per_update * (i + 1), "steps_per_s": 1000.0, "episode_return": 1.0 + i,
             "classified_fraction": 0.5} for i in range(2)]
    (path / "metrics.jsonl").write_text("\n".join(json.dumps(r) for r in rows))


@pytest.fixture
def shipped_here(tmp_path, monkeypatch):
    """Export into a temporary folder, not the package's."""
    out = tmp_path / "pretrained"
    out.mkdir()
    save = pretrained.save
    monkeypatch.setattr(pretrained, "save", lambda name, write, meta: save(name, write, meta, out))
    monkeypatch.setattr(pretrained, "HERE", out)
    return out


@pytest.mark.parametrize("network", ["lstm", "single_target", "deepsets"])
def test_the_card_records_the_networks_own_config_and_loads(tmp_path, shipped_here, network):
    """Exactly the network's config fields: lstm and single_target have no init_from, and the export
    must not add one (it did: Path('') is '.', a folder), or the card does not load."""
    runs = [tmp_path / f"s{s}" for s in (0, 1)]
    for s, run in enumerate(runs):
        _run_folder(run, network, 700 + s)
    assert export_pretrained.main([*map(str, runs), "x", "--note", "n"]) in (0, None)
    card = json.loads((shipped_here / "x.json").read_text())
    fields = {f.name for f in dataclasses.fields(nets.default_config(network))}
    assert set(card["config"]["network"]["config"]) == fields
    assert card["run_seeds"] == [700, 701] and card["config"]["run"]["num_seeds"] == 2
    per_update = TrainConfig().ppo.num_envs * TrainConfig().ppo.rollout_steps
    assert card["env_steps"] == 2 * per_update
    assert card["train_wall_s"] == pytest.approx(2 * per_update / 1000.0, abs=0.1)  # two updates at 1000 steps/s
    from jaxclass.policies import load_shipped

    shipped = load_shipped("x", shipped_here)
    assert shipped.network == network
    assert all(x.shape[0] == 2 for x in jax.tree_util.tree_leaves(shipped.params))  # the two seeds, stacked in order


def test_a_warm_start_from_a_local_run_folder_is_blanked(tmp_path, shipped_here):
    """A run started from a run folder on this machine: the card must not point at that folder."""
    start = tmp_path / "start"
    start.mkdir()
    runs = [tmp_path / f"s{s}" for s in (0, 1)]
    for s, run in enumerate(runs):
        config = dataclasses.replace(nets.default_config("attention"), init_from=str(start), init_seed=s)
        _run_folder(run, "attention", 800 + s, config)
    export_pretrained.main([*map(str, runs), "y"])
    card = json.loads((shipped_here / "y.json").read_text())
    assert card["config"]["network"]["config"]["init_from"] == ""
    assert card["run_init_from"] == [str(start)] * 2 and card["run_init_seeds"] == [0, 1]


def test_a_committed_run_folder_with_gzipped_metrics_exports(tmp_path, shipped_here):
    """Run folders committed under docs/results keep metrics.jsonl.gz: the card's curve is read from it."""
    runs = [tmp_path / f"s{s}" for s in (0, 1)]
    for s, run in enumerate(runs):
        _run_folder(run, "lstm", 900 + s)
        metrics = run / "metrics.jsonl"
        (run / "metrics.jsonl.gz").write_bytes(gzip.compress(metrics.read_bytes()))
        metrics.unlink()
    export_pretrained.main([*map(str, runs), "z"])
    card = json.loads((shipped_here / "z.json").read_text())
    per_update = TrainConfig().ppo.num_envs * TrainConfig().ppo.rollout_steps
    assert card["env_steps"] == 2 * per_update and card["train_wall_s"] == pytest.approx(2 * per_update / 1000.0, abs=0.1)


def test_runs_that_differ_in_more_than_their_seed_are_refused(tmp_path, shipped_here):
    _run_folder(tmp_path / "a", "lstm", 1)
    _run_folder(tmp_path / "b", "deepsets", 2)
    with pytest.raises(SystemExit):
        export_pretrained.main([str(tmp_path / "a"), str(tmp_path / "b"), "z"])
    assert not (shipped_here / "z.json").exists()
