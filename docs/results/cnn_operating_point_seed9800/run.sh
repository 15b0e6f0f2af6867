#!/bin/bash
# Issue 24: the mean pool's information power as the operating point of the shipped attention_cnn (policy unchanged).
# Tuning set: seed 9800 (never used), 40 episodes, 20/40 targets, both dynamics; powers 4 (shipped), 6, 8, 12.
# Choice rule (written before running): the power with the highest right % at 40 constant-velocity targets
# (mean of the 2 seeds) among those whose wrong % at 75 s is under 2.5 in every cell of this set.
# Then a confirmation on seed 9900 (5/10/20/40, both dynamics, with the other methods), rule in confirm.sh.
cd /work/main && source /work/venv/bin/activate
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( for P in 4 6 8 12; do
      taskset -c $C python -m jaxclass.evaluate --policy attention_cnn --env fusion_info_power=$P --targets 20,40 \
        --episodes 40 --seed 9800 --dynamics $D --out /work/runs/op/tune-p$P-$D > /work/runs/op/tune-p$P-$D.log 2>&1
    done ) &
done
wait
# --- added 15:28, after seeing powers 4-12 on this set: the rule above selects none, because the shipped
# power 4 itself has 2.6% wrong at 20 social-force targets (as do 6 and 8): the 2.5 margin does not
# discriminate. Revised rule, written before the powers below and before the confirmation ran: the power with
# the highest right % at 40 constant-velocity targets among {4, 6, 8, 12, 16, 24} whose wrong % at 75 s is
# under 3 (the bar) in every cell of this set; 16 and 24 added because right was still rising at 12.
