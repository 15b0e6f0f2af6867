"""Policies trained with `python -m jaxclass.train` and shipped with the package.

Each is two files here: `<name>.npz`, a policy file in the one artifact format of
`jaxclass.files` (exactly what a run folder's policy.npz is: the parameters stacked over training
seeds, with the network, its config, the observation size and the training environment in its
header; `jaxclass.policies.load_policy` reads both), and `<name>.json`, its card: the TrainConfig
it was trained with and how (command, steps, wall time, machine, learning curve; docs/results.md).
Loading rebuilds the parameter tree of `jaxclass.nets.make(network)` and checks every leaf's shape
against it, so a network change that no longer fits a shipped file fails loudly instead of
evaluating garbage. Files of the earlier shipped format (one array per tree path, the network
only in the card) still load.

    python -m jaxclass.evaluate --policy attention,deepsets,lstm,single_target,handcrafted
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import jax
import numpy as np

from jaxclass import files
from jaxclass.files import ArtifactError, write_text

HERE = Path(__file__).parent


def available() -> list[str]:
    """Names of the shipped policies."""
    return sorted(p.stem for p in HERE.glob("*.npz") if (HERE / f"{p.stem}.json").exists())


def policy_path(name: str, directory: Path = HERE) -> Path:
    """The policy file of shipped policy `name` (FileNotFoundError naming the available ones)."""
    npz, card = directory / f"{name}.npz", directory / f"{name}.json"
    if not npz.exists() or not card.exists():
        raise FileNotFoundError(f"no shipped policy {name!r} in {directory}; available: {available()}")
    return npz


def card(name: str, directory: Path = HERE) -> dict:
    """The card of shipped policy `name`: how it was trained (`<name>.json`)."""
    policy_path(name, directory)
    try:
        meta = json.loads((directory / f"{name}.json").read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise ArtifactError(f"{directory / f'{name}.json'}: not a readable card: {type(err).__name__}") from None
    if not isinstance(meta, dict):
        raise ArtifactError(f"{directory / f'{name}.json'}: not a JSON object")
    return meta


def is_policy_file(path: Path) -> bool:
    """Whether `path` is in the one artifact format (a header), not the earlier shipped format."""
    try:
        with np.load(path, allow_pickle=False) as data:
            return files.META in data.files
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as err:
        raise ArtifactError(f"{path}: not a readable shipped policy (truncated or corrupted?): {type(err).__name__}") \
            from None


def load(name: str, directory: Path = HERE) -> tuple[str, dict, dict]:
    """(network, params stacked over seeds, card) of a shipped policy, either format."""
    from jaxclass import nets
    from jaxclass.sim import EnvParams

    npz, meta = policy_path(name, directory), card(name, directory)
    if is_policy_file(npz):  # the run folder's format: its one loader
        from jaxclass.policies.networks import load_policy

        trained = load_policy(npz)
        return trained.network, trained.params, dict(meta, network=trained.network)
    try:  # the earlier shipped format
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


def save(name: str, write_policy, meta: dict, directory: Path = HERE) -> None:
    """Write `<name>.npz` with `write_policy(path)` (`jaxclass.policies.save_policy`, the run
    folder's format) and the card `<name>.json`, each atomically."""
    directory.mkdir(parents=True, exist_ok=True)
    write_policy(directory / f"{name}.npz")
    write_text(directory / f"{name}.json", json.dumps(meta, indent=1))
