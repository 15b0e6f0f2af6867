"""Shared helpers: hand-built states for worked cases; the tests' XLA optimisation level."""

from __future__ import annotations

import os

# The suite is compile-bound (small shapes, few steps): XLA's backend optimisation level 0 compiles
# in about 3/4 of the CPU time (measured: 7 training/evaluation test files, 329 s against 447 s,
# side by side one per core). It is set before JAX starts its backend, so every test process and
# every subprocess a test starts (they inherit the environment) uses it. Tests whose running time
# matters (the learning test) compile their long programs with `OPTIMISED`. The README's main job
# and every user run keep XLA's default (level 2).
if "xla_backend_optimization_level" not in os.environ.get("XLA_FLAGS", ""):
    os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") + " --xla_backend_optimization_level=0").strip()
OPTIMISED = {"xla_backend_optimization_level": 2}  # jax.jit(..., compiler_options=OPTIMISED): XLA's default

# One persistent compilation cache per test session, shared by the pytest-xdist workers and every
# subprocess a test starts (they inherit the environment): many tests compile the same programs
# (the tiny training run, the evaluation of a rule at the same shapes, reset and step of the same
# EnvParams), and a warm cache halves such a test's CPU time (measured: the evaluate CLI test, 51 s
# against 22 s user time). It caches XLA's compiled programs only, keyed by the program and the
# flags: tracing (what the no-retrace tests count) is unchanged. Set JAX_COMPILATION_CACHE_DIR to
# keep your own; the session's temporary one is removed by the process that made it.
if "JAX_COMPILATION_CACHE_DIR" not in os.environ:
    import atexit
    import shutil
    import tempfile

    _cache_dir = tempfile.mkdtemp(prefix="jaxclass-tests-xla-cache-")
    os.environ["JAX_COMPILATION_CACHE_DIR"] = _cache_dir
    atexit.register(shutil.rmtree, _cache_dir, ignore_errors=True)
os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS", "0")
os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_ENTRY_SIZE_BYTES", "0")

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from jaxclass.sim import EnvParams, EnvState, reset, step_batch  # noqa: E402


# vmapped reset, compiled once per EnvParams: eager `jax.vmap(reset)` dispatches op by op (about
# 7 s against under 2 s on this CPU)
reset_batch = jax.jit(jax.vmap(reset, in_axes=(0, None)), static_argnums=1)


def roll_targets(params: EnvParams, n_envs: int = 16, n_steps: int = 300):
    """Reset `n_envs` episodes (key 0), hover the drone for `n_steps` steps (key 1) under
    `step_batch`. Returns (reset state, then per step positions, velocities, goals, rewards as NumPy)."""
    _, s0 = reset_batch(jax.random.split(jax.random.PRNGKey(0), n_envs), params)

    @jax.jit
    def roll(s):
        def body(s, k):
            _, s, r, *_ = step_batch(jax.random.split(k, n_envs), s, jnp.zeros((n_envs, 3)), params)
            return s, (s.target_pos, s.target_vel, s.target_goal, r)
        return jax.lax.scan(body, s, jax.random.split(jax.random.PRNGKey(1), n_steps))

    _, out = roll(s0)
    return (s0,) + tuple(np.asarray(x) for x in out)


def make_state(params: EnvParams, drone_pos=(25.0, 25.0), drone_yaw=0.0, targets=(), belief=None,
               classified=None) -> EnvState:
    """State with targets given as dicts: pos (x, y), vel (vx, vy), heading, static, cls."""
    m, c = params.max_targets, params.num_classes
    pos = np.zeros((m, 2), np.float32)
    pos[:] = -100.0  # parked far away: padding must take no part wherever it is
    vel = np.zeros((m, 2), np.float32)
    heading = np.zeros(m, np.float32)
    static = np.ones(m, bool)
    cls = np.zeros(m, np.int32)
    active = np.zeros(m, bool)
    for i, t in enumerate(targets):
        pos[i] = t["pos"]
        vel[i] = t.get("vel", (0.0, 0.0))
        heading[i] = t.get("heading", float(np.arctan2(vel[i, 1], vel[i, 0])) if np.any(vel[i]) else 0.0)
        static[i] = t.get("static", not np.any(vel[i]))
        cls[i] = t.get("cls", 0)
        active[i] = True
    b = np.full((m, c), 1.0 / c, np.float32) if belief is None else np.asarray(belief, np.float32)
    return EnvState(
        drone_pos=jnp.asarray(drone_pos, jnp.float32),
        drone_yaw=jnp.asarray(drone_yaw, jnp.float32),
        drone_vel=jnp.zeros(2),
        target_pos=jnp.asarray(pos),
        target_vel=jnp.asarray(vel),
        target_heading=jnp.asarray(heading),
        target_static=jnp.asarray(static),
        target_class=jnp.asarray(cls),
        target_image=jnp.zeros(m, jnp.int32),
        target_goal=jnp.asarray(pos),
        target_desired_speed=jnp.asarray(np.linalg.norm(vel, axis=-1) * ~static, jnp.float32),
        active=jnp.asarray(active),
        belief=jnp.asarray(b),
        classified=jnp.zeros(m, bool) if classified is None else jnp.asarray(classified),
        measurement=jnp.full((m, c), 1.0 / c),
        quad_state=jnp.concatenate([jnp.asarray(drone_pos, jnp.float32), jnp.array([params.drone_altitude]),
                                    jnp.zeros(5), jnp.asarray(drone_yaw, jnp.float32)[None]]),
        last_view=jnp.zeros((m, 2), jnp.float32),
        view_seen=jnp.zeros(m, dtype=bool),
        evidence=jnp.zeros((m, c), jnp.float32),
        evidence_weight=jnp.zeros(m, jnp.float32),
        views=jnp.zeros(m, jnp.float32),
        mpc_z=jnp.zeros((params.mpc_horizon, 4), jnp.float32),
        time_step=jnp.zeros((), jnp.int32),
        episode_return=jnp.zeros((), jnp.float32),
    )


def interrupt_after(prefix: str, count: int):
    """A `log` for `jaxclass.train.run` that raises KeyboardInterrupt (a Ctrl-C) at the `count`-th
    progress line starting with `prefix`."""
    seen = []

    def log(msg, **_):
        seen.append(msg)
        if sum(m.startswith(prefix) for m in seen) == count:
            raise KeyboardInterrupt

    return log


@pytest.fixture
def build_state():
    return make_state


# Seconds each file's default-run tests take (setup + call summed from `--durations`, a 2-worker run of
# the suite on a 2-core AMD EPYC, 2026-12-25, persistent cache as below). pytest-xdist hands out whole
# files (`--dist loadfile`)
# in collection order (`--no-loadscope-reorder` in pyproject.toml: its default reorder, by number of
# tests per file, put one-test files that take 20-30 s last), so the heaviest go first
# (longest-processing-time first) and the two workers finish close together. A file not listed
# counts as FILE_SECONDS_DEFAULT (test_structure asks for every file); an out-of-date figure only costs
# balance, never correctness.
FILE_SECONDS = {
    "test_last_chunk.py": 73, "test_mpc.py": 60, "test_distill.py": 50, "test_nets.py": 50, "test_env.py": 48,
    "test_attention_batched.py": 44, "test_team_policy.py": 44, "test_search.py": 41, "test_weight_average.py": 38,
    "test_run_folder.py": 37, "test_evaluate.py": 34, "test_perception.py": 34, "test_arena_features.py": 33,
    "test_policies.py": 31, "test_pretrained.py": 30, "test_wrappers.py": 30, "test_batch.py": 26,
    "test_numpy_peer.py": 26, "test_ppo.py": 26, "test_social_forces.py": 26, "test_team.py": 25,
    "test_train_cli.py": 24, "test_attention_mlp.py": 21, "test_collisions.py": 20, "test_value_grad.py": 18,
    "test_pose_library.py": 17, "test_files.py": 16, "test_gymnax_env.py": 16, "test_sharding.py": 16,
    "test_goal_walkers.py": 15, "test_compat.py": 14, "test_fusion.py": 12, "test_calibration.py": 11,
    "test_examples.py": 10, "test_export.py": 10, "test_multi_agent.py": 10, "test_render.py": 10,
    "test_train_env.py": 10, "test_zoo.py": 8, "test_classifier.py": 7, "test_conflation.py": 7,
    "test_host_heap.py": 6, "test_observation_model.py": 6, "test_reset.py": 5, "test_ensemble_probe.py": 4,
    "test_occlusion.py": 3, "test_planner.py": 3, "test_commands.py": 2, "test_structure.py": 2,
    "test_export_pretrained.py": 1, "test_label_noise.py": 0, "test_launch.py": 0, "test_loss_pulls.py": 0,
    "test_params.py": 0, "test_pool_results.py": 0, "test_ppo_learns.py": 0, "test_quadrotor_env.py": 0,
    "test_readme.py": 0, "test_settings.py": 0, "test_tables.py": 0, "test_top_down.py": 0, "test_train_report.py": 0,
    "test_train_stages.py": 0,
}
FILE_SECONDS_DEFAULT = 10


def pytest_collection_modifyitems(config, items):
    def seconds(item):
        return FILE_SECONDS.get(item.path.name, FILE_SECONDS_DEFAULT)
    items.sort(key=lambda item: -seconds(item))  # stable: order within a file kept
