#!/usr/bin/env python3
"""areas.py DB CAMPAIGN STEP_MM

The area figures of docs/results.md ("The grids and their areas") from a results database of
reproduce.sh: per setting of the grid campaign, the covered area (cells with a success rate of at
least 50 %) of each strategy and their ratio, that ratio split into the x-extent ratio (the number
of columns with a covered cell, times the step) and the width ratio (the area over the x-extent),
and the area weighted by the success rate. With more than one trial per cell, a 95 % bootstrap
interval of both ratios over the seeds (each cell's repetitions resampled, the two strategies of a
repetition together; 1000 resamples, seed 35). Needs python3 with its sqlite3 module.
"""
import collections
import random
import sqlite3
import sys

db=sys.argv[1]; camp=sys.argv[2]; step=float(sys.argv[3])
c=sqlite3.connect(db)
rows=c.execute("SELECT form, approach, strategy, offset_x_mm, offset_y_mm, repetition, outcome='success' FROM trial_results WHERE campaign=?", (camp,)).fetchall()
cells=collections.defaultdict(list)
for f,a,s,x,y,rep,ok in rows: cells[(f,a,s,x,y)].append((rep,ok))
def measures(cellrates):
    # cellrates: {(x,y): rate}
    held=[(x,y) for (x,y),r in cellrates.items() if r>=0.5]
    area=len(held)*step*step
    xs=set(x for x,y in held)
    xext=len(xs)*step
    width=area/xext if xext else 0
    weighted=sum(cellrates.values())*step*step
    return area,xext,width,weighted
settings=sorted(set((f,a) for f,a,s,x,y in cells))
random.seed(35)
for f,a in settings:
    res={}
    for s in ('adaptive','non_adaptive'):
        cr={(x,y):sum(o for _,o in v)/len(v) for (ff,aa,ss,x,y),v in cells.items() if (ff,aa,ss)==(f,a,s)}
        res[s]=measures(cr)
    A,N=res['adaptive'],res['non_adaptive']
    line="%d %s: area %.0f/%.0f ratio %.2f | x-extent %.0f/%.0f ratio %.2f | width %.1f/%.1f ratio %.2f | weighted %.0f/%.0f ratio %.2f"%(f,a,A[0],N[0],A[0]/N[0],A[1],N[1],A[1]/N[1],A[2],N[2],A[2]/N[2],A[3],N[3],A[3]/N[3])
    reps=max(len(v) for v in cells.values())
    if reps>1:
        # bootstrap over seeds: resample each cell's repetitions, the pair (adaptive, non-adaptive) of a
        # repetition together
        keys=sorted(set((x,y) for (ff,aa,ss,x,y) in cells if (ff,aa)==(f,a)))
        ratios=[];wr=[]
        for b in range(1000):
            cra={};crn={}
            for k in keys:
                va=dict(cells[(f,a,'adaptive')+k]); vn=dict(cells[(f,a,'non_adaptive')+k])
                rs=list(va.keys())
                pick=[random.choice(rs) for _ in rs]
                cra[k]=sum(va[r] for r in pick)/len(pick); crn[k]=sum(vn[r] for r in pick)/len(pick)
            ma=measures(cra); mn=measures(crn)
            if mn[0]>0: ratios.append(ma[0]/mn[0])
            if mn[3]>0: wr.append(ma[3]/mn[3])
        ratios.sort(); wr.sort()
        line+=" | 95%% bootstrap ratio %.2f-%.2f, weighted %.2f-%.2f"%(ratios[25],ratios[974],wr[25],wr[974])
    print(line)
