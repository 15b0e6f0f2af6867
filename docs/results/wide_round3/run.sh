#!/bin/bash
# Issue 28, written 2026-12-23 14:45 UTC, before these runs start and before their evaluation sets exist anywhere.
# Capacity on top of the best distilled policies. docs/results/capacity/: 2 residual layers (mlp_layers 2, width 256)
# + the 20-40 PPO stage gave +1.65 / +1.10 cv over the same stage without them (a lead), +0.6 / +0.85 over
# attention_exit, their start. The best policies without layers are round 3 + the 1-40 stage
# (docs/results/exit_gain_round3_140/r3_140_sS: +0.81 / +1.67 cv over attention_exit on set 6811, 0.2 short of the
# ship rule at 20 cv). Here each of them gets the layers (zero-initialised: it flies exactly as before, tested) and
# the same 20-40 PPO stage (1,015,808 steps, lr 1e-4 linear to 0, training seed 99(7+S): wide_r3_20_40_sS), then the
# short 1-40 stage that kept lone targets after rounds 2 and 3 (196,608 steps, lr 1e-4 linear to 0, the stage of
# exit_gain_round3_140/run.sh, training seed 999 + S):
#   wide_r3_sS: r3_140_sS + layers + the 20-40 stage + the 1-40 stage
# Fresh set: seed 6813, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed 6814, 800
# episodes per policy and dynamics. Episodes are keyed by (seed, dynamics, count): the policies are evaluated in parts
# on the same episodes and merged (evaluate --merge).
# SHIP rule (exit_gain_round3_140's, unchanged): the mean of wide_r3_s0 and wide_r3_s1 replaces attention_exit's
# weights iff (a) >= attention_exit + 1 at 20 AND 40 cv, (b) not more than 0.5 below it at 20 / 40 sf, (c) not more
# than 1.5 below `attention` at 5 / 10 targets under either dynamics, (d) each seed misses at most 4 of 800 lone
# targets under each dynamics. Otherwise attention_exit stays. check_rules.py applies it.
# Reported beside it, no rule: r3_140_s0 / s1 on the same episodes (what the layers + stage add over round 3).
# 2026-12-23 15:40: attention_exit here is the weights shipped before this run's result (kept in
# docs/results/round3_confirm/previous_attention_exit/); round3_confirm's rule replaced them by r3_140_s0 / s1
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/wide_round3
mkdir -p $RUN
R3=docs/results/exit_gain_round3_140
train() {  # SEED-INDEX CORE (warm starts keep the layers: docs/nets.md)
  taskset -c $2 python -m jaxclass.train --preset distill --network attention --net init_from=$R3/r3_140_s$1 \
    --net init_seed=0 --net mlp_layers=2 --net mlp_width=256 --teacher '' --distill-steps 0 \
    --phases 1015808:20:40 --learning-rate 1e-4 --closing-episodes 0 --seed 99$((7 + $1)) \
    --cpu-cores $2 --out $RUN/wide_r3_20_40_s$1 >> $RUN/wide_r3_20_40_s$1.log 2>&1
  taskset -c $2 python -m jaxclass.train --preset distill --network attention --net init_from=$RUN/wide_r3_20_40_s$1 \
    --net init_seed=0 --net mlp_layers=2 --net mlp_width=256 --teacher '' --distill-steps 0 \
    --phases 196608:1:40 --learning-rate 1e-4 --closing-episodes 0 --last-chunk whole --seed $((999 + $1)) \
    --cpu-cores $2 --out $RUN/wide_r3_s$1 >> $RUN/wide_r3_s$1.log 2>&1
}
evalpart() {  # CORE POLICIES PART [COUNTS]
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6814 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets ${4:-5,10,20,40} --episodes 120 --seed 6813 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
case "$1" in
  core)  # S: train seed S on core S, evaluate it, then this core's share of the references
    train $2 $2
    evalpart $2 $RUN/wide_r3_s$2 wide$2
    if [ "$2" = 0 ]; then evalpart 0 attention_exit ref0; evalpart 0 $R3/r3_140_s1 ref2
    else evalpart 1 attention ref1 5,10; evalpart 1 $R3/r3_140_s0 ref3; fi ;;
  merge)  # 15:16: --merge joins results of the same target counts only, so attention's 5/10 part (ref1-DYN) stays
          # apart and check_rules.py reads it from there; the lone-target parts all merge
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      case $S in one-*) PARTS="wide0 wide1 ref0 ref1 ref2 ref3" ;; *) PARTS="wide0 wide1 ref0 ref2 ref3" ;; esac
      P=$(for X in $PARTS; do echo $RUN/$X-$S; done | paste -sd,)
      python -m jaxclass.evaluate --merge $P --out $RUN/eval-$S
    done ;;
esac
