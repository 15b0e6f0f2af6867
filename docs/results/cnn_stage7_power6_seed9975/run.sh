#!/bin/bash
# Issue 24, written before stage 7's training ended (21:35, training started 21:31).
# Stage 7: the shipped attention_cnn (stage 5) + 1,015,808 CNN-in-the-loop PPO steps on 20-40 targets, constant velocity,
# trained at the operating point it is run at (fusion_info_power 6 instead of 4), seeds 630 / 631:
#   python -m jaxclass.train --config runs/ft/cnn_mean5_sS/config.json --net init_from=runs/ft/cnn_mean5_sS \
#     --seed 63S --phases 1015808:20:40 --env fusion_info_power=6 --closing-episodes 0 --cpu-cores S
# Set: seed 9975 (never used), 120 episodes per cell, 5/10/20/40 targets, both dynamics, content-keyed; every policy at
# fusion_info_power 6 (the shipped policy's default operating point and stage 7's training environment).
# Rule: stage 7 ships as attention_cnn iff, on this set, its right % at 75 s (mean of its 2 seeds) is >= stage 5's at 40
# targets under both dynamics and not below stage 5's by more than 1 point at 5, 10 and 20 under either dynamics, and its
# wrong % at 75 s is under 3 at every count under both dynamics. Otherwise stage 5 stays.
cd /work/main && source /work/venv/bin/activate
P=attention_cnn,/work/runs/p6/cnn_p6_s0,/work/runs/p6/cnn_p6_s1
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  taskset -c $C python -m jaxclass.evaluate --policy $P --env fusion_info_power=6 --targets 5,10,20,40 --episodes 120 \
    --seed 9975 --dynamics $D --out /work/runs/p6/eval-$D > /work/runs/p6/eval-$D.log 2>&1 &
done
wait
