"""What files and runs recorded by earlier versions need to keep loading and reproducing exactly:
every compatibility rule of the package, in one place, each with what it keeps working and since when.
`tests/test_compat.py` checks each against old files kept in `tests/data/` (written by those versions).

Rules kept here (and who applies them):
- `DISTILL_KEY_TAG`: the distillation stage's key tag (`jaxclass.train.stages`);
- `TEACHER_PERTURB_SHAPE`: the DAgger search teacher's perturbation shape (`jaxclass.train.teacher`);
- `ADDED_FIELDS`: state fields added since training checkpoints were first written
  (`jaxclass.files.load_tree`'s `added`, `--resume`);
- `EARLIER_LAST_CHUNK`, `recorded_last_chunk`: how runs recorded before `PPOConfig.last_chunk` chunk
  their last updates (`jaxclass.train.resume`);
- `RETIRED`, `successor`: shipped names retired in 0.2.0 (`jaxclass.pretrained`, `--resume`);
- `read_earlier_format`: shipped policy files of the format before the one artifact format
  (`jaxclass.policies.load_shipped`).
Two rules stay beside the tables they read, and are only named here: a flat config.json of the format
before the settings tree (`jaxclass.train.config.FLAT_NAMES`, which is also the command line's flag
table) and `EnvParams`'s flat field names (`jaxclass.sim.param_groups`, which are still its API).
A pickle from before the data-only files is refused with a note on converting it (`jaxclass.files`).
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import jax
import numpy as np

from jaxclass.files import ArtifactError

DISTILL_KEY_TAG = 999
"""The distillation stage's key tag (`fold_in(PRNGKey(seed), tag)`): the earlier code's checkpoint
index -1 offset by 1000, a value no phase list reaches; every recorded distillation started from it."""

TEACHER_PERTURB_SHAPE = "white"
"""The DAgger search teacher's `perturb_shape` where its settings name none: the default of every
recorded run's teacher_settings (which name only the fields they changed), kept when `Search`'s own
default became "hold"."""

ADDED_FIELDS = {"EnvState": ("last_view", "view_seen", "evidence", "evidence_weight", "views")}
"""Fields added to a state class since older training checkpoints were written: such a checkpoint
still resumes, with these at their reset values (2026-12-16 on)."""

EARLIER_LAST_CHUNK = "whole"
"""`PPOConfig.last_chunk` of runs recorded before it existed (2026-12-23): every chunk ran
`updates_per_chunk` updates and the rows past a stage's end were dropped."""

RETIRED = {"attention_exit": ("attention", "its weights are now 'attention'"),
           "attention_ft40": ("attention", "'attention' (today's best single-drone weights) was fine-tuned from it"),
           "deepsets_recipe": ("deepsets", "its weights are now 'deepsets'"),
           "deepsets_distill": ("deepsets", "'deepsets' is DeepSets at the attention policy's recipe and budget"),
           "lstm_distill": ("lstm", "its weights are now 'lstm'"),
           "single_target_recipe": ("single_target", "'single_target' is the fairer one-target row (docs/results.md)")}
"""Shipped names retired in 0.2.0 (CHANGELOG.md): name -> (successor, why)."""


def recorded_last_chunk(config_json) -> str | None:
    """`EARLIER_LAST_CHUNK` where a run folder's config.json (flat or nested) predates
    `PPOConfig.last_chunk`, else None (the recorded value stands)."""
    if not isinstance(config_json, dict):
        return None
    nested = config_json.get("ppo") if isinstance(config_json.get("ppo"), dict) else {}
    return None if "last_chunk" in config_json or "last_chunk" in nested else EARLIER_LAST_CHUNK


def successor(name: str) -> str | None:
    """The shipped name that replaced retired `name` (None: not retired)."""
    return RETIRED[name][0] if name in RETIRED else None


def read_earlier_format(npz: Path, template, network: str) -> dict:
    """Parameters stacked over seeds from a shipped file of the earlier format (one array per tree
    path, `jax.tree_util.keystr`; the network only in its card), every leaf's shape checked against
    `template` (one seed of `network`'s parameters): a one-line `ArtifactError` otherwise."""
    try:
        with np.load(npz, allow_pickle=False) as data:
            arrays = dict(data)
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as err:
        raise ArtifactError(f"{npz}: not a readable shipped policy (truncated or corrupted?): {type(err).__name__}") from None
    leaves_t, treedef = jax.tree_util.tree_flatten_with_path(template)
    key = jax.tree_util.keystr
    missing = [key(p) for p, _ in leaves_t if key(p) not in arrays]
    if missing or len(arrays) != len(leaves_t):
        raise ArtifactError(f"{npz}: parameters do not fit network {network!r} "
                            f"(missing {missing[:3]}, {len(arrays)} arrays for {len(leaves_t)} leaves)")
    leaves = []
    for p, leaf in leaves_t:
        a = arrays[key(p)]
        if a.shape[1:] != np.shape(leaf):
            raise ArtifactError(f"{npz}: {key(p)} has shape {a.shape[1:]}, network {network!r} wants {np.shape(leaf)}")
        leaves.append(a)
    return jax.tree_util.tree_unflatten(treedef, leaves)
