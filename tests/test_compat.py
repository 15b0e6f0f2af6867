"""Every rule of `jaxclass.compat` against files that earlier versions wrote (tests/data/):
- run_2026-12-16/: a run folder (flat config.json, no `last_chunk`; a checkpoint whose EnvState lacks
  the fields added since) stopped after 2 of 8 updates by the code of 2026-12-16 (commit 1bf83d2),
  and the policy that code finished it with (`--resume`);
- shipped_2026-12-14/: the shipped single_target policy of 2026-12-14 in the earlier shipped format
  (its card without the learning curve);
- config_2026-12-17.json, policy_2026-12-17.npz: the first files of the one artifact format."""

import json
import shutil
from pathlib import Path

import jax
import numpy as np
import pytest

from jaxclass import compat, files, nets, train
from jaxclass.ppo import DistillConfig, checkpoint
from jaxclass.train.resume import saved_run_config

DATA = Path(__file__).parent / "data"
RUN = DATA / "run_2026-12-16"


def _arrays(path: Path) -> list:
    with np.load(path) as data:
        return [data[k] for k in sorted(data.files) if k != files.META]


def test_a_run_recorded_on_2026_12_16_resumes_and_finishes_as_that_version_did(tmp_path):
    """Today's code continues the old run folder from its checkpoint (EnvState without `last_view`,
    `view_seen`, `evidence`, ...: `ADDED_FIELDS`, with an abstract template as `--resume` builds it) with
    whole last chunks (`recorded_last_chunk`), and ends with the policy the 2026-12-16 code ended it
    with: bit-identical at XLA's default optimisation level (measured, docs/journal.md); the suite runs
    at level 0, so within 1e-5 here (a wrong key or state would move Adam's steps of ~3e-4)."""
    out = tmp_path / "run"
    shutil.copytree(RUN, out)
    (out / "policy_finished_by_that_version.npz").unlink()
    config = saved_run_config(json.loads((RUN / "config.json").read_text()))
    assert config.ppo.last_chunk == compat.EARLIER_LAST_CHUNK and config.network.name == "single_target"
    train.run(config, out, resume=True, log=lambda *a, **k: None)
    got, want = _arrays(out / train.POLICY), _arrays(RUN / "policy_finished_by_that_version.npz")
    assert len(got) == len(want) == 10
    for g, w in zip(got, want):
        np.testing.assert_allclose(g, w, rtol=0, atol=1e-5)
    rows = [json.loads(line) for line in (out / "metrics.jsonl").read_text().splitlines()]
    assert [r["update"] for r in rows] == list(range(1, 9)) and rows[1]["total_env_steps"] == 256


def test_the_old_checkpoint_needs_the_added_fields_and_loads_with_them():
    """The checkpoint's tree lacks exactly `ADDED_FIELDS`: refused with one line without them; with
    them, every recorded array in place and the added fields at their reset value (zeros)."""
    config = saved_run_config(json.loads((RUN / "config.json").read_text()))
    stage = train.stages_of(config)[0]
    fresh, _, _ = train.build_stage(config, stage)
    template = jax.eval_shape(fresh, train.stage_keys(config, stage))
    with pytest.raises(files.ArtifactError, match="does not match this configuration"):
        checkpoint.load(RUN / "checkpoint.npz", template)
    state, meta = checkpoint.load(RUN / "checkpoint.npz", template, added=compat.ADDED_FIELDS)
    assert meta["total_updates"] == 2 and meta["phase"] == 0
    for name in compat.ADDED_FIELDS["EnvState"]:
        value = np.asarray(getattr(state.env_state, name))
        assert value.shape == getattr(template.env_state, name).shape and not value.any(), name
    assert len(jax.tree_util.tree_leaves(state)) == len(_arrays(RUN / "checkpoint.npz")) + len(compat.ADDED_FIELDS["EnvState"])


def test_the_earlier_shipped_format_of_2026_12_14_loads_and_is_checked(tmp_path):
    """One array per tree path and the network only in the card: read as recorded (the arrays as NumPy
    reads them), stacked over one seed, and a card that names another shape is refused with one line."""
    from jaxclass.policies import load_shipped

    shipped = DATA / "shipped_2026-12-14"
    assert not files.has_header(shipped / "single_target.npz")
    trained = load_shipped("single_target", shipped)
    assert trained.network == "single_target" and trained.env is None  # the card of then had no environment
    with np.load(shipped / "single_target.npz") as raw:
        for path, leaf in jax.tree_util.tree_flatten_with_path(trained.params)[0]:
            np.testing.assert_array_equal(np.asarray(leaf), raw[jax.tree_util.keystr(path)])
    assert jax.tree_util.tree_leaves(trained.params)[0].shape[0] == 1
    init, _ = nets.make("single_target", trained.network_config)
    compat.read_earlier_format(shipped / "single_target.npz", init(jax.random.PRNGKey(0), 9), "single_target")
    with pytest.raises(files.ArtifactError, match="has shape"):
        compat.read_earlier_format(shipped / "single_target.npz", init(jax.random.PRNGKey(0), 7), "single_target")
    (tmp_path / "x.npz").write_bytes((shipped / "single_target.npz").read_bytes()[:500])
    with pytest.raises(files.ArtifactError, match="truncated or corrupted"):
        compat.read_earlier_format(tmp_path / "x.npz", init(jax.random.PRNGKey(0), 9), "single_target")


def test_recorded_last_chunk_reads_whole_only_where_the_file_predates_the_field():
    old = json.loads((RUN / "config.json").read_text())
    assert compat.recorded_last_chunk(old) == "whole"
    assert compat.recorded_last_chunk(json.loads((DATA / "config_2026-12-17.json").read_text())) == "whole"
    today = train.TrainConfig().to_dict()
    assert compat.recorded_last_chunk(today) is None and compat.recorded_last_chunk(dict(old, last_chunk="exact")) is None
    assert saved_run_config(today).ppo.last_chunk == "exact"


def test_a_recorded_run_naming_a_retired_policy_reads_its_successor(capsys):
    raw = json.loads((DATA / "config_2026-12-17.json").read_text())
    assert raw["network_config"]["init_from"] == "attention"
    for old, (new, _) in compat.RETIRED.items():
        assert compat.successor(old) == new and compat.successor(new) is None
    renamed = saved_run_config(dict(raw, network_config=dict(raw["network_config"], init_from="attention_ft40")))
    assert renamed.network.config.init_from == "attention" and "retired in 0.2.0" in capsys.readouterr().err


def test_the_key_tag_and_teacher_shape_recorded_runs_used():
    """The distillation stage starts from fold_in(PRNGKey(seed), 999), and the search teacher perturbs
    with "white" noise unless its settings say otherwise (Search's own default is "hold")."""
    from jaxclass.policies.search import Search
    from jaxclass.train.teacher import teacher_policy

    config = train.TrainConfig().replace(distill=DistillConfig("handcrafted", 1000))
    stage = train.stages_of(config)[0]
    assert stage.is_distill and stage.key_tag == compat.DISTILL_KEY_TAG == 999
    np.testing.assert_array_equal(train.stage_keys(config, stage)[0],
                                  jax.random.split(jax.random.fold_in(jax.random.PRNGKey(0), 999), 1)[0])
    assert teacher_policy("search").perturb_shape == compat.TEACHER_PERTURB_SHAPE == "white"
    assert teacher_policy("search", ("perturb_shape=hold",)).perturb_shape == "hold"
    assert Search.__dataclass_fields__["perturb_shape"].default == "hold"
