"""Policies trained with `python -m jaxclass.train` and shipped with the package.

Each is two files here: `<name>.npz`, a policy file in the one artifact format of
`jaxclass.files` (exactly what a run folder's policy.npz is: the parameters stacked over training
seeds, with the network, its config, the observation size and the training environment in its
header; `jaxclass.policies.load_shipped` reads them with the run folder's one loader), and
`<name>.json`, its card: the TrainConfig it was trained with and how (command, steps, wall time,
machine; docs/results.md). This package is data: names, paths, cards and the zoo built from them;
it imports nothing above `jaxclass.files` and `jaxclass.compat` (where the names retired in 0.2.0 are kept).

    python -m jaxclass.evaluate --policy attention,deepsets,lstm,single_target,handcrafted
"""

from __future__ import annotations

import json
from pathlib import Path

from jaxclass.compat import RETIRED
from jaxclass.files import ArtifactError, write_text

HERE = Path(__file__).parent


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


def entry(name: str, directory: Path = HERE, what: str = "shipped policy") -> tuple[Path, dict]:
    """(policy file, card) of shipped policy `name`, the card read once: RetiredPolicyError for a name
    retired in 0.2.0, FileNotFoundError naming the available ones, ArtifactError for an unreadable card."""
    npz, card_path = directory / f"{name}.npz", directory / f"{name}.json"
    if directory == HERE:
        check_not_retired(name, what)
    if not npz.exists() or not card_path.exists():
        raise FileNotFoundError(f"no {what} {name!r} in {directory}; available: {available()}")
    try:
        meta = json.loads(card_path.read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise ArtifactError(f"{card_path}: not a readable card: {type(err).__name__}") from None
    if not isinstance(meta, dict):
        raise ArtifactError(f"{card_path}: not a JSON object")
    return npz, meta


def policy_path(name: str, directory: Path = HERE) -> Path:
    """The policy file of shipped policy `name` (FileNotFoundError naming the available ones)."""
    return entry(name, directory)[0]


def card(name: str, directory: Path = HERE) -> dict:
    """The card of shipped policy `name`: how it was trained (`<name>.json`)."""
    return entry(name, directory)[1]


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
