#!/bin/bash
# Issue 24, written 2026-12-21 22:10, before it runs: a second set for stage 8 (40 targets only;
# docs/results/cnn_stage8_40only_seed6602/run.sh). On seed 6602 stage 8 was ahead of the shipped stage 5 at 40 targets
# (+1.6 / +1.3, cv / sf) and within 1 point at 5-20, and failed stage 7's rule only by 3.00% wrong at 5 social-force
# targets, a cell where the shipped policy left 3.25% (3.08% at power 6) and `attention` 3.33%. This second chance is
# given openly, with a stricter rule: stage 8 ships as attention_cnn iff (a) on this set it meets stage 7's rule (right %
# at 75 s, mean of its 2 seeds, >= stage 5's at 40 under both dynamics, not below stage 5's by more than 1 point at 5, 10
# and 20 under either dynamics, wrong % at 75 s under 3 at every count under both dynamics) and (b) pooled over seeds
# 6602 and 6603 (240 episodes per cell) its wrong % is under 3 at every count under both dynamics and its right % at 40
# >= stage 5's under both dynamics. Otherwise stage 5 stays.
# Set: seed 6603 (never used), 120 episodes per cell, 5/10/20/40 targets, both dynamics, content-keyed, both policies at
# power 9 (the default), stage 8's weights from docs/results/cnn_stage8_40only_seed6602/trained/.
cd /work/main && source /work/venv/bin/activate
T=docs/results/cnn_stage8_40only_seed6602/trained
P=attention_cnn,$T/s8_s0,$T/s8_s1
mkdir -p /work/runs/s8b
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  taskset -c $C python -m jaxclass.evaluate --policy $P --env fusion_info_power=9 --targets 5,10,20,40 \
    --episodes 120 --seed 6603 --dynamics $D --out /work/runs/s8b/eval-$D > /work/runs/s8b/eval-$D.log 2>&1 &
done
wait
