#!/usr/bin/env python3
"""docs/RESULTS.md and the README against the committed rows (scripts/results_tables.py).

The committed pages: every generated block is what the rows give now, RESULTS.md has no table
outside a block, the headline's state figures agree with a reading of the summaries written
here from scratch (mean and sample SD of each finished seed's last evaluation), every figure of
the README's blocks is on the results page, neither page carries an issue number, a date or a
commit hash, and every study note exists and is linked from the results page.

On a copy of docs/results: the walker_walk pixel grid reads "not yet run" with no files, how far
it got with one seed running, and its figures once three seeds finished (the estimate of its
run time then gives way to the runs' own); a step profile file appears as its table; a page
whose block was edited by hand, a table typed outside a block and an unknown block all fail."""
import csv
import glob
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GEN = os.path.join(ROOT, "scripts", "results_tables.py")
RESULTS = os.path.join(ROOT, "docs", "RESULTS.md")
README = os.path.join(ROOT, "README.md")


def run(*args):
    return subprocess.run([sys.executable, GEN, *args], capture_output=True, text=True)


def finals(summary, task, variant):
    """Each seed's last evaluation, for the seeds whose last one is at 100k env steps or later."""
    last = {}
    with open(summary) as f:
        for r in csv.DictReader(f):
            if r["task"] == task and r["variant"] == variant:
                last[r["seed"]] = (int(r["env_steps"]), float(r["eval_return"]))
    return [v for steps, v in last.values() if steps >= 100000]


def blocks(text):
    return dict(re.findall(r"<!-- results_tables: ([\w-]+) -->\n(.*?)<!-- end results_tables -->",
                           text, re.S))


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

    r = run("--check", RESULTS, README)
    check(r.returncode == 0, f"RESULTS.md and README.md are what the rows give {r.stderr.strip()}")
    results, readme = open(RESULTS).read(), open(README).read()
    check(len(results.splitlines()) <= 400 and len(readme.splitlines()) <= 150,
          f"RESULTS.md {len(results.splitlines())} lines (<= 400), README.md "
          f"{len(readme.splitlines())} (<= 150)")

    # The state headline, read here from scratch.
    head = blocks(results)["state_headline"]
    means = []
    for task, summary in (("finger_spin", "state_suite"), ("cartpole_swingup", "state_suite"),
                          ("reacher_easy", "state_suite"), ("cheetah_run", "state_suite"),
                          ("walker_walk", "learning_state"), ("ball_in_cup_catch", "state_suite")):
        v = finals(os.path.join(ROOT, "docs", "results", f"{summary}_summary.csv"), task, "prospec")
        cell = f"{statistics.mean(v):.1f} +- {statistics.stdev(v):.1f} ({len(v)})"
        check(f"| {task} | {cell} |" in head, f"{task}: ProSpec {cell}")
        means.append(statistics.mean(v))
    mean = f"{statistics.mean(means):.1f}"
    check(f"| **mean of the six** | **{mean}** |" in head, f"ProSpec's six-task mean {mean}")

    # The README's figures are on the results page.
    numbers = set()
    for body in blocks(readme).values():
        numbers |= set(re.findall(r"\d+\.\d+|\d{3,}", body))
    missing = sorted(n for n in numbers if n not in results)
    check(numbers and not missing, f"{len(numbers)} README figures, each on the results page "
                                   f"(missing: {missing})")
    for name, text in (("README.md", readme), ("docs/RESULTS.md", results)):
        found = re.findall(r"[Ii]ssue \d+|\b20\d\d-\d\d-\d\d\b|\b(?=[0-9a-f]*\d)(?=[0-9a-f]*[a-f])"
                           r"[0-9a-f]{7,40}\b", text)
        check(not found, f"{name}: no issue number, date or commit hash ({found})")
    notes = sorted(glob.glob(os.path.join(ROOT, "docs", "studies", "*.md")))
    unlinked = [os.path.basename(n) for n in notes if f"(studies/{os.path.basename(n)})" not in results]
    check(len(notes) > 10 and not unlinked, f"{len(notes)} study notes, each linked from "
                                            f"RESULTS.md (not: {unlinked})")
    links = re.findall(r"\]\(((?:studies|results)/[^)#]+)", results)
    dead = [l for l in links if not os.path.exists(os.path.join(ROOT, "docs", l))]
    check(not dead, f"RESULTS.md's {len(links)} links to notes and pictures resolve ({dead})")

    with tempfile.TemporaryDirectory() as tmp:
        shutil.copytree(os.path.join(ROOT, "docs", "results"), os.path.join(tmp, "docs", "results"))
        shutil.copytree(os.path.join(ROOT, "docs", "soak_issue12"),
                        os.path.join(tmp, "docs", "soak_issue12"))
        res = os.path.join(tmp, "docs", "results")
        for p in glob.glob(os.path.join(res, "pixels_walker*")) + glob.glob(
                os.path.join(res, "step_profile_*")):
            shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)

        def show(name):
            r = run("--root", tmp, "--print", name)
            return r.stdout if r.returncode == 0 else f"exit {r.returncode}: {r.stderr}"

        check("| walker_walk | not yet run | not yet run |" in show("pixels_headline"),
              "no pixels_walker files: walker_walk from pixels is 'not yet run'")
        times = show("run_times")
        check("| walker_walk from pixels, ProSpec | not yet run |" in times and "(estimate)" in times,
              "no runs: the run time is 'not yet run', with the estimate beside it")
        check("Not yet run" in show("step_profiles"), "no step profile: 'not yet run'")

        # One seed running, at 40k env steps.
        rows = [{"task": "walker_walk", "variant": "prospec", "seed": 1, "env_steps": s,
                 "eval_return": s / 100, "policy_return": s / 100, "planner_return": "nan"}
                for s in range(0, 40001, 5000)]
        write_csv(os.path.join(res, "pixels_walker_summary.csv"), rows)
        check("| walker_walk | running: 1 seed(s), at most 40000 env steps |"
              in show("pixels_headline"), "one seed at 40k: how far it got")

        # Three seeds finished, with their run archives.
        rows, finals_ = [], {1: 600.0, 2: 700.0, 3: 830.0}
        for seed, final in finals_.items():
            for s in range(0, 100001, 5000):
                rows.append({"task": "walker_walk", "variant": "prospec", "seed": seed,
                             "env_steps": s, "eval_return": final if s == 100000 else s / 200,
                             "policy_return": 0, "planner_return": "nan"})
            run_dir = os.path.join(res, "pixels_walker_runs", "walker_walk", "prospec", f"s{seed}")
            os.makedirs(run_dir)
            with open(os.path.join(run_dir, "status.json"), "w") as f:
                json.dump({"state": "done", "wall_s": 36000.0 + 60 * seed}, f)
            write_csv(os.path.join(run_dir, "train.csv"),
                      [{"episode": e, "env_steps": 1000 * e, "agent_steps_per_s": 1.25}
                       for e in range(1, 6)])
        write_csv(os.path.join(res, "pixels_walker_summary.csv"), rows)
        cell = f"{statistics.mean(finals_.values()):.1f} +- {statistics.stdev(finals_.values()):.1f} (3)"
        check(f"| walker_walk | {cell} | not yet run |" in show("pixels_headline"),
              f"three finished seeds: {cell} (sample SD)")
        times = show("run_times")
        check("| walker_walk from pixels, ProSpec | 10h01m-10h03m | 3 | 0.80 |" in times
              and "(estimate)" not in times, "their run times replace the estimate")
        check(re.search(r"\| walker_walk \| [^|]+ \| [^|]+ \| " + re.escape(cell) + " \|",
                        show("readme_headline")) is not None, "the README's table takes them too")

        # A step profile as prospec_train writes it (step_profile.h's table()).
        with open(os.path.join(res, "step_profile_main_t1.txt"), "w") as f:
            f.write("step profile: walker_walk from pixels, 60 agent steps from 1120 env steps, "
                    "learner threads 1, acting threads 1\n"
                    "part                                             ms/step  % of step  calls/step\n"
                    f"{'step':<46} {812.5:9.2f} {100.0:8.1f} {1.0:11.2f}\n"
                    f"{'  act':<46} {3.1:9.2f} {0.4:8.1f} {1.0:11.2f}\n"
                    f"{'    plan_or_policy':<46} {1.3:9.2f} {0.2:8.1f} {1.0:11.2f}\n"
                    f"{'update':<46} {790.0:9.2f} {97.2:8.1f} {1.0:11.2f}\n"
                    f"{'  critic':<46} {600.0:9.2f} {73.8:8.1f} {1.0:11.2f}\n"
                    f"{'    target':<46} {400.0:9.2f} {49.2:8.1f} {1.0:11.2f}\n"
                    f"{'      deep':<46} {10.0:9.2f} {1.2:8.1f} {1.0:11.2f}\n")
        with open(os.path.join(res, "step_profile_main_t2.txt"), "w") as f:
            f.write("step profile: walker_walk from pixels, 60 agent steps from 1120 env steps, "
                    "learner threads 2, acting threads 1\n"
                    "part                                             ms/step  % of step  calls/step\n"
                    f"{'step':<46} {500.0:9.2f} {100.0:8.1f} {1.0:11.2f}\n"
                    f"{'update':<46} {480.0:9.2f} {96.0:8.1f} {1.0:11.2f}\n")
        prof = show("step_profiles")
        check("| step | 812.50 | 100.0 | 500.00 | 100.0 |" in prof
              and "| update | 790.00 | 97.2 | 480.00 | 96.0 |" in prof
              and "| &nbsp;&nbsp;act | 3.10 | 0.4 | - | - |" in prof
              and "| &nbsp;&nbsp;&nbsp;&nbsp;target | 400.00 | 49.2 | - | - |" in prof
              and "plan_or_policy" not in prof and "deep" not in prof
              and "learner threads 2" in prof and "60 agent steps" in prof,
              "step profiles side by side: the step's parts to depth 1, the update's to depth 2")

        # The pixel pick control: two finished seeds a variant and one running.
        check("Not yet run" in show("pick_control") or "running" in show("pick_control"),
              "the pick control before or while its runs go")
        rows = []
        for variant, finals_ in (("prospec", (300.0, 320.0)), ("random_pick", (200.0, 210.0)),
                                 ("prospec_np", (250.0, 260.0))):
            for seed, final in enumerate(finals_, start=1):
                for st in range(0, 30001, 5000):
                    rows.append({"task": "cartpole_swingup", "variant": variant, "seed": seed,
                                 "env_steps": st, "eval_return": final if st == 30000 else st / 100,
                                 "policy_return": 0, "planner_return": "nan"})
        rows += [{"task": "cartpole_swingup", "variant": "prospec", "seed": 3, "env_steps": 0,
                  "eval_return": 10.0, "policy_return": 0, "planner_return": "nan"}]
        write_csv(os.path.join(res, "pixels_cartpole_pick_summary.csv"), rows)
        pick = show("pick_control")
        check("| ProSpec (the pick by CQ) | 2 | 1 | 250.0 +- 0.0 (2) | 310.0 +- 14.1 (2) |" in pick
              and "ProSpec - random-pick (one of the same k at random) at 30k: +105.0, exact "
                  "permutation p = 0.333 (2 and 2 seeds)" in pick,
              "the pick control: the finished seeds, and the exact permutation test")

        page = os.path.join(tmp, "page.md")
        good = "x\n<!-- results_tables: ablation -->\n<!-- end results_tables -->\n"
        with open(page, "w") as f:
            f.write(good)
        r = run("--root", tmp, "--write", page)
        text = open(page).read()
        check(r.returncode == 0 and "| ProSpec-MLP |" in text, "--write fills a block")
        with open(page, "w") as f:
            f.write(text.replace("| ProSpec-MLP | ", "| ProSpec-MLP | 1", 1))
        r = run("--root", tmp, "--check", page)
        check(r.returncode == 1 and "differs from the rows" in r.stderr, "an edited block fails")
        with open(os.path.join(tmp, "RESULTS.md"), "w") as f:
            f.write(text + "\n| typed | by hand |\n|---|---|\n")
        r = run("--root", tmp, "--check", os.path.join(tmp, "RESULTS.md"))
        check(r.returncode == 1 and "outside the generated blocks" in r.stderr,
              "a table typed outside the blocks fails")
        with open(page, "w") as f:
            f.write("<!-- results_tables: nonesuch -->\n<!-- end results_tables -->\n")
        r = run("--root", tmp, "--check", page)
        check(r.returncode == 1 and "nonesuch" in r.stderr, "an unknown block fails")
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
