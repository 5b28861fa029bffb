#!/usr/bin/env python3
"""One markdown table over several planner-check runs (scripts/planner_check_variants.sh):
per checkpoint and planner setting the pick's gain against a random candidate (mean +- standard
error over the scored steps), the imagined ranking's agreement with the real dynamics'
(rank_real) and what the real dynamics' CQ would gain (gain_real), then the mean over the
checkpoints of each group with the spread over them (sample standard deviation). A second table
(checks that have them, as run: t6): the imagined latent's MSE against the real one per horizon
step beside that of "nothing changes" (z_0 against the real one), and their ratio. A third
(checks that have them): on the same candidates, the gain of each way to pick one: the planner
(imagined CQ), the critic alone (minQ(z_0, a_0)), the real CQ (a perfect dynamics model) and the
real return (the simulator's rewards + a bootstrap at z_t: a perfect reward and dynamics model),
beside the most any pick could gain (gain_oracle).

With --positions, one table only, of checks run with the position probe (position_check.h):
per checkpoint the imagined latent's MSE ratio to "nothing changes", the body's imagined
position error and the probe's own (the real latents' decoded track) per horizon step, and the
probe's decoding MSE on held-out latents. NAME is then the check's whole name (DIR/NAME/...).

usage: scripts/planner_check_table.py [--positions] DIR NAME [NAME ...]
  NAME: the prefix planner_check_variants.sh wrote: DIR/NAME_<setting>/planner_check_summary.csv
  (runs/planner_check), or the committed copies DIR/NAME_<setting>_summary.csv
  (docs/results/planner_check_issue26)
"""
import csv
import statistics
import sys
from pathlib import Path

SETTINGS = [("t6", "k=3 t=6 (as run)"), ("t0", "critic alone (t=0)"), ("T2", "temperature 2"),
            ("k8", "k=8"), ("T2k8", "k=8, temperature 2")]


def summary(runs, name, setting):
    """The summary file of one check in either layout, or None (setting None: NAME whole)."""
    check = name if setting is None else f"{name}_{setting}"
    for path in (runs / check / "planner_check_summary.csv", runs / f"{check}_summary.csv"):
        if path.exists():
            return path
    return None


def read(path):
    with open(path) as f:
        return next(csv.DictReader(f))


def main():
    args = sys.argv[1:]
    positions = bool(args) and args[0] == "--positions"
    if positions:
        args = args[1:]
    if len(args) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    runs, names = Path(args[0]), args[1:]
    if positions:
        return position_table(runs, names)
    print("| checkpoint | " + " | ".join(label for _, label in SETTINGS) +
          " | rank_real (t=6) | gain_real (t=6) |")
    print("|---" * (len(SETTINGS) + 3) + "|")
    gains = {s: [] for s, _ in SETTINGS}
    for name in names:
        cells = []
        for setting, _ in SETTINGS:
            path = summary(runs, name, setting)
            if path is None:
                cells.append("-")
                continue
            row = read(path)
            gains[setting].append(float(row["gain"]))
            cells.append(f"{float(row['gain']):+.3f} +- {float(row['gain_se']):.3f}")
        t6 = summary(runs, name, "t6")
        extra = ["-", "-"]
        if t6 is not None:
            row = read(t6)
            extra = [f"{float(row['rank_real']):+.2f}",
                     f"{float(row['gain_real']):+.3f} +- {float(row['gain_real_se']):.3f}"]
        print(f"| {name} | " + " | ".join(cells + extra) + " |")
    means = []
    for setting, _ in SETTINGS:
        g = gains[setting]
        if len(g) >= 2:
            means.append(f"{statistics.mean(g):+.3f} (sd {statistics.stdev(g):.3f}, n={len(g)})")
        elif g:
            means.append(f"{g[0]:+.3f} (n=1)")
        else:
            means.append("-")
    print("| mean over checkpoints | " + " | ".join(means) + " | | |")
    horizon_table(runs, names)
    pickers_table(runs, names)
    return 0


PICKERS = [("planner", "planner (imagined CQ)"), ("critic_q", "critic alone"),
           ("real_cq", "real CQ"), ("real_return", "real return")]
PICKER_SETTINGS = [("t6", "k=3 t=6"), ("k8", "k=8"), ("mean", "k=3 t=6, mean continuations")]


def candidate_rows(runs, name, setting):
    """The per-candidate rows of one check in either layout, or None (setting None: NAME whole).
    A check still being written ends in a partial step (a cut row, or fewer candidates than k):
    it is left out."""
    check = name if setting is None else f"{name}_{setting}"
    for path in (runs / check / "planner_check.csv", runs / f"{check}.csv"):
        if path.exists():
            with open(path) as f:
                rows = [r for r in csv.DictReader(f) if None not in r.values()]
            if rows:
                def step_of(r):
                    return r["episode"], r["step"]
                k = sum(step_of(r) == step_of(rows[0]) for r in rows)
                tail = sum(step_of(r) == step_of(rows[-1]) for r in rows)
                if tail < k:
                    rows = rows[:-tail]
            return rows
    return None


def mean_se(values):
    return statistics.mean(values), statistics.stdev(values) / len(values) ** 0.5


def pickers_table(runs, names):
    """Per checkpoint and setting, from the per-candidate rows: what each picker's choice gains
    against a random candidate, and the planner's and the real return's choice against the
    critic alone's on the same step (paired)."""
    lines = []
    for name in names:
        for setting, label in PICKER_SETTINGS:
            rows = candidate_rows(runs, name, setting)
            if not rows or "critic_q" not in rows[0]:
                continue
            steps = {}
            for r in rows:
                steps.setdefault((r["episode"], r["step"]), []).append(r)
            gains = {key: [] for key, _ in PICKERS}
            paired = {"planner": [], "real_return": []}
            for cands in steps.values():
                value = [float(c["value"]) for c in cands]
                mean = statistics.mean(value)
                best = {key: value[max(range(len(cands)), key=lambda i: float(cands[i][key]))]
                        for key in ("critic_q", "real_cq", "real_return")}
                best["planner"] = value[[c["chosen"] for c in cands].index("1")]
                for key in gains:
                    gains[key].append(best[key] - mean)
                for key in paired:
                    paired[key].append(best[key] - best["critic_q"])
            cells = [f"{m:+.3f} +- {se:.3f}" for m, se in
                     (mean_se(gains[key]) for key, _ in PICKERS)]
            cells += [f"{m:+.3f} +- {se:.3f}" for m, se in
                      (mean_se(paired[key]) for key in ("planner", "real_return"))]
            lines.append(f"| {name}, {label} | {len(steps)} | " + " | ".join(cells) + " |")
    if not lines:
        return
    print("\nOn the same candidates, what each way to pick one gains against a random candidate "
          "(value units, mean +- standard error over the scored steps), and the planner's and the "
          "real return's pick against the critic alone's, step by step:\n")
    print("| checkpoint, setting | steps | " + " | ".join(label for _, label in PICKERS) +
          " | planner - critic | real return - critic |")
    print("|---" * (len(PICKERS) + 4) + "|")
    print("\n".join(lines))


def horizon_table(runs, names):
    rows = []
    for name in names:
        path = summary(runs, name, "t6")
        row = read(path) if path is not None else {}
        steps = sorted(int(k[len("latent_mse_h"):]) for k in row if k.startswith("latent_mse_h")
                       and not k.endswith("_se"))
        if steps:
            rows.append((name, row, steps))
    if not rows:
        return
    horizon = max(len(steps) for _, _, steps in rows)
    print("\nImagined latent MSE / MSE of \"nothing changes\" (ratio; below 1: the model predicts "
          "better than no change), per horizon step, as run:\n")
    print("| checkpoint | " + " | ".join(f"h={h}" for h in range(1, horizon + 1)) + " |")
    print("|---" * (horizon + 1) + "|")
    for name, row, steps in rows:
        cells = []
        for h in range(1, horizon + 1):
            if h not in steps:
                cells.append("-")
                continue
            model, still = float(row[f"latent_mse_h{h}"]), float(row[f"still_mse_h{h}"])
            cells.append(f"{model:.4f} / {still:.4f} ({model / still:.2f})")
        print(f"| {name} | " + " | ".join(cells) + " |")


POSITION_STEPS = (1, 3, 6)


def position_table(runs, names):
    """The imagination in latent space and in the world, per checkpoint (--positions)."""
    def cell(row, key):
        return f"{float(row[key]):.3f} +- {float(row[key + '_se']):.3f}" if key in row else "-"

    print("| checkpoint | steps | latent MSE / no change, h=" + ", ".join(map(str, POSITION_STEPS))
          + " | position error (m), h=1 | h=3 | h=6 | the probe's own (m), h=1 | h=3 | h=6 "
          "| probe MSE (held out) |")
    print("|---" * 10 + "|")
    missing = 0
    for name in names:
        path = summary(runs, name, None)
        if path is None or "position_error_h1" not in read(path):
            print(f"{name}: no check with the position probe", file=sys.stderr)
            missing += 1
            continue
        row = read(path)
        ratios = ", ".join(
            f"{float(row[f'latent_mse_h{h}']) / float(row[f'still_mse_h{h}']):.2f}"
            if f"latent_mse_h{h}" in row else "-" for h in POSITION_STEPS)
        cells = [cell(row, f"position_error_h{h}") for h in POSITION_STEPS]
        cells += [cell(row, f"probe_position_error_h{h}") for h in POSITION_STEPS]
        print(f"| {name} | {int(float(row['steps']))} | {ratios} | " + " | ".join(cells) +
              f" | {cell(row, 'probe_mse')} |")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
