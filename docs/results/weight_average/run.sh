#!/bin/bash
# Issue 28, written 2026-12-22 13:50-13:54 UTC, committed before these runs started.
# Does a Polyak average of the student's weights over a DAgger round (DistillConfig.weight_average, --weight-average)
# keep more of the search's signal than the live student? docs/results/label_noise_seed0/: a label is ~95% noise and
# a round moves the student 6-12x the signal, mostly off it; an average over the round should cancel part of that move.
# Each run is its own paired twin: the live student flies and learns exactly as without the average (tests/
# test_weight_average.py), so its weights at the end of the round (live_student/) are the unaveraged round.
#   ema_sS:  attention_exit seed S + 131,072 DAgger steps (half the usual round: what fits this session) of the
#            gain-weighted recipe (search 8 x 12 around the student, raw labels, --label-weight search_gain, lr 1e-4),
#            --weight-average 0.9 (about the last 10 of its 32 updates), then the recipe's one PPO update at 1e-5
#            from the average; training seed 99(1+S)
#   live_sS: ema_sS/live_student + the same one PPO update (same seed: same key, same episodes), so the two arms
#            differ only by the average
# Episodes: seed 6811 (120 per cell, 5/10/20/40 targets, both dynamics) and lone targets seed 6812 (800 per seed and
# dynamics), the set of docs/results/exit_gain_round3_140/; attention and attention_exit were evaluated on it there
# (part0, committed) and are merged in; no policy trained here has been evaluated on it.
# AVERAGING LEAD (written before): the 2-seed mean of ema - live is >= +0.5 at 20 AND 40 cv and >= 0 at 20 AND 40 sf.
# SHIP rule (exit_gain_round3's, unchanged): the mean of ema_s0 and ema_s1 replaces attention_exit's weights iff
# (a) >= attention_exit + 1 at 20 AND 40 cv, (b) not more than 0.5 below it at 20 / 40 sf, (c) not more than 1.5 below
# `attention` at 5 / 10 targets under either dynamics, (d) each seed misses at most 4 of 800 lone targets under each
# dynamics. check_rules.py applies both.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/weight_average
mkdir -p $RUN
P0=docs/results/exit_gain_round3_140
train() {  # S CORE
  taskset -c $2 python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
    --net init_seed=$1 --teacher search --teacher-prior student --teacher-setting samples=8 \
    --teacher-setting horizon=12 --teacher-setting perturb_space=raw --label-weight search_gain \
    --distill-steps 131072 --distill-learning-rate 1e-4 --weight-average 0.9 --phases 4096:20:40 \
    --learning-rate 1e-5 --closing-episodes 0 --seed 99$((1 + $1)) --cpu-cores $2 --out $RUN/ema_s$1 \
    >> $RUN/ema_s$1.log 2>&1
  taskset -c $2 python -m jaxclass.train --preset distill --network attention --net init_from=$RUN/ema_s$1/live_student \
    --net init_seed=0 --teacher '' --distill-steps 0 --phases 4096:20:40 --learning-rate 1e-5 --closing-episodes 0 \
    --seed 99$((1 + $1)) --cpu-cores $2 --out $RUN/live_s$1 >> $RUN/live_s$1.log 2>&1
}
evalone() {  # CORE DYNAMICS
  P=$RUN/ema_s0,$RUN/live_s0,$RUN/ema_s1,$RUN/live_s1
  taskset -c $1 python -m jaxclass.evaluate --policy $P --targets 1 --episodes 800 --seed 6812 --dynamics $2 \
    --out $RUN/part-one-$2 > $RUN/part-one-$2.log 2>&1
  taskset -c $1 python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 120 --seed 6811 \
    --dynamics $2 --out $RUN/part-$2 > $RUN/part-$2.log 2>&1
}
case "$1" in
  train0) train 0 0 ;;
  train1) train 1 1 ;;
  resume)  # S CORE: a run stopped by the session's end, from its committed checkpoint in partial_sS/
    [ -f $RUN/ema_s$2/checkpoint.npz ] || { mkdir -p $RUN/ema_s$2 && cp docs/results/weight_average/partial_s$2/* $RUN/ema_s$2/; }
    taskset -c $3 python -m jaxclass.train --resume $RUN/ema_s$2 --cpu-cores $3 >> $RUN/ema_s$2.log 2>&1
    taskset -c $3 python -m jaxclass.train --preset distill --network attention --net init_from=$RUN/ema_s$2/live_student \
      --net init_seed=0 --teacher '' --distill-steps 0 --phases 4096:20:40 --learning-rate 1e-5 --closing-episodes 0 \
      --seed 99$((1 + $2)) --cpu-cores $3 --out $RUN/live_s$2 >> $RUN/live_s$2.log 2>&1 ;;
  evalseed)  # S CORE (added 14:30, before any result: seed S's two arms on one core as soon as its run ends, so
             # the seed that ends first does not wait; then `merge`)
    # (15:28, before any result: the paired 5-40 cells first, the lone targets after, the session may end first)
    for D in constant_velocity social_forces; do
      taskset -c $3 python -m jaxclass.evaluate --policy $RUN/ema_s$2,$RUN/live_s$2 --targets 5,10,20,40 \
        --episodes 120 --seed 6811 --dynamics $D --out $RUN/s$2-$D > $RUN/s$2-$D.log 2>&1
    done
    for D in constant_velocity social_forces; do
      taskset -c $3 python -m jaxclass.evaluate --policy $RUN/ema_s$2,$RUN/live_s$2 --targets 1 --episodes 800 \
        --seed 6812 --dynamics $D --out $RUN/s$2-one-$D > $RUN/s$2-one-$D.log 2>&1
    done ;;
  merge)
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $P0/part0-$S,$RUN/s0-$S,$RUN/s1-$S --out $RUN/eval-$S
    done ;;
  eval)
    evalone 0 constant_velocity & evalone 1 social_forces & wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $P0/part0-$S,$RUN/part-$S --out $RUN/eval-$S
    done ;;
esac
