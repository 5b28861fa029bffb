#!/usr/bin/env python3
"""docs/studies/pixels_cartpole.md's bf16 against fp32 table (issue 25 item 1): cartpole_swingup from pixels,
two seeds per precision to 30k env steps, from the committed evaluation rows."""
import csv, statistics as st
def rows(p):
    return [(int(float(r['env_steps'])), float(r['mean_return'])) for r in csv.DictReader(open(p))]
import os
R=os.path.join(os.path.dirname(os.path.abspath(__file__)), '..') + '/'
runs={('bf16',1):rows(R+'docs/results/pixels_cartpole_partial/prospec_bf16_s1_eval.csv'),
      ('fp32',1):rows(R+'docs/results/pixels_cartpole_partial/prospec_fp32_s1_eval.csv'),
      ('bf16',2):rows(R+'docs/results/pixels_precision_cartpole_runs/cartpole_swingup/bf16/s2/eval.csv'),
      ('fp32',2):rows(R+'docs/results/pixels_precision_cartpole_runs/cartpole_swingup/fp32/s2/eval.csv')}
def upto(r, n=30500): return [x for x in r if x[0] <= n]
def auc(r):
    r=upto(r); a=sum((b[0]-x[0])*(x[1]+b[1])/2 for x,b in zip(r,r[1:])); return a/(r[-1][0]-r[0][0])
def at(r, step):  # nearest evaluation at or after step (bf16 s2's sit at x440 after its resume)
    c=[x for x in r if x[0] >= step and x[0] < step+1000]; return c[0][1] if c else float('nan')
for k,r in runs.items(): print(k, [(s,round(v,1)) for s,v in upto(r)])
print("| env steps | bf16 s1 | bf16 s2 | fp32 s1 | fp32 s2 | bf16 mean | fp32 mean | difference | seed gap bf16 | seed gap fp32 |")
for step in range(5000,30001,5000):
    b=[at(runs[('bf16',s)],step) for s in (1,2)]; f=[at(runs[('fp32',s)],step) for s in (1,2)]
    print(f"| {step} | {b[0]:.1f} | {b[1]:.1f} | {f[0]:.1f} | {f[1]:.1f} | {st.mean(b):.1f} | {st.mean(f):.1f} | {st.mean(b)-st.mean(f):+.1f} | {abs(b[0]-b[1]):.1f} | {abs(f[0]-f[1]):.1f} |")
ab=[auc(runs[('bf16',s)]) for s in (1,2)]; af=[auc(runs[('fp32',s)]) for s in (1,2)]
print("AUC 0-30k", [round(x,1) for x in ab], [round(x,1) for x in af], "means", round(st.mean(ab),1), round(st.mean(af),1))
