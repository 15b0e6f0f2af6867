"""Atomic checkpoints of a pytree: write a temporary file, fsync, rename over the old one.

A crash or Ctrl-C during a write leaves the previous checkpoint intact. Leaves are stored as
NumPy arrays; loading needs a template pytree of the same structure (built by the caller from
the same config), so no code objects are unpickled.
"""

from __future__ import annotations

import os
import pickle
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

FORMAT = 1


def save(path: str | os.PathLike, tree, meta: dict) -> None:
    path = Path(path)
    leaves = [np.asarray(x) for x in jax.tree_util.tree_leaves(tree)]
    payload = {"format": FORMAT, "meta": meta, "structure": str(jax.tree_util.tree_structure(tree)), "leaves": leaves}
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        pickle.dump(payload, f, protocol=pickle.HIGHEST_PROTOCOL)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def load(path: str | os.PathLike, template):
    """(tree, meta) with `template`'s structure; raises ValueError if the file does not match."""
    with open(path, "rb") as f:
        payload = pickle.load(f)
    if payload.get("format") != FORMAT:
        raise ValueError(f"{path}: unknown checkpoint format {payload.get('format')!r}")
    structure = jax.tree_util.tree_structure(template)
    if payload["structure"] != str(structure):
        raise ValueError(f"{path}: checkpoint does not match this configuration (different pytree structure)")
    shapes = [np.shape(x) for x in jax.tree_util.tree_leaves(template)]
    if [x.shape for x in payload["leaves"]] != shapes:
        raise ValueError(f"{path}: checkpoint array shapes do not match this configuration")
    return jax.tree_util.tree_unflatten(structure, [jnp.asarray(x) for x in payload["leaves"]]), payload["meta"]


def read_meta(path: str | os.PathLike) -> dict:
    """The metadata of a checkpoint, without its arrays' structure check."""
    with open(path, "rb") as f:
        return pickle.load(f)["meta"]
