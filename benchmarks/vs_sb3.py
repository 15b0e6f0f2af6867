"""jaxclass's compiled PPO against Stable-Baselines3 PPO (PyTorch, CPU) on the same task, one run.

    pip install -e '.[bench]'      # gymnasium, stable-baselines3, the CPU build torch==2.13.0
    python benchmarks/vs_sb3.py [--steps 131072] [--targets 12] [--num-envs 64] [--rollout-steps 64]

Same scenario (exactly --targets targets), same environment steps, same PPO batch sizes
(num_envs x rollout_steps per update, minibatch 256, 4 epochs, lr 3e-4, clip 0.3, gamma 0.99,
lambda 0.95). SB3 trains through `jaxclass.wrappers.GymVectorEnv` (all episodes stepped in one
jitted call; an adapter gives SB3 its VecEnv interface) with an MLP over the flattened
observation (SB3's default 64-64 tanh MlpPolicy); jaxclass trains the attention policy with its
own PPO, and also a flat 64-64 tanh MLP like SB3's (`jaxclass.nets` "mlp"), so that the
pipelines are compared with the same network. Reported side by side: environment steps/s (wall time including compilation for
jaxclass), wall time, and the fraction of targets classified in the episodes that ended during
the last quarter of training. Writes `benchmarks/results/vs_sb3-<backend>.json`.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from benchmarks import machine  # noqa: E402


def _infos(info, term, trunc, num_envs: int, steps: int, classified: list) -> list[dict]:
    """SB3's per-env infos of one step (the final observation of each finished episode); each finished
    episode's (step count, classified fraction) appended to `classified`."""
    infos = [{} for _ in range(num_envs)]
    for i in np.flatnonzero(term | trunc):
        infos[i] = {"terminal_observation": info["final_obs"][i], "TimeLimit.truncated": bool(trunc[i] and not term[i])}
        classified.append((steps, float(info["classified_fraction"][i])))
    return infos


def make_adapter(venv):
    """SB3's VecEnv interface over a Gymnasium SAME_STEP vector env."""
    from stable_baselines3.common.vec_env import VecEnv

    class Adapter(VecEnv):
        def __init__(self):
            super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)
            self._actions = None
            self.classified = []  # (step count, classified fraction) of every finished episode
            self.steps = 0

        def reset(self):
            obs, _ = venv.reset(seed=0)
            return obs

        def step_async(self, actions):
            self._actions = actions

        def step_wait(self):
            obs, r, term, trunc, info = venv.step(self._actions)
            self.steps += self.num_envs
            done = term | trunc
            return obs, r, done, _infos(info, term, trunc, self.num_envs, self.steps, self.classified)

        def close(self):
            pass

        def get_attr(self, name, indices=None):
            return [getattr(venv, name)] * self.num_envs

        def set_attr(self, name, value, indices=None):
            setattr(venv, name, value)

        def env_method(self, name, *args, indices=None, **kwargs):
            return [None] * self.num_envs

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False] * self.num_envs

    return Adapter()


def run_sb3(args) -> dict:
    import torch
    from stable_baselines3 import PPO

    from jaxclass.sim import EnvParams
    from jaxclass.wrappers import GymVectorEnv

    torch.set_num_threads(max(1, torch.get_num_threads()))
    env = make_adapter(GymVectorEnv(args.num_envs, EnvParams(min_targets=args.targets, max_targets=args.targets)))
    model = PPO("MlpPolicy", env, n_steps=args.rollout_steps, batch_size=256, n_epochs=4, learning_rate=3e-4,
                gamma=0.99, gae_lambda=0.95, clip_range=0.3, ent_coef=0.001, max_grad_norm=0.1, seed=0, verbose=0,
                device="cpu")
    t0 = time.perf_counter()
    model.learn(total_timesteps=args.steps)
    wall = time.perf_counter() - t0
    late = [c for s, c in env.classified if s > 0.75 * env.steps]
    return {"wall_s": wall, "env_steps": env.steps, "steps_per_s": env.steps / wall,
            "steady_steps_per_s": env.steps / wall,
            "classified_fraction_last_quarter": float(np.mean(late)) if late else None,
            "policy": "SB3 MlpPolicy (64-64 tanh) over the flattened observation"}


def run_jaxclass(args, network: str) -> dict:
    from jaxclass import nets, train
    from jaxclass.ppo import Phase, PPOConfig
    from jaxclass.sim import EnvParams

    net = nets.MLPConfig(max_targets=args.targets) if network == "mlp" else None  # flat: one target count
    ppo = PPOConfig(phases=(Phase(args.steps, args.targets, args.targets),), num_envs=args.num_envs,
                    rollout_steps=args.rollout_steps, num_epochs=4, updates_per_chunk=4)
    config = train.TrainConfig(ppo=ppo, env=EnvParams(randomize_beliefs=False),
                               network=train.NetworkSettings(network, net))
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        train.run(config, Path(d), log=lambda *a, **k: None)
        wall = time.perf_counter() - t0
        rows = [json.loads(x) for x in (Path(d) / "metrics.jsonl").read_text().splitlines()]
    steps = rows[-1]["total_env_steps"]
    late = [r["classified_fraction"] for r in rows if r["total_env_steps"] > 0.75 * steps
            and r.get("classified_fraction") is not None]
    chunk = config.ppo.updates_per_chunk
    steady = [r["steps_per_s"] for r in rows[chunk:]]  # chunks after the first (which compiles)
    return {"wall_s": wall, "env_steps": steps, "steps_per_s": steps / wall,
            "steady_steps_per_s": float(np.median(steady)) if steady else None,
            "classified_fraction_last_quarter": float(np.mean(late)) if late else None,
            "policy": f"jaxclass {network} policy; steps_per_s includes compilation, steady_steps_per_s not"}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=131072)
    ap.add_argument("--targets", type=int, default=12)
    ap.add_argument("--num-envs", type=int, default=64)
    ap.add_argument("--rollout-steps", type=int, default=64)
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "results")
    args = ap.parse_args(argv)
    try:
        import stable_baselines3  # noqa: F401
        import torch  # noqa: F401
    except ImportError:
        ap.error("needs the bench extra: pip install -e '.[bench]'")
    info = machine.describe()
    print(f"machine: {machine.headline(info)}")
    print(f"{args.targets} targets, {args.steps:,} env steps, {args.num_envs} envs x {args.rollout_steps} steps per update")
    res = {}
    for network in ("attention", "mlp"):
        res[f"jaxclass-{network}"] = run_jaxclass(args, network)
        print(f"jaxclass {network} done in {res[f'jaxclass-{network}']['wall_s']:.1f} s", flush=True)
    res["sb3-mlp"] = run_sb3(args)
    print(f"{'':<19} {'steps/s (wall)':>15} {'steps/s (steady)':>17} {'wall s':>8} {'classified (last 25%)':>22}")
    for k, r in res.items():
        c = "n/a" if r["classified_fraction_last_quarter"] is None else f"{r['classified_fraction_last_quarter']:.3f}"
        print(f"{k:<19} {r['steps_per_s']:>15,.0f} {r['steady_steps_per_s']:>17,.0f} {r['wall_s']:>8.1f} {c:>22}")
    sb3 = res["sb3-mlp"]["steady_steps_per_s"]
    ratios = {k: {"wall": r["steps_per_s"] / res["sb3-mlp"]["steps_per_s"], "steady": r["steady_steps_per_s"] / sb3}
              for k, r in res.items() if k.startswith("jaxclass")}
    for k, v in ratios.items():
        print(f"{k} / SB3 steps/s: {v['wall']:.1f}x over the wall time, {v['steady']:.1f}x after compilation")
    import torch
    path = machine.write_result(args.out, "vs_sb3", info, {"args": vars(args) | {"out": str(args.out)}, "results": res,
                                                           "speedup_vs_sb3": ratios, "torch": torch.__version__})
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
