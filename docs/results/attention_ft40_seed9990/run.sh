#!/bin/bash
# Issue 28 (the 80 / 50 bar), written before the runs ended. The shipped attention policy was trained on 1-12 targets
# only; ft40 = each of its seeds + PPO on 1-40 targets (the recipe's learner, lr 1e-4 -> 0 linear), 2 seeds:
#   python -m jaxclass.train --preset distill --network attention --net init_from=attention --net init_seed=S \
#     --teacher '' --distill-steps 0 --phases N:1:40 --learning-rate 1e-4 --seed 81S --cpu-cores S
# (N = 2,000,000 chosen from the first minute's speed, ~950 env steps/s per core: 2,002,944 steps, 38 min per seed)
# Held-out set nobody has looked at: seed 9990, 40 episodes per cell, 5/10/20/40 targets, both dynamics,
# content-keyed, first-order drone, synthetic model, % classified at 75 s, mean of 2 seeds.
# Ship rule: ft40 replaces `attention` iff (a) >= attention + 2 points at 20 and at 40 constant-velocity targets,
# (b) not below attention at 20 and 40 social-force targets, (c) within 1.5 points of attention at 5 and 10 under both,
# (d) each seed classifies >= 99.5% of 400 one-target episodes at 75 s (seed 9991) under both dynamics.
cd /work/main && source /work/venv/bin/activate
OUT=/work/runs/ft40/eval
P=attention,/work/runs/ft40/s0,/work/runs/ft40/s1
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 40 --seed 9990 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy $P --targets 1 --episodes 400 --seed 9991 \
      --dynamics $D --out $OUT-one-$D > $OUT-one-$D.log 2>&1 ) &
done
wait
