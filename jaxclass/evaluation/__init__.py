"""Episodes of a policy on fixed keys: `rollout` (`run_episodes`, `run_network_episodes`, the team's
`run_team_episodes`) and the train command's closing table (`closing_table`)."""

from jaxclass.evaluation.rollout import run_episodes, run_network_episodes, run_team_episodes

__all__ = ["run_episodes", "run_network_episodes", "run_team_episodes"]
