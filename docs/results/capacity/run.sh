#!/bin/bash
# Issue 28, written 2026-12-23 11:50-11:56 UTC, committed before these runs started (the DAgger at once on
# core 0 beside arena_features/run.sh, the PPO arms when arena_features/run.sh has finished on core 1).
# Is the distillation short of capacity? docs/search.md: a DAgger round keeps about a third of the search's signal, and
# neither 4x cleaner labels (repeats/) nor an average of the weights (weight_average/) kept more; the network is small
# (d = 64, one attention block, one pooling, linear heads). AttentionConfig.mlp_layers = 2 (mlp_width 256) adds two
# residual layers between the pooling and the heads, zero-initialised: a warm start from attention_exit flies exactly
# as it (tests/test_attention_mlp.py), so each arm below differs from its control only by the added capacity.
#   wide_dagger_s0: attention_exit seed 0 + the layers, the gain-weighted DAgger round of weight_average/run.sh
#                   (131,072 asked-for steps, 40 updates trained: --last-chunk whole, as that run trained) without the
#                   average, then its one PPO update at 1e-5; training seed 991. Control: weight_average/live_s0 (the
#                   same round's live student + the same PPO update, seed 991), evaluated on the same set.
#   wide_ppo_sS:    attention_exit seed S + the layers, the 20-40 PPO stage of arena_features/run.sh, training seed
#                   99(5+S). Control: arena_features' plain_sS (same command and seed, no layers).
# Episodes: seed 6811 (120 per cell, 20 / 40 targets, both dynamics), as the controls were evaluated.
# DAgger CAPACITY LEAD (written before; one seed, so +1): wide_dagger_s0 - live_s0 >= +1 at 20 AND 40 cv and >= -0.5 at
# 20 AND 40 sf. scripts/label_noise.py's beta for wide_dagger_s0 beside live_s0's (weight_average/label_noise/), no rule.
# PPO CAPACITY LEAD: the 2-seed mean of wide_ppo - plain >= +0.5 at 20 AND 40 cv and >= -0.5 at 20 AND 40 sf.
# Neither arm ships from this run: a lead gets a second seed / the ship rule's lone targets and 5 / 10 cells after.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/capacity
mkdir -p $RUN
W="--net mlp_layers=2 --net mlp_width=256"
evalarm() {  # ARM CORE
  for D in constant_velocity social_forces; do
    taskset -c $2 python -m jaxclass.evaluate --policy $RUN/$1 --targets 20,40 --episodes 120 --seed 6811 \
      --dynamics $D --out $RUN/eval-$1-$D > $RUN/eval-$1-$D.log 2>&1
  done
}
case "$1" in
  dagger)  # CORE
    taskset -c $2 python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
      --net init_seed=0 $W --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --label-weight search_gain \
      --distill-steps 131072 --distill-learning-rate 1e-4 --last-chunk whole --phases 4096:20:40 \
      --learning-rate 1e-5 --closing-episodes 0 --seed 991 --cpu-cores $2 --out $RUN/wide_dagger_s0 \
      >> $RUN/wide_dagger_s0.log 2>&1
    evalarm wide_dagger_s0 $2
    taskset -c $2 python scripts/label_noise.py --policy attention_exit --student $RUN/wide_dagger_s0 --targets 20,40 \
      --episodes 64 --snapshots 6 --every 40 --repeats 8 --seed 0 --out $RUN/label_noise > $RUN/label_noise.log 2>&1 ;;
  ppo)  # CORE: both seeds on one core, then their evaluations
    for S in 0 1; do
      taskset -c $2 python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
        --net init_seed=$S $W --teacher '' --distill-steps 0 --phases 1015808:20:40 --learning-rate 1e-4 \
        --closing-episodes 0 --seed 99$((5 + S)) --cpu-cores $2 --out $RUN/wide_ppo_s$S >> $RUN/wide_ppo_s$S.log 2>&1
    done
    for S in 0 1; do evalarm wide_ppo_s$S $2; done ;;
esac
