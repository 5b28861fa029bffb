#!/usr/bin/env python3
"""One table from a before/after benchmark log (docs/results/issue29_bench_before_after.txt, written by
alternating prospec_benchmark --no-pixel-updates --quick --cpu-time and scripts/bench_agent.sh over two
trees): per tree and round the planner latencies, the state update and the ROS loop against the
headless trainer.  usage: scripts/bench_before_after_table.py LOG"""
import re, sys, collections
txt = open(sys.argv[1]).read()
blocks = re.split(r"===== round (\d), tree (\S+) \((\w+)\)[^\n]*\n", txt)
rows = collections.OrderedDict()
for i in range(1, len(blocks) - 1, 4):
    rnd, tree, rev, body = blocks[i], blocks[i+1], blocks[i+2], blocks[i+3]
    key = f"{rev} r{rnd}"
    def g(pat):
        m = re.search(pat, body); return m.group(1) if m else "-"
    rows[key] = [g(r"act state  planner k=3 t=6  fast\s+median\s+([\d.]+)"), g(r"act pixels planner k=3 t=6  fast\s+median\s+([\d.]+)"),
                 g(r"fast plan\(\) k=3 t=6 / k=9 t=3 / k=1 t=6:\s+median\s+([\d.]+)"),
                 g(r"update state  batch 512, SAC only:\s+([\d.]+)"), g(r"update state  batch 512, \+ prediction \+ cycle:\s+([\d.]+)"),
                 g(r"\[tiny\] headless prospec_train: ([\d.]+)"), g(r"\[tiny\] ROS loop: steps \d+ in [\d.]+ s: ([\d.]+)"),
                 g(r"\[table14_state_b128\] headless prospec_train: ([\d.]+)"), g(r"\[table14_state_b128\] ROS loop: steps \d+ in [\d.]+ s: ([\d.]+)")]
print("| tree, round | act state k=3 t=6 fast (ms) | act pixels k=3 t=6 fast (ms) | fast plan() k=3 t=6 (ms) | update state 512 SAC (ms) | update state 512 full ProSpec (ms) | tiny headless (agent steps/s) | tiny ROS loop | Table 14 state b128 headless | Table 14 ROS loop |")
print("|---" * 10 + "|")
for k, v in rows.items(): print(f"| {k} | " + " | ".join(v) + " |")
