#!/usr/bin/env bash
# One check of whatever accelerator JAX finds (GPU, or the CPU when there is none), in under 10
# minutes: the environment, network, training and MPC benchmarks at sizes that fit, each writing
# its table under benchmarks/results/ with the backend in the name (e.g. train_throughput-gpu.json).
#   pip install -e '.[cuda]'   # JAX's CUDA 12 wheels, on a machine with an NVIDIA GPU
#   bash benchmarks/device_check.sh
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python}
$PY - <<'PYEOF'
import jax
print("JAX", jax.__version__, "backend:", jax.default_backend(), "devices:", jax.devices())
x = jax.numpy.ones((1024, 1024))
print("matmul check:", float((x @ x)[0, 0]), "(expect 1024.0)")
PYEOF
t0=$(date +%s)
$PY benchmarks/env_throughput.py --envs 1024,4096,16384 --targets 12,40 --seconds 1
$PY benchmarks/nets_throughput.py --nets attention,deepsets --seconds 1
# one process (several processes on one GPU would share its memory); 6 updates at the paper batch
$PY benchmarks/train_throughput.py --updates 6 --updates-per-chunk 2 --processes 1 --split
$PY benchmarks/mpc_benchmark.py --repeats 20
# the CNN in the loop against the synthetic model (docs/perception.md)
$PY benchmarks/perception_throughput.py --envs 1024,4096 --targets 12,40 --seconds 1
echo "device check done in $(( $(date +%s) - t0 )) s"
