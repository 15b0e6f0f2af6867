"""Distillation of a teacher policy into the network by DAgger (Ross et al. 2011), before PPO.

Pure PPO from scratch learns this problem slowly on a CPU (docs/training.md, "Recipe"); a teacher
that already solves part of it (the sequential single-target network, the handcrafted rule) gives
the network a good start in a few million steps of supervised learning. Like the trainer, this
knows neither the environment nor the network; the teacher is any policy with memory
(`teacher_init(obs, state, env_params) -> carry`, `teacher_act(key, obs, state, env_params,
carry) -> (action, carry)`, per episode; `jaxclass.policies.as_stateful` makes one of any policy).

One update: the student and the teacher fly `num_envs` environments for `rollout_steps` steps;
each step applies the teacher's action with probability beta (1 at the start, falling linearly to
0 halfway through the stage, then the student flies alone: DAgger's mixture) and the student's
Gaussian sample otherwise. Every visited observation is labelled with the teacher's action. Then
epochs x minibatches of the loss
    |mean - a_teacher|^2  +  NLL(a_teacher | stop_grad(mean), std)  +  vf_coef * (V - V_target)^2,
where V_target are TD(lambda) returns of the visited steps (GAE, as in PPO). With
`DistillConfig.label_weight="search_gain"` the first term is weighted per step by the search teacher's
gain there (its best plan's score minus its prior's; `teacher_weight`), normalised to mean 1 over the
minibatch and capped at `GAIN_WEIGHT_CAP`: the states where the search found most teach most, and those
where its choice was only the luckiest of near-equal draws little. The NLL term teaches
the std the size of the imitation error, so PPO starts exploring on the scale of what is left to
learn; the value term gives PPO a critic that is already warm. The heads share one trunk, so the value term moves
the mean too; `DistillConfig.value_grad="head"` sends its gradient to the value head alone.

With `DistillConfig.weight_average` = d > 0 the state also carries a Polyak average of the student's
parameters, avg <- d avg + (1 - d) params after every update (starting at the stage's initial
parameters): a search's label is mostly noise (docs/journal.md, "How much of a DAgger label is
signal"), so the live student wanders around what the labels agree on, and the average keeps the part
that persists. It changes nothing the live student does; `distilled_params` gives what the next stage
starts from.
"""

from __future__ import annotations

import dataclasses
from typing import Callable

import chex
import jax
import jax.numpy as jnp

from jaxclass.ppo.config import GAIN_WEIGHT_CAP, DistillConfig, PPOConfig
from jaxclass.ppo.collect import collect, episode_means, flatten
from jaxclass.ppo.losses import batch_apply, gaussian_log_prob, sample_action
from jaxclass.ppo.trainer import make_distill_optimizer, minibatch_epochs
from jaxclass.ppo.sharding import local_key, pmean
from jaxclass.ppo.trainer import check_shards


@chex.dataclass
class DistillState:
    params: chex.ArrayTree
    opt_state: chex.ArrayTree
    env_state: chex.ArrayTree
    obs: chex.ArrayTree
    teacher_carry: chex.ArrayTree  # the teacher's memory, one per environment
    key: chex.Array
    update: chex.Array  # () int32
    env_steps: chex.Array  # () int32 environment steps of this stage


@chex.dataclass
class AveragedDistillState(DistillState):
    """A `DistillState` with the Polyak average of the student's parameters (`DistillConfig.weight_average`
    > 0; a separate class so that checkpoints of runs without it keep their structure)."""
    avg_params: chex.ArrayTree


def distilled_params(ds: DistillState) -> chex.ArrayTree:
    """The parameters a distillation hands on: the Polyak average where it keeps one, else the student's."""
    return ds.avg_params if isinstance(ds, AveragedDistillState) else ds.params


def polyak(avg: chex.ArrayTree, params: chex.ArrayTree, decay: float) -> chex.ArrayTree:
    """decay * avg + (1 - decay) * params, leaf by leaf (in each leaf's dtype)."""
    return jax.tree_util.tree_map(lambda a, p: (decay * a + (1.0 - decay) * p).astype(a.dtype), avg, params)


@dataclasses.dataclass(frozen=True)
class Distiller:
    """`init(key, params=None) -> DistillState`, `update(state) -> (state, metrics)`,
    `update_chunk(state, length=None) -> (state, metrics stacked over the chunk's updates)` (`length`
    updates, default `updates_per_chunk`)."""

    init: Callable
    update: Callable
    update_chunk: Callable


def label_weights(weight: jax.Array) -> jax.Array:
    """(B,) non-negative raw weights -> weights of mean 1, each at most `GAIN_WEIGHT_CAP` (all zero
    where every raw weight is: nothing to learn from that minibatch); non-finite raw weights count as 0."""
    w = jnp.where(jnp.isfinite(weight), jnp.maximum(weight, 0.0), 0.0)
    total = jnp.mean(w)
    return jnp.minimum(w / jnp.where(total > 0.0, total, 1.0), GAIN_WEIGHT_CAP)  # total 0: w is all 0


def value_head_only(params: dict) -> dict:
    """`params` with every leaf but the value head's behind `stop_gradient`: a loss on the value computed from these
    trains the value head alone (`DistillConfig.value_grad="head"`). The heads must be `params["heads"]` with a
    "value" entry (every network of `jaxclass.nets`, `heads.init_heads`)."""
    if not isinstance(params, dict) or "value" not in params.get("heads", {}):
        raise ValueError("DistillConfig.value_grad='head' needs the network's parameters to hold params['heads']"
                         "['value'] (jaxclass.nets.heads); this network's do not")
    stopped = jax.tree_util.tree_map(jax.lax.stop_gradient, params)
    return {**stopped, "heads": {**stopped["heads"], "value": params["heads"]["value"]}}


def distill_loss(params, apply, batch: dict, vf_coef: float, vf_clip: float, value_grad: str = "all"):
    """The loss of the module docstring; `batch["weight"]` (optional, (B,)) weighs the imitation term; `value_grad`
    "head": the value term trains the value head only (a second pass of the trunk, its features stopped)."""
    mean, log_std, value = batch_apply(apply)(params, batch["features"], batch["mask"])
    if value_grad == "head":
        value = batch_apply(apply)(value_head_only(params), batch["features"], batch["mask"])[2]
    sq = jnp.sum(jnp.square(mean - batch["label"]), axis=-1)
    bc = jnp.mean(sq * label_weights(batch["weight"])) if "weight" in batch else jnp.mean(sq)
    nll = -jnp.mean(gaussian_log_prob(batch["label"], jax.lax.stop_gradient(mean), log_std))
    vf = jnp.mean(jnp.minimum(jnp.square(value - batch["target"]), vf_clip))
    total = bc + nll + vf_coef * vf
    return total, {"loss": total, "bc_loss": bc, "nll": nll, "vf_loss": vf}


def _start_state(decay: float, fields: dict) -> DistillState:
    """The stage's first state; with an average (decay > 0), it starts at the initial parameters."""
    return AveragedDistillState(avg_params=fields["params"], **fields) if decay > 0.0 else DistillState(**fields)


def _averaged(new: DistillState, old: DistillState, decay: float, metrics: dict) -> DistillState:
    """`new` with `old`'s average (if it keeps one) moved towards `new`'s (live, untouched) parameters;
    `metrics["average_gap"]`: how far the student is from the average, the global L2 norm of the difference."""
    if not isinstance(old, AveragedDistillState):
        return new
    new = new.replace(avg_params=polyak(old.avg_params, new.params, decay))
    metrics["average_gap"] = jnp.sqrt(sum(jnp.sum(jnp.square(a - p)) for a, p in zip(
        jax.tree_util.tree_leaves(new.avg_params), jax.tree_util.tree_leaves(new.params))))
    return new


def _check_arguments(config: PPOConfig, distill: DistillConfig, num_shards: int, teacher_weight) -> None:
    if (distill.label_weight != "uniform") != (teacher_weight is not None):
        raise ValueError(f"make_distiller: DistillConfig.label_weight={distill.label_weight!r} needs teacher_weight "
                         f"given exactly when it is not 'uniform'")
    if distill.steps <= 0:
        raise ValueError("make_distiller needs DistillConfig.steps > 0")
    check_shards(config, num_shards)


def make_distiller(config: PPOConfig, distill: DistillConfig, env_params, reset: Callable, step_batch: Callable, apply: Callable,
                   net_init: Callable, obs_dim: int, teacher_init: Callable, teacher_act: Callable,
                   axis_name: str | None = None, num_shards: int = 1,
                   teacher_for: Callable | None = None, teacher_weight: Callable | None = None) -> Distiller:
    """`config`: the learner's batch shape, value loss and gradient clip; `distill`: the stage's
    length and learning rate. `axis_name`, `num_shards`: data parallel, as in `make_trainer`.
    `teacher_for(student_params) -> (teacher_init, teacher_act)`: a teacher built around the student
    as it is at each update (a search with the student as its prior: expert iteration); when given,
    it replaces `teacher_init` / `teacher_act` (still used for the first episode's carry).
    `teacher_weight(carry) -> weight`: a label's raw weight from the teacher's carry after it labelled
    (per episode; `Search.gain`), used where `distill.label_weight` is not "uniform"."""
    _check_arguments(config, distill, num_shards, teacher_weight)
    n, t_len = config.per_device(num_shards)[0], config.rollout_steps
    optimizer = make_distill_optimizer(config, distill)
    v_apply = batch_apply(apply)
    vmapped = lambda init, act: (jax.vmap(init, in_axes=(0, 0, None)), jax.vmap(act, in_axes=(0, 0, 0, None, 0)))
    v_teacher_init0, v_teacher_act0 = vmapped(teacher_init, teacher_act)
    beta_steps = 0.5 * distill.steps  # teacher share 1 -> 0 over the first half

    def init(key, params=None) -> DistillState:
        k_net, k_env, k_run = jax.random.split(key, 3)
        if params is None:
            params = net_init(k_net, obs_dim)
        obs, env_state = jax.vmap(reset, in_axes=(0, None))(jax.random.split(local_key(k_env, axis_name), n),
                                                            env_params)
        fields = dict(params=params, opt_state=optimizer.init(params), env_state=env_state, obs=obs,
                      teacher_carry=v_teacher_init0(obs, env_state, env_params), key=k_run,
                      update=jnp.int32(0), env_steps=jnp.int32(0))
        return _start_state(distill.weight_average, fields)

    def update(ds: DistillState):
        beta = jnp.clip(1.0 - ds.env_steps.astype(jnp.float32) / beta_steps, 0.0, 1.0)
        # the teacher around the parameters that fly this update's rollout, or the fixed one
        v_teacher_init, v_teacher_act = ((v_teacher_init0, v_teacher_act0) if teacher_for is None
                                         else vmapped(*teacher_for(ds.params)))

        def act(k_act, obs, env_state, mean, log_std, t_carry):  # DAgger: the teacher's label, mixed in
            k_s, k_t, k_mix = k_act
            # the label as the teacher gives it (a search in "raw" space may give one past the box, unbiased
            # there: jaxclass/policies/search.py); `collect` clips the action that flies
            label, t_carry = v_teacher_act(jax.random.split(k_t, n), obs, env_state, env_params, t_carry)
            use_teacher = jax.random.uniform(k_mix, (n,)) < beta
            action = jnp.where(use_teacher[:, None], label, sample_action(k_s, mean, log_std))
            extras = dict(label=label, teacher=use_teacher.astype(jnp.float32))
            if teacher_weight is not None:
                extras["weight"] = jax.vmap(teacher_weight)(t_carry).astype(jnp.float32)
            return action, extras, t_carry

        def reset_carry(obs, env_state, done, t_carry):  # a new episode: the teacher's memory starts again
            fresh = v_teacher_init(obs, env_state, env_params)
            return jax.tree_util.tree_map(
                lambda a, b: jnp.where(done.reshape(done.shape + (1,) * (a.ndim - 1)), a, b), fresh, t_carry)

        r = collect(ds.params, ds.env_state, ds.obs, ds.key, ds.teacher_carry, v_apply=v_apply, act=act,
                    num_act_keys=3, step_batch=step_batch, env_params=env_params, n=n, t_len=t_len, config=config,
                    axis_name=axis_name, reset_carry=reset_carry)
        traj, key = r.traj, r.key
        flat = lambda x: flatten(x, n, t_len)
        batch = {"features": flat(traj["features"]), "mask": flat(traj["mask"]), "label": flat(traj["label"]),
                 "target": flat(r.targets)}
        if teacher_weight is not None:
            batch["weight"] = flat(traj["weight"])
        key, k_epochs = jax.random.split(key)
        loss = lambda p, b: distill_loss(p, apply, b, config.vf_coef, config.vf_clip, distill.value_grad)
        (params, opt_state), aux = minibatch_epochs(local_key(k_epochs, axis_name), ds.params, ds.opt_state, batch,
                                                    loss, optimizer, config, axis_name, num_shards)
        metrics = jax.tree_util.tree_map(jnp.mean, pmean(aux, axis_name))
        metrics.update(beta=beta, **episode_means(r.episode),
                       **pmean(dict(teacher_share=jnp.mean(traj["teacher"]), reward_mean=jnp.mean(traj["reward"]),
                                    value_mean=jnp.mean(traj["value"])), axis_name))
        if teacher_weight is not None:  # how much the search found, on average, at the visited steps
            metrics["teacher_gain"] = pmean(jnp.mean(traj["weight"]), axis_name)
        new = ds.replace(params=params, opt_state=opt_state, env_state=r.env_state, obs=r.obs, teacher_carry=r.carry,
                         key=key, update=ds.update + 1, env_steps=ds.env_steps + config.steps_per_update)
        new = _averaged(new, ds, distill.weight_average, metrics)
        metrics["env_steps"] = new.env_steps
        return new, metrics

    def update_chunk(ds: DistillState, length: int | None = None):
        n = config.updates_per_chunk if length is None else length  # `length` updates (default updates_per_chunk)
        return jax.lax.scan(lambda s, _: update(s), ds, None, length=n)

    return Distiller(init=init, update=update, update_chunk=update_chunk)
