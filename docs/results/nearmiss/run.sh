#!/bin/bash
# Issue 28, written 2026-12-24 22:16 UTC, before sets 6856 / 6857 exist anywhere.
# Why: two committed lines each cleared the ship rule's +1 at one count only, on one 120-episode set: round6/r6_sS
# (+0.48 / +1.33 at 20 / 40 cv on set 6852) and quarterrate/qr_sS (+1.50 / +0.28 on set 6854). One set's 20-target
# cell moves ~0.8 by itself (the shipped weights over seven fresh sets: sd 0.79), so a single set cannot tell these
# apart from noise. Judge both again, on twice the episodes of a set that chose neither.
# NOTHING TRAINS HERE: round6/r6_s0, r6_s1 and quarterrate/qr_s0, qr_s1 as committed.
# RULE (docs/results/ship_rule.py, unchanged): each line's 2-seed mean against attention_exit (the weights shipped
# now) on fresh set 6856 with 240 episodes per cell (5/10/20/40, both dynamics; lone targets seed 6857, 800 per
# dynamics): (a) >= +1 at 20 AND 40 cv, (b) not more than 0.5 below at 20 / 40 sf, (c) not more than 1.5 below
# attention at 5 / 10, (d) each seed <= 4 of 800 lone missed. If both lines pass, the one with the larger mean of its
# two (a) gains ships. check_rules.py applies it.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/nearmiss
H=docs/results
mkdir -p $RUN
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6857 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 240 --seed 6856 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
case "$1" in
  # attention_exit holds two seeds (two evaluations), so part0 has three seed-evaluations and part1 four
  part0) evalpart 0 attention_exit,$H/round6/r6_s0 part0 ;;
  part1) evalpart 1 attention,$H/round6/r6_s1,$H/quarterrate/qr_s0,$H/quarterrate/qr_s1 part1 ;;
  merge)
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
# Added 22:32 UTC: part0 and part1 ran 22:16-22:26 (both cores, then round7's training started on each). RESULT
# (rules_output.txt): r6 2-seed mean 81.52 / 54.54 cv vs attention_exit 80.50 / 53.53: (a) +1.02 / +1.01 passes, (b)
# sf +0.76 / +1.16, (c), (d) hold (lone 1-3 of 800); qr 81.26 / 53.97: (a) +0.76 / +0.44 fails. SHIP: attention_exit
# is now round6/r6_s0 / r6_s1 (scripts/export_pretrained.py; the previous weights in previous_attention_exit/).
