#!/bin/bash
# Issue 24: confirmation of the operating point chosen on seed 9800 (tune.sh's revised rule: power 6; 81.44 vs
# power 8's 81.38 at 40 cv targets, 12-24 over 3% wrong at 20 social-force targets). Written before it runs.
# Set: seed 9900 (never used), 40 episodes, 5/10/20/40 targets, both dynamics, content-keyed.
# Rule: the shipped attention_cnn's default fusion_info_power becomes 6 iff, on this set, power 6 (mean of the 2
# seeds) has wrong % at 75 s under 3 at every count under both dynamics, right % at 40 >= power 4's under both
# dynamics, and right % at 5-20 within 1.5 points of power 4's. The other methods run with the same rule (power 6)
# for the bar "attention_cnn has the highest right-label % at 10-40".
cd /work/main && source /work/venv/bin/activate
E="--env observation_model=cnn --env num_classes=10 --env fusion_pool=mean"
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( for P in 4 6; do
      taskset -c $C python -m jaxclass.evaluate --policy attention_cnn --env fusion_info_power=$P --targets 5,10,20,40 \
        --episodes 40 --seed 9900 --dynamics $D --out /work/runs/op/confirm-p$P-$D > /work/runs/op/confirm-p$P-$D.log 2>&1
    done
    taskset -c $C python -m jaxclass.evaluate --policy attention,single_target,handcrafted $E --env fusion_info_power=6 \
      --targets 5,10,20,40 --episodes 40 --seed 9900 --dynamics $D --out /work/runs/op/confirm-others-$D \
      > /work/runs/op/confirm-others-$D.log 2>&1 ) &
done
wait
# --- outcome (15:47): power 6 is ahead at every count under both dynamics (40: cv 81.6 vs 78.6, sf 87.6 vs 86.1)
# but has 3.5% wrong at 5 cv targets (power 4: 3.0, also not under 3): the rule fails, the default stays 4.
