#!/usr/bin/env python3
"""How often the perception's view towards a candidate names the candidate's true room type.

Reads the traces of an `eval` run: every candidate of every step with a `view` distribution is
scored against the region label of the candidate viewpoint (vp2room_label.json of its building).
Prints the share right, the share equal to the current room's type, and the share right among
the views whose candidate lies in another room (what subgoal steering needs).
Usage: scripts/eval-views.py RESULTS_DIR BUILDINGS_DIR
"""
import json,glob,sys,os
root=sys.argv[1]; bdir=sys.argv[2]
labels={}
def lab(scan):
    if scan not in labels:
        j=json.load(open(os.path.join(bdir,scan,'vp2room_label.json')))
        labels[scan]={vp:v['region_label'] for vp,v in j['pano_info'][scan].items()}
    return labels[scan]
n=ok=same_as_here=n_cross=ok_cross=0
for f in glob.glob(root+'/traces/*.json'):
    t=json.load(open(f)); scan=t['building'] if isinstance(t['building'],str) else t['building']['id']
    L=lab(scan)
    for s in t['steps']:
        here=L.get(s['viewpoint'])
        for c in s['candidates']:
            v=c.get('view')
            if not v: continue
            truth=L.get(c.get('viewpoint'))
            if truth is None: continue
            pred=max(v,key=v.get)
            n+=1; ok+=pred==truth; same_as_here+=pred==here
            if truth!=here: n_cross+=1; ok_cross+=pred==truth
if n == 0:
    sys.exit(f"{root}: no candidate views in the traces")
print(f"{root}: views {n}, right {100*ok/n:.1f} %, = current room type {100*same_as_here/n:.1f} %; views into another room {n_cross}, right {100*ok_cross/max(1,n_cross):.1f} %")
