#!/usr/bin/env python3
"""scripts/imagination_table.py on a made-up spec: returns over the seeds that reached the end
only (a seed cut short is left out), at 25k / 50k as prospec_grid.py takes them, the latent ratio
and position error from the imagination checks, the pick's gain with its standard error combined
from the checks' (sqrt(sum se^2) / n), the best candidate's gain against noise alone (k counted
from the per-candidate rows in --per-check); a check the spec names but that is missing is one line on
stderr, exit 1. Then the committed spec: every row it names is committed, so the tables in
docs/studies/imagination.md recompute."""
import csv
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TABLE = os.path.join(ROOT, "scripts", "imagination_table.py")


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def main():
    failures = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what, flush=True)
        if not ok:
            failures.append(what)

    with tempfile.TemporaryDirectory() as tmp:
        evals = []
        # Seeds 1 and 2 reach 100k (800 and 900 at the end); seed 3 stops at 50k.
        for seed, end, final in ((1, 100000, 800.0), (2, 100000, 900.0), (3, 50000, 10.0)):
            for steps in range(0, end + 1, 25000):
                ret = final if steps == end else steps / 1000.0 + seed
                evals.append({"task": "walker_walk", "variant": "v", "seed": seed,
                              "env_steps": steps, "eval_return": ret, "policy_return": ret,
                              "planner_return": "nan"})
        write_csv(os.path.join(tmp, "summary.csv"), evals)
        checks = os.path.join(tmp, "checks")
        os.makedirs(os.path.join(checks, "b"))
        write_csv(os.path.join(checks, "a_summary.csv"),
                  [{"gain": 0.3, "gain_se": 0.3, "gain_oracle": 1.0, "value_noise": 1.0, "pick_distance": 1.0, "latent_mse_h1": 0.5,
                    "still_mse_h1": 1.0, "latent_mse_h3": 1.0, "still_mse_h3": 1.0,
                    "latent_mse_h6": 3.0, "still_mse_h6": 1.0, "position_error_h1": 0.1,
                    "position_error_h6": 0.3}])
        write_csv(os.path.join(checks, "b", "planner_check_summary.csv"),
                  [{"gain": 0.1, "gain_se": 0.4, "gain_oracle": 2.0, "value_noise": 1.0, "pick_distance": 0.8, "latent_mse_h1": 1.5,
                    "still_mse_h1": 1.0, "latent_mse_h3": 2.0, "still_mse_h3": 1.0,
                    "latent_mse_h6": 1.0, "still_mse_h6": 1.0, "position_error_h1": 0.3,
                    "position_error_h6": 0.5}])
        spec = os.path.join(tmp, "spec.yaml")
        with open(spec, "w") as f:
            f.write(f"checks: {checks}\nend_env_steps: 100000\ntasks:\n  walker_walk:\n"
                    f"    v:\n      returns: {{summary: {tmp}/summary.csv, variant: v}}\n"
                    "      imagination: [a, b]\n      pick: [a, b]\n")
        r = subprocess.run([sys.executable, TABLE, spec], capture_output=True, text=True)
        rows = [l for l in r.stdout.splitlines() if l.startswith("| v |")]
        check(r.returncode == 0 and len(rows) == 1, f"one row: exit {r.returncode} {r.stderr}")
        cells = [c.strip() for c in rows[0].strip("|").split("|")] if rows else []
        # at 25k: 26 and 27; at 50k: 51 and 52; final 800 and 900 (sample sd 70.7); seed 3 out.
        check(cells[1:4] == ["26.5 +- 0.7 (2)", "51.5 +- 0.7 (2)", "850.0 +- 70.7 (2)"],
              f"returns over the two finished seeds: {cells[1:4]}")
        check(cells[5] == "1.00 (2), 1.50 (2), 2.00 (2)", f"latent ratios: {cells[5]}")
        check(cells[6:8] == ["0.200 +- 0.141 (2)", "0.400 +- 0.141 (2)"], f"positions {cells[6:8]}")
        check(cells[8] == "+0.200 +- 0.250 (2)", f"gain, SE sqrt(0.09 + 0.16) / 2: {cells[8]}")
        check(cells[9] == "1.500 +- 0.707 (2)", f"the best pick's gain {cells[9]}")
        # Noise alone, k = 3 equal candidates, 4 rollouts each: E[max of 3 normals] = 3 / (2
        # sqrt(pi)) = 0.8463 standard errors, a sample SE of 4 rollouts being c4 = 0.9213 of the
        # true one on average: the best's gain 1.0 is 1.0887 of it, 2.0 is 2.1773.
        check(cells[10] == "1.63 +- 0.77 (2)", f"the best's gain over noise alone {cells[10]}")
        check(cells[11] == "0.90 +- 0.14 (2)" and cells[12] == "-", f"pick_distance {cells[11:]}")

        # --per-check: k counted from the per-candidate rows (a: 3 per step, b: 2), so b's best
        # is measured against E[max of 2 normals] = 1 / sqrt(pi): 2.0 / (0.5642 / 0.9213) = 3.27.
        write_csv(os.path.join(checks, "a.csv"), [{"episode": 0, "step": s_, "candidate": c}
                                                  for s_ in (0, 4) for c in range(3)])
        write_csv(os.path.join(checks, "b", "planner_check.csv"),
                  [{"episode": 0, "step": 0, "candidate": c} for c in range(2)])
        r = subprocess.run([sys.executable, TABLE, "--per-check", checks], capture_output=True,
                           text=True)
        got = [l for l in r.stdout.splitlines() if l.startswith("| a |") or l.startswith("| b |")]
        check(r.returncode == 0 and got == ["| a | 3 | +0.300 +- 0.300 | 1.000 | 1.09 |",
                                            "| b | 2 | +0.100 +- 0.400 | 2.000 | 3.27 |"],
              f"--per-check: {got} {r.stderr}")

        with open(spec, "a") as f:
            f.write("      critic: [nonesuch]\n")
        r = subprocess.run([sys.executable, TABLE, spec], capture_output=True, text=True)
        check(r.returncode == 1 and len(r.stderr.strip().splitlines()) == 1 and
              "nonesuch" in r.stderr, f"a missing check is one line, exit 1: {r.stderr!r}")
    committed = os.path.join(ROOT, "docs", "results", "imagination_tables.yaml")
    r = subprocess.run([sys.executable, TABLE, committed], capture_output=True, text=True)
    check(r.returncode == 0 and r.stdout.count("**") == 6, f"the committed spec: {r.stderr!r}")
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
