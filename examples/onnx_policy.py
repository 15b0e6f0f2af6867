"""Fly an exported policy with numpy and onnxruntime only (no JAX, no jaxclass): what a drone's
companion computer runs.

    python -m jaxclass export --policy attention --out exported     # on the training machine
    python -m jaxclass export --detector --out exported
    python examples/onnx_policy.py --model exported                   # here: one decision on a made-up scene

`observe` builds the observation from what the drone knows, exactly as `jaxclass.sim.observation`
does: tracked targets in the world frame (position m, velocity m/s, heading rad, fused class belief,
this step's reading, classified flag) and the drone's pose (position m, velocity m/s, yaw rad).
`OnnxPolicy.command` returns the viewpoint command: where to fly next in the world frame.
`--check FILE` compares everything against what JAX computed on recorded simulator states
(`examples/record_onnx_check.py` writes FILE): the observation, the action and the detector's
probabilities; exit 1 on a mismatch. Validated: numerics. Not validated: sim-to-real (docs/deploy.md).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import onnxruntime as ort


def normalized_entropy(p: np.ndarray) -> np.ndarray:
    """Entropy over the last axis divided by log C, in [0, 1] (0 log 0 = 0)."""
    p = np.asarray(p, np.float64)
    h = -np.sum(np.where(p > 0, p * np.log(np.where(p > 0, p, 1.0)), 0.0), axis=-1)
    return np.clip(h / np.log(p.shape[-1]), 0.0, 1.0)


def rotate(vec: np.ndarray, angle) -> np.ndarray:
    """2-D vectors (last axis) turned counter-clockwise by `angle` rad."""
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([c * vec[..., 0] - s * vec[..., 1], s * vec[..., 0] + c * vec[..., 1]], -1)


def observe(drone: dict, targets: dict, env: dict) -> tuple[np.ndarray, np.ndarray]:
    """(features (M, F) float32, mask (M,) bool) of one scene, as the simulator builds them.

    drone: pos (2,), vel (2,), yaw (); targets: pos (M, 2), vel (M, 2), heading (M,), belief (M, C),
    measurement (M, C) (uniform where unseen this step), classified (M,), active (M,) (False: padding);
    env: the contract's "environment" (obs_pos_scale, obs_vel_scale, features, arena_size)."""
    yaw = float(drone["yaw"])
    rel_pos = rotate(targets["pos"] - drone["pos"], -yaw) / env["obs_pos_scale"]
    rel_vel = rotate(targets["vel"] - drone["vel"], -yaw) / env["obs_vel_scale"]
    rel_heading = targets["heading"] - yaw
    columns = [rel_pos, rel_vel, np.stack([np.cos(rel_heading), np.sin(rel_heading)], -1),
               normalized_entropy(targets["belief"])[:, None], normalized_entropy(targets["measurement"])[:, None],
               np.asarray(targets["classified"], np.float64)[:, None]]
    if env["features"] == "arena":
        half, m = 0.5 * env["arena_size"], len(targets["pos"])
        columns += [targets["pos"] / half - 1.0, np.broadcast_to(np.asarray(drone["pos"]) / half - 1.0, (m, 2)),
                    np.broadcast_to([np.cos(yaw), np.sin(yaw)], (m, 2))]
    active = np.asarray(targets["active"], bool)
    feats = np.where(active[:, None], np.concatenate(columns, -1), 0.0).astype(np.float32)
    return feats, active


class OnnxPolicy:
    """`policy.onnx` and its `contract.json` from a folder `python -m jaxclass export` wrote."""

    def __init__(self, folder, threads: int = 1):
        folder = Path(folder)
        self.contract = json.loads((folder / "contract.json").read_text())
        options = ort.SessionOptions()
        options.intra_op_num_threads = options.inter_op_num_threads = threads
        self.session = ort.InferenceSession(str(folder / "policy.onnx"), options, providers=["CPUExecutionProvider"])

    def act(self, features: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(action (B, 3) in [-1, 1], value (B,)) of a batch of observations (B, M, F), (B, M); rows
        padded (mask False) where the contract fixes the target axis (the LSTM's)."""
        features, mask = np.asarray(features, np.float32), np.asarray(mask, bool)
        targets = self.contract["inputs"]["features"]["shape"][1]
        if isinstance(targets, int):
            if features.shape[1] > targets:
                raise ValueError(f"this policy takes at most {targets} targets, got {features.shape[1]}")
            extra = targets - features.shape[1]
            features, mask = np.pad(features, ((0, 0), (0, extra), (0, 0))), np.pad(mask, ((0, 0), (0, extra)))
        action, value = self.session.run(None, {"features": features, "mask": mask})
        return action, value

    def command(self, drone: dict, targets: dict) -> dict:
        """The viewpoint to fly to next: world-frame x, y (m) and yaw (rad), and the action itself."""
        features, mask = observe(drone, targets, self.contract["environment"])
        action = self.act(features[None], mask[None])[0][0]
        view = self.contract["outputs"]["action"]["viewpoint"]
        d_body = action[:2] * view["max_step_m"]
        pos = np.clip(np.asarray(drone["pos"]) + rotate(d_body, float(drone["yaw"])), 0.0,
                      self.contract["environment"]["arena_size"])
        yaw = (float(drone["yaw"]) + action[2] * view["max_dyaw_rad"] + np.pi) % (2 * np.pi) - np.pi
        return {"x": float(pos[0]), "y": float(pos[1]), "yaw": float(yaw), "action": action}


class OnnxDetector:
    """`detector.onnx` (`export --detector`): crops (B, S, S) -> probabilities (B, 11), the last "no digit"."""

    def __init__(self, folder, threads: int = 1):
        options = ort.SessionOptions()
        options.intra_op_num_threads = options.inter_op_num_threads = threads
        self.session = ort.InferenceSession(str(Path(folder) / "detector.onnx"), options,
                                            providers=["CPUExecutionProvider"])

    def probs(self, crops: np.ndarray) -> np.ndarray:
        return self.session.run(None, {"crops": np.asarray(crops, np.float32)})[0]


def check(model: Path, recorded: Path) -> dict:
    """Largest differences between this runtime and JAX on the recorded states of `recorded`."""
    data = np.load(recorded)
    policy = OnnxPolicy(model)
    env = policy.contract["environment"]
    obs = [observe({"pos": data["drone_pos"][i], "vel": data["drone_vel"][i], "yaw": data["drone_yaw"][i]},
                   {k: data["target_" + k][i] for k in ("pos", "vel", "heading", "belief", "measurement",
                                                       "classified", "active")}, env)
           for i in range(len(data["drone_pos"]))]
    features, mask = np.stack([o[0] for o in obs]), np.stack([o[1] for o in obs])
    action, _ = policy.act(features, mask)
    out = {"states": len(features), "targets": [int(mask.sum(1).min()), int(mask.sum(1).max())],
           "observation": float(np.abs(features - data["features"]).max()),
           "mask_equal": bool((mask == data["mask"]).all()), "action": float(np.abs(action - data["action"]).max())}
    if "crops" in data and (model / "detector.onnx").exists():
        out["crops"] = len(data["crops"])
        out["detector"] = float(np.abs(OnnxDetector(model).probs(data["crops"]) - data["probs"]).max())
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--model", type=Path, required=True, help="the folder `python -m jaxclass export` wrote")
    ap.add_argument("--check", type=Path, help="recorded states and JAX's answers (examples/record_onnx_check.py)")
    ap.add_argument("--tolerance", type=float, default=1e-4, help="largest difference allowed (default 1e-4)")
    args = ap.parse_args(argv)
    if args.check is None:
        policy = OnnxPolicy(args.model)
        c = policy.contract["environment"]["num_classes"]
        targets = {"pos": np.array([[30.0, 25.0], [20.0, 32.0]]), "vel": np.array([[0.5, 0.0], [0.0, -0.4]]),
                   "heading": np.array([np.pi, 0.5]), "belief": np.full((2, c), 1.0 / c),
                   "measurement": np.full((2, c), 1.0 / c), "classified": np.zeros(2, bool), "active": np.ones(2, bool)}
        cmd = policy.command({"pos": np.array([25.0, 25.0]), "vel": np.zeros(2), "yaw": 0.0}, targets)
        print(f"fly to x {cmd['x']:.2f} m, y {cmd['y']:.2f} m, yaw {cmd['yaw']:.3f} rad (action {cmd['action']})")
        return 0
    result = check(args.model, args.check)
    result["jax_imported"] = "jax" in sys.modules
    print(json.dumps(result))
    worst = max(result["observation"], result["action"], result.get("detector", 0.0))
    ok = worst <= args.tolerance and result["mask_equal"] and not result["jax_imported"]
    print(("agrees with JAX" if ok else "DIFFERS from JAX") + f": largest difference {worst:.2e} (tolerance "
          f"{args.tolerance:g}) on {result['states']} states with {result['targets'][0]}-{result['targets'][1]} targets"
          + (f" and {result['crops']} crops" if "crops" in result else ""))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
