# Runs a `rigmap export-map --format maya-py` script against the maya.cmds stub (maya_stub/) and
# plays a take through the network it built:
#   python3 maya_map_run.py SCRIPT TAKE.csv OUT.csv
# Sets the source node's attributes frame by frame from the take's columns (named as the map's
# source curves), reads every control's target attribute, writes frame,<control>... to OUT.csv.
# Prints the calls the script made, by kind, and the nodes it created, by type.
import collections
import csv
import os
import runpy
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "maya_stub"))
import maya.cmds as cmds  # noqa: E402

script, take, out = sys.argv[1:4]
names = runpy.run_path(script, run_name="__main__")
counts = collections.Counter(call[0] for call in cmds.log)
print("calls: " + ", ".join("%s %d" % kv for kv in sorted(counts.items())))
types = collections.Counter(call[1] for call in cmds.log if call[0] == "createNode")
print("nodes: " + ", ".join("%s %d" % kv for kv in sorted(types.items())))
controls = [m[0] for m in names["MAP"]]
sources = sorted({s for m in names["MAP"] for s, _ in m[4]})
with open(take, newline="") as f:
    rows = list(csv.DictReader(f))
with open(out, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["frame"] + controls)
    for row in rows:
        for s in sources:
            attr = names["SOURCE_ATTRIBUTE"].format(source=s)
            cmds.setAttr(names["SOURCE_NODE"] + "." + attr, float(row[s]))
        values = [cmds.getAttr(names["TARGET"].format(control=c)) for c in controls]
        w.writerow([row["frame"]] + [repr(v) for v in values])
