#!/bin/bash
# Issue 28, written 2026-12-22 08:10 UTC, before these runs start and before their evaluation set exists anywhere.
# Two runs side by side, one per core, each the gain-weighted DAgger stage of docs/results/exit_gain_round2/run.sh
# (262,144 steps on 20-40 targets, search samples 8 / horizon 12 rebuilt around the student, distillation lr 1e-4,
# then the one PPO update at lr 1e-5); only the start and the training seed differ:
#   round2_s1: the second seed of round 2, from attention_exit's seed 1 (exit_gain_weight_s1/trained_gain_s1), seed 983
#   round3_s0: a third round, from round 2's seed-0 student (exit_gain_round2/trained_round2), seed 984
# Rules (check_rules.py applies them), on a set nobody has looked at: seed 6807, 120 episodes per cell, 5/10/20/40
# targets, both dynamics; lone targets seed 6808, 800 episodes per dynamics:
#   SHIP (round 2, two seeds: trained_round2 and round2_s1): their mean replaces attention_exit's weights iff
#     (a) >= attention_exit + 1 at 20 AND 40 cv, (b) not more than 0.5 below it at 20 / 40 sf, (c) not more than 1.5
#     below `attention` at 5 / 10 targets under either dynamics, (d) each seed misses at most 4 of 800 lone targets
#     under each dynamics (the rule that shipped the current weights, docs/results/exit_gain_weight_s1/check_rules.py).
#   LEAD (round 3, one seed): a lead for a further round iff (a) >= its start (trained_round2) + 1 at 20 AND 40 cv,
#     (b) not more than 0.5 below it at 20 / 40 sf, (c) at most 4 of 800 lone targets missed under each dynamics.
# The bar (80 / 50 at 20 / 40 cv) is reported beside both.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_gain_round3
mkdir -p $RUN
common() {
  python -m jaxclass.train --preset distill --network attention --net init_seed=0 --teacher search \
    --teacher-prior student --teacher-setting samples=8 --teacher-setting horizon=12 --teacher-setting perturb_space=raw \
    --label-weight search_gain --distill-steps 262144 --distill-learning-rate 1e-4 --phases 4096:20:40 \
    --learning-rate 1e-5 --closing-episodes 0 "$@"
}
if [ "$1" = train ]; then
  taskset -c 0 bash -c "$(declare -f common); common --net init_from=docs/results/exit_gain_weight_s1/trained_gain_s1 \
    --seed 983 --cpu-cores 0 --out $RUN/round2_s1" >> $RUN/round2_s1.log 2>&1 &
  taskset -c 1 bash -c "$(declare -f common); common --net init_from=docs/results/exit_gain_round2/trained_round2 \
    --seed 984 --cpu-cores 1 --out $RUN/round3_s0" >> $RUN/round3_s0.log 2>&1 &
  wait
  exit
fi
if [ "$1" = resume ]; then  # resume NAME CORE
  taskset -c $3 python -m jaxclass.train --resume $RUN/$2 --cpu-cores $3 >> $RUN/$2.log 2>&1
  exit
fi
OUT=$RUN/eval
P=attention,attention_exit,docs/results/exit_gain_round2/trained_round2,$RUN/round2_s1,$RUN/round3_s0
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy $P --targets 1 --episodes 800 --seed 6808 --dynamics $D \
      --out $OUT-one-$D > $OUT-one-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 120 --seed 6807 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1 ) &
done
wait
