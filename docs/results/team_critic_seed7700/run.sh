#!/bin/bash
# Issue 25 item 3, written before the runs ended: on a set nobody has looked at (seed 7700, 32 episodes, 2 drones,
# 20/40 targets, both dynamics, content-keyed): the critic "mean" (mean_s0+mean_s1) vs "pooled" (pooled_s0+pooled_s1),
# both = stage 2 + 163,840 team steps, beside stage 2 (the shipped attention_team) and two independent attention drones.
# Critic rule: "pooled" is the better critic iff its mean-of-seeds % classified at 75 s is above "mean"'s at 40
# targets under both dynamics (and not below by more than 1 point at 20); otherwise the mean stays.
# Ship rule (stage 2's): the better of the two ships as attention_team stage 3 iff it is >= stage 2 at 40 targets
# under both dynamics and > the two independent attention drones at 20 and 40 under both.
cd /work/main && source /work/venv/bin/activate
P=/work/runs/critic/mean_s0,/work/runs/critic/mean_s1,/work/runs/critic/pooled_s0,/work/runs/critic/pooled_s1,attention_team,attention
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  taskset -c $C python -m jaxclass.evaluate --policy $P --drones 2 --targets 20,40 --episodes 32 --seed 7700 \
    --dynamics $D --out /work/runs/critic/eval-$D > /work/runs/critic/eval-$D.log 2>&1 &
done
wait
