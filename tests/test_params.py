import dataclasses

import jax
import pytest

from jaxclass.sim import EnvParams


def test_paper_defaults():
    p = EnvParams()
    assert (p.max_targets, p.min_targets, p.num_classes) == (12, 1, 2)
    assert (p.dt, p.max_steps, p.b_max) == (0.25, 400, 0.95)
    assert (p.w_J, p.w_l, p.w_H, p.w_t, p.w_a) == (100.0, 5.0, 1.0, 0.3, 0.01)
    assert p.max_steps * p.dt == 100.0


def test_frozen_hashable_and_static_under_jit():
    p = EnvParams()
    assert hash(p) == hash(EnvParams())
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.dt = 0.5  # type: ignore[misc]
    # a pytree without leaves: jit sees it as static structure
    assert jax.tree_util.tree_leaves(p) == []
    assert jax.tree_util.tree_structure(p) != jax.tree_util.tree_structure(p.replace(dt=0.5))


@pytest.mark.parametrize(
    "changes, field, text",
    [
        ({"min_targets": 13}, "min_targets", "[1, max_targets=12]"),
        ({"num_classes": 1}, "num_classes", "[2,"),
        ({"max_targets": 0}, "max_targets", "[1,"),
        ({"dt": 0.0}, "dt", "(0.0"),
        ({"dt": float("nan")}, "dt", "finite"),
        ({"arena_size": -1.0}, "arena_size", "(0.0"),
        ({"b_max": 0.4}, "b_max", "1/num_classes"),
        ({"b_max": 1.0}, "b_max", "1.0)"),
        ({"error_rate": 1.5}, "error_rate", "[0.0, 1.0]"),
        ({"max_steps": 2.5}, "max_steps", "int"),
        ({"arena_size": 10.0, "max_targets": 50}, "max_targets", "placement cell"),
    ],
)
def test_bad_values_name_field_and_range(changes, field, text):
    with pytest.raises(ValueError) as err:
        EnvParams(**changes)
    assert f"EnvParams.{field}" in str(err.value)
    assert text in str(err.value)


def test_each_group_checks_its_own_fields():
    """A group built on its own refuses a bad value of one of its fields, naming it as users set it
    (`EnvParams.<field>`); every field of every group is checked by its group or, where its bound is
    another group's field (p_max, the observation model, the placement cells), by EnvParams."""
    from jaxclass.sim.param_groups import GROUPS

    bad = {int: 10**12, float: float("nan"), str: 3, bool: "yes"}
    across = {"p_max", "observation_model"}  # bounded by num_classes / the registry: EnvParams checks them
    for group, cls in GROUPS.items():
        for f in dataclasses.fields(cls):
            value = bad.get(type(getattr(cls(), f.name)), 1.5)  # a nested setting: not its class
            if f.name in across:
                continue
            with pytest.raises(ValueError, match=rf"EnvParams\.{f.name}\b"):
                cls(**{f.name: value})
    with pytest.raises(ValueError, match=r"EnvParams\.p_max"):
        EnvParams(p_max=0.3)


def test_replace_revalidates():
    with pytest.raises(ValueError, match="EnvParams.num_classes"):
        EnvParams().replace(num_classes=0)
