"""Hand-written functional PPO (clipped surrogate + adaptive KL penalty), compiled whole.

See docs/training.md. `make_trainer` builds the pure functions of one curriculum phase.
"""

from jaxclass.ppo.config import DistillConfig, Phase, PPOConfig
from jaxclass.ppo.losses import Batch, batch_apply, gae, ppo_loss, update_kl_coef
from jaxclass.ppo.trainer import Trainer, TrainState, make_optimizer, make_trainer

__all__ = ["Batch", "DistillConfig", "PPOConfig", "Phase", "TrainState", "Trainer", "batch_apply", "gae", "make_optimizer",
           "make_trainer", "ppo_loss", "update_kl_coef"]
