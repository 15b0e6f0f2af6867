"""Policy networks as plain (init, apply) function pairs over parameter pytrees (paper §IV-B.2, §VI-A).

`network = jaxclass.nets.make(name, config=None)` with name in `NETWORKS`: a `Network` (init,
apply, its batched form where it has one), which unpacks as `init, apply = make(name)`.
"""

from jaxclass.nets.attention_policy import AttentionConfig
from jaxclass.nets.attention_team_policy import AttentionTeamConfig
from jaxclass.nets.deepsets_policy import DeepSetsConfig
from jaxclass.nets.lstm_policy import LSTMConfig
from jaxclass.nets.mlp_policy import MLPConfig
from jaxclass.nets.network import Network
from jaxclass.nets.registry import NETWORKS, TEAM_NETWORKS, check_network, config_from_dict, default_config, make, takes_team
from jaxclass.nets.single_target_policy import SingleTargetConfig

__all__ = ["AttentionConfig", "AttentionTeamConfig", "DeepSetsConfig", "LSTMConfig", "MLPConfig", "NETWORKS", "Network",
           "SingleTargetConfig", "TEAM_NETWORKS", "check_network", "config_from_dict", "default_config", "make",
           "takes_team"]
