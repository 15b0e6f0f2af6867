"""run.sh's rules applied to its results (written before any result existed): python check_rules.py RUN, RUN holding
evaluate's folders eval-ARM_sS-DYN (20 / 40 targets, set 6811) and one-ARM_sS-DYN (lone targets, set 6812).
attention_exit on the same episodes comes from docs/results/exit_gain_round3_140/ (no rule needs more of it)."""
import json
import sys
from pathlib import Path

run = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
ref = Path(__file__).resolve().parent.parent / "exit_gain_round3_140"
cv, sf = "constant_velocity", "social_forces"
arms = [f"{a}_s{s}" for a in ("arena", "plain") for s in (0, 1)]


def cell(folder, dyn, n, name=None):
    m = json.loads((folder / "results.json").read_text())["methods"]
    c = m[name or next(iter(m))][dyn][str(n)]
    return c["pct_classified_at_t"], c["pct_classified_at_t_stderr"]


# (added after the runs, the rules unchanged: the committed folder holds the merged eval-DYN / one-DYN, methods by arm)
per_arm = lambda kind, a, dyn, n: (cell(run / f"{kind}-{a}-{dyn}", dyn, n) if (run / f"{kind}-{a}-{dyn}").exists()
                                   else cell(run / f"{kind}-{dyn}", dyn, n, a))
r = {(a, dyn, n): per_arm("eval", a, dyn, n) for a in arms for dyn in (cv, sf) for n in (20, 40)}
exit_ = {(dyn, n): cell(ref / f"eval-{dyn}", dyn, n, "attention_exit") for dyn in (cv, sf) for n in (20, 40)}
lone = {(a, dyn): 800 * (1 - per_arm("one", a, dyn, 1)[0] / 100) for a in arms for dyn in (cv, sf)}
print("% classified at 75 s (± s.e.), 120 episodes per cell, set 6811; lone targets missed of 800, set 6812")
for dyn in (cv, sf):
    print(dyn)
    print(f"  {'attention_exit':15s}", " / ".join(f"{exit_[dyn, n][0]:.2f} ± {exit_[dyn, n][1]:.2f}" for n in (20, 40)))
    for a in arms:
        print(f"  {a:15s}", " / ".join(f"{r[a, dyn, n][0]:.2f} ± {r[a, dyn, n][1]:.2f}" for n in (20, 40)),
              f"  lone missed {lone[a, dyn]:.0f}")
mean = lambda arm, dyn, n: (r[f"{arm}_s0", dyn, n][0] + r[f"{arm}_s1", dyn, n][0]) / 2
diff = {(dyn, n): mean("arena", dyn, n) - mean("plain", dyn, n) for dyn in (cv, sf) for n in (20, 40)}
for dyn in (cv, sf):
    print(f"2-seed means {dyn[:2]}: arena {mean('arena', dyn, 20):.2f} / {mean('arena', dyn, 40):.2f}, plain "
          f"{mean('plain', dyn, 20):.2f} / {mean('plain', dyn, 40):.2f}; arena - plain {diff[dyn, 20]:+.2f} / "
          f"{diff[dyn, 40]:+.2f}; per seed " + ", ".join(
              f"s{s} {r[f'arena_s{s}', dyn, 20][0] - r[f'plain_s{s}', dyn, 20][0]:+.2f} / "
              f"{r[f'arena_s{s}', dyn, 40][0] - r[f'plain_s{s}', dyn, 40][0]:+.2f}" for s in (0, 1)))
lead = all(diff[cv, n] >= 0.5 for n in (20, 40)) and all(diff[sf, n] >= -0.5 for n in (20, 40))
print(f"FEATURE LEAD (arena - plain >= +0.5 at 20 and 40 cv, >= -0.5 at 20 and 40 sf): {lead}")
a = all(mean("arena", cv, n) - exit_[cv, n][0] >= 1 for n in (20, 40))
b = all(mean("arena", sf, n) - exit_[sf, n][0] >= -0.5 for n in (20, 40))
d = all(lone[f"arena_s{s}", dyn] <= 4.5 for s in (0, 1) for dyn in (cv, sf))
print(f"SHIP (a) >= attention_exit + 1 at 20 and 40 cv: {a}; (b) sf not 0.5 below: {b}; (d) lone <= 4 of 800: {d}; "
      f"(c) needs 5 / 10 targets, evaluated only if (a), (b), (d) hold")
