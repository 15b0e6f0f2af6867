"""Data-only artifacts (jaxclass/files.py): round trip, atomic writes, and every bad file refused
with one line (exit 2 in the CLIs), a crafted pickle never executed."""

import os
import pickle
import subprocess
import sys

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass import files, nets
from jaxclass.policies import load_policy, save_policy
from jaxclass.features import NUM_FEATURES


class _RunsCode:
    """Unpickling this creates a marker file: what a crafted policy.pkl could do."""

    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


def _params(seeds=2):
    init, _ = nets.make("deepsets")
    return jax.tree_util.tree_map(lambda x: jnp.stack([x + i for i in range(seeds)]), init(jax.random.PRNGKey(0), NUM_FEATURES))


def test_tree_round_trip_and_no_temp_file_left(tmp_path):
    tree = {"a": np.arange(3.0), "b": [np.ones((2, 2), np.float32), np.int32(7)]}
    files.save_tree(tmp_path / "t.npz", tree, {"step": 5})
    out, meta = files.load_tree(tmp_path / "t.npz", tree)
    assert meta == {"step": 5}
    jax.tree_util.tree_map(np.testing.assert_array_equal, out, tree)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.npz"]
    with np.load(tmp_path / "t.npz", allow_pickle=False) as data:  # plain arrays only
        assert all(data[k].dtype != object for k in data.files)


def test_mismatched_and_broken_files_give_one_line(tmp_path):
    tree = {"a": np.zeros(3), "b": np.zeros((2, 2))}
    path = tmp_path / "t.npz"
    files.save_tree(path, tree, {})
    with pytest.raises(files.ArtifactError, match="array 0 has shape"):
        files.load_tree(path, {"a": np.zeros(4), "b": np.zeros((2, 2))})
    with pytest.raises(files.ArtifactError, match="different parameter tree"):
        files.load_tree(path, {"a": np.zeros(3)})
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(files.ArtifactError, match="truncated or corrupted"):
        files.load_tree(path, tree)
    path.write_bytes(b"\x00" * 100)
    with pytest.raises(files.ArtifactError, match="truncated or corrupted"):
        files.read_meta(path)


def test_policy_round_trip_and_shape_check(tmp_path):
    params = _params()
    save_policy(tmp_path / "policy.npz", "deepsets", NUM_FEATURES, params)
    trained = load_policy(tmp_path / "policy.npz")
    network, loaded = trained.network, trained.params
    assert network == "deepsets"
    jax.tree_util.tree_map(np.testing.assert_array_equal, loaded, params)
    save_policy(tmp_path / "other.npz", "lstm", NUM_FEATURES, params)
    with pytest.raises(files.ArtifactError, match="does not match|has shape"):
        load_policy(tmp_path / "other.npz")


def test_crafted_pickle_is_refused_and_never_run(tmp_path):
    run = tmp_path / "downloaded-run"
    run.mkdir()
    marker = tmp_path / "pwned"
    (run / "policy.pkl").write_bytes(pickle.dumps(_RunsCode(marker)))
    p = subprocess.run([sys.executable, "-m", "jaxclass.cli.evaluate", "--policy", str(run), "--targets", "1",
                        "--episodes", "1", "--out", str(tmp_path / "eval")], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2, p.stderr
    assert "is a pickle from an older jaxclass" in p.stderr and "convert_pickle.py" in p.stderr
    assert "Traceback" not in p.stderr
    assert not marker.exists()


def test_truncated_policy_and_checkpoint_exit_2(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    save_policy(run / "policy.npz", "deepsets", NUM_FEATURES, _params())
    (run / "policy.npz").write_bytes((run / "policy.npz").read_bytes()[:200])
    p = subprocess.run([sys.executable, "-m", "jaxclass.cli.evaluate", "--policy", str(run), "--targets", "1",
                        "--episodes", "1"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "truncated or corrupted" in p.stderr and "Traceback" not in p.stderr
    (run / "config.json").write_text("{}")
    (run / "checkpoint.npz").write_bytes(b"PK\x03\x04 not really")
    p = subprocess.run([sys.executable, "-m", "jaxclass.train", "--resume", str(run)], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 2 and "truncated or corrupted" in p.stderr and "Traceback" not in p.stderr


def _old_env_state_class():
    """EnvState as it was before the novel-view fusion fields (the same name, as in an old file)."""
    import chex

    from jaxclass.compat import ADDED_FIELDS
    from jaxclass.sim.state import EnvState

    new = set(ADDED_FIELDS["EnvState"])
    fields = [f for f in EnvState.__dataclass_fields__ if f not in new]
    return chex.dataclass(type("EnvState", (), {"__annotations__": {f: chex.Array for f in fields}})), fields


def test_a_checkpoint_from_before_added_state_fields_still_loads(tmp_path):
    """A train-state-like tree whose EnvState lacks `last_view`/`view_seen` (today's files before
    issue 24) loads into today's template: every old array in place, the new fields at the
    template's (reset) values; without `added` it is refused with one line."""
    from jaxclass.ppo import checkpoint
    from jaxclass.sim import EnvParams, reset
    from jaxclass.compat import ADDED_FIELDS

    _, state = jax.vmap(reset, in_axes=(0, None))(jax.random.split(jax.random.PRNGKey(3), 4), EnvParams(max_targets=3))
    state = state.replace(belief=state.belief + 0.25, time_step=state.time_step + 7)  # not the template's values
    old_cls, fields = _old_env_state_class()
    old = {"env_state": old_cls(**{f: getattr(state, f) for f in fields}), "step": jnp.int32(5)}
    assert "last_view" not in str(jax.tree_util.tree_structure(old))
    checkpoint.save(tmp_path / "ckpt.npz", old, {"update": 5})
    template = {"env_state": state.replace(belief=state.belief * 0, time_step=state.time_step * 0,
                                           last_view=state.last_view + 1.0), "step": jnp.int32(0)}
    tree, meta = checkpoint.load(tmp_path / "ckpt.npz", template, added=ADDED_FIELDS)
    assert meta == {"update": 5} and int(tree["step"]) == 5
    for f in fields:
        np.testing.assert_array_equal(np.asarray(getattr(tree["env_state"], f)), np.asarray(getattr(state, f)), err_msg=f)
    np.testing.assert_array_equal(np.asarray(tree["env_state"].last_view), np.asarray(template["env_state"].last_view))
    np.testing.assert_array_equal(np.asarray(tree["env_state"].view_seen), np.zeros((4, 3), bool))
    with pytest.raises(files.ArtifactError, match="does not match this configuration"):
        checkpoint.load(tmp_path / "ckpt.npz", template)
    checkpoint.save(tmp_path / "new.npz", template, {})  # today's files load as before
    tree, _ = checkpoint.load(tmp_path / "new.npz", template, added=ADDED_FIELDS)
    np.testing.assert_array_equal(np.asarray(tree["env_state"].last_view), np.asarray(template["env_state"].last_view))
