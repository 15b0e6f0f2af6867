#!/bin/bash
# Issue 24, written 2026-12-21 22:32, before it runs: the shipped attention_cnn (stage 8, power 9) on a set that chose
# nothing. Seeds 6602 and 6603 decided stage 8's release, so the figures pooled on them are slightly flattering; this
# set measures the release against the bars with no decision riding on it: under 3% wrong at every count 5-40
# under both dynamics, and at least 80% of 40 constant-velocity targets right at 75 s.
# Set: seed 6604 (never used), 120 episodes per cell, 5/10/20/40 targets, both dynamics, content-keyed, mean of the 2
# seeds. Run at low priority beside the clean-clone CI.
# NOT RUN YET (22:53): started beside the CI, stopped after its first cell to let the CI finish within the session;
# no result was looked at. The next session runs it as written (about 15 min on the 2 cores).
# Ran as written 2026-12-22 00:24-00:33 UTC (AMD EPYC, 2 cores, alone); results beside this file.
cd /work/main && source /work/venv/bin/activate
mkdir -p /work/runs/rel
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  nice -n 10 taskset -c $C python -m jaxclass.evaluate --policy attention_cnn --targets 5,10,20,40 \
    --episodes 120 --seed 6604 --dynamics $D --out /work/runs/rel/eval-$D > /work/runs/rel/eval-$D.log 2>&1 &
done
wait
