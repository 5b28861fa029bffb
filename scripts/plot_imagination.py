#!/usr/bin/env python3
"""How good the imagination is over a training run, from the agent's training_stats.csv.

  scripts/plot_imagination.py RUN_DIR [--out PNG] [--bin-env-steps 5000]

Reads RUN_DIR/training_stats.csv (one row per ~training_stats report; the imagination columns
are per-horizon lists "e1;e2;...", averaged over that report's completed checks) and, per bin of
env steps, averages each horizon step's error weighted by the checks behind it. Writes a PNG
(gnuplot) with three panels (imagined vs true probe-body position; the dynamics model's latent MSE under
the executed actions beside the "nothing changes" yardstick; the probe's held-out and training
MSE) and prints the table the PNG shows.
"""
import argparse
import csv
import math
import os
import shutil
import subprocess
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


def plot(bins, horizon, bin_steps, out, title):
    """Three panels by gnuplot (a Debian package, as for scripts/prospec_grid.py's plots)."""
    if not shutil.which("gnuplot"):
        print("plot_imagination: gnuplot not found, no PNG", file=sys.stderr)
        return
    data = out + ".dat"
    with open(data, "w") as f:
        # env steps, then per j: position, model, still; then probe held-out, probe training.
        for start, b in bins.items():
            cols = [start + bin_steps / 2]
            for j in range(horizon):
                for key in ("position", "model", "still"):
                    cols.append(b[key][j] if j < len(b[key]) else float("nan"))
            cols += [b["probe"], b["probe_loss"]]
            f.write(" ".join("NaN" if not math.isfinite(c) else f"{c:g}" for c in cols) + "\n")
    col = lambda j, k: 2 + 3 * j + k  # k: 0 position, 1 model, 2 still
    pos = ", ".join(f"'{data}' using 1:{col(j, 0)} with lines lw 2 lc palette frac "
                    f"{j / max(1, horizon - 1):.3f} title 'j={j + 1}'" for j in range(horizon))
    lat = ", ".join(f"'{data}' using 1:{col(j, 1)} with lines lw 2 lc palette frac "
                    f"{j / max(1, horizon - 1):.3f} title 'model j={j + 1}', "
                    f"'{data}' using 1:{col(j, 2)} with lines dt 3 lc palette frac "
                    f"{j / max(1, horizon - 1):.3f} title 'still j={j + 1}'"
                    for j in range(horizon))
    probe = (f"'{data}' using 1:{2 + 3 * horizon} with lines lw 2 title 'held out', "
             f"'{data}' using 1:{3 + 3 * horizon} with lines lw 2 title 'training batches'")
    script = (
        "set terminal pngcairo noenhanced size 1500,450 font ',9'\n"
        f"set output '{out}'\n"
        "set palette defined (0 'dark-blue', 1 'dark-green', 2 'orange')\nunset colorbox\n"
        f"set multiplot layout 1,3 title 'imagination over training: {title}'\n"
        "set grid\nset xlabel 'env steps'\nset key top right\n"
        "set title 'imagined vs true probe-body position'\nset ylabel 'mean distance (m)'\n"
        f"plot {pos}\n"
        "set title 'latent MSE: model (executed actions) vs nothing changes'\n"
        "set ylabel 'MSE'\nset logscale y\n"
        f"plot {lat}\n"
        "set title 'probe decoding MSE {vx, y, z}'\n"
        f"plot {probe}\n"
        "unset multiplot\n")
    subprocess.run(["gnuplot"], input=script, text=True, check=False)
    os.remove(data)
    print(f"wrote {out}")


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
    out = args.out or os.path.join(args.run_dir, "imagination.png")
    plot(bins, horizon, args.bin_env_steps, out, os.path.abspath(args.run_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main())
