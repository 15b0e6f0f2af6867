#!/bin/bash
# Issue 28, written 2026-12-23 03:20 UTC, before either arm starts.
# Question: is the label's noise what stops the DAgger student (docs/search.md: a cheap search label is ~95% noise,
# the student moves 6-12x the signal, mostly off it)? `Search.repeats` K makes each plan K times with independent keys
# and flies (labels with) their mean: the label's noise falls K times, its signal stays.
# Paired arms, one seed, identical but for repeats: from attention_exit seed 0, the gain-weighted round of
# docs/results/weight_average/ (search 8 x 12 around the student, raw labels, --label-weight search_gain, lr 1e-4) at
# half its batch (32 envs x 64 steps = 2,048 labels per update) for 40 updates (81,920 steps; --last-chunk exact, the
# default now, so 40 are trained), then one PPO update (2,048 steps, lr 1e-5), training seed 994:
#   k1: repeats=1 (today's labels);  k4: repeats=4 (4x the search per label: ~4x the wall time)
# Evaluation: set 6811 (120 episodes per cell), 20 and 40 targets, both dynamics: the episodes of
# docs/results/weight_average/ and exit_gain_round3_140/ (attention_exit's rows there are on the same episodes).
# LEAD rule (one seed): k4 - k1 >= +0.5 at 20 AND 40 cv, and >= -0.5 at 20 and 40 sf. A lead is worth a second seed
# and a full-batch run; no policy ships from this. check_rules.py applies it.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/repeats
mkdir -p $RUN
arm() {  # K CORE
  taskset -c $2 python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
    --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
    --teacher-setting horizon=12 --teacher-setting perturb_space=raw --teacher-setting repeats=$1 \
    --label-weight search_gain --distill-steps 81920 --distill-learning-rate 1e-4 --num-envs 32 \
    --phases 2048:20:40 --learning-rate 1e-5 --closing-episodes 0 --seed 994 --cpu-cores $2 --out $RUN/k$1 \
    >> $RUN/k$1.log 2>&1
}
evaldyn() {  # CORE DYNAMICS
  taskset -c $1 python -m jaxclass.evaluate --policy $RUN/k1,$RUN/k4 --targets 20,40 --episodes 120 --seed 6811 \
    --dynamics $2 --out $RUN/$2 > $RUN/$2.log 2>&1
}
evalarm() {  # K CORE: one arm on both dynamics (the same episodes as evaldyn's: keyed by seed, dynamics, count)
  for D in constant_velocity social_forces; do
    taskset -c $2 python -m jaxclass.evaluate --policy $RUN/k$1 --targets 20,40 --episodes 120 --seed 6811 \
      --dynamics $D --out $RUN/k$1-$D > $RUN/k$1-$D.log 2>&1
  done
}
case "$1" in
  k4) arm 4 $2 ;;
  k1) arm 1 $2 ;;
  eval) evaldyn 0 constant_velocity & evaldyn 1 social_forces & wait ;;
  # added 03:35, before either arm ended: each arm evaluated as soon as it ends, then merged into DIR/{cv,sf}
  k1eval) arm 1 $2; evalarm 1 $2 ;;
  k4eval) arm 4 $2; evalarm 4 $2 ;;
  # as run (04:30, before k4 ended): k1eval on core 0; k4 on core 1, its two dynamics then split over both cores
  # (evaluate --policy RUN/k4 --targets 20,40 --episodes 120 --seed 6811 --dynamics D, one per core), then merge
  merge) for D in constant_velocity social_forces; do
           python -m jaxclass.evaluate --merge $RUN/k1-$D,$RUN/k4-$D --out $RUN/$D; done ;;
esac
