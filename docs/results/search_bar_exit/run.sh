#!/bin/bash
# Issue 28, written 2026-12-24 08:09 UTC, before set 6844 exists anywhere. Why: attention_exit now ships new weights
# (docs/results/no_stage/); the search bar (search >= +5 over the shipped policy at 20 and 40 cv) was last
# measured around the previous ones (search_hold_default: 87.8 / 63.5, the policy not flown on that set).
# Here, paired on one set: the search as in search_hold_default (perturb_space=raw, perturb_shape=hold, 16 x 24 raw)
# around the shipped attention_exit, beside attention_exit itself; seed 6844, 30 episodes per cell (time: this runs
# beside a clean-clone CI check), constant velocity, 20 targets on core 0, 40 on core 1.
# RULE: search_attention_exit - attention_exit >= +5 at 20 AND 40 -> "the search bar holds against the shipped weights".
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/search_bar_exit
mkdir -p $RUN
for C in 0 1; do
  N=$([ $C = 0 ] && echo 20 || echo 40)
  taskset -c $C python -m jaxclass.evaluate --policy attention_exit,search --search-prior attention_exit \
    --search perturb_space=raw --search perturb_shape=hold --targets $N --episodes 30 --seed 6844 \
    --dynamics constant_velocity --out $RUN/t$N > $RUN/t$N.log 2>&1 &
done
wait
# Added 08:18 UTC: ran 08:09-08:17 beside the CI check. RESULT: 20 targets search 86.67 +- 1.0 vs
# attention_exit 78.5 +- 1.3 (+8.17); 40 targets 65.08 +- 0.57 vs 53.88 +- 0.85 (+11.21) -> the search bar holds
# against the shipped weights.
