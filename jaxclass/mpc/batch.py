"""`mpc_step` for a batch of drones, split over every local device (both cores of a CPU too).

One drone's solve is a chain of 10 Adam iterations over a 20-step model rollout: small sequential
operations that one XLA device runs on one core at a time. Splitting the drones over the local
devices (`jax.shard_map`; on a CPU, one XLA device per core: `XLA_FLAGS=
--xla_force_host_platform_device_count=N`, as `python -m jaxclass.train` sets by default) runs
the shares side by side; each drone's result is unchanged (the solves are independent).
"""

from __future__ import annotations

import jax
import numpy as np
from jax.sharding import Mesh
from jax.sharding import PartitionSpec as P

from jaxclass.mpc.params import MPCParams, QuadrotorParams
from jaxclass.mpc.solver import mpc_step


def batch_mpc_step(quad: QuadrotorParams = QuadrotorParams(), mpc: MPCParams = MPCParams(), devices=None):
    """`step(solver_states, drone_states (B, 9), goals (B, 4)) -> (u (B, 4), solver_states)`,
    jitted; split over `devices` (default `jax.local_devices()`) when B divides evenly."""
    devices = jax.local_devices() if devices is None else list(devices)
    one = jax.vmap(lambda s, x, g: mpc_step(s, x, g, quad, mpc))
    plain = jax.jit(one)
    if len(devices) == 1:
        return plain
    mesh = Mesh(np.asarray(devices), ("drones",))
    split = jax.jit(jax.shard_map(one, mesh=mesh, in_specs=P("drones"), out_specs=P("drones")))

    def step(solver_states, drone_states, goals):
        return (split if drone_states.shape[0] % len(devices) == 0 else plain)(solver_states, drone_states, goals)

    return step
