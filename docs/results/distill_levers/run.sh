#!/bin/bash
# Issue 28, written 2026-12-23 19:10 UTC, before these runs start and before their evaluation set exists anywhere.
# Why: the rounds have converged (round 4: +0.42 / +0.58 cv over its start, docs/results/round4/), yet the cheap
# search around today's attention_exit still classifies +6.1 / +6.1 more at 20 / 40 cv (83.2 / 58.1 against 77.1 /
# 52.0, docs/results/search_ceiling_6819/): the teacher has points left and a round keeps about a tenth of them. So
# the levers now are on the distillation. Two arms, each the round-4 seed-0 recipe with ONE thing changed, so that
# round4_s0 + its stage (docs/results/round4/r4_140_s0: same start attention_exit seed 0, same training seeds 1005 /
# 1007, same teacher, same steps) is the control on the same episodes:
#   lr3e5_s0:  --distill-learning-rate 3e-5 (for 1e-4): a student that follows each batch's label noise less (a label
#              is ~95% noise, docs/search.md "How much of a DAgger label is signal"), the signal adding up over updates
#   mlp2_s0:   --net mlp_layers=2 --net mlp_width=256 (zero-initialised: it starts flying exactly as attention_exit
#              seed 0, docs/nets.md): capacity inside the round, where it has the teacher's labels to fit (in PPO
#              stages the layers added nothing on top of the rounds, docs/results/wide_round3/)
# each then the same 1-40 stage as round 4 (196,608 PPO steps, lr 1e-4 linear to 0, seed 1007; the layers kept).
# A round takes 85-130 min per core; it may run over two sessions, its checkpoints committed in partial_ARM/ between
# them (a resume is exact: docs/training.md).
# Fresh set: seed 6820, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed 6821, 800.
# LEAD rule (one seed each): an arm is a lead iff (arm + stage) - r4_140_s0 >= +1.0 at 20 AND 40 cv on these episodes,
# and it misses at most 4 of 800 lone targets under each dynamics. A lead gets its second seed and then the ship rule
# (docs/results/ship_rule.py) on a fresh set; nothing ships from one seed. attention_exit reported beside, no rule.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/distill_levers
HERE=docs/results/distill_levers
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
stage() {  # ARM CORE EXTRA-FLAGS...
  local arm=$1 core=$2; shift 2
  taskset -c $core python -m jaxclass.train --preset distill --network attention --net init_from=$RUN/$arm \
    --net init_seed=0 --teacher '' --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --closing-episodes 0 \
    --last-chunk whole --seed 1007 --cpu-cores $core --out $RUN/${arm}_140 "$@" >> $RUN/${arm}_140.log 2>&1
}
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6821 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6820 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
case "$1" in
  lr)    round lr3e5_s0 $2 --distill-learning-rate 3e-5 && stage lr3e5_s0 $2 ;;  # CORE (the later flag wins)
  mlp2)  round mlp2_s0 $2 --net mlp_layers=2 --net mlp_width=256 \
           && stage mlp2_s0 $2 --net mlp_layers=2 --net mlp_width=256 ;;  # CORE
  eval)  # after both arms' stages
    evalpart 0 $RUN/lr3e5_s0_140,$R4/r4_140_s0 part0 &
    evalpart 1 $RUN/mlp2_s0_140,attention_exit part1 &
    wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
# Ran (2026-12-23 20:48-21:52 UTC, second session): `run.sh lr 1` and `run.sh mlp2 0` resumed the committed partials;
# the eval was evalpart's same commands run one part at a time (/tmp/part.sh: part0 on core 1 as soon as lr's stage was
# done, part1 on core 0 after mlp2's), then the same four merges. Verdict in rules_output.txt (check_rules.py).
