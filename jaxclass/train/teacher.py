"""The policy a network is distilled from (`DistillConfig.teacher`, `--teacher`), built where training
needs it: the search (around the shipped attention policy) lives above the networks it plans with,
so the learner, not the policy layer, puts the two together. Built once per run: the command line's
check and the distillation stage share one (cached by name and settings)."""

from __future__ import annotations

import functools

from jaxclass.policies.handcrafted import handcrafted
from jaxclass.policies.networks import shipped_network_policy
from jaxclass.compat import TEACHER_PERTURB_SHAPE
from jaxclass.policies.search import around_shipped, with_settings


@functools.lru_cache(maxsize=4)
def teacher_policy(name: str, search_settings: tuple = ()):
    """"handcrafted", "search" (around the shipped attention policy's first seed, with `search_settings`:
    FIELD=VALUE texts, `DistillConfig.teacher_settings`), or a shipped policy (`jaxclass.pretrained`; its
    first training seed) acting on the observation alone (`shipped_network_policy`: why memoryless)."""
    if search_settings and name != "search":
        raise ValueError(f"teacher settings ({', '.join(search_settings)}) are the 'search' teacher's; "
                         f"the teacher is {name!r}")
    if name == "handcrafted":
        return handcrafted
    if name == "search":  # expert iteration: the search around the shipped attention policy (its first seed)
        teacher = around_shipped(perturb_shape=TEACHER_PERTURB_SHAPE)[0]  # recorded runs keep their teacher
        return with_settings(teacher, search_settings, "--teacher-setting")
    return shipped_network_policy(name, "DistillConfig.teacher", "'handcrafted', 'search' or ")
