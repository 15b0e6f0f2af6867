"""A straightforward vectorised NumPy implementation of the same environment step.

It is the peer of `jaxclass.sim` in `benchmarks/env_throughput.py`: batched over episodes with
array operations (no Python loop over episodes or targets), written the way one would write it
without JAX. `tests/test_numpy_peer.py` checks that its transition equals the JAX one.
State is a dict of arrays with a leading batch axis, holding the `EnvState` fields.
"""

from __future__ import annotations

import numpy as np

from jaxclass.sim.params import EnvParams

F = np.float32


def _norm_entropy(p):
    with np.errstate(divide="ignore", invalid="ignore"):
        h = -np.sum(np.where(p > 0, p * np.log(np.where(p > 0, p, 1.0)), 0.0), axis=-1)
    return np.clip(h / np.log(p.shape[-1]), 0.0, 1.0)


def _conflate(b, p):
    logits = np.log(np.maximum(b, 1e-30)) + np.log(np.maximum(p, 1e-30))
    logits -= logits.max(axis=-1, keepdims=True)
    e = np.exp(logits)
    return e / e.sum(axis=-1, keepdims=True)


def reset(rng: np.random.Generator, n: int, p: EnvParams) -> dict:
    """`n` fresh episodes (first-order drone) (same distribution as `jaxclass.sim.reset`, different random stream)."""
    m, c = p.max_targets, p.num_classes
    count = rng.integers(p.min_targets, p.max_targets + 1, size=n)
    active = np.arange(m)[None, :] < count[:, None]
    side = p.placement_cells_per_side
    cell = p.arena_size / side
    draws = np.sort(rng.integers(0, side * side - m + 1, size=(n, m)), axis=1) + np.arange(m)
    idx = np.take_along_axis(draws, np.argsort(rng.random((n, m)), axis=1), axis=1)
    margin = p.target_radius + 0.15
    pos = np.stack([idx % side, idx // side], -1) * cell + margin + rng.random((n, m, 2)) * (cell - 2 * margin)
    static = (rng.random((n, m)) < p.static_fraction) | ~active
    speed = np.clip(p.target_speed_mean + p.target_speed_std * rng.standard_normal((n, m, 2)), 0, p.target_speed_max)
    vel = np.where(static[..., None], 0.0, speed * np.where(rng.random((n, m, 2)) < 0.5, -1.0, 1.0))
    heading = np.where(static, rng.uniform(-np.pi, np.pi, (n, m)), np.arctan2(vel[..., 1], vel[..., 0]))
    return {
        "drone_pos": (rng.random((n, 2)) * p.arena_size).astype(F),
        "drone_yaw": rng.uniform(-np.pi, np.pi, n).astype(F),
        "drone_vel": np.zeros((n, 2), F),
        "target_pos": pos.astype(F),
        "target_vel": vel.astype(F),
        "target_heading": heading.astype(F),
        "target_static": static,
        "target_class": rng.integers(0, c, (n, m)).astype(np.int32),
        "target_goal": np.zeros((n, m, 2), F),  # constant-velocity dynamics only
        "target_desired_speed": np.zeros((n, m), F),
        "active": active,
        "belief": np.full((n, m, c), 1.0 / c, F),
        "classified": np.zeros((n, m), bool),
        "measurement": np.full((n, m, c), 1.0 / c, F),
        "quad_state": np.zeros((n, 9), F),  # first-order drone only: the quadrotor is not modelled here
        "mpc_z": np.zeros((n, 0, 4), F),
        "time_step": np.zeros(n, np.int32),
        "episode_return": np.zeros(n, F),
    }


def _move_targets(pos, vel, static, active, p):
    lo, hi = p.target_radius, p.arena_size - p.target_radius
    m = pos.shape[1]
    eye = np.eye(m, dtype=bool)[None]
    pair = active[:, :, None] & active[:, None, :] & ~eye
    movable = active & ~static
    share = np.where(pair, np.where(movable[:, None, :], 0.5, 1.0), 0.0) * movable[:, :, None]
    sub_dt = p.dt / p.physics_substeps
    for _ in range(p.physics_substeps):
        pos = np.where(movable[..., None], pos + vel * sub_dt, pos)
        # walls
        below, above = pos < lo, pos > hi
        wall = movable[..., None]
        new_pos = np.clip(np.where(below, 2 * lo - pos, np.where(above, 2 * hi - pos, pos)), lo, hi)
        new_vel = np.where((below & (vel < 0)) | (above & (vel > 0)), -vel, vel)
        pos, vel = np.where(wall, new_pos, pos), np.where(wall, new_vel, vel)
        # pairs
        d = pos[:, :, None, :] - pos[:, None, :, :]
        dist = np.sqrt(np.sum(d * d, -1) + 1e-12)
        n = d / dist[..., None]
        vrel = np.sum((vel[:, :, None, :] - vel[:, None, :, :]) * n, -1)
        contact = pair & (2 * p.target_radius - dist > 0) & (vrel < 0) & ~(static[:, :, None] & static[:, None, :])
        score = np.where(contact, 2 * p.target_radius - dist, -np.inf)
        choice = contact & (score >= score.max(axis=2, keepdims=True))
        mutual = choice & choice.transpose(0, 2, 1) & ~static[:, :, None]
        imp = np.where(mutual, np.where(static[:, None, :], 2.0, 1.0) * vrel, 0.0)
        vel = vel - np.sum(imp[..., None] * n, axis=2)
        # separation
        for k in range(p.separation_iters):
            if k > 0:
                d = pos[:, :, None, :] - pos[:, None, :, :]
                dist = np.sqrt(np.sum(d * d, -1) + 1e-12)
                n = d / dist[..., None]
            push = share * np.maximum(2 * p.target_radius - dist, 0.0) * 1.001
            pos = np.where(movable[..., None], np.clip(pos + np.sum(push[..., None] * n, axis=2), lo, hi), pos)
    return pos.astype(F), vel.astype(F)


def _project(pts, drone_pos, yaw, p):
    """pts (N, ..., 3) -> pixels (N, ..., 2), depth (N, ...)."""
    c, s = np.cos(yaw), np.sin(yaw)
    cp, sp = np.cos(p.camera_pitch), np.sin(p.camera_pitch)
    zeros = np.zeros_like(c)
    right = np.stack([s, -c, zeros], -1)
    optical = np.stack([cp * c, cp * s, -sp + zeros], -1)
    down = np.stack([-sp * c, -sp * s, -cp + zeros], -1)
    cam = np.concatenate([drone_pos, np.full((len(drone_pos), 1), p.drone_altitude)], -1)
    shape = (len(drone_pos),) + (1,) * (pts.ndim - 2) + (3,)
    rel = pts - cam.reshape(shape)
    depth = np.sum(rel * optical.reshape(shape), -1)
    safe = np.where(depth > p.near_m, depth, 1.0)
    u = 0.5 * p.image_width + p.focal_px * np.sum(rel * right.reshape(shape), -1) / safe
    v = 0.5 * p.image_height + p.focal_px * np.sum(rel * down.reshape(shape), -1) / safe
    return np.stack([u, v], -1), depth


def _in_image(px, p):
    return (px[..., 0] >= 0) & (px[..., 0] <= p.image_width) & (px[..., 1] >= 0) & (px[..., 1] <= p.image_height)


def _classify(drone_pos, yaw, pos, heading, cls, active, u_noise, p):
    n, m = pos.shape[:2]
    c = p.num_classes
    side = np.stack([-np.sin(heading), np.cos(heading)], -1) * p.target_radius
    left, right = pos - side, pos + side
    z0, z1 = np.zeros((n, m, 1)), np.full((n, m, 1), p.target_height)
    corners = np.stack([np.concatenate(x, -1) for x in ((left, z0), (right, z0), (right, z1), (left, z1))], -2)
    px, depth = _project(corners, drone_pos, yaw, p)
    x, y = px[..., 0], px[..., 1]
    area = 0.5 * np.abs(np.sum(x * np.roll(y, -1, -1) - np.roll(x, -1, -1) * y, -1))
    h_l = np.linalg.norm(px[..., 3, :] - px[..., 0, :], axis=-1)
    h_r = np.linalg.norm(px[..., 2, :] - px[..., 1, :], axis=-1)
    width = np.linalg.norm(0.5 * (px[..., 2, :] + px[..., 1, :]) - 0.5 * (px[..., 3, :] + px[..., 0, :]), axis=-1)
    skew = np.abs(h_l - h_r) / np.maximum(width, 1.0)
    front = np.all(depth > p.near_m, -1)
    fits = front & np.all(_in_image(px, p), -1)
    area, skew = np.where(front, area, 0.0), np.where(front, skew, 0.0)
    centre = np.concatenate([pos, np.full((n, m, 1), 0.5 * p.target_height)], -1)
    cpx, cdepth = _project(centre, drone_pos, yaw, p)
    in_view = (cdepth > p.near_m) & _in_image(cpx, p)
    facing = np.sum((drone_pos[:, None, :] - pos) * np.stack([np.cos(heading), np.sin(heading)], -1), -1) > 0
    # line of sight: ray camera -> centre of i against cylinder k
    cam = np.concatenate([drone_pos, np.full((n, 1), p.drone_altitude)], -1)
    dvec = centre - cam[:, None, :]  # (n, m, 3)
    f = cam[:, None, None, :2] - pos[:, None, :, :]  # (n, 1, m, 2) -> k
    a = np.sum(dvec[..., :2] ** 2, -1)[:, :, None]
    b = 2 * np.sum(f * dvec[:, :, None, :2], -1)
    cc = np.sum(f**2, -1) - p.target_radius**2
    disc = b * b - 4 * a * cc
    sq = np.sqrt(np.maximum(disc, 0))
    a_safe = np.where(a > 1e-12, a, 1.0)
    s_lo = np.where(a > 1e-12, (-b - sq) / (2 * a_safe), -np.inf)
    s_hi = np.where(a > 1e-12, (-b + sq) / (2 * a_safe), np.inf)
    radial = np.where(a > 1e-12, disc >= 0, cc <= 0)
    dz = dvec[..., 2][:, :, None]
    z0s = cam[:, 2][:, None, None]
    t0, t1 = -z0s / dz, (p.target_height - z0s) / dz
    lo = np.maximum(np.maximum(s_lo, np.minimum(t0, t1)), 0.0)
    hi = np.minimum(np.minimum(s_hi, np.maximum(t0, t1)), 1.0)
    hit = radial & (lo <= hi)
    blocker = active[:, None, :] & ~np.eye(m, dtype=bool)[None]
    visible = ~np.any(hit & blocker, axis=2)
    detected = active & in_view & facing & visible & (area >= p.min_area_px)
    e = np.minimum(area / p.area_ref_px, 1.0) * np.exp(-p.skew_gain * skew) * np.where(fits, 1.0, p.outside_penalty)
    p_top = 1.0 / c + (p.p_max - 1.0 / c) * e
    wrong = u_noise < p.error_rate
    offset = 1 + np.clip(np.floor(u_noise / max(p.error_rate, 1e-12) * (c - 1)), 0, c - 2).astype(np.int32)
    read = np.where(wrong, (cls + offset) % c, cls)
    onehot = np.eye(c, dtype=F)[read]
    probs = onehot * p_top[..., None] + (1 - onehot) * ((1 - p_top) / (c - 1))[..., None]
    probs = np.where(detected[..., None], probs, 1.0 / c)
    return probs.astype(F), detected


def transition(state: dict, action: np.ndarray, u_noise: np.ndarray, p: EnvParams):
    """Batched twin of `jaxclass.sim.transition` (no auto-reset); `u_noise` is (N, M)."""
    a = np.where(np.isfinite(action), np.clip(action, -1, 1), 0.0).astype(F)
    d_body, dyaw = a[:, :2] * p.max_step_m, a[:, 2] * p.max_dyaw
    yaw = state["drone_yaw"]
    c, s = np.cos(yaw), np.sin(yaw)
    d_world = np.stack([c * d_body[:, 0] - s * d_body[:, 1], s * d_body[:, 0] + c * d_body[:, 1]], -1)
    drone_pos = np.clip(state["drone_pos"] + d_world, 0.0, p.arena_size)
    drone_vel = (drone_pos - state["drone_pos"]) / p.dt
    drone_yaw = (yaw + dyaw + np.pi) % (2 * np.pi) - np.pi
    active, static = state["active"], state["target_static"]
    pos, vel = _move_targets(state["target_pos"], state["target_vel"], static, active, p)
    moving = np.sum(vel**2, -1) > 1e-8
    heading = np.where(moving, np.arctan2(vel[..., 1], vel[..., 0]), state["target_heading"])
    probs, detected = _classify(drone_pos, drone_yaw, pos, heading, state["target_class"], active, u_noise, p)
    fuse = active & ~state["classified"]
    belief = np.where(fuse[..., None], _conflate(state["belief"], probs), state["belief"]).astype(F)
    classified = state["classified"] | (active & (belief.max(-1) > p.b_max))
    act = active.astype(F)
    r = (p.w_H * np.sum(act * (_norm_entropy(state["belief"]) - _norm_entropy(belief)), -1)
         + p.w_l * np.sum(act * (classified.astype(F) - state["classified"].astype(F)), -1)
         + np.where(np.all(classified | ~active, -1), p.w_J, 0.0)
         - p.w_t - p.w_a * (np.linalg.norm(d_body, axis=-1) + np.abs(dyaw))).astype(F)
    t = state["time_step"] + 1
    terminated = np.all(classified | ~active, -1)
    truncated = (t >= p.max_steps) & ~terminated
    nxt = dict(state, drone_pos=drone_pos.astype(F), drone_yaw=drone_yaw.astype(F), drone_vel=drone_vel.astype(F),
               target_pos=pos, target_vel=vel, target_heading=heading.astype(F), belief=belief,
               classified=classified, measurement=probs, time_step=t, episode_return=state["episode_return"] + r)
    info = {"num_classified": np.sum(classified & active, -1),
            "num_observed_unclassified": np.sum(detected & ~state["classified"], -1)}
    return nxt, r, terminated, truncated, info


def observe(state: dict, p: EnvParams) -> tuple[np.ndarray, np.ndarray]:
    """Features (N, M, 9) and mask (N, M), as `jaxclass.sim.observation.observe`."""
    yaw = state["drone_yaw"][:, None]
    c, s = np.cos(-yaw), np.sin(-yaw)

    def rot(v):
        return np.stack([c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]], -1)

    rel_pos = rot(state["target_pos"] - state["drone_pos"][:, None]) / p.obs_pos_scale
    rel_vel = rot(state["target_vel"] - state["drone_vel"][:, None]) / p.obs_vel_scale
    rh = state["target_heading"] - yaw
    feats = np.concatenate([rel_pos, rel_vel, np.stack([np.cos(rh), np.sin(rh)], -1),
                            _norm_entropy(state["belief"])[..., None], _norm_entropy(state["measurement"])[..., None],
                            state["classified"][..., None].astype(F)], -1)
    return np.where(state["active"][..., None], feats, 0.0).astype(F), state["active"]


def step(rng: np.random.Generator, state: dict, action: np.ndarray, p: EnvParams):
    """Transition with fresh classifier noise, auto-reset of finished episodes, observation.

    Returns (obs, state, reward, terminated, truncated, info), like `jaxclass.sim.step`."""
    u = rng.random(state["active"].shape).astype(F)
    nxt, r, terminated, truncated, info = transition(state, action, u, p)
    done = terminated | truncated
    if done.any():
        fresh = reset(rng, int(done.sum()), p)
        for k in nxt:
            nxt[k] = nxt[k].copy()
            nxt[k][done] = fresh[k]
    return observe(nxt, p), nxt, r, terminated, truncated, info
