#!/bin/bash
# Issue 28, written 2026-12-23 22:45 UTC, before these runs start and before their evaluation set exists anywhere
# (for the next session: the cores are held by distill_lr3e4 now).
# Why: scripts/loss_pulls.py (docs/results/loss_pulls/) at today's attention_exit seed 0: on the shared trunk the
# value term's gradient (0.05 x value loss) is as large as the imitation's at 20 targets and three times it at 40
# (1.37 / 2.56 against 1.13 / 0.81), its Adam-scaled pull on the mean a tenth to a fifth of the imitation's, whose
# batch gradient is mostly label noise that cancels over a round; and a round moves the mean 6-12x the teacher's
# signal with almost none of it along the signal (docs/search.md). Two one-factor arms of round 4 seed 0's recipe
# (distill_levers/run.sh's `round`: start attention_exit seed 0, training seeds 1005 / 1007), each then the same
# 1-40 stage (whose own value loss is the recipe's, vf_coef 0.05, value_grad all):
#   vhead_s0: --value-grad head: the value loss trains the value head alone, the trunk left to the imitation and
#             the NLL (the critic, which the search teacher uses as its bootstrap, still learns on the trunk's features)
#   vf0_s0:   --vf-coef 0: no value loss in the round at all (nor in its one PPO update at lr 1e-5): the critic is the
#             start's head on a moving trunk; a no-code companion, to tell the trunk's pull from the critic's quality
# Control: docs/results/round4/r4_140_s0, as in distill_levers. A round takes ~85 min per core; checkpoints in
# partial_ARM/ between sessions (`run.sh ARM CORE` resumes).
# Fresh set: seed 6827, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed 6828, 800.
# LEAD rule (as distill_levers'): an arm is a lead iff (arm + stage) - r4_140_s0 >= +1.0 at 20 AND 40 cv on these
# episodes and it misses at most 4 of 800 lone targets under each dynamics. A lead gets its second seed (round 4
# seed 1's recipe against r4_140_s1), then the ship rule (docs/results/ship_rule.py) on a further fresh set.
# label_noise.py's beta of each arm's round at the 384 + 384 states of distill_levers/label_noise/ beside, no rule.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/distill_value
HERE=docs/results/distill_value
R4=docs/results/round4
mkdir -p $RUN
round() {  # ARM CORE EXTRA-FLAGS...
  local arm=$1 core=$2; shift 2
  if [ -f $RUN/$arm/checkpoint.npz ] || [ -f $HERE/partial_$arm/checkpoint.npz ]; then
    [ -f $RUN/$arm/checkpoint.npz ] || { mkdir -p $RUN/$arm && cp $HERE/partial_$arm/* $RUN/$arm/; }
    taskset -c $core python -m jaxclass.train --resume $RUN/$arm --cpu-cores $core >> $RUN/$arm.log 2>&1
  else
    taskset -c $core python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
      --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --label-weight search_gain \
      --distill-steps 262144 --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 \
      --closing-episodes 0 --last-chunk whole --seed 1005 --cpu-cores $core --out $RUN/$arm "$@" \
      >> $RUN/$arm.log 2>&1
  fi
}
stage() {  # ARM CORE
  local arm=$1 core=$2
  taskset -c $core python -m jaxclass.train --preset distill --network attention --net init_from=$RUN/$arm \
    --net init_seed=0 --teacher '' --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --closing-episodes 0 \
    --last-chunk whole --seed 1007 --cpu-cores $core --out $RUN/${arm}_140 >> $RUN/${arm}_140.log 2>&1
}
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6828 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6827 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
case "$1" in
  vhead) round vhead_s0 $2 --value-grad head && stage vhead_s0 $2 ;;  # CORE
  vf0)   round vf0_s0 $2 --vf-coef 0 && stage vf0_s0 $2 ;;  # CORE
  eval)  # after both arms' stages (a part per core; run one part alone if only one arm is done, the other later)
    evalpart 0 $RUN/vhead_s0_140,$R4/r4_140_s0 part0 &
    evalpart 1 $RUN/vf0_s0_140,attention_exit part1 &
    wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
# Added 2026-12-24 01:03 UTC, before any arm's round has finished (vhead_s0 at 50 of 65 updates on core 0, vf0_s0
# started at 01:01 on core 1): the two rounds end an hour apart, so `eval` runs as `evalsplit`: part0 (vhead_s0_140,
# r4_140_s0) on core 0 after vhead's stage, then attention_exit alone (part1a) on core 0; vf0_s0_140 alone (part1b)
# on core 1 after its stage; then the four merges of the three parts (`merge`: of those parts that exist, so vhead can be decided first). The same commands and episodes as `eval`;
# evaluate's episodes are fixed by the seed, not by which policies share a run.
case "$1" in
  evalsplit0) evalpart 0 $RUN/vhead_s0_140,$R4/r4_140_s0 part0 && evalpart 0 attention_exit part1a ;;
  evalsplit1) evalpart 1 $RUN/vf0_s0_140 part1b ;;
  merge)
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      P=""; for K in part0 part1a part1b; do [ -f $RUN/$K-$S/results.json ] && P="$P,$RUN/$K-$S"; done
      python -m jaxclass.evaluate --merge ${P#,} --out $RUN/eval-$S
    done ;;
esac
# Added 2026-12-24 04:00 UTC, before vf0_s0_140 is evaluated: the machine of 12-24 02:10 was shut down with vf0_s0 at
# 40 of 65 updates, and its checkpoint (uncommitted) was lost with /work/runs; vf0_s0 was trained again from scratch
# by `run.sh vf0 1` (the same command and seeds). part0 / part1a survive only as their merge, committed in
# docs/results/distill_value/eval-*. So part1b runs on whichever core is free (`evalsplit1on CORE`), and `mergec`
# merges the committed eval-* with part1b (the same episodes: evaluate's are fixed by the seed).
case "$1" in
  evalsplit1on) evalpart $2 $RUN/vf0_s0_140 part1b ;;
  mergec)
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $HERE/eval-$S,$RUN/part1b-$S --out $RUN/eval-$S
    done ;;
esac
