#!/bin/bash
# Issue 24, written before it runs (17:39): a powered confirmation of power 6 as attention_cnn's default operating point.
# Set: seed 9960 (never used), 120 episodes per cell, 5/10/20/40 targets, both dynamics, content-keyed.
# Rule: the default becomes fusion_info_power 6 (a later change: the card's operating point) iff, on this set, power 6
# (mean of the 2 seeds) has wrong % at 75 s under 3 at every count under both dynamics, right % at 40 >= power 4's
# under both dynamics, and right % at 5-20 not below power 4's by more than 1 point. Otherwise the default stays 4.
cd /work/main && source /work/venv/bin/activate
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( for P in 6 4; do
      taskset -c $C python -m jaxclass.evaluate --policy attention_cnn --env fusion_info_power=$P --targets 5,10,20,40 \
        --episodes 120 --seed 9960 --dynamics $D --out /work/runs/op/confirm2-p$P-$D > /work/runs/op/confirm2-p$P-$D.log 2>&1
    done ) &
done
wait
