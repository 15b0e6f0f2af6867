#!/bin/bash
# Issue 28, written 2026-12-22 00:35 UTC, before the runs start.
# Lead from issue 24 (docs/perception.md "Stage 8"): a PPO stage on the large counts only lifted the CNN policy's right
# labels at 40 targets by about a point where a stage on 1-40 targets had bought nothing (exit_ppo_seed6303). The
# analogue here, on the two counts the bar names: attention_exit (2 seeds) + a PPO stage on 20-40 targets only
# (uniform per episode), lr 1e-4 -> 0 linear, everything else the ft40 recipe, one run per seed, side by side:
#   python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit --net init_seed=S \
#     --teacher '' --distill-steps 0 --phases N:20:40 --learning-rate 1e-4 --seed 95S --cpu-cores S --out RUN/sS
# N = 1,015,808 (248 updates of 4,096) unless the first minutes' speed says it would not end by ~01:50; then the N used
# is in the runs' config.json and in docs/search.md.
# Held-out set nobody has looked at: seed 6701, 80 episodes per cell, 5/10/20/40 targets, both dynamics,
# content-keyed, first-order drone, synthetic model, % classified at 75 s, mean of 2 seeds; one target: seed 6702,
# 400 episodes.
# Rule: the stage replaces attention_exit's weights iff (a) >= attention_exit + 1 point at 40 and not below it at 20
# constant-velocity targets, (b) not more than 0.5 below it at 20 and 40 social-force targets, (c) within 1.5 points
# of attention at 5 and 10 under both, (d) each seed >= 99.5% of 400 one-target episodes under both dynamics.
# Issue 28's bar (80 / 50 at 20 / 40 cv) is judged on the same figures whatever the rule says.
# (attention_exit here is the weights shipped before 2026-12-22 02:00, kept in
# docs/results/exit_ppo2040_stage3_seed6707/previous_attention_exit/; this line's stages replaced them.)
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_ppo2040
mkdir -p $RUN
if [ "$1" = train ]; then
  N=${N:-1015808}
  for S in 0 1; do
    ( taskset -c $S python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
        --net init_seed=$S --teacher '' --distill-steps 0 --phases $N:20:40 --learning-rate 1e-4 --seed 95$S \
        --cpu-cores $S --out $RUN/s$S > $RUN/train_s$S.log 2>&1 ) &
  done
  wait; exit
fi
OUT=$RUN/eval
P=attention,attention_exit,$RUN/s0,$RUN/s1
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 80 --seed 6701 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy attention_exit,$RUN/s0,$RUN/s1 --targets 1 --episodes 400 \
      --seed 6702 --dynamics $D --out $OUT-one-$D > $OUT-one-$D.log 2>&1 ) &
done
wait
