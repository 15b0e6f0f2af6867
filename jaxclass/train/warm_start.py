"""Warm starts: a network that starts as a trained attention or attention-team policy
(`network_config.init_from`, a shipped name or a run folder, and `init_seed`, which of its
training seeds). The source is read once per run: every stage's builder asks for it, and the
read is cached by the settings and the policy file's modification time."""

from __future__ import annotations

import functools
from pathlib import Path

import jax
import jax.numpy as jnp

from jaxclass import files, nets
from jaxclass.policies import load_policy, load_shipped


def check_init_from(network_config) -> None:
    """ValueError (one line) where `network_config.init_from` names neither a shipped policy nor a run
    folder with a final policy: said before anything compiles, not as a FileNotFoundError mid-run."""
    name = getattr(network_config, "init_from", "")
    if not name:
        return
    from jaxclass import pretrained

    if Path(name).is_dir():
        if not (Path(name) / files.POLICY_FILE).exists():
            raise ValueError(f"network_config.init_from: run folder {name} has no {files.POLICY_FILE} (not finished?)")
        return
    pretrained.check_not_retired(name, "network_config.init_from")
    if name not in pretrained.available():
        raise ValueError(f"network_config.init_from must be a shipped policy ({', '.join(pretrained.available())}) "
                         f"or a run folder holding {files.POLICY_FILE}, got {name!r}")


def _source(network_config) -> tuple[dict, str, str, tuple]:
    """(parameters of the chosen seed, network, how to name it, the groups copied) of `init_from`."""
    path = Path(network_config.init_from) / files.POLICY_FILE
    return _read_source(network_config, path.stat().st_mtime_ns if path.is_file() else None)


@functools.lru_cache(maxsize=4)
def _read_source(network_config, stamp) -> tuple[dict, str, str, tuple]:
    name = network_config.init_from
    if Path(name).is_dir():  # a run folder of python -m jaxclass.train: its final policy
        trained, what = load_policy(Path(name) / files.POLICY_FILE), f"run folder {name}"
    else:
        trained, what = load_shipped(name), repr(name)
    if trained.network not in ("attention", "attention_team"):
        raise ValueError(f"network_config.init_from must name an attention or attention_team policy (shipped or a run "
                         f"folder), {what} is {trained.network!r}")
    seeds = jax.tree_util.tree_leaves(trained.params)[0].shape[0]
    if network_config.init_seed >= seeds:
        raise ValueError(f"network_config.init_seed must be in [0, {seeds - 1}] for {what}, got {network_config.init_seed}")
    base = jax.tree_util.tree_map(lambda x: jnp.asarray(x[network_config.init_seed]), trained.params)
    copied = ("sab", "pma", "heads", "mates") if nets.takes_team(trained.network) else ("sab", "pma", "heads")
    if "mlp" in base:  # a policy with residual layers (AttentionConfig.mlp_layers) brings them along
        copied += ("mlp",)
    return base, trained.network, what, copied


def warm_started(net_init, network_config):
    """`net_init` with the target encoder, pooling and heads of the policy
    `network_config.init_from` (its seed `init_seed`) copied in: the attention network then starts
    as that policy (fine-tuning), the team network as independent copies of it
    (`jaxclass.nets.attention_team_policy`)."""
    if not getattr(network_config, "init_from", ""):
        return net_init
    base, network, what, copied = _source(network_config)

    def init(key, obs_dim):
        params = net_init(key, obs_dim)
        if "mates" in set(copied) - set(params):
            raise ValueError(f"network_config.init_from: {what} is a team policy; it starts a team network only "
                             f"(--network attention_team)")
        if set(copied) - set(params):
            raise ValueError(f"network_config.init_from: {what} has {len(base['mlp'])} residual layers "
                             f"(AttentionConfig.mlp_layers); give this network as many (--net mlp_layers=...)")
        loaded = {k: base[k] for k in copied}
        if network == "attention":
            loaded["sab"] = with_new_inputs(loaded["sab"], params["sab"]["q"]["w"].shape[0], what)
        shapes = lambda tree: jax.tree_util.tree_map(jnp.shape, tree)
        if shapes({k: params[k] for k in copied}) != shapes(loaded):
            raise ValueError(f"network_config.init_from: {what}'s parameters do not fit this network's config "
                             f"(heads, widths, residual layers)")
        return dict(params, **loaded)

    return init


def with_new_inputs(sab: dict, d_in: int, what: str) -> dict:
    """A set-encoder block trained on fewer feature columns, given `d_in` inputs: the extra
    columns (appended last, `jaxclass.features`: the "arena" set extends the "paper" one) enter its
    query, key and value layers with zero weights, so the network starts as the trained policy
    exactly and learns what the new columns are worth."""
    have = sab["q"]["w"].shape[0]
    if have == d_in:
        return sab
    if have > d_in:
        raise ValueError(f"network_config.init_from: {what} reads {have} feature columns, this environment gives "
                         f"{d_in} (EnvParams.features); it can start a network with as many or more only")
    pad = lambda layer: dict(layer, w=jnp.concatenate([layer["w"], jnp.zeros((d_in - have,) + layer["w"].shape[1:],
                                                                            layer["w"].dtype)]))
    return dict(sab, **{k: pad(sab[k]) for k in ("q", "k", "v")})
