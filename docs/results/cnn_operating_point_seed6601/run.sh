#!/bin/bash
# Issue 24, written 2026-12-21 20:46, before it runs: a powered test of a higher information power as attention_cnn's
# operating point. Why: on the tuning set (seed 9800, 40 episodes, docs/perception.md "The mean pool's operating point")
# power 12 labelled 84.2% of 40 constant-velocity targets right against power 6's 81.4 (16 and 24: no more), and was
# ruled out only by one 40-episode cell at 3.0% wrong (20 social-force targets); power 6's wrong labels pooled over 400
# episodes per cell are at most 2.2%, so the margin for a higher power was never measured with enough episodes. The
# shipped policy at power 6 is 0.2 points under the 40-target bar (79.8 +- 0.4 pooled). Power 9 runs beside as the
# fallback named here in advance.
# Set: seed 6601 (never used), 120 episodes per cell, 5/10/20/40 targets, both dynamics, content-keyed, attention_cnn
# (mean of its 2 seeds) at fusion_info_power 6 (the shipped default), 9 and 12.
# Rule: the default becomes 12 iff, on this set, power 12 has wrong % at 75 s under 3 at every count under both
# dynamics, right % at 40 >= power 6's under both dynamics, and right % at 5-20 not below power 6's by more than 1 point
# under either dynamics. If 12 fails, the same rule is applied to 9. If both fail, the default stays 6. Whatever the
# rule says, the figures are reported; a change is confirmed on no further set this session (the rule is the
# confirmation: the tuning was seed 9800).
cd /work/main && source /work/venv/bin/activate
mkdir -p /work/runs/op
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( for P in 12 6 9; do
      taskset -c $C python -m jaxclass.evaluate --policy attention_cnn --env fusion_info_power=$P --targets 5,10,20,40 \
        --episodes 120 --seed 6601 --dynamics $D --out /work/runs/op/p$P-$D > /work/runs/op/p$P-$D.log 2>&1
    done ) &
done
wait
