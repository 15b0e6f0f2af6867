#!/bin/bash
# Issue 24: how many targets end wrong at few targets, measured with more episodes (a measurement, not a ship
# decision: the default stays power 4 this session whatever it shows). Seed 9950 (never used), 200 episodes,
# 5 constant-velocity targets, attention_cnn at fusion_info_power 4 and 6, one core each.
# (A first try at 5 and 10 targets, niced beside training, was stopped at 16:27: too slow to finish.)
cd /work/main && source /work/venv/bin/activate
for P in 4 6; do
  taskset -c $([ $P = 4 ] && echo 0 || echo 1) python -m jaxclass.evaluate --policy attention_cnn --env fusion_info_power=$P \
    --targets 5 --episodes 200 --seed 9950 --dynamics constant_velocity --out /work/runs/op/floor-p$P > /work/runs/op/floor-p$P.log 2>&1 &
done
wait
