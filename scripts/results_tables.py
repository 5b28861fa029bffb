#!/usr/bin/env python3
"""results_tables: every table of docs/RESULTS.md (and the README's copies), from committed rows.

  scripts/results_tables.py --write docs/RESULTS.md README.md   # fill the pages' blocks
  scripts/results_tables.py --check docs/RESULTS.md README.md   # exit 1 if a block differs
  scripts/results_tables.py --print NAME                        # one block, to stdout
  (--root DIR first: another tree, whose docs/results/results_tables.yaml says where the rows are)

A page holds each generated table between two comment lines,

  <!-- results_tables: NAME -->
  ...
  <!-- end results_tables -->

and --write replaces what lies between them. --check also fails when a markdown table sits
outside every block (a table typed by hand), or when a block's name is unknown.

The rows: docs/results/results_tables.yaml names them (grid summaries, run archives, raw
benchmark outputs, docs/results/anchors.csv). Returns follow prospec_grid.py's definitions
(at_step, area_under_curve) and imagination_table.py's rule for a finished seed (its last
evaluation at or past the grid's end); mean +- sample SD (n - 1) over the seeds, their number in
brackets. A grid whose files are not there yet reads "not yet run".
"""
import csv
import glob
import itertools
import json
import math
import os
import re
import subprocess
import sys

import yaml

# Beside this script (its directory is on the path when it runs):
import imagination_table as imag  # seed_curves, cell, the planner-pick rows
import prospec_grid as grid  # read_status, median_steps_per_s, at_step, area_under_curve

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SPEC = os.path.join("docs", "results", "results_tables.yaml")
BEGIN = re.compile(r"^<!-- results_tables: ([\w-]+) -->$")
END = "<!-- end results_tables -->"
TASKS = ["finger_spin", "cartpole_swingup", "reacher_easy", "cheetah_run", "walker_walk",
         "ball_in_cup_catch"]


class TablesError(Exception):
    pass


def path(rel):
    return os.path.join(ROOT, rel)


def exists(rel):
    return bool(rel) and os.path.exists(path(rel))


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return out + ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]


# ---- returns ------------------------------------------------------------------------------

def finished(summary, task, variant, end):
    """[evaluations] of each seed of task/variant that reached `end` env steps (from a grid's
    summary.csv), and how far the others got ({seed: env steps})."""
    if not exists(summary):
        return None, {}
    curves = imag.seed_curves(path(summary), task, variant)
    done = [c for _, c in sorted(curves.items()) if c and c[-1]["env_steps"] >= end]
    going = {s: c[-1]["env_steps"] for s, c in curves.items() if c and c[-1]["env_steps"] < end}
    return done, going


def final_values(done):
    return [c[-1]["eval_return"] for c in done]


def return_cell(summary, task, variant, end, digits=1):
    """mean +- SD (n) of the finished seeds' final returns; 'not yet run' or how far it is."""
    done, going = finished(summary, task, variant, end)
    if done is None or (not done and not going):
        return "not yet run", []
    if not done:
        return f"running: {len(going)} seed(s), at most {max(going.values())} env steps", []
    values = final_values(done)
    text = imag.cell(values, digits)
    if going:
        text += f"; {len(going)} more running"
    return text, values


def anchors(spec):
    rows = {}
    with open(path(spec["anchors"])) as f:
        for r in csv.DictReader(f):
            rows[(r["method"], r["task"])] = r
    return rows


def anchor_cell(a):
    if a is None:
        return "-"
    text = a["mean"] + (f" +- {a['sd']}" if a["sd"] else "")
    return text + (f" ({a['seeds']})" if a["seeds"] else "")


def mean_cell(values, count):
    """The mean over tasks of per-task means, only when every task has one."""
    if len(values) < count or not values:
        return f"- ({len(values)} of {count} tasks)"
    return f"{sum(values) / len(values):.1f}"


def state_headline(spec):
    s, end, a = spec["state"], spec["end_env_steps"], anchors(spec)
    header = ["task"] + [f"{k}, ours" for k in s["agents"]] + list(s["anchors"])
    rows, means = [], {k: [] for k in s["agents"]}
    anchor_means = {m: [] for m in s["anchors"]}
    for task, summary in s["tasks"].items():
        row = [task]
        for agent, variant in s["agents"].items():
            text, values = return_cell(summary, task, variant, end)
            row.append(text)
            if values:
                means[agent].append(sum(values) / len(values))
        for m in s["anchors"]:
            r = a.get((m, task))
            row.append(anchor_cell(r))
            if r:
                anchor_means[m].append(float(r["mean"]))
        rows.append(row)
    n = len(s["tasks"])
    rows.append(["**mean of the six**"] + [f"**{mean_cell(means[k], n)}**" for k in s["agents"]]
                + [mean_cell(anchor_means[m], n) for m in s["anchors"]])
    return table(header, rows)


def state_settings(spec):
    s, end = spec["state"], spec["end_env_steps"]
    rows = []
    for e in s["settings"]:
        base_text, _ = return_cell(s["tasks"][e["task"]], e["task"], s["agents"][e["agent"]], end)
        text, _ = return_cell(e["summary"], e["task"], e["variant"], end)
        rows.append([e["task"], e["agent"], e["setting"], text, base_text])
    return table(["task", "agent", "one setting changed", "final", "the suite's setting"], rows)


def best_other(a, task, obs, exclude):
    """The highest anchor of `obs` at 100k env steps on `task` (the method named)."""
    best = None
    for (method, t), r in a.items():
        if t == task and r["obs"] == obs and method not in exclude and r["env_steps"] == "100000":
            if best is None or float(r["mean"]) > float(best["mean"]):
                best = r
    return (anchor_cell(best) + f", {best['method']}") if best else "-"


def pixels_headline(spec):
    p, end, a = spec["pixels"], spec["end_env_steps"], anchors(spec)
    header = ["task"] + [f"{k}, ours" for k in p["agents"]] + ["ProSpec (paper)",
                                                                "best other published"]
    rows = []
    for task, source in p["tasks"].items():
        row = [task]
        for variant in p["agents"].values():
            row.append(return_cell(source["summary"], task, variant, end)[0] if source
                       else "not yet run")
        row += [anchor_cell(a.get(("ProSpec (paper)", task))),
                best_other(a, task, "pixels", {"ProSpec (paper)"})]
        rows.append(row)
    return table(header, rows)


def readme_headline(spec):
    """The README's one table: ProSpec from state and from pixels against the paper and the best
    state agent, each figure also in state_headline or pixels_headline."""
    s, p, end, a = spec["state"], spec["pixels"], spec["end_env_steps"], anchors(spec)
    rows, ours, best_means = [], [], {}
    for task in s["tasks"]:
        text, values = return_cell(s["tasks"][task], task, s["agents"]["ProSpec"], end)
        if values:
            ours.append(sum(values) / len(values))
        best = max((a[(m, task)] for m in s["best"] if (m, task) in a),
                   key=lambda r: float(r["mean"]))
        source = p["tasks"].get(task)
        pixels = (return_cell(source["summary"], task, p["agents"]["ProSpec"], end)[0] if source
                  else "not yet run")
        rows.append([task, text, f"{best['mean']} ({best['method']})", pixels,
                     anchor_cell(a.get(("ProSpec (paper)", task)))])
    means = {m: [float(a[(m, t)]["mean"]) for t in s["tasks"] if (m, t) in a] for m in s["best"]}
    full = {m: v for m, v in means.items() if len(v) == len(s["tasks"])}
    top = max(full, key=lambda m: sum(full[m])) if full else None
    rows.append(["**mean of the six**", f"**{mean_cell(ours, len(s['tasks']))}**",
                 f"{mean_cell(full[top], len(s['tasks']))} ({top})" if top else "-", "-",
                 mean_cell([float(a[("ProSpec (paper)", t)]["mean"]) for t in s["tasks"]],
                           len(s["tasks"]))])
    return table(["task", "from state: ProSpec, ours", "best state agent", "from pixels: ProSpec, "
                  "ours", "ProSpec (paper, pixels)"], rows)


def readme_times(spec):
    """run_times' rows that the README shows (readme: true), and the estimate."""
    short = dict(spec, run_times=[e for e in spec["run_times"] if e.get("readme")] +
                 [e for e in spec["run_times"] if not e.get("readme") and
                  e["what"] == spec.get("pixel_walker_estimate", {}).get("from")])
    rows = run_times(short)
    keep = {e["what"] for e in spec["run_times"] if e.get("readme")}
    return rows[:2] + [r for r in rows[2:] if r.split(" | ")[0].lstrip("| ") in keep
                       or "estimate" in r or "projected" in r]


def pixel_curves(spec):
    out = []
    for png in spec["pixels"]["curves"]:
        if exists(png):
            name = os.path.basename(png)[:-4]
            out.append(f"![{name}: mean over seeds, shaded +- 1 SD](results/{os.path.basename(png)})")
    return out or ["(no pixel curve committed yet)"]


def at(done, step):
    return [grid.at_step(c, step) for c in done]


def ablation(spec):
    ab, end, a = spec["ablation"], spec["end_env_steps"], anchors(spec)
    rows = []
    for label, variant in ab["variants"].items():
        done, _ = finished(ab["summary"], ab["task"], variant, end)
        done = done or []
        paper = a.get((f"{label} (paper)", "dmc_median"))
        rows.append([label, imag.cell(final_values(done), 1), imag.cell(at(done, 25000), 1),
                     imag.cell(at(done, 50000), 1),
                     imag.cell([grid.area_under_curve(c) for c in done], 1),
                     paper["mean"] if paper else "-"])
    return table(["variant", "final (100k)", "at 25k", "at 50k", "AUC",
                  "paper: DMC median from pixels"], rows)


# ---- the planner's pick (imagination_table.py's rows, its columns in short) -------------------

# imagination_table.py's row: variant, 25k, 50k, 100k, AUC, latent ratios, position h=1, h=6,
# pick gain, best pick's gain, best / noise alone, pick_distance, critic alone.
PICK_COLUMNS = [(3, "final (100k)"), (8, "pick gain +- SE"), (12, "critic alone (t=0) gain +- SE"),
                (10, "best / noise alone"), (5, "latent MSE / no change, h=1, 3, 6"),
                (6, "position error h=1 (m)")]


def planner_pick(spec):
    with open(path(spec["planner_pick"])) as f:
        pick = yaml.safe_load(f)
    end = int(pick.get("end_env_steps", 100000))
    defaults = {"pick_k": pick.get("pick_k", 3), "value_rollouts": pick.get("value_rollouts", 4)}
    checks = os.path.join(ROOT, pick["checks"])
    rows = []
    for task, variants in pick["tasks"].items():
        for variant, v in variants.items():
            v = dict(v)
            if "returns" in v:
                v["returns"] = dict(v["returns"], summary=path(v["returns"]["summary"]))
            try:
                line = imag.variant_row(checks, task, variant, v, end, defaults)
            except imag.TableError as e:
                raise TablesError(str(e))
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            rows.append([task, variant] + [cells[i] for i, _ in PICK_COLUMNS])
    return table(["task", "variant"] + [h for _, h in PICK_COLUMNS], rows)


# ---- run times ------------------------------------------------------------------------------

def hours(seconds):
    h, m = divmod(int(round(seconds / 60)), 60)
    return f"{h}h{m:02d}m"


def timed_runs(entry):
    """(wall seconds of each finished run, s per agent step of each run with a train.csv)."""
    base = path(os.path.join(entry["runs"], entry["task"], entry["variant"]))
    walls, steps = [], []
    for run in sorted(glob.glob(os.path.join(base, "s*"))):
        status = grid.read_status(run)
        if status.get("state") == "done" and "wall_s" in status:
            walls.append(status["wall_s"])
            rate = grid.median_steps_per_s(run)
            if math.isfinite(rate) and rate > 0:
                steps.append(1.0 / rate)
    return walls, steps


def span(values, fmt):
    lo, hi = fmt(min(values)), fmt(max(values))
    return lo if lo == hi else f"{lo}-{hi}"


def run_times(spec):
    rows = []
    for e in spec["run_times"]:
        walls, steps = timed_runs(e)
        if not walls:
            rows.append([e["what"], "not yet run", "-", "-"])
            continue
        rows.append([e["what"], span(walls, hours), len(walls),
                     span(steps, lambda s: f"{s:.2f}") if steps else "-"])
    est = spec.get("pixel_walker_estimate")
    if est:
        base = next(e for e in spec["run_times"] if e["what"] == est["from"])
        walker = [e for e in spec["run_times"] if e["task"] == "walker_walk" and "pixels" in e["what"]]
        _, steps = timed_runs(base)
        if steps and not any(timed_runs(e)[0] for e in walker):
            n = est["agent_steps"]
            rows.append([f"walker_walk from pixels, ProSpec: {n} agent steps at {est['label']} "
                         "s per step",
                         span([n * s for s in steps], hours) + " (estimate)", "-", "-"])
    ros = spec.get("ros_walker_rate")
    if ros and exists(ros["file"]):
        rate = ros_learning_rate(path(ros["file"]))
        rows.append([ros["what"], hours(ros["total_env_steps"] / rate) + " (projected)", "-",
                     f"{ros['action_repeat'] / rate:.2f}"])
    return table(["run (to 100k env steps)", "wall time per run", "runs", "s per agent step"], rows)


def permutation_p(a, b):
    """Two-sided exact permutation test of mean(a) - mean(b): the share of all splits of the
    pooled values into groups of len(a) and len(b) whose |difference| is at least the observed."""
    pooled, n = a + b, len(a)
    observed = abs(sum(a) / len(a) - sum(b) / len(b))
    hits = total = 0
    for idx in itertools.combinations(range(len(pooled)), n):
        x = [pooled[i] for i in idx]
        y = [pooled[i] for i in range(len(pooled)) if i not in idx]
        hits += abs(sum(x) / len(x) - sum(y) / len(y)) >= observed - 1e-9
        total += 1
    return hits / total


def pick_control(spec):
    """The pixel control of what the pick by CQ adds: each variant's finished seeds (their last
    evaluation at the grid's end) at the checkpoints and in AUC, and ProSpec against random-pick
    and ProSpec-NP by an exact two-sided permutation test over seeds."""
    pc = spec["pick_control"]
    summary, end = pc["summary"], pc["end_env_steps"]
    if not exists(summary):
        return [f"Not yet run (`scripts/prospec_grid.py run {pc['grid']}`)."]
    rows, finals = [], {}
    for variant, label in pc["variants"].items():
        curves = imag.seed_curves(path(summary), pc["task"], variant)
        done = [c for c in curves.values() if c and c[-1]["env_steps"] >= end]
        running = len(curves) - len(done)
        finals[variant] = [grid.at_step(c, end) for c in done]
        cells = [imag.cell([grid.at_step(c, st) for c in done], 1) for st in pc["at"]]
        rows.append([label, len(done), running] + cells +
                    [imag.cell([grid.area_under_curve(c) for c in done], 1)])
    out = table(["variant", "seeds done", "running"] + [f"at {st // 1000}k" for st in pc["at"]]
                + ["AUC"], rows)
    base = finals.get("prospec", [])
    for other in ("random_pick", "prospec_np"):
        o = finals.get(other, [])
        if len(base) >= 2 and len(o) >= 2:
            diff = sum(base) / len(base) - sum(o) / len(o)
            out += ["", f"ProSpec - {pc['variants'][other]} at {end // 1000}k: {diff:+.1f}, "
                        f"exact permutation p = {permutation_p(base, o):.3f} "
                        f"({len(base)} and {len(o)} seeds)."]
    return out


def ros_learning_rate(progress_file):
    """The median env steps/s of the agent node's progress lines once it updates (the lines of
    docs/results/ros_walker_step/*.txt: "... | N updates | R env steps/s | ETA ...")."""
    rates = []
    for line in open(progress_file):
        m = re.search(r"\| (\d+) updates \| ([\d.]+) env steps/s", line)
        if m and int(m.group(1)) > 0:
            rates.append(float(m.group(2)))
    if not rates:
        raise TablesError(f"{progress_file}: no progress line with updates")
    rates.sort()
    return rates[len(rates) // 2] if len(rates) % 2 else sum(rates[len(rates) // 2 - 1:][:2]) / 2


# ---- raw benchmark outputs ------------------------------------------------------------------

def speed_updates(spec):
    text = open(path(spec["speed"]["updates"])).read()
    one = text.split("== 2 thread(s)")[0]
    gemm = re.search(r"GEMM 2048x2048 ([\d.]+) GFLOP/s", one).group(1)
    bf16 = re.search(r"bf16 GEMM 2048x2048 ([\d.]+) GFLOP/s", one).group(1)
    rows = []
    for m in re.finditer(r"pixel (SAC|ProSpec)\s+batch (\d+) (.+?)\s{2,}([\d.]+) s\s+x([\d.]+) of "
                         r"fp32\s+([\d.]+) GFLOP/s", one):
        kind, batch, path_, sec, speedup, gflops = m.groups()
        if "fp32 default" in path_ or path_ == "bf16, channels-last, one pass":
            rows.append([kind, batch, path_.replace(" (the fp32 default)", ""), sec,
                         f"{float(speedup):.2f}x", gflops])
    out = table(["update", "batch", "encoder path", "s per update", "against fp32",
                 "GFLOP/s (SAC part)"], rows)
    return out + ["", f"One thread. This CPU's limit, measured in the same run: fp32 GEMM "
                      f"{gemm} GFLOP/s, bf16 GEMM {bf16} GFLOP/s (2048x2048)."]


def speed_state_parts(spec):
    text = open(path(spec["speed"]["state_parts"])).read()
    rows = []
    for block in re.findall(r"== new \(round (\d)\)\n(.*?)(?=\n==|\n\n)", text, re.S):
        rnd, body = block
        vals = dict(re.findall(r"^\s+(.+?)\s+median\s+([\d.]+) ms", body, re.M))
        rows.append([f"round {rnd}", vals["Learner::update SAC only"],
                     vals["Learner::update + prediction (ProSpec-NC)"],
                     vals["Learner::update full ProSpec"], vals["prediction loss fwd+bwd"],
                     vals["cycle loss fwd+bwd"]])
    runs = {k: [] for k in ("full_new", "sac_new")}
    for k, v in re.findall(r"^(full_new|sac_new) ([\d.]+) s wall", text, re.M):
        runs[k].append(float(v))
    out = table(["median of calls", "SAC only (ms)", "+ prediction, ProSpec-NC (ms)",
                 "full ProSpec (ms)", "prediction loss (ms)", "cycle loss (ms)"], rows)
    ratio = sum(runs["full_new"]) / sum(runs["sac_new"])
    return out + ["", f"Whole runs of 1000 updates (walker_walk, 3000 env steps): full ProSpec "
                      f"{' / '.join(f'{v:.2f}' for v in runs['full_new'])} s against plain SAC "
                      f"{' / '.join(f'{v:.2f}' for v in runs['sac_new'])} s, {ratio:.1f}x."]


def speed_acting(spec):
    text = open(path(spec["speed"]["acting"])).read()
    vals = {}
    for obs, what, which, ms in re.findall(r"^act (state|pixels)\s+(plain policy|planner k=\d+ t=\d+)"
                                           r"\s+(libtorch|fast)\s+median\s+([\d.]+) ms", text, re.M):
        vals[(obs, which, what)] = ms
    settings = ["plain policy", "planner k=3 t=6", "planner k=9 t=3", "planner k=32 t=6"]
    rows = []
    for obs in ("state", "pixels"):
        for which in ("fast", "libtorch"):
            rows.append([obs, which] + [vals.get((obs, which, s), "-") + " ms" for s in settings])
    return table(["observation", "acting path", "policy alone"] + settings[1:], rows)


def step_profiles(spec):
    """scripts/bench_step_profile.sh's tables side by side, one column pair per file (its
    heading line says the task, the steps and the thread counts): the step's parts to depth 1,
    the update's to depth 2."""
    files = sorted(glob.glob(path(spec["speed"]["step_profiles"])))
    if not files:
        return ["Not yet run (`scripts/bench_step_profile.sh OUT_DIR BUILD_DIR`; its tables go to "
                "docs/results/step_profile_*.txt)."]
    order, values, headings = [], {}, []
    for f in files:
        lines = open(f).read().splitlines()
        if not lines or not lines[0].startswith("step profile: "):
            raise TablesError(f"{f}: not a step profile (no 'step profile: ' heading)")
        headings.append(f"`{os.path.basename(f)}`: {lines[0][len('step profile: '):]}")
        for line in lines[2:]:
            # step_profile.h's "%-46s %9.2f %8.1f %11.2f": the label, indented by depth
            m = re.match(r"(\s*\S.*?)\s+(-?[\d.]+)\s+(-?[\d.]+)\s+(-?[\d.]+)$", line)
            if not m:
                continue
            label = m.group(1).rstrip()
            depth = (len(label) - len(label.lstrip())) // 2
            if depth == 0:
                top = label.strip()
            # The update's parts to depth 2; the step's to depth 1 (render is env_step whole).
            if depth > 2 or (depth == 2 and top != "update"):
                continue
            key = (depth, label.strip())
            if key not in values:
                order.append(key)
                values[key] = {}
            values[key][f] = (m.group(2), m.group(3))
    rows = []
    for depth, label in order:
        row = [("&nbsp;&nbsp;" * depth) + label]
        for f in files:
            ms, pct = values[(depth, label)].get(f, ("-", "-"))
            row += [ms, pct]
        rows.append(row)
    header = ["part"]
    for i in range(len(files)):
        header += [f"({i + 1}) ms per step", f"({i + 1}) % of the step"]
    caption = "; ".join(f"({i + 1}) {h}" for i, h in enumerate(headings))
    return [caption, ""] + table(header, rows)


def ros_loop(spec):
    """The ROS loop against the headless trainer: scripts/bench_before_after_table.py's last row
    (the later tree's second round, on the quieter machine)."""
    here = os.path.dirname(os.path.abspath(__file__))
    r = subprocess.run([sys.executable, os.path.join(here, "bench_before_after_table.py"),
                        path(spec["speed"]["ros_loop"])], capture_output=True, text=True)
    if r.returncode != 0:
        raise TablesError(f"bench_before_after_table.py: {r.stderr.strip()}")
    last = [c.strip() for c in r.stdout.strip().splitlines()[-1].strip("|").split("|")]
    rows = []
    for label, headless, ros in (("tiny networks (test/agent/small_state.yaml)", last[6], last[7]),
                                 ("Table 14 networks, state, batch 128", last[8], last[9])):
        rows.append([label, headless, ros, f"{100 * float(ros) / float(headless):.0f} %"])
    return table(["case", "headless prospec_train (agent steps/s)", "ROS loop (agent steps/s)",
                  "ROS / headless"], rows)


def csv_rows(rel):
    with open(path(rel)) as f:
        return list(csv.DictReader(f))


def simulator(spec):
    rows = [[r["task"], r["action_repeat"], r["raw_state"], r["node_state"], r["raw_84x84"],
             r["node_84x84"]] for r in csv_rows(spec["speed"]["simulator"])]
    return table(["task", "action repeat", "raw loop, state", "node (lock-step ROS), state",
                  "raw loop, 84x84 pixels", "node, 84x84 pixels"], rows)


def streams(spec):
    rows = []
    for r in csv_rows(spec["speed"]["streams"]):
        ceiling = r["raw_loop_ceiling"]
        frac = f"{float(r['agent_steps_per_s']) / float(ceiling):.3f}" if ceiling else "-"
        rows.append([r["run"], r["n"], r["agent_steps_per_s"], r["env_steps_per_s"],
                     r["updates_per_s"], ceiling or "-", frac])
    return table(["run", "N simulators", "agent steps/s", "env steps/s", "updates/s",
                  "N x raw loop", "fraction"], rows)


def realtime(spec):
    rows = [[r["real_time_factor"] + f" ({r['period_ms']} ms)", r["learner"], r["agent_steps_per_s"],
             f"{r['latency_p50_ms']} / {r['latency_p99_ms']} ms", f"{r['missed']} of {r['periods']}"]
            for r in csv_rows(spec["speed"]["realtime"])]
    return table(["real-time factor (period)", "learner", "agent steps/s", "latency p50 / p99",
                  "missed periods"], rows)


def soak(spec):
    rows = []
    for e in spec["soak"]:
        with open(path(e["summary"])) as f:
            s = json.load(f)
        lo, hi = s["agent_rss_mib_after_full_min_max"]
        rows.append([e["run"], f"{s['machine_load_1min_mean']:.1f}", f"{s['duration_min']:.0f} min",
                     f"{s['service_calls']} / {s['unexpected_service_answers']}",
                     f"{s['sim_kills']} / {min(s['recoveries_s']):.2f}-{max(s['recoveries_s']):.2f} s",
                     f"{lo}-{hi} MiB", f"{s['stalls']} / {s['stall_max_s']:.2f} s",
                     f"{s['stop_seconds']:.2f} s"])
    return table(["run", "load (2 cores)", "length", "service calls / wrong answers",
                  "simulator kills / back in", "agent memory once the replay is full",
                  "stalls > 1 s / longest", "Ctrl-C to gone"], rows)


BLOCKS = {"pick_control": pick_control, "readme_headline": readme_headline, "readme_times": readme_times,
          "state_headline": state_headline, "state_settings": state_settings,
          "pixels_headline": pixels_headline, "pixel_curves": pixel_curves, "ablation": ablation,
          "planner_pick": planner_pick, "run_times": run_times, "speed_updates": speed_updates,
          "speed_state_parts": speed_state_parts, "speed_acting": speed_acting,
          "step_profiles": step_profiles, "ros_loop": ros_loop, "simulator": simulator,
          "streams": streams, "realtime": realtime, "soak": soak}


def render(spec, name):
    if name not in BLOCKS:
        raise TablesError(f"unknown block '{name}' (known: {', '.join(sorted(BLOCKS))})")
    try:
        return BLOCKS[name](spec)
    except (OSError, KeyError, ValueError, IndexError, AttributeError, ZeroDivisionError) as e:
        raise TablesError(f"block {name}: {type(e).__name__}: {e}")


def fill(spec, text, where):
    """The page with every block regenerated, and the problems found (hand-typed tables)."""
    out, problems, inside, cache = [], [], None, {}
    for n, line in enumerate(text.splitlines(), 1):
        m = BEGIN.match(line)
        if m:
            if inside:
                problems.append(f"{where}:{n}: block '{m.group(1)}' opens inside '{inside}'")
            inside = m.group(1)
            if inside not in cache:
                cache[inside] = render(spec, inside)
            out += [line] + cache[inside]
            continue
        if line == END:
            if not inside:
                problems.append(f"{where}:{n}: an end with no block open")
            inside = None
            out.append(line)
            continue
        if inside:
            continue  # the old content, replaced
        if line.startswith("|") and where.endswith("RESULTS.md"):
            problems.append(f"{where}:{n}: a table outside the generated blocks: {line[:60]}")
        out.append(line)
    if inside:
        problems.append(f"{where}: block '{inside}' is not closed")
    return "\n".join(out) + "\n", problems


def main(argv):
    global ROOT
    if len(argv) >= 2 and argv[0] == "--root":
        ROOT, argv = os.path.abspath(argv[1]), argv[2:]
    if not argv or argv[0] not in ("--write", "--check", "--print") or len(argv) < 2:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    try:
        with open(path(SPEC)) as f:
            spec = yaml.safe_load(f)
        if argv[0] == "--print":
            print("\n".join(render(spec, argv[1])))
            return 0
        failed = False
        for page in argv[1:]:
            with open(page) as f:
                text = f.read()
            new, problems = fill(spec, text, page)
            for p in problems:
                print(f"results_tables: {p}", file=sys.stderr)
            failed |= bool(problems)
            if argv[0] == "--write":
                if new != text:
                    with open(page, "w") as f:
                        f.write(new)
            elif new != text:
                old_lines, new_lines = text.splitlines(), new.splitlines()
                for i in range(max(len(old_lines), len(new_lines))):
                    a = old_lines[i] if i < len(old_lines) else ""
                    b = new_lines[i] if i < len(new_lines) else ""
                    if a != b:
                        print(f"results_tables: {page}:{i + 1} differs from the rows:\n"
                              f"  page: {a}\n  rows: {b}\n"
                              f"run scripts/results_tables.py --write {' '.join(argv[1:])}",
                              file=sys.stderr)
                        break
                failed = True
    except (TablesError, OSError, yaml.YAMLError) as e:
        print(f"results_tables: {e}", file=sys.stderr)
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
