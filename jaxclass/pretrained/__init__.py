"""Policies trained with `python -m jaxclass.train` and shipped with the package.

Each is two files here: `<name>.npz` (the parameter leaves, one array per tree path, leading axis
= training seed) and `<name>.json` (network name, the PPOConfig it was trained with, and how:
command, steps, wall time, machine; docs/results.md). `load(name)` rebuilds the parameter tree of
`jaxclass.nets.make(network)` and checks every leaf's shape against it, so a network change that
no longer fits a shipped file fails loudly instead of evaluating garbage.

    python -m jaxclass.evaluate --policy attention,deepsets,lstm,single_target,handcrafted
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import jax
import numpy as np

from jaxclass.files import ArtifactError, atomic_write, write_text

HERE = Path(__file__).parent


def available() -> list[str]:
    """Names of the shipped policies."""
    return sorted(p.stem for p in HERE.glob("*.npz") if (HERE / f"{p.stem}.json").exists())


def _key(path) -> str:
    return jax.tree_util.keystr(path)


def load(name: str, directory: Path = HERE) -> tuple[str, dict, dict]:
    """(network, params stacked over seeds, metadata) of a shipped policy."""
    from jaxclass import nets
    from jaxclass.sim import EnvParams

    npz, meta_path = directory / f"{name}.npz", directory / f"{name}.json"
    if not npz.exists() or not meta_path.exists():
        raise FileNotFoundError(f"no shipped policy {name!r} in {directory}; available: {available()}")
    try:
        meta = json.loads(meta_path.read_text())
        config = meta.get("config") if isinstance(meta.get("config"), dict) else {}
        init, _ = nets.make(meta["network"], nets.config_from_dict(meta["network"], config.get("network_config")))
        with np.load(npz, allow_pickle=False) as data:
            arrays = dict(data)
    except (OSError, ValueError, KeyError, TypeError, EOFError, zipfile.BadZipFile) as err:
        raise ArtifactError(f"{npz}: not a readable shipped policy (truncated or corrupted?): {type(err).__name__}") from None
    template = init(jax.random.PRNGKey(0), meta.get("obs_dim", EnvParams().obs_dim))
    leaves_t, treedef = jax.tree_util.tree_flatten_with_path(template)
    missing = [_key(p) for p, _ in leaves_t if _key(p) not in arrays]
    if missing or len(arrays) != len(leaves_t):
        raise ArtifactError(f"{npz}: parameters do not fit network {meta['network']!r} "
                         f"(missing {missing[:3]}, {len(arrays)} arrays for {len(leaves_t)} leaves)")
    leaves = []
    for p, leaf in leaves_t:
        a = arrays[_key(p)]
        if a.shape[1:] != np.shape(leaf):
            raise ArtifactError(f"{npz}: {_key(p)} has shape {a.shape[1:]}, network {meta['network']!r} wants "
                             f"{np.shape(leaf)}")
        leaves.append(a)
    return meta["network"], jax.tree_util.tree_unflatten(treedef, leaves), meta


def save(name: str, network: str, stacked_params, meta: dict, directory: Path = HERE) -> None:
    """Write `<name>.npz` and `<name>.json` atomically (temporary file, then rename)."""
    directory.mkdir(parents=True, exist_ok=True)
    flat = {_key(p): np.asarray(x) for p, x in jax.tree_util.tree_flatten_with_path(stacked_params)[0]}
    atomic_write(directory / f"{name}.npz", lambda f: np.savez_compressed(f, **flat))
    write_text(directory / f"{name}.json", json.dumps(dict(meta, network=network), indent=1))
