"""Train a viewpoint policy with PPO: `python -m jaxclass.train [--preset default|distill|ppo|paper] [flags]`.

With no arguments it runs the embedded `default` preset: 1M steps of distillation from the
shipped single-target network, then 0.5M of PPO, on 1-10 targets (about 3 minutes on a 2-core
CPU), and closes with a table of this run against the handcrafted rule and the shipped attention
policy (`jaxclass.evaluation.closing_table`). Every learner, distillation and run setting has a flag
(`--num-envs 128`, `--phases 1000000:1:12,...`, `--teacher`, `--seed`), every `EnvParams` field is set with `--env FIELD=VALUE`
(`--env dynamics=social_forces`, `--env pose_library=lib.npz`, nested `--env social.v0=3`) and
every network-config field with `--net FIELD=VALUE` (`--net num_heads=8`); `--config run.json`
loads a config (preset < config file < flags); `--out DIR` picks the run folder; `--resume DIR`
continues a run exactly where its last checkpoint left it. The whole config, one tree
(`jaxclass.train.config.TrainConfig`: `ppo`, `env`, `network`, `distill`, `run`), is saved.

The run folder holds config.json, metrics.jsonl (one line per update), checkpoint.npz (written
atomically after every chunk of updates and on Ctrl-C), policy.npz (final parameters; both are
data-only files, `jaxclass.files`), learning_curve.png and, for runs of 1M steps or more,
summary.json (the closing table) and closing.json (its size, which `--resume` keeps).

The package, one concern per module:
- `stages`: the run's stages (distillation, PPO phases) and the keys each starts from;
- `compiled`: each stage jitted, vmapped over seeds and split over devices (`build`, `build_distill`);
- `warm_start`: a network that starts as a trained attention policy (`--net init_from=...`);
- `loop`: `run`, the loop over stages with its checkpoints and metrics;
- `report`: progress lines, the summary, the learning curve, the closing table;
- `config`: `TrainConfig`, the whole run's settings as one tree, and the presets;
- `launch`: local processes of one multi-process run.
The command line is `jaxclass.cli.train` (`python -m jaxclass.train` runs it).
"""

from jaxclass.ppo.sharding import over_seeds
from jaxclass.train.compiled import build, build_distill, build_stage
from jaxclass.train.loop import CHECKPOINT, POLICY, NonFiniteLoss, run
from jaxclass.train.report import closing, closing_episodes, plot_learning_curve, summarise
from jaxclass.train.stages import DISTILL_KEY_TAG, Stage, distill_phase, seed_keys, stage_keys, stages_of
from jaxclass.train.warm_start import warm_started
from jaxclass.train.config import PRESETS, NetworkSettings, RunSettings, TrainConfig, as_train_config

__all__ = ["CHECKPOINT", "DISTILL_KEY_TAG", "POLICY", "PRESETS", "NetworkSettings", "NonFiniteLoss", "RunSettings",
           "Stage", "TrainConfig", "as_train_config",
           "build", "build_distill", "build_stage", "closing", "closing_episodes",
           "distill_phase", "over_seeds", "plot_learning_curve", "run",
           "seed_keys", "stage_keys", "stages_of", "summarise", "warm_started"]
