#!/bin/bash
# Issue 28, written 2026-12-22 01:37 UTC, before the runs start. Stage 2 (docs/results/exit_ppo2040_stage2_seed6705/)
# met (a)-(c) but failed (d): seed 0 missed 6 of 800 lone constant-velocity targets (attention_exit 9 of 1,600).
# Stage 3: a short last stage that also meets lone targets: 196,608 PPO steps (48 updates) on 1-40 targets from each
# stage-2 seed (committed weights), lr 1e-4 -> 0 linear, new training seeds 97S:
#   python -m jaxclass.train --preset distill --network attention \
#     --net init_from=docs/results/exit_ppo2040_stage2_seed6705/trained_sS --net init_seed=0 --teacher '' \
#     --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --seed 97S --cpu-cores S --closing-episodes 0 --out RUN/sS
# Set nobody has looked at: seed 6707, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed
# 6708, 800 episodes per seed and dynamics.
# Rule (stage 2's, unchanged): stage 3 replaces attention_exit's weights iff (a) two-seed mean >= attention_exit + 1 at
# 40 and not below it at 20 cv, (b) not more than 0.5 below it at 20 / 40 sf, (c) not more than 1.5 below attention at
# 5 and 10 under both dynamics, (d) each seed >= 99.5% of lone targets under both dynamics (at most 4 of 800 missed).
# Otherwise attention_exit stays. This is the last try of this line this session.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_ppo2040_s3
mkdir -p $RUN
if [ "$1" = train ]; then
  for S in 0 1; do
    ( taskset -c $S python -m jaxclass.train --preset distill --network attention \
        --net init_from=docs/results/exit_ppo2040_stage2_seed6705/trained_s$S --net init_seed=0 --teacher '' \
        --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --seed 97$S --cpu-cores $S --closing-episodes 0 \
        --out $RUN/s$S > $RUN/train_s$S.log 2>&1 ) &
  done
  wait; exit
fi
OUT=$RUN/eval
P=attention,attention_exit,$RUN/s0,$RUN/s1
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy attention_exit,$RUN/s0,$RUN/s1 --targets 1 --episodes 800 \
      --seed 6708 --dynamics $D --out $OUT-one-$D > $OUT-one-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 120 --seed 6707 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1 ) &
done
wait
