#!/usr/bin/env python3
"""The experiment runner (scripts/prospec_grid.py) on a tiny grid: --variants runs only the runs
it names (an unknown name is refused); killed with SIGKILL while a run is half done, it resumes
where that run's last checkpoint was; the resumed run's evaluations equal an uninterrupted
run's, no evaluation row is doubled, and the summary's rows are the per-run eval.csv rows.
The curve averages seeds at the step each evaluation was due, however far a resume shifted it.
Archived and restored into an empty directory (as on a new machine), the finished runs are
skipped by `run` and summarised as before; restored from the summary.csv alone, likewise, with
the runs that had not finished left to start again; a longer grid's runs restored as a shorter
one's first part (`restore --first-part`), those with shifted evaluations left out.

  test_prospec_grid.py --trainer PATH/prospec_train
"""
import argparse
import csv
import importlib.util
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GRID = os.path.join(ROOT, "scripts", "prospec_grid.py")
STEPS = 4000  # cartpole, action repeat 8: 500 agent steps, 4 episodes


def write_grid(path, name, variants):
    lines = [f"name: {name}", "obs: state", "profile: test/tools/tiny_profile.yaml",
             "tasks: [cartpole_swingup]", "seeds: [3]",
             f"set: [train.total_env_steps={STEPS}, train.checkpoint_every_env_steps=1000]",
             "variants:"] + [f"  {v}: {o}" for v, o in variants.items()]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def run(args, grid, out, *extra, **kw):
    return subprocess.Popen([sys.executable, GRID, "run", grid, "--out", out, "--trainer",
                             args.trainer, "--poll", "0.2", "--report-every", "5"] + list(extra),
                            **kw)


def last_steps(run_dir):
    try:
        r = rows(os.path.join(run_dir, "train.csv"))
        return int(r[-1]["env_steps"]) if r else 0
    except (OSError, KeyError):
        return 0


def curve_of_shifted_seeds(check):
    # Seed 1 resumed mid-episode, so its evaluations ran 416 env steps late; seed 2 stopped early.
    spec = importlib.util.spec_from_file_location("prospec_grid", GRID)
    grid = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(grid)

    def ev(pairs):
        return [{"env_steps": s, "eval_return": r} for s, r in pairs]

    one = grid.scheduled(ev([(0, 10.0), (5000, 20.0), (10416, 40.0), (15416, 80.0)]))
    two = grid.scheduled(ev([(0, 30.0), (5000, 40.0), (10000, 60.0)]))
    points = grid.curve_points([one, two])
    check(list(points) == [0, 5000, 10000, 15000], f"due steps {list(points)}")
    check(points[10000][0] == 50.0 and points[10000][2] == 2, f"10416 and 10000 averaged: "
          f"{points[10000]}")
    check(points[15000][0] == 80.0 and points[15000][2] == 1, f"one seed at 15000: "
          f"{points[15000]}")
    check(grid.at_step(ev([(0, 1.0), (5000, 2.0), (25416, 3.0)]), 25000) == 3.0,
          "the 25k return is the evaluation due at 25k")


def grid_tool(*argv):
    return subprocess.run([sys.executable, GRID] + list(argv), capture_output=True, text=True)


def checked_before_running(args, check, tmp):
    # A misspelt key and a renamed one are refused by `check`, each in one line naming its
    # variant and key; the good variant passes; nothing is written anywhere.
    grid = os.path.join(tmp, "typos.yaml")
    write_grid(grid, "typos", {"good": "[]", "misspelt": "[sac.batchsize=64]",
                               "renamed": "[sac.actor_update_freq=2]"})
    before = sorted(os.listdir(tmp))
    r = subprocess.run([sys.executable, GRID, "check", grid, "--trainer", args.trainer],
                       capture_output=True, text=True)
    lines = r.stdout.strip().splitlines()
    check(r.returncode == 1 and len(lines) == 3, f"check: exit {r.returncode}, {lines}")
    check(any("misspelt" in l and "sac.batchsize" in l for l in lines) and
          any("renamed" in l and "sac.actor_update_every_updates" in l for l in lines) and
          not any("/good:" in l for l in lines), "each refused variant named with its key")
    check(lines[-1:] == ["check: 1 of 3 runs set up, 2 refused"], f"summary line {lines[-1:]}")
    check(sorted(os.listdir(tmp)) == before and not os.path.exists(os.path.join(ROOT, "runs",
                                                                              "grid_typos")),
          "check wrote nothing")
    good = os.path.join(tmp, "good")
    os.makedirs(good)
    write_grid(os.path.join(good, "one.yaml"), "one", {"prospec": "[]"})
    r = subprocess.run([sys.executable, GRID, "check", good, "--trainer", args.trainer],
                       capture_output=True, text=True)
    check(r.returncode == 0 and r.stdout.strip() == "check: 1 of 1 runs set up",
          f"a directory of grids: {r.stdout.strip()!r}")


def restored_and_skipped(args, check, tmp, grid, out, results):
    archive = os.path.join(tmp, "archive")
    check(grid_tool("archive", out, archive).returncode == 0, "archive")
    check(not os.path.exists(os.path.join(archive, "cartpole_swingup", "prospec", "s3",
                                          "checkpoint")), "the archive holds no checkpoint")
    again = os.path.join(tmp, "restored")
    r = grid_tool("restore", grid, archive, "--out", again)
    check(r.returncode == 0 and "2 finished runs" in r.stdout, f"restore: {r.stdout.strip()}")
    began = time.time()
    proc = run(args, grid, again, stdout=subprocess.PIPE, text=True)
    log, _ = proc.communicate(timeout=120)
    check(proc.returncode == 0 and "2 already done" in log, "run skips the restored runs")
    check(not os.path.exists(os.path.join(again, "cartpole_swingup", "prospec", "s3",
                                          "run.log")), "no trainer started")
    mine = {r["variant"]: r for r in rows(os.path.join(again, "results.csv"))}
    check(all(mine[v]["final_mean"] == results[v]["final_mean"] and
              mine[v]["wall_s_total"] == results[v]["wall_s_total"] for v in results),
          "restored results equal the original's, wall time included")

    # From the summary.csv alone; one run cut short there is left to start again.
    summary = rows(os.path.join(out, "summary.csv"))
    cut = [r for r in summary if not (r["variant"] == "prospec_np" and int(r["env_steps"]) > 2000)]
    legacy = os.path.join(tmp, "summary.csv")
    with open(legacy, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(summary[0]))
        w.writeheader()
        w.writerows(cut)
    third = os.path.join(tmp, "from_summary")
    r = grid_tool("restore", grid, legacy, "--out", third)
    check(r.returncode == 0 and "1 finished runs" in r.stdout and "prospec_np/s3" in r.stdout,
          f"restore from summary.csv: {r.stdout.strip()}")
    s = grid_tool("summarize", third)
    check(s.returncode == 0 and "restored from committed evaluation rows" in s.stdout,
          "the summary says which runs carry no train.csv")
    mine = {r["variant"]: r for r in rows(os.path.join(third, "results.csv"))}
    check(mine["prospec"]["final_mean"] == results["prospec"]["final_mean"] and
          mine["prospec_np"]["complete"] == "0", "its returns, and the cut run not finished")
    bad = grid_tool("restore", grid, os.path.join(tmp, "nonesuch"), "--out", third)
    check(bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1,
          f"a missing source is one line, exit 2: {bad.stderr.strip()}")


def first_part_restored(check, tmp):
    """`restore --first-part`: a longer grid's finished runs as a shorter grid's, their rows up to
    its env steps; a run whose evaluations a resume shifted off the schedule is left to run."""
    archive = os.path.join(tmp, "longer")
    for seed, steps in ((3, (0, 2000, 4000, 6000)), (4, (0, 2528, 4528, 6528))):
        d = os.path.join(archive, "cartpole_swingup", "prospec", f"s{seed}")
        os.makedirs(d)
        with open(os.path.join(d, "eval.csv"), "w") as f:
            f.write("env_steps,mean_return\n" + "".join(f"{st},{st / 10}\n" for st in steps))
        with open(os.path.join(d, "train.csv"), "w") as f:
            f.write("episode,env_steps,return\n"
                    + "".join(f"{e},{1000 * e},{e}.5\n" for e in range(1, 7)))
        with open(os.path.join(d, "status.json"), "w") as f:
            f.write('{"state": "done", "wall_s": 99.0}')
    grid = os.path.join(tmp, "shorter.yaml")
    write_grid(grid, "shorter", {"prospec": "[]"})
    with open(grid) as f:
        text = f.read().replace("seeds: [3]", "seeds: [3, 4]")
    with open(grid, "w") as f:
        f.write(text)
    out = os.path.join(tmp, "shorter_out")
    r = grid_tool("restore", grid, archive, "--out", out, "--first-part")
    check(r.returncode == 0 and "1 finished runs" in r.stdout and "prospec/s4" in r.stdout,
          f"restore --first-part: {r.stdout.strip()}")
    run3 = os.path.join(out, "cartpole_swingup", "prospec", "s3")
    check([x["env_steps"] for x in rows(os.path.join(run3, "eval.csv"))] == ["0", "2000", "4000"]
          and rows(os.path.join(run3, "train.csv"))[-1]["env_steps"] == str(STEPS),
          "its rows up to the shorter grid's env steps")
    with open(os.path.join(run3, "status.json")) as f:
        status = f.read()
    check('"first_part_to_env_steps": 4000' in status and "wall_s" not in status,
          "its status says so, without the longer run's wall time")
    check(not os.path.exists(os.path.join(out, "cartpole_swingup", "prospec", "s4")),
          "the shifted run is not taken")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--trainer", required=True)
    args = parser.parse_args()
    tmp = tempfile.mkdtemp(prefix="prospec_grid_test_")
    failures = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what, flush=True)
        if not ok:
            failures.append(what)

    curve_of_shifted_seeds(check)

    # 1. An uninterrupted reference run: the first variant of a two-variant grid, picked with
    # --variants (the other must not start); a name not in the grid is refused, changing nothing.
    grid = os.path.join(tmp, "grid.yaml")
    write_grid(grid, "killed", {"prospec": "[]", "prospec_np": "[prospec.planner_enabled=false]"})
    ref_out = os.path.join(tmp, "ref")
    bad = run(args, grid, ref_out, "--variants", "prospec,nonesuch", stderr=subprocess.PIPE,
              text=True)
    _, err = bad.communicate(timeout=60)
    check(bad.returncode == 2 and "nonesuch" in err and len(err.strip().splitlines()) == 1
          and not os.path.exists(ref_out), f"an unknown variant is one line, exit 2: {err!r}")
    check(run(args, grid, ref_out, "--variants", "prospec").wait(timeout=600) == 0,
          "reference grid finishes")
    ref_eval = rows(os.path.join(ref_out, "cartpole_swingup", "prospec", "s3", "eval.csv"))
    check(len(ref_eval) == STEPS // 1000 + 1, f"reference has {STEPS // 1000 + 1} evaluations")
    check(not os.path.exists(os.path.join(ref_out, "cartpole_swingup", "prospec_np")),
          "the variant not selected did not start")

    # 2. The whole two-run grid, killed (SIGKILL, runner and trainer) half-way.
    out = os.path.join(tmp, "killed")
    first = os.path.join(out, "cartpole_swingup", "prospec", "s3")
    began = time.time()
    proc = run(args, grid, out, start_new_session=True)
    deadline = time.time() + 600
    while time.time() < deadline and last_steps(first) < 2500 and proc.poll() is None:
        time.sleep(0.1)
    check(proc.poll() is None, "the grid was still running when killed")
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    killed_at = last_steps(first)
    check(os.path.isdir(os.path.join(first, "checkpoint")) and 0 < killed_at < STEPS,
          f"killed mid-run at {killed_at} env steps with a checkpoint on disk")

    # 3. Resumed: the same command finishes the grid.
    check(run(args, grid, out).wait(timeout=600) == 0, "resumed grid finishes")
    elapsed = time.time() - began
    log = open(os.path.join(first, "run.log")).read()
    check("resumed from" in log, "the killed run resumed from its checkpoint")
    got = rows(os.path.join(first, "eval.csv"))
    steps = [int(r["env_steps"]) for r in got]
    check(steps == sorted(set(steps)), f"no evaluation doubled or out of order: {steps}")
    check([(r["env_steps"], r["mean_return"]) for r in got] ==
          [(r["env_steps"], r["mean_return"]) for r in ref_eval],
          "resumed evaluations equal the uninterrupted run's")
    for variant in ("prospec", "prospec_np"):
        d = os.path.join(out, "cartpole_swingup", variant, "s3")
        status = open(os.path.join(d, "status.json")).read()
        check('"done"' in status, f"{variant} done")

    # 4. The summary is the per-run CSVs.
    summary = rows(os.path.join(out, "summary.csv"))
    for variant in ("prospec", "prospec_np"):
        mine = [(r["env_steps"], float(r["eval_return"])) for r in summary
                if r["variant"] == variant]
        theirs = [(r["env_steps"], float(r["mean_return"]))
                  for r in rows(os.path.join(out, "cartpole_swingup", variant, "s3", "eval.csv"))]
        check(mine == theirs, f"summary rows of {variant} equal its eval.csv")
    results = {r["variant"]: r for r in rows(os.path.join(out, "results.csv"))}
    check(abs(float(results["prospec"]["final_mean"]) - float(got[-1]["mean_return"])) < 1e-9,
          "results' final return is the last evaluation's")
    check(float(results["prospec"]["final_planner_mean"]) ==
          float(got[-1]["planner_mean_return"]), "the planner-on figure is recorded")
    # Run time: the runs' wall times summed (the killed segment's is lost with its runner); one
    # job at a time, so above zero and at most the runner invocations' own time.
    total = sum(float(r["wall_s_total"]) for r in results.values())
    check(0 < total <= elapsed, f"run time in all {total:.0f} s, runners took {elapsed:.0f} s")
    check("Run time:" in open(os.path.join(out, "results.md")).read(), "results.md gives it")
    if shutil.which("gnuplot"):
        check(os.path.getsize(os.path.join(out, "cartpole_swingup.png")) > 1000, "curve plotted")

    # 5. Archived, then restored into an empty directory: nothing runs again, same figures.
    restored_and_skipped(args, check, tmp, grid, out, results)
    # 6. Checked before running.
    checked_before_running(args, check, tmp)
    # 7. A longer grid's runs as a shorter one's first part.
    first_part_restored(check, tmp)
    if failures:
        print(f"{len(failures)} check(s) failed; files kept in {tmp}")
        return 1
    shutil.rmtree(tmp)
    return 0


if __name__ == "__main__":
    sys.exit(main())
