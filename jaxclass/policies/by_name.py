"""Policies by name, as the command lines take them (`--policy random,attention,runs/my-run`): a
built-in rule, a shipped network (`jaxclass.pretrained`), the shipped single-target network
without its sequential memory, or a run folder of `python -m jaxclass.train` (its policy.npz).
Shared by `jaxclass.evaluate` and `jaxclass.render`."""

from __future__ import annotations

from pathlib import Path

from jaxclass import pretrained
from jaxclass.files import ArtifactError
from jaxclass.policies.handcrafted import handcrafted, random_policy
from jaxclass.policies.networks import load_policy, network_policies, teacher_policy
from jaxclass.policies.planner import planner

POLICY_FILE = "policy.npz"  # in a run folder of python -m jaxclass.train
BUILTIN = {"random": random_policy, "handcrafted": handcrafted, "planner": planner}
NEAREST = "single_target_nearest"  # the shipped single-target network without the sequential memory


class PolicySpecError(ValueError):
    """A `--policy` name that is none of the above, or a run folder whose policy cannot be loaded."""


def policies_by_name(spec: str) -> dict:
    """Comma-separated names -> {name: list of policies} (one per training seed; built-ins have one)."""
    out = {}
    for name in [s for s in spec.split(",") if s]:
        if name in BUILTIN:
            out[name] = [BUILTIN[name]]
            continue
        if name == NEAREST:
            out[name] = [teacher_policy("single_target")]
            continue
        if name in pretrained.available():
            network, params, _ = pretrained.load(name)
            out[name] = network_policies(network, params)
            continue
        if not Path(name).is_dir():
            raise PolicySpecError(f"--policy: {name!r} is neither a built-in ({', '.join(BUILTIN)}), a shipped policy "
                                  f"({', '.join(pretrained.available()) or 'none'}) nor a run folder")
        try:
            network, params = load_policy(Path(name) / POLICY_FILE)
        except ArtifactError as err:
            raise PolicySpecError(f"--policy: {err} (a run folder has policy.npz once its training ended)")
        if network == "mlp":
            raise PolicySpecError(f"--policy: {name!r} is a flat mlp policy, tied to its training target count")
        out[Path(name).name] = network_policies(network, params)
    return out
