#!/usr/bin/env python3
"""Where an agent's steps are lost: for every step of an `eval` run whose candidate views show no
goal-type room while the unvisited candidates show more than one type (the steps a subgoal must
decide), how often the chosen candidate is the teacher's, and how often the teacher's candidate
view shows the current room's type (a move inside the room). docs/prediction.md quotes it.
Usage: scripts/teacher-agreement.py RESULTS_DIR [RESULTS_DIR ...]
"""
import glob, json, sys

def top(p):
    return max(p, key=p.get) if p else None

for run in sys.argv[1:]:
    n = chosen = inside = 0
    for f in glob.glob(run + '/traces/*.json'):
        t = json.load(open(f))
        goal = t['episode']['goal_region_label']
        for s in t['steps']:
            if s['chosen'] < 0:
                continue
            cands = s['candidates']
            if any(top(c['view']) == goal for c in cands):
                continue
            if len({top(c['view']) for c in cands if not c['visited']}) < 2:
                continue
            teacher = [c for c in cands if c['viewpoint'] == s['teacher']]
            if not teacher:
                continue
            n += 1
            chosen += cands[s['chosen']]['viewpoint'] == s['teacher']
            inside += top(teacher[0]['view']) == s['truth']['type']
    if n == 0:
        sys.exit(f"{run}: no deciding steps in the traces")
    print(f"{run}: {n} deciding steps, chosen = teacher {100 * chosen / n:.1f} %, teacher inside the current room {100 * inside / n:.1f} %")
