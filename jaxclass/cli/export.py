"""Export a policy to ONNX for a flight stack without JAX: `python -m jaxclass export --policy NAME|RUN_FOLDER --out DIR`.

Writes `DIR/policy.onnx` and `DIR/contract.json`; `--detector` writes the CNN instead (`DIR/detector.onnx`
and `DIR/detector_contract.json`: crops -> calibrated class probabilities). The policy's graph takes the
observation by the names of `jaxclass.sim.Observation`'s fields, `features` float32 (batch, targets,
features) and `mask` bool (batch, targets), the batch and target axes dynamic, and returns `action` float32
(batch, 3), the action `evaluate` flies (the mean of the policy's Gaussian clipped to [-1, 1]), and `value`
float32 (batch,), the critic. `contract.json` says what a flight stack needs to feed it: each feature
column's meaning and scaling, the mask, the action's meaning and bounds, the environment the policy was
trained on, the jaxclass version and the sha256 of the source policy file.

The converter is jax2onnx (the `[deploy]` extra: jax2onnx, onnx, onnxruntime): it traces the same `apply`
that training and evaluation run, so there is no second implementation of the network to keep in step. Set
networks `attention`, `deepsets`, `lstm` (it reads one observation's targets as a sequence sorted by
distance and keeps no state between steps; its target axis is fixed) and `attention_team` (one observation
per drone, the joint action) export; the single-target network (flown through the sequential extension), the
search and the hand-written rule answer with one line, exit 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import logging
import sys
from pathlib import Path

import jax
import jax.numpy as jnp

from jaxclass import __version__, features, files, nets, pretrained
from jaxclass.features import MATE_DIM
from jaxclass.cli.arguments import ArgumentParser, write_failed

EXPORTABLE = ("attention", "deepsets", "lstm", "attention_team")
ONNX_FILE, CONTRACT_FILE = "policy.onnx", "contract.json"
DETECTOR_FILE, DETECTOR_CONTRACT_FILE = "detector.onnx", "detector_contract.json"
# networks whose target axis is fixed (pad with mask False): the LSTM sorts its targets by distance, and
# jax2onnx 0.17 converts a sort only along a static axis. Its length: `--max-targets`, by default the
# larger of the training environment's max_targets and the 40 the zoo evaluates at.
STATIC_TARGETS = ("lstm",)
STATIC_TARGETS_DEFAULT = 40
RULES = ("search", "handcrafted", "sequential")  # evaluate's policies that are programs, not networks
OPSET = 21


class ExportError(ValueError):
    """A policy that cannot be exported (one line; exit 2 on the command line)."""


def _source(policy: str):
    """(TrainedPolicy, path of its policy file) of a shipped name or a run folder."""
    from jaxclass.policies.networks import load_policy, load_shipped

    if Path(policy).is_dir():
        path = Path(policy) / files.POLICY_FILE
        if not path.exists():
            raise ExportError(f"--policy {policy}: no {files.POLICY_FILE} there (has its training ended?)")
        return load_policy(path), path
    if policy in RULES:
        raise ExportError(f"--policy {policy}: a program run by the host (planning or a rule), not a network; only "
                          f"trained networks export ({', '.join(EXPORTABLE)})")
    if policy in pretrained.RETIRED:
        raise ExportError(f"--policy: {pretrained.retired_message(policy)}")
    if policy not in pretrained.available():
        raise ExportError(f"--policy must be a shipped policy ({', '.join(pretrained.available())}) or a run folder, "
                          f"got {policy!r}")
    return load_shipped(policy), pretrained.policy_path(policy)


def _feature_columns(obs_dim: int) -> list[dict]:
    cols = [("rel_pos_x", "(target - drone) x position in the drone's body frame / EnvParams.obs_pos_scale"),
            ("rel_pos_y", "(target - drone) y position in the drone's body frame / EnvParams.obs_pos_scale"),
            ("rel_vel_x", "(target - drone) x velocity in the body frame / EnvParams.obs_vel_scale"),
            ("rel_vel_y", "(target - drone) y velocity in the body frame / EnvParams.obs_vel_scale"),
            ("facing_cos", "cos(target heading - drone yaw)"), ("facing_sin", "sin(target heading - drone yaw)"),
            ("belief_entropy", "normalised entropy of the fused class belief, [0, 1]"),
            ("measurement_entropy", "normalised entropy of this step's measurement, 1 if unseen"),
            ("classified", "1 once the target is classified, else 0")]
    if obs_dim == features.NUM_ARENA_FEATURES:
        cols += [("target_arena_x", "target x / (arena_size / 2) - 1, world frame"),
                 ("target_arena_y", "target y / (arena_size / 2) - 1, world frame"),
                 ("drone_arena_x", "drone x / (arena_size / 2) - 1"), ("drone_arena_y", "drone y / (arena_size / 2) - 1"),
                 ("drone_yaw_cos", "cos(drone yaw)"), ("drone_yaw_sin", "sin(drone yaw)")]
    return [{"index": i, "name": n, "meaning": m} for i, (n, m) in enumerate(cols[:obs_dim])]


def contract(trained, path: Path, seed_index: int, max_targets: int | None = None) -> dict:
    """What a flight stack needs to feed the exported graph and read its output."""
    env = trained.env
    dim = env.obs_dim if env else features.NUM_FEATURES
    targets = "targets"
    if trained.network in STATIC_TARGETS:
        targets = max_targets or max(getattr(env, "max_targets", 0), STATIC_TARGETS_DEFAULT)
    return {
        "format": "jaxclass.onnx_policy/1", "jaxclass_version": __version__,
        "source": {"policy_file": str(path), "sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
                   "network": trained.network, "network_config": dataclasses.asdict(trained.network_config)
                   if dataclasses.is_dataclass(trained.network_config) else None, "seed_index": seed_index},
        "inputs": {
            "features": {"dtype": "float32", "shape": ["batch", targets, dim],
                         "frame": "the drone's body frame: x forward, y left (jaxclass/features.py)",
                         "columns": _feature_columns(dim),
                         "scales": {"obs_pos_scale_m": getattr(env, "obs_pos_scale", None),
                                    "obs_vel_scale_m_per_s": getattr(env, "obs_vel_scale", None)}},
            "mask": {"dtype": "bool", "shape": ["batch", targets],
                     "meaning": "True for a real target, False for padding rows (their features are ignored); at "
                                "least one True per row" + ("" if targets == "targets" else
                                f"; the target axis is fixed: pad to {targets} rows with mask False")}},
        "outputs": {
            "action": {"dtype": "float32", "shape": ["batch", 3], "bounds": [-1.0, 1.0],
                       "meaning": "the viewpoint command evaluate flies: the mean of the policy's Gaussian clipped to "
                                  "[-1, 1]^3, a displacement of the viewpoint (docs/api.md, the action)",
                       "viewpoint": {"dx_dy_m": "action[:2] * max_step_m, in the body frame (x forward, y left)",
                                     "dyaw_rad": "action[2] * max_dyaw_rad",
                                     "max_step_m": None if env is None else env.max_step_m,
                                     "max_dyaw_rad": None if env is None else env.max_dyaw}},
            "value": {"dtype": "float32", "shape": ["batch"], "meaning": "the critic's estimate of the return"}},
        "environment": None if env is None else env.to_dict(),
        "opset": OPSET,
    }


def _as_team(terms: dict, drones: int) -> dict:
    """The contract of a team network: one observation per drone (`jaxclass.sim.team.learner_observation`)."""
    f = terms["inputs"]["features"]
    dim = f["shape"][2] + 1
    f["shape"], terms["inputs"]["mask"]["shape"] = ["batch", drones, "rows", dim], ["batch", drones, "rows"]
    f["team_rows"] = (f"per drone (its body frame): its target rows (the columns below, then a 0 flag column), then "
                      f"its {drones - 1} teammate row(s): MATE_DIM = {MATE_DIM} columns (relative position / "
                      f"obs_pos_scale, relative velocity / obs_vel_scale, cos and sin of the yaw difference), zeros to "
                      f"{dim - 1} columns, then a 1 flag column; the teammates' mask is True")
    terms["outputs"]["action"]["shape"] = ["batch", drones, 3]
    terms["outputs"]["action"]["meaning"] += "; one row per drone, in the drones' order"
    return terms


def act_function(trained, seed_index: int = 0):
    """(features (B, M, F), mask (B, M)) -> (action (B, 3), value (B,)): the policy as evaluate flies it (a team
    network: (B, K, rows, F + 1), (B, K, rows) -> (B, K, 3), (B,))."""
    seeds = jax.tree_util.tree_leaves(trained.params)[0].shape[0]
    if not 0 <= seed_index < seeds:
        raise ExportError(f"--seed-index must be in [0, {seeds - 1}] for this policy, got {seed_index}")
    params = jax.tree_util.tree_map(lambda x: jnp.asarray(x[seed_index]), trained.params)
    _, apply = nets.make(trained.network, trained.network_config)

    def act(features, mask):
        mean, _, value = jax.vmap(apply, in_axes=(None, 0, 0))(params, features, mask)
        mean = mean.reshape(features.shape[:-2] + (3,))  # a team network's joint action: (B, K, 3)
        return jnp.clip(mean, -1.0, 1.0), value

    return act


def _converter():
    try:
        from jax2onnx import to_onnx
    except ImportError:
        raise ExportError("export needs the [deploy] extra: pip install -e '.[deploy]' (jax2onnx, onnx, onnxruntime)") \
            from None
    logging.getLogger("onnx_ir").setLevel(logging.ERROR)  # its serialiser warns about untyped shape constants
    return to_onnx


def _write(out: Path, onnx_name: str, model, contract_name: str, terms: dict) -> None:
    out.mkdir(parents=True, exist_ok=True)
    files.atomic_write(out / onnx_name, lambda f: f.write(model.SerializeToString()))
    files.write_text(out / contract_name, json.dumps(terms, indent=1))


def export(policy: str, out: str | Path, seed_index: int = 0, max_targets: int | None = None) -> dict:
    """Write `out/policy.onnx` and `out/contract.json` for shipped policy or run folder `policy`; the contract.
    `max_targets` fixes the target axis of networks that need it (`STATIC_TARGETS`)."""
    if max_targets is not None and not 1 <= max_targets <= 10_000:
        raise ExportError(f"--max-targets must be in [1, 10000], got {max_targets}")
    trained, path = _source(policy)
    if trained.network not in EXPORTABLE:
        raise ExportError(f"--policy {policy}: network {trained.network!r} cannot be exported yet (exportable: "
                          f"{', '.join(EXPORTABLE)}; the sequential single-target flight is not in the graph)")
    to_onnx = _converter()
    act = act_function(trained, seed_index)
    terms = contract(trained, path, seed_index, max_targets)
    if nets.takes_team(trained.network):
        terms = _as_team(terms, trained.env.num_drones)
    shape = tuple(terms["inputs"]["features"]["shape"])
    model = to_onnx(act, [jax.ShapeDtypeStruct(shape, jnp.float32), jax.ShapeDtypeStruct(shape[:-1], jnp.bool_)],
                    model_name=f"jaxclass_{trained.network}", opset=OPSET,
                    input_names=["features", "mask"], output_names=["action", "value"])
    _write(Path(out), ONNX_FILE, model, CONTRACT_FILE, terms)
    return terms


def detector_function(weights: str = ""):
    """crops (B, S, S) -> probabilities (B, 11) of the CNN `weights` ("" = shipped), calibrated as
    the simulator reads it (softmax of logits / the fitted temperature; `cnn_calibrated=True`)."""
    from jaxclass.perception.cnn import cnn_logits, load_cnn, pool_by_reshape

    params, config = load_cnn(weights)

    def probs(crops):
        return jax.nn.softmax(cnn_logits(params, crops, pool=pool_by_reshape) / config.temperature, axis=-1)

    return probs, config


def detector_contract(weights: str = "") -> dict:
    from jaxclass.perception import cnn, crop

    _, config = cnn.load_cnn(weights)
    path = Path(weights) if weights else cnn.WEIGHTS_FILE
    s = config.crop_px
    return {
        "format": "jaxclass.onnx_detector/1", "jaxclass_version": __version__,
        "source": {"weights_file": str(path), "sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
                   "config": dataclasses.asdict(config)},
        "inputs": {"crops": {
            "dtype": "float32", "shape": ["batch", s, s], "channels": "one grey channel, rows top to bottom",
            "value_range": f"background 0.0, target body {crop.PLATE}, ink 1.0, plus sensor noise (not clipped)",
            "window": "the square image window centred on the projected digit centre, side = the digit's projected "
                      f"height, resampled to {s} x {s} (jaxclass/perception/crop.py, docs/perception.md)"}},
        "outputs": {"probs": {
            "dtype": "float32", "shape": ["batch", config.num_classes + 1],
            "meaning": f"softmax over digits 0..{config.num_classes - 1} and a last 'no digit' class, logits divided by "
                       f"the fitted temperature {config.temperature:.6g} (calibrated as shipped)",
            "reading": "the simulator keeps the episode's C digits and 'no digit', renormalises, and reads the top digit "
                       "only where it beats 'no digit' and 1/C (jaxclass.perception.reading.reading_from_probs)"}},
        "opset": OPSET,
    }


def export_detector(out: str | Path, weights: str = "") -> dict:
    """Write `out/detector.onnx` and `out/detector_contract.json` for CNN weights ("" = shipped); the contract."""
    to_onnx = _converter()
    probs, config = detector_function(weights)
    terms = detector_contract(weights)
    model = to_onnx(probs, [jax.ShapeDtypeStruct(("batch", config.crop_px, config.crop_px), jnp.float32)],
                    model_name="jaxclass_detector", opset=OPSET, input_names=["crops"], output_names=["probs"])
    _write(Path(out), DETECTOR_FILE, model, DETECTOR_CONTRACT_FILE, terms)
    return terms


def main(argv: list[str] | None = None) -> int:
    ap = ArgumentParser(prog="python -m jaxclass export", description=__doc__.split("\n\n")[0],
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    what = ap.add_mutually_exclusive_group(required=True)
    what.add_argument("--policy", help="a shipped name (python -m jaxclass policies) or a run folder")
    what.add_argument("--detector", nargs="?", const="", metavar="WEIGHTS",
                      help="the CNN detector instead (the shipped weights, or a weights file)")
    ap.add_argument("--out", type=Path, required=True, help="folder for policy.onnx and contract.json")
    ap.add_argument("--seed-index", type=int, default=0, help="which training seed of the policy (default 0)")
    ap.add_argument("--max-targets", type=int, help="the fixed target axis of the LSTM's graph (default: the larger of "
                    f"its training max_targets and {STATIC_TARGETS_DEFAULT}); the other networks take any number")
    args = ap.parse_args(argv)
    try:
        if args.detector is not None:
            export_detector(args.out, args.detector)
        else:
            export(args.policy, args.out, args.seed_index, args.max_targets)
    except (ExportError, files.ArtifactError) as err:
        ap.error(str(err))
    except OSError as err:
        return write_failed(ap.prog, err, args.out)
    names = (DETECTOR_FILE, DETECTOR_CONTRACT_FILE) if args.detector is not None else (ONNX_FILE, CONTRACT_FILE)
    print(f"wrote {args.out / names[0]} and {args.out / names[1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
