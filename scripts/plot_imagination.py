#!/usr/bin/env python3
"""How good the imagination is over a training run, from the agent's training_stats.csv.

  scripts/plot_imagination.py RUN_DIR [--out PNG] [--bin-env-steps 5000]

Reads RUN_DIR/training_stats.csv (one row per ~training_stats report; the imagination columns
are per-horizon lists "e1;e2;...", averaged over that report's completed checks) and, per bin of
env steps, averages each horizon step's error weighted by the checks behind it. Writes a PNG
with three panels (imagined vs true probe-body position; the dynamics model's latent MSE under
the executed actions beside the "nothing changes" yardstick; the probe's held-out and training
MSE) and prints the table the PNG shows.
"""
import argparse
import csv
import math
import os
import sys


def values(cell):
    return [float(v) for v in cell.split(";")] if cell else []


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def binned(rows, bin_steps):
    """{bin start: {"position": [..], "model": [..], "still": [..], "probe": x, "probe_loss": y}}"""
    sums = {}
    for row in rows:
        checks = int(float(row.get("imagination_checks") or 0))
        start = int(float(row["env_steps"])) // bin_steps * bin_steps
        b = sums.setdefault(start, {"n": 0, "position": [], "model": [], "still": [],
                                    "probe": [0.0, 0], "probe_loss": [0.0, 0]})
        probe = float(row.get("probe_heldout_error") or "nan")
        if math.isfinite(probe):
            b["probe"][0] += probe
            b["probe"][1] += 1
        loss = float(row.get("probe_loss") or "nan")
        if math.isfinite(loss):
            b["probe_loss"][0] += loss
            b["probe_loss"][1] += 1
        if checks == 0:
            continue
        b["n"] += checks
        for key, column in (("position", "imagined_position_error"),
                            ("model", "model_latent_error"), ("still", "still_latent_error")):
            for j, v in enumerate(values(row.get(column, ""))):
                if not math.isfinite(v):
                    continue
                while len(b[key]) <= j:
                    b[key].append([0.0, 0])
                b[key][j][0] += v * checks
                b[key][j][1] += checks
    out = {}
    for start, b in sorted(sums.items()):
        mean = lambda pairs: [s / n if n else float("nan") for s, n in pairs]
        out[start] = {k: mean(b[k]) for k in ("position", "model", "still")}
        out[start]["checks"] = b["n"]
        out[start]["probe"] = b["probe"][0] / b["probe"][1] if b["probe"][1] else float("nan")
        out[start]["probe_loss"] = (b["probe_loss"][0] / b["probe_loss"][1]
                                    if b["probe_loss"][1] else float("nan"))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run_dir")
    p.add_argument("--out", help="PNG path (default RUN_DIR/imagination.png)")
    p.add_argument("--bin-env-steps", type=int, default=5000)
    args = p.parse_args()
    path = os.path.join(args.run_dir, "training_stats.csv")
    try:
        rows = read_rows(path)
    except OSError as e:
        print(f"plot_imagination: cannot read {path}: {e.strerror}", file=sys.stderr)
        return 1
    if not rows or "imagination_checks" not in rows[0]:
        print(f"plot_imagination: {path} has no imagination columns", file=sys.stderr)
        return 1
    bins = binned(rows, args.bin_env_steps)
    horizon = max((len(b["position"]) for b in bins.values()), default=0)
    print("env steps | checks | position error j=1..t (m) | model latent MSE | still latent MSE "
          "| probe held-out MSE | probe train MSE")
    for start, b in bins.items():
        fmt = lambda xs: " ".join(f"{x:.3f}" for x in xs)
        print(f"{start:>9} | {b['checks']:>6} | {fmt(b['position'])} | {fmt(b['model'])} | "
              f"{fmt(b['still'])} | {b['probe']:.4f} | {b['probe_loss']:.4f}")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    steps = [s + args.bin_env_steps / 2 for s in bins]
    cmap = plt.get_cmap("viridis")
    for j in range(horizon):
        colour = cmap(j / max(1, horizon - 1))
        pick = lambda key: [b[key][j] if j < len(b[key]) else float("nan") for b in bins.values()]
        axes[0].plot(steps, pick("position"), color=colour, label=f"j={j + 1}")
        axes[1].plot(steps, pick("model"), color=colour, label=f"model j={j + 1}")
        axes[1].plot(steps, pick("still"), color=colour, linestyle=":",
                     label=f"nothing changes j={j + 1}")
    axes[0].set_title("imagined vs true probe-body position")
    axes[0].set_ylabel("mean distance (m)")
    axes[1].set_title("latent MSE: model (executed actions) vs still")
    axes[1].set_yscale("log")
    axes[2].plot(steps, [b["probe"] for b in bins.values()], label="held out (unseen latents)")
    axes[2].plot(steps, [b["probe_loss"] for b in bins.values()], label="training batches")
    axes[2].set_title("probe decoding MSE {vx, y, z}")
    axes[2].set_yscale("log")
    for ax in axes:
        ax.set_xlabel("env steps")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"imagination over training: {os.path.abspath(args.run_dir)}", fontsize=9)
    fig.tight_layout()
    out = args.out or os.path.join(args.run_dir, "imagination.png")
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
