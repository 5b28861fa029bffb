#!/usr/bin/env python3
"""imagination_table: issue 26's table per task, variant by variant, from committed rows only.

  scripts/imagination_table.py SPEC.yaml      (docs/results/imagination_tables.yaml)
  scripts/imagination_table.py --per-check DIR [ROLLOUTS]   (every pick check in DIR)

The spec names, per task and variant, where each figure comes from:

  checks: docs/results/planner_check_issue26   # prospec_planner_check outputs
  tasks:
    walker_walk:
      ProSpec:
        returns: {summary: docs/results/learning_state_summary.csv, variant: prospec}
        imagination: [position_walker_walk_prospec_s1_100000, ...]   # checks at one checkpoint
        pick: [walker_prospec_s1_100k_t6, ...]                        # k = 3, t = 6 as run
        critic: [...]                                                 # the same, t = 0

and the table gives, per variant: the returns at 25k / 50k / 100k env steps and the AUC (mean +-
sample standard deviation over the seeds that reached the grid's end; prospec_grid.py's own
definitions), the imagined latent MSE over that of "nothing changes" at horizon steps 1, 3 and 6
(mean of the checks' ratios), the imagined position error at steps 1 and 6 (metres, mean over the
checks), the pick's gain against a random candidate (value units; mean over the checks, standard
error combined from theirs), the best candidate's gain (what any pick could gain at most) and
that over what the rollouts' noise alone would give it were the candidates' values all equal
(noise_only_best; 1: nothing to choose from), pick_distance, and the same gain scored by the
critic alone (t = 0). The spec's pick_k and value_rollouts (3 and 4) are those of its pick checks.
Each cell says over how many seeds or checks it is (n); "-" where nothing was measured.
"""
import csv
import math
import os
import sys
from pathlib import Path

import yaml

# Beside this script (its directory is on the path when it runs):
import planner_check_table as checks_table  # where a check's files are, in either layout
import prospec_grid as grid  # the returns' definitions (at_step, area_under_curve, mean_std)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class TableError(Exception):
    pass


def seed_curves(summary, task, variant):
    """{seed: [evaluations]} of one task and variant from a grid's summary.csv."""
    curves = {}
    with open(os.path.join(ROOT, summary)) as f:
        for r in csv.DictReader(f):
            if r["task"] == task and r["variant"] == variant:
                curves.setdefault(int(r["seed"]), []).append(
                    {"env_steps": int(r["env_steps"]), "eval_return": float(r["eval_return"])})
    return curves


def check_summary(checks, name):
    """The one summary row of a check, in either layout; TableError naming it if absent."""
    path = checks_table.summary(Path(ROOT, checks), name, None)
    if path is None:
        raise TableError(f"no check summary {name} under {checks}")
    return checks_table.read(path)


def cell(values, digits, sd=True):
    values = [v for v in values if math.isfinite(v)]
    if not values:
        return "-"
    mean, std = grid.mean_std(values)
    spread = f" +- {std:.{digits}f}" if sd and len(values) > 1 else ""
    return f"{mean:.{digits}f}{spread} ({len(values)})"


def gain_cell(rows):
    """Mean of the checks' gains, its standard error combined from theirs."""
    if not rows:
        return "-"
    gains = [float(r["gain"]) for r in rows]
    se = math.sqrt(sum(float(r["gain_se"]) ** 2 for r in rows)) / len(rows)
    return f"{sum(gains) / len(gains):+.3f} +- {se:.3f} ({len(rows)})"


def returns_cells(spec, task, end_env_steps):
    if not spec:
        return ["-"] * 4
    curves = seed_curves(spec["summary"], task, spec["variant"])
    # A seed counts once it reached the end (the grids' last evaluation is at or just past it).
    done = [c for c in curves.values() if c and c[-1]["env_steps"] >= end_env_steps]
    cells = [cell([grid.at_step(c, m) for c in done], 1) for m in grid.MILESTONES]
    cells.append(cell([c[-1]["eval_return"] for c in done], 1))
    cells.append(cell([grid.area_under_curve(c) for c in done], 1))
    return cells


def expected_max_normal(k):
    """E[max of k independent standard normals] (0.8463 for k = 3), by quadrature."""
    step, total = 1e-3, 0.0
    for i in range(-8000, 8000):
        x = (i + 0.5) * step
        phi = math.exp(-x * x / 2) / math.sqrt(2 * math.pi)
        cdf = 0.5 * (1 + math.erf(x / math.sqrt(2)))
        total += x * k * phi * cdf ** (k - 1) * step
    return total


def noise_only_best(k, n, value_noise):
    """The best of k candidates' gain over their mean if their true values were equal and each
    were measured with the noise of n rollouts: E[max of k normals] x the true standard error,
    which the checks' value_noise (a mean of sample standard errors) estimates low by c4(n)."""
    c4 = math.sqrt(2 / (n - 1)) * math.gamma(n / 2) / math.gamma((n - 1) / 2)
    return expected_max_normal(k) * value_noise / c4


def variant_row(checks, task, variant, spec, end_env_steps, spec_defaults):
    cells = returns_cells(spec.get("returns"), task, end_env_steps)
    imagination = [check_summary(checks, n) for n in spec.get("imagination", [])]
    ratios = []
    for h in (1, 3, 6):
        ratios.append(cell([float(r[f"latent_mse_h{h}"]) / float(r[f"still_mse_h{h}"])
                            for r in imagination if f"latent_mse_h{h}" in r], 2, sd=False))
    cells.append(", ".join(ratios))
    for h in (1, 6):
        cells.append(cell([float(r[f"position_error_h{h}"]) for r in imagination
                           if f"position_error_h{h}" in r], 3))
    pick = [check_summary(checks, n) for n in spec.get("pick", [])]
    cells.append(gain_cell(pick))
    # The most any pick among the same candidates could gain (the best one's value): what the
    # candidates leave to choose from; and that against what it would be from the rollouts'
    # noise alone, were the k candidates' values all the same (1 = nothing to choose from).
    cells.append(cell([float(r["gain_oracle"]) for r in pick], 3))
    k, n = int(spec_defaults["pick_k"]), int(spec_defaults["value_rollouts"])
    cells.append(cell([float(r["gain_oracle"]) / noise_only_best(k, n, float(r["value_noise"]))
                       for r in pick], 2))
    cells.append(cell([float(r["pick_distance"]) for r in pick], 2))
    cells.append(gain_cell([check_summary(checks, n) for n in spec.get("critic", [])]))
    return f"| {variant} | " + " | ".join(cells) + " |"


def candidates_per_step(checks, name):
    rows = checks_table.candidate_rows(Path(ROOT, checks), name, None)
    if not rows:
        raise TableError(f"no per-candidate rows of {name} under {checks}")
    return sum((r["episode"], r["step"]) == (rows[0]["episode"], rows[0]["step"]) for r in rows)


def per_check(checks, rollouts):
    print("| check | k | pick gain +- SE | best pick's gain | best / noise alone |\n|---|---|---|---|---|")
    names = sorted({f[:-len("_summary.csv")] if f.endswith("_summary.csv") else f
                    for f in os.listdir(checks)
                    if f.endswith("_summary.csv") or
                    os.path.exists(os.path.join(checks, f, "planner_check_summary.csv"))})
    for name in names:
        r = check_summary(checks, name)
        noise = float(r.get("value_noise", "nan"))
        if not math.isfinite(noise):
            continue  # one rollout per value: no noise measured
        k = candidates_per_step(checks, name)
        ratio = float(r["gain_oracle"]) / noise_only_best(k, rollouts, noise)
        print(f"| {name} | {k} | {float(r['gain']):+.3f} +- {float(r['gain_se']):.3f} | "
              f"{float(r['gain_oracle']):.3f} | {ratio:.2f} |")


HEADER = ("| variant | return 25k | 50k | 100k | AUC | latent MSE / no change, h=1, 3, 6 | "
          "position error h=1 (m) | h=6 (m) | pick gain +- SE | best pick's gain | best / noise alone | "
          "pick_distance | "
          "critic alone (t=0) gain +- SE |")


def main():
    if len(sys.argv) not in (2, 3, 4) or (sys.argv[1] == "--per-check") != (len(sys.argv) > 2):
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    try:
        if sys.argv[1] == "--per-check":
            per_check(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 4)
            return 0
        with open(sys.argv[1]) as f:
            spec = yaml.safe_load(f)
        end = int(spec.get("end_env_steps", 100000))
        defaults = {"pick_k": spec.get("pick_k", 3), "value_rollouts": spec.get("value_rollouts", 4)}
        for task, variants in spec["tasks"].items():
            print(f"\n**{task}**\n\n{HEADER}\n" + "|---" * (HEADER.count("|") - 1) + "|")
            for variant, v in variants.items():
                print(variant_row(spec["checks"], task, variant, v, end, defaults))
    except (TableError, OSError, KeyError, ValueError, yaml.YAMLError) as e:
        print(f"imagination_table: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
