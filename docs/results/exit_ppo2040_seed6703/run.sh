#!/bin/bash
# Issue 28, written 2026-12-22 01:02 UTC, after the seed-6701 set and before this one runs.
# On seed 6701 the 20-40 PPO stage (docs/results/exit_ppo2040_seed6701/run.sh) met terms (a)-(c) of its rule
# (+1.6 / +1.1 at 20 / 40 cv, +0.7 / +2.3 sf, within 0.4 of attention at 5 / 10) and FAILED (d): seed 0 classified
# 99.25% of 400 one-target social-force episodes (3 missed; attention_exit 2 of its 2 x 400). So it is not shipped on
# that set. A second chance, given openly and with a stricter rule (as issue 24's stage 8 got):
# Sets nobody has looked at: seed 6703, 80 episodes per cell, 5/10/20/40 targets, both dynamics; one target: seed 6704,
# 800 episodes per seed and dynamics. Same policies, same content-keyed episodes in every column.
# Rule: the stage replaces attention_exit's weights iff
#   (a)-(c) of the 6701 rule hold on seed 6703 AND on 6701 + 6703 pooled (160 episodes per cell):
#       (a) >= attention_exit + 1 at 40 and not below it at 20 cv, (b) not more than 0.5 below it at 20 / 40 sf,
#       (c) within 1.5 of attention at 5 and 10 under both dynamics;
#   (d) each seed classifies >= 99.5% of lone targets under both dynamics on seed 6704 (800 episodes: at most 4 missed)
#       AND pooled with seed 6702 (1,200 episodes: at most 6 missed).
# Otherwise it is written down as a lead and attention_exit stays.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_ppo2040
OUT=$RUN/eval6703
P=attention,attention_exit,$RUN/s0,$RUN/s1
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 80 --seed 6703 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy attention_exit,$RUN/s0,$RUN/s1 --targets 1 --episodes 800 \
      --seed 6704 --dynamics $D --out $OUT-one-$D > $OUT-one-$D.log 2>&1 ) &
done
wait
