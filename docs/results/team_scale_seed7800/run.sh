#!/bin/bash
# Issue 25 item 6: the shipped attention_team (stage 2) beyond 20/40 targets and 2 drones, beside independent
# attention drones (and one drone at 80): seed 7800 (never used), 16 episodes, content-keyed, one core per dynamics.
cd /work/main && source /work/venv/bin/activate
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy attention_team,attention --drones 2 --targets 10,80 --episodes 16 \
      --seed 7800 --dynamics $D --out /work/runs/scale/k2-$D > /work/runs/scale/k2-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy attention_team,attention --drones 4 --targets 40,80 --episodes 16 \
      --seed 7800 --dynamics $D --out /work/runs/scale/k4-$D > /work/runs/scale/k4-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy attention --targets 80 --episodes 16 \
      --seed 7800 --dynamics $D --out /work/runs/scale/k1-$D > /work/runs/scale/k1-$D.log 2>&1 ) &
done
wait
