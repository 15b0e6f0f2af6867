"""The simulator-using planner (jaxclass/policies/planner.py): hand-worked choices and settings checks."""

import math

import jax
import numpy as np
import pytest

from jaxclass.policies import Planner
from jaxclass.sim import EnvParams

PARAMS = EnvParams(max_targets=3)
PLANNER = Planner(distances=(3.0,), candidates=3, horizon=16)


def test_plans_for_the_target_it_can_classify(build_state):
    # target 0 stands 3 m in front of the drone facing it; target 1 is 20 m behind; target 2 is
    # already classified, right in front too: the planner must pick target 0
    s = build_state(PARAMS, drone_pos=(25.0, 25.0), drone_yaw=0.0, targets=[
        {"pos": (28.0, 25.0), "heading": math.pi},
        {"pos": (5.0, 25.0), "heading": 0.0},
        {"pos": (28.0, 27.0), "heading": math.pi},
    ], classified=np.array([False, False, True]))
    plan = jax.jit(lambda k, s: PLANNER.plan(k, s, PARAMS))
    j, di = plan(jax.random.PRNGKey(0), s)
    assert int(j) == 0 and int(di) == 0
    # with target 0 classified as well, only target 1 is left
    j, _ = plan(jax.random.PRNGKey(0), s.replace(classified=s.classified.at[0].set(True)))
    assert int(j) == 1


@pytest.mark.parametrize("field, value", [("distances", ()), ("distances", (60.0,)), ("candidates", 0),
                                          ("horizon", 1.5), ("replan", True)])
def test_bad_settings_name_the_field(field, value):
    with pytest.raises(ValueError, match=f"Planner.{field}"):
        Planner(**{field: value})
