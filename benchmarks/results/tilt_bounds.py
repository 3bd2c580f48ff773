#!/usr/bin/env python3
"""tilt_bounds.py DB

The slices of docs/results.md judged at tilt bounds of 10, 15 and 20 deg from the stored tilts
(the criterion is 15 deg and stays so): a trial of the validate-top-x campaign counts as held at a
bound when it succeeded or failed `tilted` only, with its tilt when grasped and at the end both
within the bound; the limit held on each side is the largest offset up to which at least 2 of 3
seeds are held at every offset from 0. Needs python3 with its sqlite3 module.
"""
import collections
import sqlite3
import sys

c=sqlite3.connect(sys.argv[1])
rows=c.execute("SELECT form, strategy, offset_x_mm, outcome, failure_reason, grasp_tilt_deg, final_tilt_deg FROM trial_results WHERE campaign='validate-top-x'").fetchall()
for form in (2,3,5):
  for strat in ('non_adaptive','adaptive'):
    out=[]
    for B in (10,15,20):
        ok=collections.defaultdict(int)
        for f,s,x,o,r,gt,ft in rows:
            if f!=form or s!=strat: continue
            judged = (o=='success' or r=='tilted') and gt is not None and gt<=B and ft<=B
            ok[x]+=1 if judged else 0
        def held(sign):
            h=None
            for k in range(0,55,5):
                if ok[sign*k]>=2: h=k
                else: break
            return h
        out.append('%d deg: +x %s, -x %s'%(B, held(1), held(-1)))
    print(form, strat, ' | '.join(out))
