"""Training checkpoints: the whole train state as a data-only `.npz` (`jaxclass.files`).

Written atomically (a crash or Ctrl-C during a write leaves the previous checkpoint intact).
Loading needs a template pytree of the same structure, built by the caller from the same config;
the file holds only arrays and JSON, so loading it runs no code from it.
"""

from __future__ import annotations

import os

import jax.numpy as jnp
import jax

from jaxclass.files import ArtifactError, load_tree, read_meta, save_tree

__all__ = ["ArtifactError", "load", "read_meta", "save"]


def save(path: str | os.PathLike, tree, meta: dict) -> None:
    save_tree(path, tree, meta)


def load(path: str | os.PathLike, template, added: dict | None = None):
    """(tree, meta) with `template`'s structure; raises ArtifactError (a ValueError) if the file
    is unreadable or does not match. `added`: fields newer than the file (`jaxclass.files.load_tree`)."""
    tree, meta = load_tree(path, template, added=added)
    return jax.tree_util.tree_map(jnp.asarray, tree), meta
