"""run.sh's rules applied to its results: python check_rules.py DIR, DIR holding eval-ARM-DYN (per arm) or the merged
eval-DYN (methods by arm). Controls on the same episodes: weight_average/live_s0 (its merged DYN/ folders) and
arena_features/plain_sS (its merged eval-DYN/)."""
import json
import sys
from pathlib import Path

d = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
res = Path(__file__).resolve().parent.parent
cv, sf = "constant_velocity", "social_forces"


def cell(folder, dyn, n, name=None):
    m = json.loads((folder / "results.json").read_text())["methods"]
    c = m[name or next(iter(m))][dyn][str(n)]
    return c["pct_classified_at_t"], c["pct_classified_at_t_stderr"]


arm = lambda a, dyn, n: (cell(d / f"eval-{a}-{dyn}", dyn, n) if (d / f"eval-{a}-{dyn}").exists()
                         else cell(d / f"eval-{dyn}", dyn, n, a))
r = {(a, dyn, n): arm(a, dyn, n) for a in ("wide_dagger_s0", "wide_ppo_s0", "wide_ppo_s1")
     for dyn in (cv, sf) for n in (20, 40)}
r.update({("live_s0", dyn, n): cell(res / "weight_average" / dyn, dyn, n, "live_s0") for dyn in (cv, sf) for n in (20, 40)})
r.update({(f"plain_s{s}", dyn, n): cell(res / "arena_features" / f"eval-{dyn}", dyn, n, f"plain_s{s}")
          for s in (0, 1) for dyn in (cv, sf) for n in (20, 40)})
print("% classified at 75 s (± s.e.), 120 episodes per cell, set 6811")
for dyn in (cv, sf):
    print(dyn)
    for a in ("live_s0", "wide_dagger_s0", "plain_s0", "wide_ppo_s0", "plain_s1", "wide_ppo_s1"):
        print(f"  {a:15s}", " / ".join(f"{r[a, dyn, n][0]:.2f} ± {r[a, dyn, n][1]:.2f}" for n in (20, 40)))
dd = {(dyn, n): r["wide_dagger_s0", dyn, n][0] - r["live_s0", dyn, n][0] for dyn in (cv, sf) for n in (20, 40)}
for dyn in (cv, sf):
    print(f"wide_dagger_s0 - live_s0 {dyn[:2]}: {dd[dyn, 20]:+.2f} / {dd[dyn, 40]:+.2f}")
lead = all(dd[cv, n] >= 1 for n in (20, 40)) and all(dd[sf, n] >= -0.5 for n in (20, 40))
print(f"DAgger CAPACITY LEAD (>= +1 at 20 and 40 cv, >= -0.5 at 20 and 40 sf): {lead}")
dp = {(dyn, n): sum(r[f"wide_ppo_s{s}", dyn, n][0] - r[f"plain_s{s}", dyn, n][0] for s in (0, 1)) / 2
      for dyn in (cv, sf) for n in (20, 40)}
for dyn in (cv, sf):
    print(f"wide_ppo - plain, 2-seed mean {dyn[:2]}: {dp[dyn, 20]:+.2f} / {dp[dyn, 40]:+.2f}; per seed " + ", ".join(
        f"s{s} {r[f'wide_ppo_s{s}', dyn, 20][0] - r[f'plain_s{s}', dyn, 20][0]:+.2f} / "
        f"{r[f'wide_ppo_s{s}', dyn, 40][0] - r[f'plain_s{s}', dyn, 40][0]:+.2f}" for s in (0, 1)))
lead = all(dp[cv, n] >= 0.5 for n in (20, 40)) and all(dp[sf, n] >= -0.5 for n in (20, 40))
print(f"PPO CAPACITY LEAD (2-seed mean >= +0.5 at 20 and 40 cv, >= -0.5 at 20 and 40 sf): {lead}")


def compare(arms, controls, label, rule):
    """A later run's rule (written before its runs): the 2-seed mean of arms - controls, +0.5 at 20 and 40 cv, sf not
    below -0.5; skipped while its results are absent."""
    merged = d / f"eval-{cv}" / "results.json"
    if not ((d / f"eval-{arms[0]}-{cv}").exists() or (merged.exists() and arms[0] in json.loads(merged.read_text())[
            "methods"])):
        return
    r.update({(a, dyn, n): arm(a, dyn, n) for a in arms for dyn in (cv, sf) for n in (20, 40)})
    for dyn in (cv, sf):
        print(dyn, " ".join(f"{a} " + " / ".join(f"{r[a, dyn, n][0]:.2f}" for n in (20, 40)) for a in arms))
    diff = {(dyn, n): sum(r[a, dyn, n][0] - r[c, dyn, n][0] for a, c in zip(arms, controls)) / 2
            for dyn in (cv, sf) for n in (20, 40)}
    for dyn in (cv, sf):
        both = [(r[arms[0], dyn, n][0] + r[arms[1], dyn, n][0]) / 2 for n in (20, 40)]
        print(f"{label}, 2-seed mean {dyn[:2]}: {diff[dyn, 20]:+.2f} / {diff[dyn, 40]:+.2f}; "
              f"{arms[0][:-3]} mean {both[0]:.2f} / {both[1]:.2f}")
    lead = all(diff[cv, n] >= 0.5 for n in (20, 40)) and all(diff[sf, n] >= -0.5 for n in (20, 40))
    print(f"{rule} (2-seed mean >= +0.5 at 20 and 40 cv, >= -0.5 at 20 and 40 sf): {lead}")


compare(("wide4_ppo_s0", "wide4_ppo_s1"), ("wide_ppo_s0", "wide_ppo_s1"), "wide4_ppo - wide_ppo", "DOSE LEAD")  # run2.sh
compare(("wide_arena_ppo_s0", "wide_arena_ppo_s1"), ("wide_ppo_s0", "wide_ppo_s1"), "wide_arena_ppo - wide_ppo",
        "COMBINED LEAD")  # run3.sh
