#!/usr/bin/env bash
# Issue 28, written 2026-12-22 02:16 UTC before it runs: a measurement, no decision rides on it. The cheap search
# (samples 8, horizon 12, perturb_space raw: the DAgger teacher's setting) around the NEW attention_exit (after the
# three PPO stages), on the episodes the ceiling was measured on around the previous weights
# (docs/results/search_ceiling_seed6505/cheap_s8_h12: policy 73.9 / 47.0, search 79.9 / 54.5 at 20 / 40 cv), so the
# two can be read side by side: does a better student still have a teacher ~6 points above it?
# One count per core.
cd /work/main && source /work/venv/bin/activate
OUT=/work/runs/ceil_new
mkdir -p $OUT
for T in 20 40; do
  C=$([ $T = 20 ] && echo 0 || echo 1)
  taskset -c $C python -m jaxclass.evaluate --policy attention_exit,search --targets $T --episodes 40 --seed 6505 \
    --dynamics constant_velocity --search-prior attention_exit --search samples=8 --search horizon=12 \
    --search perturb_space=raw --out $OUT/t$T > $OUT/t$T.log 2>&1 &
done
wait
