"""Policies that are not learned networks: `policy(key, obs, state, params) -> action`."""

from jaxclass.policies.handcrafted import handcrafted, random_policy

__all__ = ["handcrafted", "random_policy"]
