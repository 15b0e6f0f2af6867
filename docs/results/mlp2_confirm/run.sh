#!/bin/bash
# Issue 28, written 2026-12-23 21:55 UTC (committed 21:56), after distill_levers' verdict (rules_output.txt there: neither arm a lead)
# and before this set exists anywhere. mlp2_s0_140 (two residual layers inside round 4 seed 0, then the stage) was
# +1.17 at 20 cv over its paired control r4_140_s0 but -0.54 at 40 and -1.9 / -1.4 sf on set 6820: not a lead. Is
# the 20-target gain real? A fresh set only at the bar's counts, twice the episodes: seed 6822, 240 per cell, 20 / 40
# targets, both dynamics; attention_exit beside. Diagnostic rule for the NEXT session (not a ship rule): mlp2 gets
# its second seed (round 4 seed 1's recipe + the layers, against r4_140_s1) iff here mlp2_s0_140 - r4_140_s0 >= +1.0
# at 20 cv AND >= 0 at 40 cv AND >= -0.5 at 20 and 40 sf. Otherwise the layers inside a round are dropped.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/mlp2_confirm
mkdir -p $RUN
part() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 20,40 --episodes 240 --seed 6822 --dynamics $D \
      --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
case "$1" in
  part0) part 0 docs/results/distill_levers/mlp2_s0_140 part0 ;;
  part1) part 1 docs/results/round4/r4_140_s0,attention_exit part1 ;;
  merge) for D in constant_velocity social_forces; do
           python -m jaxclass.evaluate --merge $RUN/part0-$D,$RUN/part1-$D --out $RUN/eval-$D; done ;;
esac
