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


# names retired in 0.2.0 (CHANGELOG.md): the zoo is named by role; each answers with its successor
RETIRED = {"attention_exit": ("attention", "its weights are now 'attention'"),
           "attention_ft40": ("attention", "'attention' (today's best single-drone weights) was fine-tuned from it"),
           "deepsets_recipe": ("deepsets", "its weights are now 'deepsets'"),
           "deepsets_distill": ("deepsets", "'deepsets' is DeepSets at the attention policy's recipe and budget"),
           "lstm_distill": ("lstm", "its weights are now 'lstm'"),
           "single_target_recipe": ("single_target", "'single_target' is the fairer one-target row (docs/results.md)")}


class RetiredPolicyError(ValueError):
    """A shipped name retired in 0.2.0: one line naming its successor (exit 2 on the command lines)."""


def retired_message(name: str, what: str = "shipped policy") -> str:
    """One line: retired name `name` and its successor."""
    successor, why = RETIRED[name]
    return f"{what} {name!r} was retired in 0.2.0: use {successor!r} ({why}; CHANGELOG.md)"


def check_not_retired(name: str, what: str = "shipped policy") -> None:
    """RetiredPolicyError where `name` is a retired shipped name."""
    if name in RETIRED:
        raise RetiredPolicyError(retired_message(name, what))


def available() -> list[str]:
    """Names of the shipped policies."""
    return sorted(p.stem for p in HERE.glob("*.npz") if (HERE / f"{p.stem}.json").exists())


def policy_path(name: str, directory: Path = HERE) -> Path:
    """The policy file of shipped policy `name` (FileNotFoundError naming the available ones)."""
    npz, card = directory / f"{name}.npz", directory / f"{name}.json"
    if directory == HERE:
        check_not_retired(name)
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


def _trained_on(config: dict) -> dict:
    """Targets, dynamics, observation model and drones of a card's training config (nested or flat)."""
    ppo, env = config.get("ppo", config), config.get("env", config)
    phases = ppo.get("phases") or [{"min_targets": env.get("min_targets", 1), "max_targets": env.get("max_targets", 1)}]
    return {"targets": [min(p["min_targets"] for p in phases), max(p["max_targets"] for p in phases)],
            "dynamics": env.get("dynamics", "constant_velocity"),
            "observation_model": env.get("observation_model", "synthetic"),
            "drones": env.get("num_drones", 1)}


def zoo() -> list[dict]:
    """The zoo: one dict per shipped policy from its card (role, recommended, network, what it was trained on,
    budget, held-out figures), the recommended ones first; `python -m jaxclass policies` prints it."""
    rows = []
    for name in available():
        meta = card(name)
        machine = meta.get("machine") or {}
        rows.append({"name": name, "role": meta.get("role", ""), "recommended": bool(meta.get("recommended")),
                     "network": meta.get("network", ""), "trained_on": _trained_on(meta.get("config") or {}),
                     "env_steps": meta.get("env_steps"), "budget": meta.get("budget", ""),
                     "train_wall_s": meta.get("train_wall_s"), "machine": machine.get("cpu", ""),
                     "previous_name": meta.get("previous_name"), "held_out": meta.get("held_out")})
    return sorted(rows, key=lambda r: (not r["recommended"], r["name"]))
