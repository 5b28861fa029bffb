#!/usr/bin/env python3
"""Timing summary and learning curve of one prospec_train run (scripts/device/gpu_run.sh).

Reads OUT/train.csv, eval.csv, config.yaml and nvidia_smi.csv (when present); writes
OUT/summary.md and OUT/curve.svg, and prints the summary. Standard library only: the GPU machine
has python3 but not necessarily numpy, matplotlib or PyYAML.
"""
import argparse
import csv
import math
import os
import re
import sys


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def config_values(path):
    """section.key -> text, from the two-level YAML prospec_train writes."""
    values, section = {}, None
    if not os.path.exists(path):
        return values
    for line in open(path):
        m = re.match(r"^(\w+):\s*$", line)
        if m:
            section = m.group(1)
            continue
        m = re.match(r"^\s+(\w+):\s*(.*?)\s*$", line)
        if m and section:
            values[section + "." + m.group(1)] = m.group(2).strip("'\"")
    return values


def gpu_memory(path):
    """(largest memory.used, memory.total) in MiB from nvidia-smi's CSV, or None."""
    rows = read_csv(path)
    used = [number(r.get(" memory.used [MiB]", r.get("memory.used [MiB]"))) for r in rows]
    total = [number(r.get(" memory.total [MiB]", r.get("memory.total [MiB]"))) for r in rows]
    used = [u for u in used if not math.isnan(u)]
    total = [t for t in total if not math.isnan(t)]
    return (max(used), max(total) if total else math.nan) if used else None


def svg_curve(train, evals, path):
    """Episode returns (grey) and evaluation means (blue) over env steps, as a plain SVG."""
    points = [(number(r["env_steps"]), number(r["return"])) for r in train]
    eval_points = [(number(r["env_steps"]), number(r["mean_return"])) for r in evals]
    every = [p for p in points + eval_points if not math.isnan(p[1])]
    width, height, pad = 640, 360, 50
    x_max = max([p[0] for p in every] + [1.0])
    y_max = max([p[1] for p in every] + [1.0])

    def xy(p):
        return (pad + (width - 2 * pad) * p[0] / x_max,
                height - pad - (height - 2 * pad) * p[1] / y_max)

    def polyline(ps, colour):
        if not ps:
            return ""
        text = " ".join("%.1f,%.1f" % xy(p) for p in ps)
        return ('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>\n' % (colour, text) +
                "".join('<circle cx="%.1f" cy="%.1f" r="3" fill="%s"/>\n' % (*xy(p), colour)
                        for p in ps))

    with open(path, "w") as f:
        f.write('<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d">\n' % (width, height))
        f.write('<rect width="100%" height="100%" fill="white"/>\n')
        f.write('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="black"/>\n' %
                (pad, height - pad, width - pad, height - pad))
        f.write('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="black"/>\n' %
                (pad, pad, pad, height - pad))
        f.write('<text x="%d" y="%d" font-size="12">env steps (max %d)</text>\n' %
                (width // 2 - 50, height - 15, x_max))
        f.write('<text x="5" y="%d" font-size="12">return (max %.0f)</text>\n' % (pad - 15, y_max))
        f.write('<text x="%d" y="20" font-size="12">walker_walk pixels: episodes (grey), '
                'evaluations (blue)</text>\n' % pad)
        f.write(polyline([p for p in points if not math.isnan(p[1])], "grey"))
        f.write(polyline([p for p in eval_points if not math.isnan(p[1])], "blue"))
        f.write("</svg>\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", required=True)
    parser.add_argument("--device", default="cuda")
    parser.add_argument("--seconds", type=float, default=math.nan, help="training time limit")
    parser.add_argument("--target-env-steps", type=int, default=100000)
    args = parser.parse_args()

    train = read_csv(os.path.join(args.out, "train.csv"))
    evals = read_csv(os.path.join(args.out, "eval.csv"))
    config = config_values(os.path.join(args.out, "config.yaml"))
    batch = config.get("sac.batch_size", "?")
    repeat = number(config.get("env.action_repeat", "2"))
    lines = ["# prospec_train walker_walk from pixels on %s" % args.device, ""]
    lines.append("- config: batch %s, render backend %s, device %s" %
                 (batch, config.get("render.backend", "?"), config.get("system.device", "?")))
    if not train:
        lines.append("- no episode finished within %.0f s: no rates to report" % args.seconds)
    else:
        last = train[-1]
        steps, wall = number(last["env_steps"]), number(last["wall_s"])
        # Episodes with a critic loss had learner updates (one per agent step); the others are
        # the initial uniform exploration (acting and rendering only).
        learning = [r for r in train if not math.isnan(number(r["critic_loss"]))]
        exploring = [r for r in train if math.isnan(number(r["critic_loss"]))]
        lines.append("- %d episodes, %d env steps in %.0f s of training (%.1f env steps/s overall)" %
                     (len(train), steps, wall, steps / max(wall, 1e-9)))
        explore_rate = (sum(number(r["agent_steps_per_s"]) for r in exploring) / len(exploring) *
                        repeat if exploring else math.nan)
        if exploring:
            lines.append("- exploration: %.1f env steps/s (acting + rendering, no updates)" %
                         explore_rate)
        if learning:
            agent_rate = sum(number(r["agent_steps_per_s"]) for r in learning) / len(learning)
            learn_rate = agent_rate * repeat
            lines.append("- learning: %.2f updates/s at batch %s (one update per agent step, "
                         "acting and rendering included) = %.1f env steps/s" %
                         (agent_rate, batch, learn_rate))
            explore_steps = number(config.get("sac.initial_random_env_steps", "1000"))
            rest = max(args.target_env_steps - explore_steps, 0)
            projected = (explore_steps / explore_rate if explore_rate > 0 else 0) + rest / learn_rate
            lines.append("- projected time to %d env steps: %.1f h (evaluations not included)" %
                         (args.target_env_steps, projected / 3600))
        else:
            lines.append("- no episode with learner updates finished: updates/s not measured")
        if evals:
            lines.append("- last evaluation at %s env steps: mean return %s" %
                         (evals[-1]["env_steps"], evals[-1]["mean_return"]))
    memory = gpu_memory(os.path.join(args.out, "nvidia_smi.csv"))
    if memory:
        lines.append("- GPU memory: %.0f MiB used at most, of %.0f MiB (nvidia-smi every 2 s)" %
                     memory)
    elif args.device == "cuda":
        lines.append("- GPU memory: no nvidia-smi samples")
    svg_curve(train, evals, os.path.join(args.out, "curve.svg"))
    text = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "summary.md"), "w") as f:
        f.write(text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
