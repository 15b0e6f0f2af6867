#!/bin/bash
# Issue 28 item 4 (fair comparisons), written before any of the new runs ended: every learned baseline
# beside its recipe-trained retrain, on a set nobody has looked at (seed 9985, 40 episodes per cell, 5/10/20/40
# targets, both dynamics, content-keyed, first-order drone, synthetic model, % classified at 75 s).
#   lstm_distill          = the recipe (--preset distill --network lstm), 2 seeds (700, 701)
#   single_target_recipe  = the recipe's learner (64 x 64 batch, vf_coef 0.05, lr 3e-4 -> 0 linear) on 1 target,
#                           the attention policy's 11,005,952 steps, 2 seeds (710, 711); DAgger from itself is void
#   deepsets_distill      = the recipe of the previous release (3M DAgger + 4M PPO, constant lr), 2 seeds (shipped)
# The question is the ranking: does any baseline trained like attention come level with it?
cd /work/main && source /work/venv/bin/activate
OUT=/work/runs/fair/eval
P=attention,lstm_distill,lstm,single_target_recipe,single_target,deepsets_distill,deepsets,handcrafted
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 40 --seed 9985 \
    --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1 &
done
wait
