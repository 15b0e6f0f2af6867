"""Policies: `policy(key, obs, state, params) -> action`, or with memory (`init` +
`(key, obs, state, params, carry) -> (action, carry)`: `Sequential`, `Planner`,
`jaxclass.policies.search.Search`). The rules (handcrafted, random), the simulator-using references
(planner, search) and trained networks as policies (`network_policies`, with `save_policy` /
`load_policy` for a run folder's policy file); `jaxclass.policies.by_name` resolves the command
lines' names."""

from jaxclass.policies.handcrafted import fly_to_viewpoint, handcrafted, make_handcrafted, random_policy
from jaxclass.policies.planner import Planner, planner
from jaxclass.policies.networks import load_policy, load_shipped, network_policies, save_policy, shipped_network_policy
from jaxclass.policies.sequential import Sequential, as_stateful, nearest_todo, network_on_target

__all__ = ["Planner", "Sequential", "as_stateful", "fly_to_viewpoint", "handcrafted", "make_handcrafted", "nearest_todo",
           "load_policy", "network_on_target", "network_policies", "planner", "random_policy", "save_policy",
           "load_shipped", "shipped_network_policy"]
