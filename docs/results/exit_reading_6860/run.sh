#!/bin/bash
# Issue 28, written 2026-12-25 00:09 UTC, before sets 6860 / 6861 exist anywhere. A measurement, no rule: the shipped
# attention_exit (round6's r6_sS, shipped on set 6856) on a fresh set that did not choose it, 240 episodes per cell
# (5/10/20/40, both dynamics; lone targets 6861, 800 per seed): its reading against the bar (80 / 50 at 20 / 40
# cv) beside round6's own set 6852 (80.67 / 54.81, 120 episodes). One seed per core (the two seeds' policy files).
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_reading_6860
mkdir -p $RUN
evalpart() {  # CORE POLICY PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6861 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 240 --seed 6860 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
evalpart 0 docs/results/round6/r6_s0 part0 &
evalpart 1 docs/results/round6/r6_s1 part1 &
wait
for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
  python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
done
# Added 00:10 UTC, while it runs, nothing of it looked at: how the issue reads it. The bar (80 / 50 at 20 / 40
# cv) is called met by the shipped weights if the episode-weighted mean of the two sets that did not choose them
# (6852: 120 episodes, 80.67 / 54.81; 6860: 240) is at least 80 / 50.
# Added 00:17 UTC: ran 00:09-00:16 beside a clean-clone CI check. RESULT (eval-*/results.md): r6_s0 / r6_s1 cv 80.35
# / 55.12 and 79.75 / 53.85 at 20 / 40, 2-seed mean 80.05 / 54.49 (sf 88.79 / 62.74); lone 0 / 0 of 800 cv, 2 / 2
# sf. With set 6852 (80.67 / 54.81, 120 episodes), the episode-weighted mean of the two sets that did not choose them:
# 80.26 / 54.60 -> the bar (80 / 50) is called met, at 20 targets by about 0.3 (the mean's s.e.
# at 20 about 0.45, from the sd of 120-episode sets, 0.79).
