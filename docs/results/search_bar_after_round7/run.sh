#!/bin/bash
# Issue 28, written 2026-12-24 22:32 UTC, before set 6858 exists anywhere. Why: attention_exit shipped new weights
# (docs/results/nearmiss/: round6's r6_sS), and round7 may replace them; the issue's search bar (search >= +5 over the
# shipped policy at 20 and 40 cv) was last measured around the weights before (search_bar_exit/: +8.2 / +11.2).
# Run AFTER round7's verdict is committed, against whatever attention_exit ships then; exactly search_bar_exit's
# commands (the search with perturb_space=raw, perturb_shape=hold, 16 x 24, around the shipped attention_exit, beside
# attention_exit itself) on seed 6858, 30 episodes per cell, constant velocity, 20 targets on core 0, 40 on core 1.
# RULE: search_attention_exit - attention_exit >= +5 at 20 AND 40 -> "the search bar holds against the shipped weights".
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/search_bar_after_round7
mkdir -p $RUN
for C in 0 1; do
  N=$([ $C = 0 ] && echo 20 || echo 40)
  taskset -c $C python -m jaxclass.evaluate --policy attention_exit,search --search-prior attention_exit \
    --search perturb_space=raw --search perturb_shape=hold --targets $N --episodes 30 --seed 6858 \
    --dynamics constant_velocity --out $RUN/t$N > $RUN/t$N.log 2>&1 &
done
wait
# Added 00:09 UTC (2026-12-25): ran 23:55-00:09 beside a clean-clone CI check, against attention_exit = round6's r6_sS
# (round7 did not ship). RESULT: 20 targets search 88.33 +- 1.1 vs attention_exit 81.58 +- 1.0 (+6.75); 40 targets
# 65.33 +- 0.7 vs 52.25 +- 0.7 (+13.08) -> the search bar holds against the shipped weights.
