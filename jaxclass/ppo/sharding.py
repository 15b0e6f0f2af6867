"""Data parallelism: the environment batch split over every device of every process.

One 1-D `Mesh` named "data" over `jax.devices()` (all processes' devices once
`jax.distributed.initialize` has run). A training stage runs under `jax.shard_map`: each device
steps its own `num_envs / D` environments, computes GAE and its share of every minibatch
(`minibatch_size / D` samples), and the gradients are averaged across devices once per minibatch
(`lax.pmean`), so every device applies the same optimiser step and the learner (parameters,
optimiser state, keys, counters) stays replicated. Random draws that must differ between devices
(environment resets and steps, action samples, minibatch shuffles) fold the device index into the
replicated key (`local_key`). With one device none of this is used: the stage is the plain
jitted function.

A stage's functions are compiled here too (`compile_stage`, `chunked`): mapped over a leading
training-seeds axis (`over_seeds`), jitted, and on several devices run under `shard_map`.

On the host, `place` turns a host (NumPy) train state into global arrays on the mesh (resume), and
`to_host` gathers a global train state back (checkpoints: every process calls it, process 0
writes).
"""

from __future__ import annotations

import dataclasses
import functools

import jax
import numpy as np
from jax.flatten_util import ravel_pytree
from jax.sharding import Mesh, NamedSharding
from jax.sharding import PartitionSpec as P

DATA = "data"
# fields of a train / distill state that hold one entry per environment (axis 0, or 1 under seeds)
ENV_FIELDS = ("env_state", "obs", "teacher_carry")


def data_mesh(devices=None) -> Mesh:
    devices = jax.devices() if devices is None else devices
    return Mesh(np.asarray(devices), (DATA,))


def local_key(key: jax.Array, axis_name: str | None) -> jax.Array:
    """`key` made distinct per device along `axis_name` (unchanged when None)."""
    return key if axis_name is None else jax.random.fold_in(key, jax.lax.axis_index(axis_name))


def rollout_keys(key: jax.Array, axis_name: str | None):
    """(key carried through a rollout, the state's next key). On one device the rollout carries
    the state's key itself and ends with the state's next key; data parallel, the carried key is
    made distinct per device and the state's next key is split off beforehand, so it stays
    replicated (None: take the carried key at the end)."""
    if axis_name is None:
        return key, None
    next_key, k_roll = jax.random.split(key)
    return local_key(k_roll, axis_name), next_key


def pmean(tree, axis_name: str | None):
    return tree if axis_name is None else jax.lax.pmean(tree, axis_name)


def pmean_flat(tree, axis_name: str | None):
    """`pmean` of a whole pytree as one flat vector: one all-reduce instead of one per leaf (over
    Gloo each costs about half a millisecond however small the leaf)."""
    if axis_name is None:
        return tree
    flat, unravel = ravel_pytree(tree)
    return unravel(jax.lax.pmean(flat, axis_name))


def psum(tree, axis_name: str | None):
    return tree if axis_name is None else jax.lax.psum(tree, axis_name)


def state_specs(state_cls, env_axis: int = 1):
    """PartitionSpec prefix tree of a train / distill state class (a chex dataclass): environment
    fields split on `env_axis` (1: after the seeds axis), everything else replicated."""
    env = P(*([None] * env_axis + [DATA]))
    return state_cls(**{f.name: (env if f.name in ENV_FIELDS else P()) for f in dataclasses.fields(state_cls)})


def shard_stage(fn, mesh: Mesh, in_specs, out_specs):
    """`fn` (written for one device's share, collectives over DATA) run on every device of `mesh`."""
    # the replication of outputs follows from the pmeans in the trainer, not from a type check (which
    # rejects branches of lax.cond that are replicated on one side and per device on the other)
    return jax.shard_map(fn, mesh=mesh, in_specs=in_specs, out_specs=out_specs, check_vma=False)


def _spec_leaves(specs, tree):
    """One PartitionSpec per leaf of `tree`, from the prefix tree `specs`."""
    return jax.tree_util.tree_flatten(
        jax.tree_util.tree_map(lambda s, sub: jax.tree_util.tree_map(lambda _: s, sub), specs, tree,
                               is_leaf=lambda x: isinstance(x, P)))[0]


def place(tree, mesh: Mesh, specs):
    """Host arrays (every process holds the whole tree) as global arrays laid out by `specs`."""
    leaves, treedef = jax.tree_util.tree_flatten(tree)
    out = []
    for x, spec in zip(leaves, _spec_leaves(specs, tree)):
        x = np.asarray(x)
        out.append(jax.make_array_from_callback(x.shape, NamedSharding(mesh, spec), lambda idx, x=x: x[idx]))
    return jax.tree_util.tree_unflatten(treedef, out)


def to_host(tree):
    """NumPy copy of a tree of (possibly multi-process) global arrays. With several processes
    every process must call it (sharded leaves are gathered collectively)."""
    def one(x):
        if not isinstance(x, jax.Array) or x.is_fully_addressable:
            return np.asarray(x)
        if x.is_fully_replicated:
            return np.asarray(x.addressable_data(0))
        from jax.experimental import multihost_utils

        return np.asarray(multihost_utils.process_allgather(x, tiled=True))

    return jax.tree_util.tree_map(one, tree)


def over_seeds(fn, num_seeds: int):
    """`fn` mapped over a leading seeds axis of every argument and output. One seed: the axis is
    squeezed and restored around the plain function rather than vmapped (a size-1 vmap measured 20%
    slower: XLA:CPU keeps the unit batch dimension in every matmul)."""
    if num_seeds > 1:
        return jax.vmap(fn)
    one = lambda tree: jax.tree_util.tree_map(lambda x: x[0], tree)
    return lambda *args: jax.tree_util.tree_map(lambda x: x[None], fn(*(one(a) for a in args)))


def compile_stage(fns: dict, num_seeds: int, num_devices: int, state_cls) -> dict:
    """Each `(fn, in_specs, out_specs)` of `fns` mapped over the seeds and jitted: as it is on one
    device, under `shard_map` over the data mesh on several (specs name "state" for the state's
    own layout); keys and counters are taken as host values (replicated on every process)."""
    return {name: _host_args(_compiled(fn, i, o, num_seeds, num_devices, state_cls)) for name, (fn, i, o) in fns.items()}


def _compiled(fn, in_specs, out_specs, num_seeds: int, num_devices: int, state_cls):
    fn = over_seeds(fn, num_seeds)
    if num_devices == 1:
        return jax.jit(fn)
    st = state_specs(state_cls)
    sub = lambda spec: st if spec == "state" else (tuple(sub(x) for x in spec) if isinstance(spec, tuple)
                                                   and not isinstance(spec, P) else spec)
    return jax.jit(shard_stage(fn, data_mesh(), sub(in_specs), sub(out_specs)))


def chunked(update_chunk, default_length: int, num_seeds: int, num_devices: int, state_cls):
    """`chunk(state, updates=None)`: `updates` updates (default `default_length`) of
    `update_chunk(state, length=n)` in one compiled scan, each length compiled once."""
    @functools.lru_cache(maxsize=None)
    def of_length(n: int):
        return _compiled(functools.partial(update_chunk, length=n), ("state",), ("state", P()), num_seeds, num_devices,
                         state_cls)

    def chunk(state, updates: int | None = None):
        n = default_length if updates is None else updates
        if not isinstance(n, int) or n < 1:
            raise ValueError(f"chunk: updates must be an int >= 1, got {updates!r}")
        return of_length(n)(state)

    return chunk


def _host_args(fn):
    """Keys and counters passed as host values (replicated on every process)."""
    def host(a):
        if jax.process_count() > 1 and isinstance(a, jax.Array) and not isinstance(a, jax.core.Tracer) \
                and len(a.devices()) == 1:
            return np.asarray(a)
        return a

    return lambda *args: fn(*map(host, args))
