"""Policies by name, as the command lines take them (`--policy random,attention,runs/my-run`): a
built-in rule, a shipped network (`jaxclass.pretrained`), the shipped single-target network
without its sequential memory, or a run folder of `python -m jaxclass.train` (its policy.npz).
Shared by `jaxclass.cli.evaluate` and `jaxclass.cli.render`."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

from jaxclass import pretrained, settings
from jaxclass.files import POLICY_FILE, ArtifactError
from jaxclass.policies.handcrafted import handcrafted, random_policy
from jaxclass.policies.networks import load_policy, load_shipped, shipped_network_policy
from jaxclass.policies.planner import planner
from jaxclass.perception.reading import with_observation_model
from jaxclass.sim import EnvParams
from jaxclass.sim.classifier import check_observation_files

BUILTIN = {"random": random_policy, "handcrafted": handcrafted, "planner": planner}
NEAREST = "single_target_nearest"  # the shipped single-target network without the sequential memory
SEARCH = "search"  # jaxclass.policies.search.Search around the shipped attention policy, one per training seed


class PolicySpecError(ValueError):
    """A `--policy` name that is none of the above, or a run folder whose policy cannot be loaded."""


@dataclasses.dataclass
class NamedPolicy:
    """What one `--policy` name resolves to: one policy per training seed, the environment it was
    trained on (None for the rules and for shipped files that do not record one), and the
    observation size a flat network is tied to (None: any target count)."""

    name: str
    policies: list
    env: EnvParams | None = None
    fixed_targets: int | None = None


def search_policies(search_texts: list[str] = (), prior: str | None = None) -> NamedPolicy:
    """`search`: the search (`jaxclass.policies.search`) around each training seed of the shipped
    policy `prior` (default the shipped attention policy; named `search_<prior>` otherwise), its settings
    from `--search FIELD=VALUE` assignments (a PolicySpecError names the flag and the field)."""
    from jaxclass.policies.search import PRIOR, SET_NETWORKS, SETTINGS, around, with_settings

    prior = prior or PRIOR
    try:
        pretrained.check_not_retired(prior, "--search-prior")
    except pretrained.RetiredPolicyError as err:
        raise PolicySpecError(str(err))
    trained = load_shipped(prior) if prior in pretrained.available() else None
    if trained is None or trained.network not in SET_NETWORKS:
        raise PolicySpecError(f"--search-prior: the search is built around a shipped policy whose network is one of "
                              f"{', '.join(SET_NETWORKS)} (a set network with no memory); got {prior!r}"
                              + ("" if trained is None else f" (network {trained.network})"))
    policies = around(trained)
    try:
        first = with_settings(policies[0], search_texts, "--search")
    except ValueError as err:
        raise PolicySpecError(str(err)) from None
    changes = {name: getattr(first, name) for name in SETTINGS}
    name = SEARCH if prior == PRIOR else f"{SEARCH}_{prior}"
    return NamedPolicy(name, [dataclasses.replace(p, **changes, name=name) for p in policies], trained.env)


def _shipped(name: str):
    """Shipped policy `name` (a retired name: one line naming its successor)."""
    try:
        return load_shipped(name)
    except (ArtifactError, pretrained.RetiredPolicyError) as err:
        raise PolicySpecError(f"--policy: {err}")


def _names(spec: str, search_texts, search_prior) -> list[str]:
    """The names of `--policy` (PolicySpecError for an empty one, or search settings without the search)."""
    names = [s.strip() for s in spec.split(",")]
    if spec.strip() and "" in names:
        raise PolicySpecError(f"--policy: an empty name in {spec!r} (two commas in a row, or one at an end)")
    names = [s for s in names if s]
    if search_texts and SEARCH not in names:
        raise PolicySpecError("--search sets the search's fields: add 'search' to --policy")
    if search_prior is not None and SEARCH not in names:
        raise PolicySpecError("--search-prior is the prior of --policy search: add 'search' to --policy")
    return names


def resolve_policies(spec: str, search_texts: list[str] = (), search_prior: str | None = None) -> list[NamedPolicy]:
    """Comma-separated names -> one `NamedPolicy` each, in order (`search` with its
    `--search FIELD=VALUE` settings, around `search_prior`)."""
    names = _names(spec, search_texts, search_prior)
    out, folders, leads_to = [], {}, {}
    for name in names:
        if name == SEARCH:
            out.append(search_policies(search_texts, search_prior))
            continue
        if name in BUILTIN:
            out.append(NamedPolicy(name, [BUILTIN[name]]))
            continue
        if name == NEAREST:
            out.append(NamedPolicy(name, [shipped_network_policy("single_target")]))
            continue
        if name in pretrained.available() or name in pretrained.RETIRED:
            trained = _shipped(name)
        elif not Path(name).is_dir():
            raise PolicySpecError(f"--policy: {name!r} is neither a built-in ({', '.join(BUILTIN)}), a shipped policy "
                                  f"({', '.join(pretrained.available()) or 'none'}) nor a run folder")
        else:
            try:
                trained = load_policy(Path(name) / POLICY_FILE)
            except ArtifactError as err:
                raise PolicySpecError(f"--policy: {err} (a run folder has policy.npz once its training ended)")
            # named by the path as written (a link names its own run); "listed twice" compares where it leads
            folders[len(out)], leads_to[len(out)] = Path(os.path.abspath(name)), Path(name).resolve()
            name = Path(name).name
        out.append(NamedPolicy(name, trained.policies(), trained.env,
                               getattr(trained.network_config, "max_targets", None)))
    return _told_apart(out, folders, leads_to)


def _told_apart(named: list[NamedPolicy], folders: dict, leads_to: dict) -> list[NamedPolicy]:
    """`named` with every run folder named by as many of its path's last parts as tell it from the
    others (runs/ft40/s0 and runs/sd/s0 become ft40/s0 and sd/s0: the results are keyed by name, and
    one would silently replace the other); a policy listed twice (two paths to one folder included) is a
    PolicySpecError. `folders`: the run folders' paths as written, made absolute; `leads_to`: where they lead."""
    paths = [leads_to.get(i, Path(p.name)) for i, p in enumerate(named)]
    for i, path in enumerate(paths):
        if paths.index(path) != i:
            raise PolicySpecError(f"--policy names {named[i].name!r} twice")
    parts = dict.fromkeys(folders, 1)
    while True:
        names = [("/".join(folders[i].parts[-parts[i]:]) if i in folders else p.name) for i, p in enumerate(named)]
        clash = [i for i in folders if names.count(names[i]) > 1 and parts[i] < len(folders[i].parts)]
        if not clash:
            return [dataclasses.replace(p, name=n) for p, n in zip(named, names)]
        for i in clash:
            parts[i] += 1


def policies_by_name(spec: str) -> dict:
    """Comma-separated names -> {name: list of policies} (one per training seed; built-ins have one)."""
    return {p.name: p.policies for p in resolve_policies(spec)}


def training_env(named: list[NamedPolicy], log=None) -> EnvParams | None:
    """The environment the trained policies among `named` were trained on (target counts and
    belief randomisation aside): that of the first one that records it, None if none does.
    `log` is told when others were trained on a different one."""
    envs = [(p.name, p.env) for p in named if p.env is not None]
    if not envs:
        return None
    strip = lambda e: e.replace(min_targets=1, max_targets=1, randomize_beliefs=False)
    name, env = envs[0]
    others = [n for n, e in envs[1:] if strip(e) != strip(env)]
    if others and log is not None:
        log(f"note: {', '.join(others)} trained on another environment than {name}; using {name}'s "
            f"(override with --env FIELD=VALUE)")
    return env.replace(randomize_beliefs=False)


def command_line_env(named: list[NamedPolicy], env_texts: list[str], observation_model: str | None = None,
                     log=None) -> tuple[EnvParams, bool]:
    """The environment `evaluate` and `render` run: the trained policies' recorded one (or the
    defaults), then each `--env FIELD=VALUE`, then `--observation-model` (ten digit classes for the
    CNN unless `--env num_classes=...` was given); its pose library or CNN weights are loaded and
    checked. Returns (env, whether it came from a policy's record); ValueErrors name the flag."""
    recorded = training_env(named, log)
    env = recorded or EnvParams()
    for text in env_texts:
        env = settings.assign(env, text, "--env")
    if observation_model is not None:
        given = any(t.startswith("num_classes=") for t in env_texts)
        env = with_observation_model(env, observation_model, env.num_classes if given else None)
    check_observation_files(env)
    other = [p for p in named if p.env is not None and p.env.features != env.features]
    if other:
        raise ValueError(f"{', '.join(p.name for p in other)} read EnvParams.features={other[0].env.features!r}, this run "
                         f"gives {env.features!r} (the first policy's, or --env): evaluate policies of different feature "
                         f"sets in separate runs and merge them (--merge)")
    return env, recorded is not None
