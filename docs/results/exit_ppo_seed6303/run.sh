#!/bin/bash
# Issue 28 item 2, "DAgger ... then PPO": written before the runs started (2026-12-18 17:39 UTC).
# attention_exit (ft40 + raw-label search DAgger, 2 seeds) + the ft40 recipe's PPO on 1-40 targets (lr 1e-4 -> 0
# linear), one run per seed, side by side, one core each:
#   python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit --net init_seed=S \
#     --teacher '' --distill-steps 0 --phases N:1:40 --learning-rate 1e-4 --seed 92S --cpu-cores S --out RUN/sS
# (N = 2,000,000 unless the first minutes' speed says it would not end within ~70 min; then the N used is in the
#  runs' config.json and in docs/search.md.)
# Held-out set nobody has looked at: seed 6303, 40 episodes per cell, 5/10/20/40 targets, both dynamics,
# content-keyed, first-order drone, synthetic model, % classified at 75 s, mean of 2 seeds; one target: seed 6304,
# 400 episodes.
# Rule: the PPO stage replaces attention_exit's weights iff (a) >= attention_exit + 2 points at 20 and at 40
# constant-velocity targets, (b) not below attention_exit at 20 and 40 social-force targets, (c) within 1.5 points
# of attention at 5 and 10 under both, (d) each seed >= 99.5% of 400 one-target episodes under both dynamics.
# A lead (written down, not shipped) iff (a) holds at 40 alone.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_ppo
if [ "$1" = train ]; then
  N=${N:-2000000}
  for S in 0 1; do
    ( taskset -c $S python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
        --net init_seed=$S --teacher '' --distill-steps 0 --phases $N:1:40 --learning-rate 1e-4 --seed 92$S \
        --cpu-cores $S --out $RUN/s$S > $RUN/train_s$S.log 2>&1 ) &
  done
  wait; exit
fi
OUT=$RUN/eval
P=attention,attention_exit,$RUN/s0,$RUN/s1
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 40 --seed 6303 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy attention_exit,$RUN/s0,$RUN/s1 --targets 1 --episodes 400 \
      --seed 6304 --dynamics $D --out $OUT-one-$D > $OUT-one-$D.log 2>&1 ) &
done
wait
