#!/bin/bash
# Issue 28 item 2 (distilling the search), written before the training runs ended. Students: the 1-40 fine-tune of
# the shipped attention policy (ft40, docs/training.md "Fine-tuning on 1-40 targets", run folders runs/ft40/sS), then
# DAgger on 20-40 targets with a cheap search as the teacher (samples 8, horizon 12: about 4x cheaper than the
# defaults; around the shipped attention policy's seed 0), distillation lr 1e-4, 2 seeds:
#   python -m jaxclass.train --preset distill --network attention --net init_from=runs/ft40/sS --net init_seed=0 \
#     --teacher search --teacher-setting samples=8 --teacher-setting horizon=12 --distill-steps N \
#     --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 --seed 90S --closing-episodes 0 --cpu-cores S
# (N chosen from the first updates' speed; the one PPO update at lr 1e-5 after it is the command's required phase)
# Held-out set nobody has looked at: seed 9995, 40 episodes per cell, 5/10/20/40 targets, both dynamics, content-keyed,
# first-order drone, synthetic model, % classified at 75 s, mean of 2 seeds; one target: seed 9996, 400 episodes.
# Ship rule (the ft40 rule): the distilled policy replaces `attention` iff (a) >= attention + 2 points at 20 and at 40
# constant-velocity targets, (b) not below attention at 20 and 40 social-force targets, (c) within 1.5 points of
# attention at 5 and 10 under both, (d) each seed classifies >= 99.5% of 400 one-target episodes at 75 s under both.
# Also read off: distilled vs ft40 (what the search's labels add to its student).
cd /work/main && source /work/venv/bin/activate
OUT=/work/runs/sd/eval
P=attention,/work/runs/ft40/s0,/work/runs/ft40/s1,/work/runs/sd/s0,/work/runs/sd/s1
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 40 --seed 9995 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy $P --targets 1 --episodes 400 --seed 9996 \
      --dynamics $D --out $OUT-one-$D > $OUT-one-$D.log 2>&1 ) &
done
wait
