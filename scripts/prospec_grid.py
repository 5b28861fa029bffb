#!/usr/bin/env python3
"""prospec_grid: run a grid of prospec_train runs (tasks x variants x seeds) and summarise it.

  scripts/prospec_grid.py run GRID.yaml [--out DIR] [--jobs N] [--trainer PATH]
                                       [--tasks T,..] [--variants V,..] [--seeds S,..]
  scripts/prospec_grid.py summarize DIR
  scripts/prospec_grid.py status DIR
  scripts/prospec_grid.py archive DIR DEST
  scripts/prospec_grid.py restore GRID.yaml SOURCE [--out DIR] [--first-part]
  scripts/prospec_grid.py check GRID.yaml|DIR [...] [--trainer PATH]

A grid file (see grids/*.yaml) names the runs:

  name: walker_walk_state              # default output: runs/grid_<name>
  obs: state                           # pixels | state (prospec_train --obs)
  profile: config/profiles/cpu_state.yaml   # optional, relative to the repository
  tasks: [walker_walk]                 # each uses config/<task>.yaml
  seeds: [1, 2, 3]
  set: [train.total_env_steps=100000]  # overrides for every run
  variants:                            # name -> overrides
    prospec: []
    prospec_np: [prospec.planner_enabled=false]

Each run is one prospec_train process with one libtorch thread, in DIR/<task>/<variant>/s<seed>
(its eval.csv, train.csv, checkpoint/, run.log, status.json). `--jobs` runs go at once. Runs
checkpoint every train.checkpoint_every_env_steps (10000 unless the grid sets it) with their
replay buffer, so a grid stopped by anything, even SIGKILL, loses at most that interval of each
running run: `run` again and finished runs are skipped, interrupted ones resume from their
checkpoint (prospec_train drops CSV rows written after it), ones stopped before their first
checkpoint start again from 0 (without their rows). `--tasks`, `--variants` and
`--seeds` run only the runs they name (the comparison that matters first, the rest later into
the same DIR); the progress line and ETA count those, the summary the whole grid.

`summarize` (also run at the end of `run`) writes DIR/summary.csv (every evaluation of every
run), DIR/results.csv and DIR/results.md (per task and variant: final return mean, std and per
seed, returns at 25k and 50k env steps, area under the curve, wall time, agent steps/s) and
DIR/<task>.png (mean curve per variant with the spread over seeds shaded, by gnuplot).

`archive` copies each run's eval.csv, train.csv and status.json (no checkpoint: it holds the
replay buffer) to DEST/<task>/<variant>/s<seed>/; scripts/snapshot_results.sh puts them in
docs/results/<name>_runs/ so that they are committed. `restore` brings finished runs back into a
grid directory on another machine, or after runs/ was lost, so that `run` skips them and the
summary covers them: SOURCE is such an archive, or (for grids snapshotted before archives
existed) a committed summary.csv, whose evaluation rows become eval.csv of each run that reached
the grid's env steps; those runs have no train.csv, so their wall time, speed and planner
columns are unknown and the summary says how many such runs it covers. A run not finished in
SOURCE is not restored (without its checkpoint it starts again), nor one DIR already has.
`--first-part`: SOURCE is the archive of a longer grid with the same runs (a 100k grid for a 30k
one): each run's rows up to this grid's env steps, for a trainer shown to reproduce that run
(rerun one seed and compare its rows first); their status says so and gives no wall time. A run
without an evaluation at exactly that step (a resume shifted its evaluations) is not taken.

`check` sets each task and variant of the grids up as its first run would start (`prospec_train
--check`: config, profile, overrides, simulator and agent, nothing trained or written), one line
per refused run with prospec_train's reason, exit 1 if any is refused: a misspelt or renamed key
costs seconds, not the hours of a run that stops at its start. One seed per task and variant (the
seed changes no setting). A directory stands for every grid file (*.yaml) in it.
"""

import argparse
import concurrent.futures
import csv
import fcntl
import json
import math
import os
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_SET = ["train.checkpoint_every_env_steps=10000", "train.checkpoint_replay=true",
               "system.learner_threads=1", "system.acting_threads=1"]
MILESTONES = (25000, 50000)


class GridError(Exception):
    pass


def load_grid(path):
    try:
        with open(path) as f:
            grid = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise GridError(f"{path}: cannot read the grid ({e})")
    if not isinstance(grid, dict):
        raise GridError(f"{path}: a grid is a map (name, tasks, seeds, variants, ...)")
    known = {"name", "obs", "profile", "tasks", "seeds", "set", "variants"}
    unknown = set(grid) - known
    if unknown:
        raise GridError(f"{path}: unknown key(s) {sorted(unknown)}; known: {sorted(known)}")
    for key in ("name", "tasks", "seeds", "variants"):
        if key not in grid:
            raise GridError(f"{path}: missing '{key}'")
    if not isinstance(grid["variants"], dict) or not grid["variants"]:
        raise GridError(f"{path}: 'variants' must map names to lists of overrides")
    for name, overrides in grid["variants"].items():
        if not isinstance(overrides, list):
            raise GridError(f"{path}: variant '{name}' must be a list of key=value overrides")
    if grid.get("obs", "state") not in ("state", "pixels"):
        raise GridError(f"{path}: 'obs' must be state or pixels")
    grid.setdefault("set", [])
    grid.setdefault("obs", "state")
    return grid


def runs_of(grid, out):
    # Task, then seed, then variant: a grid stopped early has whole tasks, each seed with every
    # variant, rather than every seed of the first variant only.
    for task in grid["tasks"]:
        for seed in grid["seeds"]:
            for variant, overrides in grid["variants"].items():
                yield {"task": task, "variant": variant, "seed": int(seed),
                       "overrides": DEFAULT_SET + list(grid["set"]) + list(overrides),
                       "dir": os.path.join(out, task, variant, f"s{seed}")}


def select(runs, grid, args):
    """The runs that --tasks/--variants/--seeds name (all when none is given)."""
    wanted = {}
    for key, known in (("tasks", grid["tasks"]), ("variants", list(grid["variants"])),
                       ("seeds", [str(s) for s in grid["seeds"]])):
        given = getattr(args, key, None)
        if not given:
            continue
        names = [n.strip() for n in given.split(",") if n.strip()]
        unknown = [n for n in names if n not in known]
        if unknown or not names:
            raise GridError(f"--{key} {given}: not in the grid's {key} ({', '.join(known)})")
        wanted[key] = set(names)
    field = {"tasks": "task", "variants": "variant", "seeds": "seed"}
    return [r for r in runs
            if all(str(r[field[key]]) in names for key, names in wanted.items())]


RUN_FILES = ("eval.csv", "train.csv", "status.json")


def archive(args):
    grid = load_grid(os.path.join(args.dir, "grid.yaml"))
    copied = 0
    for r in runs_of(grid, os.path.abspath(args.dir)):
        if not os.path.exists(os.path.join(r["dir"], "eval.csv")):
            continue
        dest = os.path.join(args.dest, r["task"], r["variant"], f"s{r['seed']}")
        os.makedirs(dest, exist_ok=True)
        for name in RUN_FILES:
            if os.path.exists(os.path.join(r["dir"], name)):
                shutil.copyfile(os.path.join(r["dir"], name), os.path.join(dest, name))
        copied += 1
    print(f"archive: {copied} runs -> {args.dest}")
    return 0


def restore_rows(source):
    """{(task, variant, seed): eval.csv rows} from a committed summary.csv."""
    try:
        with open(source) as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise GridError(f"{source}: cannot read ({e})")
    need = {"task", "variant", "seed", "env_steps", "eval_return", "policy_return",
            "planner_return"}
    if rows and not need <= set(rows[0]):
        raise GridError(f"{source}: not a grid summary.csv (columns {sorted(need)})")
    runs = {}
    for row in rows:
        runs.setdefault((row["task"], row["variant"], int(row["seed"])), []).append(
            {"env_steps": row["env_steps"], "mean_return": row["eval_return"],
             "policy_mean_return": row["policy_return"],
             "planner_mean_return": row["planner_return"]})
    return runs


def restore(args):
    grid = load_grid(args.grid)
    out = os.path.abspath(args.out or os.path.join(ROOT, "runs", "grid_" + grid["name"]))
    lock = lock_dir(out)  # noqa: F841 (not beside a live grid's runs)
    from_summary = os.path.isfile(args.source)
    if from_summary and args.first_part:
        raise GridError("--first-part takes a grid's archive directory, not a summary.csv")
    rows = restore_rows(args.source) if from_summary else {}
    if not from_summary and not os.path.isdir(args.source):
        raise GridError(f"{args.source}: neither an archive directory nor a summary.csv")
    os.makedirs(out, exist_ok=True)
    shutil.copyfile(args.grid, os.path.join(out, "grid.yaml"))
    restored, skipped = 0, []
    for r in runs_of(grid, out):
        name = f"{r['task']}/{r['variant']}/s{r['seed']}"
        if read_status(r["dir"]).get("state") or os.path.exists(os.path.join(r["dir"], "eval.csv")):
            continue  # DIR's own run, finished or not, wins
        if from_summary:
            evals = rows.get((r["task"], r["variant"], r["seed"]))
            if not evals:
                continue
            if int(evals[-1]["env_steps"]) < total_env_steps(r):
                skipped.append(name)
                continue
            os.makedirs(r["dir"], exist_ok=True)
            with open(os.path.join(r["dir"], "eval.csv"), "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=list(evals[0]))
                w.writeheader()
                w.writerows(evals)
            write_status(r["dir"], {"state": "done", "task": r["task"], "variant": r["variant"],
                                    "seed": r["seed"], "restored_from": args.source})
        else:
            src = os.path.join(args.source, r["task"], r["variant"], f"s{r['seed']}")
            if not os.path.isdir(src):
                continue
            if read_status(src).get("state") != "done":
                skipped.append(name)
                continue
            os.makedirs(r["dir"], exist_ok=True)
            if args.first_part:
                if not restore_first_part(src, r, args.source):
                    shutil.rmtree(r["dir"])
                    skipped.append(name)
                    continue
            else:
                for f in RUN_FILES:
                    if os.path.exists(os.path.join(src, f)):
                        shutil.copyfile(os.path.join(src, f), os.path.join(r["dir"], f))
        restored += 1
    print(f"restore: {restored} finished runs -> {out}"
          + (f"; not finished there, will start again: {', '.join(skipped)}" if skipped else ""))
    return 0


def restore_first_part(src, run, source):
    """A longer grid's finished run as this grid's run: its eval.csv and train.csv rows up to
    this grid's total_env_steps (the same run's first part where the trainer reproduces it,
    which the user has checked: `restore --first-part`). No wall time: the run's was longer.
    False, nothing written, when it has no evaluation at exactly that step (it ended before, or
    a resume shifted its evaluations: a run of this grid would not give its rows)."""
    total = total_env_steps(run)
    with open(os.path.join(src, "eval.csv")) as fin:
        if not any(int(float(r["env_steps"])) == total for r in csv.DictReader(fin)):
            return False
    for f in ("eval.csv", "train.csv"):
        path = os.path.join(src, f)
        if not os.path.exists(path):
            continue
        with open(path) as fin:
            rows = list(csv.DictReader(fin))
        with open(os.path.join(run["dir"], f), "w", newline="") as fout:
            w = csv.DictWriter(fout, fieldnames=list(rows[0]) if rows else [])
            w.writeheader()
            w.writerows(r for r in rows if int(float(r["env_steps"])) <= total)
    write_status(run["dir"], {"state": "done", "task": run["task"], "variant": run["variant"],
                              "seed": run["seed"], "restored_from": source,
                              "first_part_to_env_steps": total})
    return True


def read_status(run_dir):
    try:
        with open(os.path.join(run_dir, "status.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def write_status(run_dir, status):
    tmp = os.path.join(run_dir, "status.json.tmp")
    with open(tmp, "w") as f:
        json.dump(status, f, indent=1)
    os.replace(tmp, os.path.join(run_dir, "status.json"))


def command(grid, run, trainer):
    checkpoint = os.path.join(run["dir"], "checkpoint")
    if os.path.isdir(checkpoint):
        cmd = [trainer, "--resume", checkpoint, "--out", run["dir"]]
    else:
        cmd = [trainer, "--config", os.path.join(ROOT, "config", run["task"] + ".yaml"),
               "--obs", grid["obs"], "--seed", str(run["seed"]), "--out", run["dir"]]
        if grid.get("profile"):
            cmd += ["--profile", os.path.join(ROOT, grid["profile"])]
    for override in run["overrides"]:
        cmd += ["--set", override]
    return cmd


def check_grids(args):
    trainer = find_trainer(args.trainer)
    env = dict(run_environment(), OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    refused = checked = 0
    paths = []
    for given in args.grids:
        paths += (sorted(os.path.join(given, f) for f in os.listdir(given) if f.endswith(".yaml"))
                  if os.path.isdir(given) else [given])
    grids = [(path, load_grid(path)) for path in paths]  # an unreadable one stops all, first
    # An empty directory: each command is a fresh run's, never a resume of one in runs/.
    scratch = tempfile.mkdtemp(prefix="prospec_grid_check_")
    jobs = []
    for i, (path, grid) in enumerate(grids):
        jobs += [(path, r, command(grid, r, trainer) + ["--check"])
                 for r in runs_of(grid, os.path.join(scratch, str(i)))
                 if r["seed"] == int(grid["seeds"][0])]

    def set_up(job):
        return subprocess.run(job[2], capture_output=True, text=True, env=env, cwd=ROOT)

    # One process per core (each set-up is one thread); reported in the grids' order.
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        for (path, r, _), proc in zip(jobs, pool.map(set_up, jobs)):
            checked += 1
            if proc.returncode != 0:
                refused += 1
                lines = [l for l in proc.stderr.splitlines() if l.startswith("prospec_train:")]
                reason = lines[-1] if lines else (proc.stderr.strip().splitlines() or ["?"])[-1]
                print(f"{path}: {r['task']}/{r['variant']}: {reason}")
    shutil.rmtree(scratch)
    print(f"check: {checked - refused} of {checked} runs set up"
          + (f", {refused} refused" if refused else ""))
    return 1 if refused else 0


def last_env_steps(run_dir):
    """Env steps of the run's latest finished episode (train.csv), 0 before the first."""
    try:
        with open(os.path.join(run_dir, "train.csv")) as f:
            rows = list(csv.DictReader(f))
        return int(rows[-1]["env_steps"]) if rows else 0
    except (OSError, KeyError, ValueError, IndexError):
        return 0


def total_env_steps(run):
    for override in reversed(run["overrides"]):
        if override.startswith("train.total_env_steps="):
            return int(override.split("=", 1)[1])
    return 100000


def find_trainer(explicit):
    if explicit:
        return explicit
    for candidate in ("build/prospec/devel/lib/prospec/prospec_train",
                      "install/lib/prospec/prospec_train", "build_dev/devel/lib/prospec/prospec_train"):
        path = os.path.join(ROOT, candidate)
        if os.access(path, os.X_OK):
            return path
    found = shutil.which("prospec_train")
    if found:
        return found
    raise GridError("prospec_train not found: build it (scripts/build.sh) or pass --trainer")


def run_environment():
    """os.environ as scripts/env.sh completes it (OpenBLAS's kernels by the CPU's instruction
    sets: without it OpenBLAS may pick older ones, a state ProSpec update ~20 % slower here)."""
    listing = subprocess.run(["bash", "-c", f'. "{ROOT}/scripts/env.sh" && env -0'],
                             check=True, capture_output=True).stdout
    return dict(item.split("=", 1) for item in listing.decode().split("\0") if "=" in item)


def format_duration(seconds):
    if seconds is None or not math.isfinite(seconds):
        return "?"
    seconds = int(seconds)
    return f"{seconds // 3600}h{seconds // 60 % 60:02d}m"


def lock_dir(path):
    """One live grid per directory: an OS lock (flock) on <path>.lock, as prospec_train and the
    agent node take on their run dirs (include/prospec/agent/run_dir_lock.h), held until this
    process ends in any way. Returns the lock's file descriptor (keep it open)."""
    lock = path.rstrip(os.sep) + ".lock"
    os.makedirs(os.path.dirname(lock), exist_ok=True)
    fd = os.open(lock, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = os.pread(fd, 512, 0).decode(errors="replace").strip() or "a process"
        os.close(fd)
        raise GridError(f"{path} is in use by a live grid ({holder}): give this one another "
                        "--out, or stop that one")
    stamp = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    os.ftruncate(fd, 0)
    os.pwrite(fd, f"pid {os.getpid()} on {socket.gethostname()}, since {stamp}\n".encode(), 0)
    return fd


def run_grid(args):
    grid = load_grid(args.grid)
    out = os.path.abspath(args.out or os.path.join(ROOT, "runs", "grid_" + grid["name"]))
    trainer = find_trainer(args.trainer)
    lock = lock_dir(out)  # noqa: F841 (held while the grid runs)
    # A subset (--variants prospec,prospec_np, say) runs first; the summary still covers the grid.
    runs = select(list(runs_of(grid, out)), grid, args)
    os.makedirs(out, exist_ok=True)
    shutil.copyfile(args.grid, os.path.join(out, "grid.yaml"))
    pending = [r for r in runs if read_status(r["dir"]).get("state") != "done"]
    running = {}  # pid -> (run, Popen, start time, env steps at start)
    stop = {"now": False}

    def on_signal(signum, _frame):
        stop["now"] = True
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)

    env = dict(run_environment(), OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    start = time.time()
    # Capped as report_progress caps them (a run may end a little past its budget, mid-episode).
    done_steps_start = sum(min(last_env_steps(r["dir"]), total_env_steps(r)) for r in runs)
    last_report = 0.0
    failures = []
    print(f"[grid {grid['name']}] {len(runs)} runs selected, {len(runs) - len(pending)} already done, "
          f"{args.jobs} at once, output {out}", flush=True)
    while (pending or running) and not stop["now"]:
        while pending and len(running) < args.jobs and not stop["now"]:
            run = pending.pop(0)
            os.makedirs(run["dir"], exist_ok=True)
            status = read_status(run["dir"])
            status.update(state="running", task=run["task"], variant=run["variant"],
                          seed=run["seed"])
            write_status(run["dir"], status)
            log = open(os.path.join(run["dir"], "run.log"), "a")
            # Through scripts/env.sh: its BLAS settings (thread count, kernels) apply to runs too.
            shell = ". " + os.path.join(ROOT, "scripts", "env.sh") + " && exec " + " ".join(
                shlex.quote(c) for c in command(grid, run, trainer))
            proc = subprocess.Popen(["bash", "-c", shell], stdout=log,
                                    stderr=subprocess.STDOUT, env=env, cwd=ROOT)
            log.close()
            running[proc.pid] = (run, proc, time.time())
        time.sleep(args.poll)
        for pid, (run, proc, began) in list(running.items()):
            code = proc.poll()
            if code is None:
                continue
            del running[pid]
            status = read_status(run["dir"])
            status["wall_s"] = status.get("wall_s", 0.0) + (time.time() - began)
            steps = last_env_steps(run["dir"])
            if code == 0 and steps >= total_env_steps(run):
                status["state"] = "done"
            else:
                status["state"] = "failed" if code != 0 else "stopped"
                failures.append(f"{run['task']}/{run['variant']}/s{run['seed']} (exit {code}, "
                                f"see {run['dir']}/run.log)")
            write_status(run["dir"], status)
        if time.time() - last_report >= args.report_every or not (pending or running):
            last_report = time.time()
            report_progress(grid, runs, running, start, done_steps_start)
    for run, proc, began in running.values():
        proc.send_signal(signal.SIGTERM)  # prospec_train saves a checkpoint and stops
    for run, proc, began in running.values():
        try:
            proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            proc.kill()
        status = read_status(run["dir"])
        status["wall_s"] = status.get("wall_s", 0.0) + (time.time() - began)
        status["state"] = "stopped"
        write_status(run["dir"], status)
    summarize(out)
    if stop["now"]:
        print(f"[grid {grid['name']}] stopped; run the same command again to resume", flush=True)
        return 130
    if failures:
        print(f"[grid {grid['name']}] {len(failures)} run(s) failed: " + "; ".join(failures),
              file=sys.stderr, flush=True)
        return 1
    return 0


def report_progress(grid, runs, running, start, done_steps_start):
    steps = {r["dir"]: last_env_steps(r["dir"]) for r in runs}
    total = sum(total_env_steps(r) for r in runs)
    done = sum(min(steps[r["dir"]], total_env_steps(r)) for r in runs)
    finished = sum(1 for r in runs if read_status(r["dir"]).get("state") == "done")
    elapsed = time.time() - start
    rate = (done - done_steps_start) / elapsed if elapsed > 0 else 0
    eta = (total - done) / rate if rate > 0 else None
    now = ", ".join(f"{r['task']}/{r['variant']}/s{r['seed']} "
                    f"{100.0 * steps[r['dir']] / total_env_steps(r):.0f}%"
                    for r, _, _ in running.values())
    print(f"[grid {grid['name']}] runs {finished}/{len(runs)} done | env steps "
          f"{100.0 * done / total:.1f}% | {rate:.0f} env steps/s | ETA {format_duration(eta)}"
          + (f" | running: {now}" if now else ""), flush=True)


def read_evals(run_dir):
    try:
        with open(os.path.join(run_dir, "eval.csv")) as f:
            rows = list(csv.DictReader(f))
    except OSError:
        return []

    def number(row, key):
        try:
            return float(row.get(key, "nan"))
        except ValueError:
            return float("nan")
    return [{"env_steps": int(row["env_steps"]), "eval_return": number(row, "mean_return"),
             "policy_return": number(row, "policy_mean_return"),
             "planner_return": number(row, "planner_mean_return")} for row in rows]


def median_steps_per_s(run_dir):
    try:
        with open(os.path.join(run_dir, "train.csv")) as f:
            values = sorted(float(r["agent_steps_per_s"]) for r in csv.DictReader(f))
    except (OSError, KeyError, ValueError):
        return float("nan")
    return values[len(values) // 2] if values else float("nan")


PLANNER_COLUMNS = ("planner_override_fraction", "planner_cq_spread", "planner_action_change",
                   "planner_latent_mse", "planner_q_error")


def planner_means(run_dir):
    """The planner's diagnostics (train.csv, per episode), averaged over the run's second half."""
    try:
        with open(os.path.join(run_dir, "train.csv")) as f:
            rows = list(csv.DictReader(f))
    except OSError:
        return {}
    rows = rows[len(rows) // 2:]
    out = {}
    for key in PLANNER_COLUMNS:
        values = []
        for r in rows:
            try:
                v = float(r.get(key) or "nan")
            except ValueError:
                continue
            if math.isfinite(v):
                values.append(v)
        out[key] = sum(values) / len(values) if values else float("nan")
    return out


def mean_std(values):
    values = [v for v in values if math.isfinite(v)]
    if not values:
        return float("nan"), float("nan")
    mean = sum(values) / len(values)
    if len(values) < 2:
        return mean, float("nan")
    return mean, math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))


def eval_period(evals):
    """Env steps between evaluations (the first two rows; 1 when there are fewer)."""
    return max(evals[1]["env_steps"] - evals[0]["env_steps"], 1) if len(evals) > 1 else 1


def scheduled(evals):
    """{due env steps: return}: each evaluation under the multiple of the period it was due at.
    Evaluations run at the first episode end past each multiple of the period, which a resume
    from a mid-episode checkpoint shifts by up to an episode (10416 for 10000), so seeds agree on
    the due step, not on the step an evaluation ran at."""
    period = eval_period(evals)
    out = {}
    for e in evals:
        out.setdefault(e["env_steps"] // period * period, e["eval_return"])
    return out


def at_step(evals, step):
    """The first evaluation at or after `step` and before the next one was due (the same shift
    as scheduled(); `step` need not be a multiple of the period), NaN if there is none."""
    period = eval_period(evals)
    for e in evals:
        if step <= e["env_steps"] < step + period:
            return e["eval_return"]
    return float("nan")


def area_under_curve(evals):
    """Trapezoid area under the evaluation curve over its env steps, divided by that span: the
    mean return over training (1000 = at the maximum from the first step)."""
    if len(evals) < 2:
        return float("nan")
    area = sum((b["env_steps"] - a["env_steps"]) * (a["eval_return"] + b["eval_return"]) / 2
               for a, b in zip(evals, evals[1:]))
    return area / (evals[-1]["env_steps"] - evals[0]["env_steps"])


def summarize(out):
    grid = load_grid(os.path.join(out, "grid.yaml"))
    runs = list(runs_of(grid, out))
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["task", "variant", "seed", "env_steps", "eval_return", "policy_return",
                    "planner_return"])
        for r in runs:
            for e in read_evals(r["dir"]):
                w.writerow([r["task"], r["variant"], r["seed"], e["env_steps"], e["eval_return"],
                            e["policy_return"], e["planner_return"]])
    results = []
    for task in grid["tasks"]:
        for variant in grid["variants"]:
            group = [r for r in runs if r["task"] == task and r["variant"] == variant]
            # Statistics over finished runs only; a run still going is listed, marked, in the
            # per-seed column with the env steps it has reached.
            complete = [r for r in group if read_status(r["dir"]).get("state") == "done"]
            evals = {r["seed"]: read_evals(r["dir"]) for r in complete}
            finals = {s: (e[-1]["eval_return"] if e else float("nan")) for s, e in evals.items()}
            row = {"task": task, "variant": variant, "seeds": len(group),
                   "complete": len(complete),
                   "final_env_steps": min((e[-1]["env_steps"] for e in evals.values() if e),
                                          default=0)}
            row["final_mean"], row["final_std"] = mean_std(list(finals.values()))
            per_seed = [f"{finals[s]:.1f}" for s in sorted(finals)]
            for r in group:
                partial = read_evals(r["dir"])
                if r not in complete and partial:
                    per_seed.append(f"(s{r['seed']}: {partial[-1]['eval_return']:.1f} at "
                                    f"{partial[-1]['env_steps']}, unfinished)")
            row["final_per_seed"] = " ".join(per_seed)
            planner_finals = [e[-1]["planner_return"] for e in evals.values() if e]
            row["final_planner_mean"], row["final_planner_std"] = mean_std(planner_finals)
            for m in MILESTONES:
                row[f"at_{m // 1000}k_mean"], row[f"at_{m // 1000}k_std"] = mean_std(
                    [at_step(e, m) for e in evals.values()])
            row["auc_mean"], row["auc_std"] = mean_std(
                [area_under_curve(e) for e in evals.values()])
            walls = [read_status(r["dir"]).get("wall_s", float("nan")) for r in complete]
            row["wall_s_mean"] = mean_std(walls)[0]
            # Every run's time, finished or not: what the group has cost so far.
            row["wall_s_total"] = sum(read_status(r["dir"]).get("wall_s", 0.0) for r in group)
            row["agent_steps_per_s"] = mean_std([median_steps_per_s(r["dir"]) for r in complete])[0]
            planner = [planner_means(r["dir"]) for r in complete]
            for key in PLANNER_COLUMNS:
                row[key] = mean_std([p.get(key, float("nan")) for p in planner])[0]
            results.append(row)
    keys = list(results[0].keys()) if results else []
    with open(os.path.join(out, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(results)
    with open(os.path.join(out, "results.md"), "w") as f:
        f.write(f"Grid `{grid['name']}` ({grid['obs']}), eval return = the protocol's "
                "(policy mean, planner off, unless train.eval_with_planner); mean +- std over "
                "seeds (n-1).\n\n")
        f.write("| task | variant | seeds done | env steps | final | per seed | final, planner "
                "on | at 25k | at 50k | AUC | wall/run | agent steps/s |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|\n")

        def pm(mean, std):
            if not math.isfinite(mean):
                return "-"
            return f"{mean:.1f}" + (f" +- {std:.1f}" if math.isfinite(std) else "")
        for r in results:
            f.write(f"| {r['task']} | {r['variant']} | {r['complete']}/{r['seeds']} | "
                    f"{r['final_env_steps']} | {pm(r['final_mean'], r['final_std'])} | "
                    f"{r['final_per_seed']} | "
                    f"{pm(r['final_planner_mean'], r['final_planner_std'])} | "
                    f"{pm(r['at_25k_mean'], r['at_25k_std'])} | "
                    f"{pm(r['at_50k_mean'], r['at_50k_std'])} | "
                    f"{pm(r['auc_mean'], r['auc_std'])} | {format_duration(r['wall_s_mean'])} | "
                    f"{pm(r['agent_steps_per_s'], float('nan'))} |\n")
        done = sum(r["complete"] for r in results)
        untimed = sum(1 for r in runs if read_status(r["dir"]).get("state") == "done"
                      and not os.path.exists(os.path.join(r["dir"], "train.csv")))
        if untimed:
            f.write(f"\n{untimed} finished run(s) were restored from committed evaluation rows "
                    "alone (no train.csv): their returns are above, their wall time, speed and "
                    "planner columns are not in the figures.\n")
        f.write(f"\nRun time: {format_duration(sum(r['wall_s_total'] for r in results))} in all "
                f"({done} of {len(runs)} runs done; the sum of every run's wall time, a grid run "
                "with --jobs N on N free cores takes about 1/N of it).\n")
        if any(math.isfinite(r["planner_cq_spread"]) for r in results):
            f.write("\nThe planner while collecting data (train.csv, means over the second half of "
                    "each run, then over seeds): how often it overrode the policy's own draw "
                    "(candidate 0), the CQ spread of the k candidates, how far the executed action "
                    "moved, the imagined next latent's MSE against the real one, and the critic's "
                    "error on that imagined latent.\n\n")
            f.write("| task | variant | override fraction | CQ spread | action change | "
                    "latent MSE | Q error |\n|---|---|---|---|---|---|---|\n")
            for r in results:
                if math.isfinite(r["planner_cq_spread"]):
                    f.write(f"| {r['task']} | {r['variant']} | "
                            f"{r['planner_override_fraction']:.3f} | {r['planner_cq_spread']:.3f} | "
                            f"{r['planner_action_change']:.3f} | {r['planner_latent_mse']:.4f} | "
                            f"{r['planner_q_error']:.3f} |\n")
    for task in grid["tasks"]:
        plot_task(out, grid, task, runs)
    return results


def curve_points(curves):
    """{due env steps: (mean, std, seeds)} over the runs' scheduled() evaluations."""
    points = {}
    for s in sorted({s for c in curves for s in c}):
        values = [c[s] for c in curves if s in c]
        points[s] = mean_std(values) + (len(values),)
    return points


def plot_task(out, grid, task, runs):
    if not shutil.which("gnuplot"):
        print("prospec_grid: gnuplot not found, no plots", file=sys.stderr)
        return
    plots = []
    for i, variant in enumerate(grid["variants"]):
        curves = [scheduled(read_evals(r["dir"])) for r in runs if r["task"] == task and
                  r["variant"] == variant]
        points = curve_points(curves)
        data = os.path.join(out, f".{task}_{variant}.dat")
        with open(data, "w") as f:
            for s, (mean, std, n) in points.items():
                std = 0.0 if not math.isfinite(std) else std
                f.write(f"{s} {mean} {mean - std} {mean + std} {n}\n")
        if points:
            plots.append(f"'{data}' using 1:3:4 with filledcurves fs transparent solid 0.2 "
                         f"lc {i + 1} notitle, '{data}' using 1:2 with linespoints lc {i + 1} "
                         f"lw 2 pt 7 ps 0.5 title '{variant}'")
    if not plots:
        return
    script = ("set terminal pngcairo noenhanced size 900,560\n"
              f"set output '{os.path.join(out, task)}.png'\n"
              f"set title '{task} ({grid['obs']}): mean eval return, shaded +- 1 std over seeds'\n"
              "set xlabel 'env steps'\nset ylabel 'return'\nset yrange [0:1000]\n"
              "set key left top\nset grid\nplot " + ", ".join(plots) + "\n")
    subprocess.run(["gnuplot"], input=script, text=True, check=False)


def status(args):
    grid = load_grid(os.path.join(args.dir, "grid.yaml"))
    for r in runs_of(grid, os.path.abspath(args.dir)):
        s = read_status(r["dir"])
        print(f"{r['task']}/{r['variant']}/s{r['seed']}: {s.get('state', 'pending')}, "
              f"{last_env_steps(r['dir'])} env steps, wall {format_duration(s.get('wall_s'))}")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="verb", required=True)
    p = sub.add_parser("run", help="run (or resume) a grid")
    p.add_argument("grid")
    p.add_argument("--out", help="output directory (default runs/grid_<name>)")
    p.add_argument("--jobs", type=int, default=1, help="runs at once (one core each)")
    p.add_argument("--trainer", help="prospec_train binary (default: the build's)")
    for key, example in (("tasks", "walker_walk"), ("variants", "prospec,prospec_np"),
                         ("seeds", "2,3")):
        p.add_argument("--" + key, metavar=key.upper(),
                       help=f"run only these {key}, comma-separated (e.g. {example})")
    p.add_argument("--poll", type=float, default=2.0, help=argparse.SUPPRESS)
    p.add_argument("--report-every", type=float, default=60.0, help="seconds between progress lines")
    p = sub.add_parser("summarize", help="(re)write summary.csv, results.md and the plots")
    p.add_argument("dir")
    p = sub.add_parser("status", help="one line per run")
    p.add_argument("dir")
    p = sub.add_parser("archive", help="copy each run's CSVs and status (not its checkpoint)")
    p.add_argument("dir")
    p.add_argument("dest")
    p = sub.add_parser("restore", help="bring finished runs back from an archive or summary.csv")
    p.add_argument("grid")
    p.add_argument("source")
    p.add_argument("--out", help="grid directory (default runs/grid_<name>)")
    p.add_argument("--first-part", action="store_true",
                   help="SOURCE is a longer grid's archive: take each run's rows up to this "
                        "grid's total_env_steps (where the trainer reproduces that run)")
    p = sub.add_parser("check", help="set each task and variant up as its run would start")
    p.add_argument("grids", nargs="+", help="grid files, or directories of them")
    p.add_argument("--trainer", help="prospec_train binary (default: the build's)")
    args = parser.parse_args()
    try:
        if args.verb == "run":
            if args.jobs < 1:
                raise GridError("--jobs must be >= 1")
            return run_grid(args)
        if args.verb == "summarize":
            summarize(os.path.abspath(args.dir))
            print(open(os.path.join(args.dir, "results.md")).read())
            return 0
        if args.verb == "archive":
            return archive(args)
        if args.verb == "restore":
            return restore(args)
        if args.verb == "check":
            return check_grids(args)
        return status(args)
    except GridError as e:
        print(f"prospec_grid: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
