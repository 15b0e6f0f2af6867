#!/bin/bash
# Issue 28, written 2026-12-22 10:25 UTC, before these runs start and before their evaluation set exists anywhere.
# Round 3 on both seeds, each followed by the short 1-40 stage that restored lone targets after round 2
# (docs/results/exit_gain_round2_140/: +0.9 / +0.8 at 20 / 40 cv over attention_exit, just under the rule's +1).
#   round3_s1: the gain-weighted DAgger stage of docs/results/exit_gain_round3/run.sh (262,144 steps on 20-40
#              targets, search 8 x 12 rebuilt around the student, lr 1e-4, then the one PPO update at lr 1e-5) from
#              round 2's seed 1 (docs/results/exit_gain_round3/round2_s1), training seed 987
#   r3_140_s0: round 3's seed 0 (docs/results/exit_gain_round3/round3_s0) + 196,608 PPO steps on 1-40 targets,
#              lr 1e-4 -> 0, seed 988 (the stage of docs/results/exit_gain_round2_140/run.sh)
#   r3_140_s1: round3_s1 + the same stage, seed 989
# Set nobody has looked at: seed 6811, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed
# 6812, 800 episodes per seed and dynamics. Episodes are keyed by (seed, dynamics, count), so the policies are
# evaluated in two parts on the same episodes and merged (evaluate --merge).
# SHIP rule (exit_gain_round3's, unchanged): the mean of r3_140_s0 and r3_140_s1 replaces attention_exit's weights iff
# (a) >= attention_exit + 1 at 20 AND 40 cv, (b) not more than 0.5 below it at 20 / 40 sf, (c) not more than 1.5 below
# `attention` at 5 / 10 targets under either dynamics, (d) each seed misses at most 4 of 800 lone targets under each
# dynamics. Otherwise attention_exit stays. check_rules.py applies it.
# Reported beside it, no rule: round 2 + stage (r2_140_s0/s1) on the same episodes, i.e. what the third round adds.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_gain_round3_140
mkdir -p $RUN
R3=docs/results/exit_gain_round3
R2=docs/results/exit_gain_round2_140
stage() {  # FROM SEED CORE OUT
  taskset -c $3 python -m jaxclass.train --preset distill --network attention --net init_from=$1 --net init_seed=0 \
    --teacher '' --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --seed $2 --cpu-cores $3 \
    --closing-episodes 0 --last-chunk whole --out $RUN/$4 >> $RUN/$4.log 2>&1
}
# 2026-12-23: --last-chunk whole (docs/training.md, "The last chunk of a stage") keeps the stage as r3_140_s0 ran it
# (its last chunk whole; the 2 updates past its 48 run at learning rate 0, so the weights are the same either way);
# the resumed round3_s1 continues with whole by itself (its config.json predates the setting)
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6812 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6811 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
HERE=docs/results/exit_gain_round3_140
case "$1" in
  resume1)  # added 2026-12-22 12:00: round3_s1 ran 40 of its 65 updates this session (28-32 labelled steps/s, beside
            # other work); its checkpoint is committed in partial/ and resumes exactly; then its stage, as train1
            # 2026-12-22 14:07: resumed to 50 of 65 (34 steps/s) and stopped for docs/results/weight_average/; partial/ holds 50
            # 2026-12-23 03:02: resumed to the end (55 steps/s), then its stage and eval1 (eval1's four evaluations run
            # one after another on core 0, the other core being busy); round3_s1/ and r3_140_s1/ hold them, partial/ removed
    [ -f $RUN/round3_s1/checkpoint.npz ] || { mkdir -p $RUN/round3_s1 && cp $HERE/partial/{checkpoint.npz,config.json,metrics.jsonl} $RUN/round3_s1/; }
    taskset -c 0 python -m jaxclass.train --resume $RUN/round3_s1 --cpu-cores 0 >> $RUN/round3_s1.log 2>&1
    stage $RUN/round3_s1 989 0 r3_140_s1 ;;
  train1)  # core 0: round 3's second seed, then its stage
    taskset -c 0 python -m jaxclass.train --preset distill --network attention --net init_seed=0 --teacher search \
      --teacher-prior student --teacher-setting samples=8 --teacher-setting horizon=12 \
      --teacher-setting perturb_space=raw --label-weight search_gain --distill-steps 262144 \
      --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 --closing-episodes 0 \
      --net init_from=$R3/round2_s1 --seed 987 --cpu-cores 0 --out $RUN/round3_s1 >> $RUN/round3_s1.log 2>&1
    stage $RUN/round3_s1 989 0 r3_140_s1 ;;
  train0)  # core 1: round 3's first seed's stage, then the first evaluation part
    stage $R3/round3_s0 988 1 r3_140_s0
    evalpart 1 attention,attention_exit,$R2/r2_140_s0,$R2/r2_140_s1,$RUN/r3_140_s0 part0 ;;
  eval1)  # after train1: the last policy, split over both cores, then the merge
    ( taskset -c 0 python -m jaxclass.evaluate --policy $RUN/r3_140_s1 --targets 1 --episodes 800 --seed 6812 \
        --dynamics constant_velocity --out $RUN/part1-one-constant_velocity > $RUN/part1-one-cv.log 2>&1
      taskset -c 0 python -m jaxclass.evaluate --policy $RUN/r3_140_s1 --targets 5,10,20,40 --episodes 120 \
        --seed 6811 --dynamics constant_velocity --out $RUN/part1-constant_velocity > $RUN/part1-cv.log 2>&1 ) &
    ( taskset -c 1 python -m jaxclass.evaluate --policy $RUN/r3_140_s1 --targets 1 --episodes 800 --seed 6812 \
        --dynamics social_forces --out $RUN/part1-one-social_forces > $RUN/part1-one-sf.log 2>&1
      taskset -c 1 python -m jaxclass.evaluate --policy $RUN/r3_140_s1 --targets 5,10,20,40 --episodes 120 \
        --seed 6811 --dynamics social_forces --out $RUN/part1-social_forces > $RUN/part1-sf.log 2>&1 ) &
    wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      P0=$RUN/part0-$S; [ -d $P0 ] || P0=$HERE/part0-$S  # committed after the first session
      python -m jaxclass.evaluate --merge $P0,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
