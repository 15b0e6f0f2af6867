"""One decision's latency: the exported ONNX policy under onnxruntime (one thread) against the jitted JAX
policy, batch 1, at 5 / 12 / 40 targets, side by side in one run.

    python benchmarks/deploy_latency.py [--policy attention] [--calls 1000]

Each side runs in its own process (so each process's resident memory is its own): the ONNX side imports
only numpy and onnxruntime. p50 and p99 over `--calls` calls after 50 warm-up calls, on observations
drawn from the simulator. Prints a table, writes `benchmarks/results/deploy_latency-<backend>.json`.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COUNTS = (5, 12, 40)

_ONNX = """
import json, sys, time, numpy as np, onnxruntime as ort
o = ort.SessionOptions(); o.intra_op_num_threads = 1; o.inter_op_num_threads = 1
s = ort.InferenceSession(sys.argv[1], o, providers=["CPUExecutionProvider"])
data = np.load(sys.argv[2]); calls = int(sys.argv[3]); out = {}
for n in json.loads(sys.argv[4]):
    f, m = data[f"f{n}"], data[f"m{n}"]
    for i in range(50): s.run(None, {"features": f[i % len(f)][None], "mask": m[i % len(m)][None]})
    t = []
    for i in range(calls):
        a = time.perf_counter(); s.run(None, {"features": f[i % len(f)][None], "mask": m[i % len(m)][None]})
        t.append(time.perf_counter() - a)
    out[n] = [float(np.percentile(t, 50)) * 1e3, float(np.percentile(t, 99)) * 1e3]
rss = [int(l.split()[1]) / 1024 for l in open("/proc/self/status") if l.startswith("VmRSS:")][0]
print(json.dumps({"ms": out, "rss_mb": rss}))
"""

_JAX = """
import json, sys, time, numpy as np, jax, jax.numpy as jnp
from jaxclass.cli.export import _source, act_function
trained, _ = _source(sys.argv[1]); act = jax.jit(act_function(trained, 0))
data = np.load(sys.argv[2]); calls = int(sys.argv[3]); out = {}
for n in json.loads(sys.argv[4]):
    f, m = data[f"f{n}"], data[f"m{n}"]
    for i in range(50): jax.block_until_ready(act(f[i % len(f)][None], m[i % len(m)][None]))
    t = []
    for i in range(calls):
        a = time.perf_counter(); jax.block_until_ready(act(f[i % len(f)][None], m[i % len(m)][None]))
        t.append(time.perf_counter() - a)
    out[n] = [float(np.percentile(t, 50)) * 1e3, float(np.percentile(t, 99)) * 1e3]
rss = [int(l.split()[1]) / 1024 for l in open("/proc/self/status") if l.startswith("VmRSS:")][0]
print(json.dumps({"ms": out, "rss_mb": rss}))
"""


def observations(path: Path) -> None:
    """64 simulator observations at each count (after a few random steps), saved for both sides."""
    import jax
    import numpy as np

    from jaxclass.sim import EnvParams, reset, step

    arrays = {}
    for n in COUNTS:
        params = EnvParams(min_targets=n, max_targets=n)
        keys = jax.random.split(jax.random.PRNGKey(n), 64)
        obs, state = jax.vmap(reset, in_axes=(0, None))(keys, params)
        for t in range(5):
            a = jax.random.uniform(jax.random.PRNGKey(t), (64, 3), minval=-1, maxval=1)
            obs, state, *_ = jax.vmap(step, in_axes=(0, 0, 0, None))(keys, state, a, params)
        arrays[f"f{n}"], arrays[f"m{n}"] = np.asarray(obs.features, np.float32), np.asarray(obs.mask)
    np.savez(path, **arrays)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--policy", default="attention")
    ap.add_argument("--calls", type=int, default=1000)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from benchmarks import machine
    from jaxclass.cli import export

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        export.export(args.policy, tmp / "onnx")
        observations(tmp / "obs.npz")
        counts = json.dumps(list(COUNTS))
        run = lambda code, first: json.loads(subprocess.run(
            [sys.executable, "-c", code, first, str(tmp / "obs.npz"), str(args.calls), counts], check=True,
            capture_output=True, text=True, env={"JAX_PLATFORMS": "cpu", "PATH": "/usr/bin:/bin",
                                                 "PYTHONPATH": str(ROOT)}).stdout.splitlines()[-1])
        onnx_side = run(_ONNX, str(tmp / "onnx" / export.ONNX_FILE))
        jax_side = run(_JAX, args.policy)
    info = machine.describe()
    rows = [{"targets": n, "onnxruntime_p50_ms": onnx_side["ms"][str(n)][0], "onnxruntime_p99_ms": onnx_side["ms"][str(n)][1],
             "jax_p50_ms": jax_side["ms"][str(n)][0], "jax_p99_ms": jax_side["ms"][str(n)][1]} for n in COUNTS]
    lines = [f"machine: {machine.headline(info)}; policy {args.policy}, batch 1, {args.calls} calls",
             "| targets | onnxruntime p50 ms | p99 ms | jitted JAX p50 ms | p99 ms |", "|---|---|---|---|---|"]
    lines += [f"| {r['targets']} | {r['onnxruntime_p50_ms']:.3f} | {r['onnxruntime_p99_ms']:.3f} | {r['jax_p50_ms']:.3f} | "
              f"{r['jax_p99_ms']:.3f} |" for r in rows]
    lines.append(f"resident memory: onnxruntime process {onnx_side['rss_mb']:.0f} MB, JAX process {jax_side['rss_mb']:.0f} MB")
    text = "\n".join(lines)
    print(text)
    path = machine.write_result(args.out, "deploy_latency", info,
                                {"policy": args.policy, "calls": args.calls, "rows": rows,
                                 "onnxruntime_rss_mb": onnx_side["rss_mb"], "jax_rss_mb": jax_side["rss_mb"]}, text)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
