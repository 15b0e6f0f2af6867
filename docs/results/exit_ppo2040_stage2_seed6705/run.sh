#!/bin/bash
# Issue 28, written 2026-12-22 01:10 UTC, before the runs start. Stage 1 (attention_exit + 1M PPO steps on 20-40
# targets, docs/results/exit_ppo2040_seed6701/) gained a little on both sets but failed both rules: seed 6701 on one
# seed's lone social-force targets (99.25%), seed 6703 on the 40-target gain (+0.66; pooled +0.88, rule +1). Its
# training curve was still rising (classified fraction 0.730 -> 0.769 and 0.735 -> 0.757, first vs last updates).
# Stage 2: one more 1,015,808-step PPO stage on 20-40 targets from each stage-1 seed (committed weights), same recipe
# (lr 1e-4 -> 0 linear), new training seeds 96S:
#   python -m jaxclass.train --preset distill --network attention \
#     --net init_from=docs/results/exit_ppo2040_seed6701/trained_sS --net init_seed=0 --teacher '' --distill-steps 0 \
#     --phases 1015808:20:40 --learning-rate 1e-4 --seed 96S --cpu-cores S --closing-episodes 0 --out RUN/sS
# Set nobody has looked at: seed 6705, 160 episodes per cell, 5/10/20/40 targets, both dynamics, content-keyed;
# one target: seed 6706, 800 episodes per seed and dynamics.
# Rule: stage 2 replaces attention_exit's weights iff, on these sets, (a) its two-seed mean is >= attention_exit + 1 at
# 40 and not below it at 20 constant-velocity targets, (b) not more than 0.5 below it at 20 / 40 social-force targets,
# (c) not more than 1.5 below attention at 5 and 10 under both dynamics (the earlier rules' "within 1.5 of attention",
# meant as a guard against a regression: being above attention does not fail it), (d) each seed classifies >= 99.5%
# of lone targets under both dynamics (at most 4 of 800 missed). Otherwise attention_exit stays.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_ppo2040_s2
mkdir -p $RUN
if [ "$1" = train ]; then
  for S in 0 1; do
    ( taskset -c $S python -m jaxclass.train --preset distill --network attention \
        --net init_from=docs/results/exit_ppo2040_seed6701/trained_s$S --net init_seed=0 --teacher '' --distill-steps 0 \
        --phases 1015808:20:40 --learning-rate 1e-4 --seed 96$S --cpu-cores $S --closing-episodes 0 \
        --out $RUN/s$S > $RUN/train_s$S.log 2>&1 ) &
  done
  wait; exit
fi
OUT=$RUN/eval
P=attention,attention_exit,$RUN/s0,$RUN/s1
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 160 --seed 6705 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy attention_exit,$RUN/s0,$RUN/s1 --targets 1 --episodes 800 \
      --seed 6706 --dynamics $D --out $OUT-one-$D > $OUT-one-$D.log 2>&1 ) &
done
wait
