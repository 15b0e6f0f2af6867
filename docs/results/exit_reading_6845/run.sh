#!/bin/bash
# Issue 28, written 2026-12-24 08:26 UTC, before set 6845 exists anywhere. A measurement, no rule: one more fresh reading of the
# shipped attention_exit (docs/results/no_stage/) at 20 / 40 cv, 120 episodes per cell, seed 6845, so the bar's
# 20-target cell (80.65 on set 6840, 79.96 on 6842, 78.5 +- 1.3 on 30 eps of 6844) is read on one more set; every
# set's reading is reported, this one whatever it says. 20 targets on core 0, 40 on core 1.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_reading_6845
mkdir -p $RUN
for C in 0 1; do
  N=$([ $C = 0 ] && echo 20 || echo 40)
  taskset -c $C python -m jaxclass.evaluate --policy attention_exit --targets $N --episodes 120 --seed 6845 \
    --dynamics constant_velocity --out $RUN/t$N > $RUN/t$N.log 2>&1 &
done
wait
# Added 08:26 UTC: RESULT 20 targets 78.23 +- 0.58, 40 targets 53.52 +- 0.38. Over the three fresh
# 120-episode sets (6840, 6842, 6845) the shipped weights read 79.61 / 53.42: the 20-target cell is short of 80.
