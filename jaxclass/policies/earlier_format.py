"""Shipped policy files of the format before the one artifact format (one array per tree path, the
network only in the card): read for compatibility, never written. Every file shipped since 0.1.0 has
the header of `jaxclass.files` and is read by `jaxclass.policies.networks.load_policy`."""

from __future__ import annotations

import zipfile
from pathlib import Path

import jax
import numpy as np

from jaxclass import files, nets, pretrained
from jaxclass.files import ArtifactError
from jaxclass.sim import EnvParams


def is_policy_file(path: Path) -> bool:
    """Whether `path` is in the one artifact format (a header), not the earlier shipped format."""
    try:
        with np.load(path, allow_pickle=False) as data:
            return files.META in data.files
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as err:
        raise ArtifactError(f"{path}: not a readable shipped policy (truncated or corrupted?): {type(err).__name__}") \
            from None


def load_earlier_format(name: str, directory: Path = pretrained.HERE) -> tuple[str, dict, dict]:
    """(network, params stacked over seeds, card) of a shipped file in the earlier format, every leaf's
    shape checked against the network the card names (one-line `ArtifactError` otherwise)."""
    npz, meta = pretrained.policy_path(name, directory), pretrained.card(name, directory)
    try:
        config = meta.get("config") if isinstance(meta.get("config"), dict) else {}
        init, _ = nets.make(meta["network"], nets.config_from_dict(meta["network"], config.get("network_config")))
        with np.load(npz, allow_pickle=False) as data:
            arrays = dict(data)
    except (OSError, ValueError, KeyError, TypeError, EOFError, zipfile.BadZipFile) as err:
        raise ArtifactError(f"{npz}: not a readable shipped policy (truncated or corrupted?): {type(err).__name__}") from None
    template = init(jax.random.PRNGKey(0), meta.get("obs_dim", EnvParams().obs_dim))
    leaves_t, treedef = jax.tree_util.tree_flatten_with_path(template)
    key = jax.tree_util.keystr
    missing = [key(p) for p, _ in leaves_t if key(p) not in arrays]
    if missing or len(arrays) != len(leaves_t):
        raise ArtifactError(f"{npz}: parameters do not fit network {meta['network']!r} "
                            f"(missing {missing[:3]}, {len(arrays)} arrays for {len(leaves_t)} leaves)")
    leaves = []
    for p, leaf in leaves_t:
        a = arrays[key(p)]
        if a.shape[1:] != np.shape(leaf):
            raise ArtifactError(f"{npz}: {key(p)} has shape {a.shape[1:]}, network {meta['network']!r} wants "
                                f"{np.shape(leaf)}")
        leaves.append(a)
    return meta["network"], jax.tree_util.tree_unflatten(treedef, leaves), meta
