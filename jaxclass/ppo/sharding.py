"""Data parallelism: the environment batch split over all local devices with `jax.sharding`.

The train state is placed with `NamedSharding`s over a 1-D `Mesh` named "data": environment
states and observations are split along their environment axis, the learner (parameters,
optimiser state, keys, counters) is replicated. `jax.jit` then partitions the whole update
(GSPMD): each device steps its share of environments and runs the network on it; the loss is a
mean over minibatches gathered across devices, so gradients are averaged over all of them. On
one device this is a no-op. Multi-host: call `jax.distributed.initialize()` on every host before
anything else; `jax.devices()` then lists all hosts' devices and the same code shards over them
(docs/training.md).
"""

from __future__ import annotations

import jax
import numpy as np
from jax.sharding import Mesh, NamedSharding
from jax.sharding import PartitionSpec as P


def data_mesh(devices=None) -> Mesh:
    devices = jax.devices() if devices is None else devices
    return Mesh(np.asarray(devices), ("data",))


def shard_train_state(ts, mesh: Mesh, env_axis: int = 1):
    """Place `ts` (a TrainState, seeds on axis 0 so environments on `env_axis`) on `mesh`."""
    n_dev = mesh.devices.size

    def env_spec(x):
        if x.ndim > env_axis and x.shape[env_axis] % n_dev == 0:
            return NamedSharding(mesh, P(*([None] * env_axis + ["data"])))
        return NamedSharding(mesh, P())

    replicated = NamedSharding(mesh, P())
    env_part = {"env_state": ts.env_state, "obs": ts.obs}
    placed = jax.tree_util.tree_map(lambda x: jax.device_put(x, env_spec(x)), env_part)
    rest = {k: jax.tree_util.tree_map(lambda x: jax.device_put(x, replicated), getattr(ts, k))
            for k in ("params", "opt_state", "key", "kl_coef", "update", "env_steps")}
    return ts.replace(**placed, **rest)
