# Runs a `rigmap export-map --format blender-py` script in Blender on a small character and plays
# a take through the drivers it added:
#   blender -b --factory-startup --python blender_map_run.py -- SCRIPT TAKE.csv OUT.csv MODE
# MODE "shape-keys": a mesh object named as the script's TARGET_OBJECT with one shape key per
# control; "properties": an Empty of that name (the script adds its custom properties). Sets the
# source object's custom properties frame by frame from the take's columns (named as the map's
# source curves), reads every control's driven value, writes frame,<control>... to OUT.csv.
import csv
import runpy
import sys

import bpy

script, take, out, mode = sys.argv[sys.argv.index("--") + 1:][:4]
config = runpy.run_path(script, run_name="rigmap_map")  # its names, without building
controls = [m[0] for m in config["MAP"]]
sources = sorted({s for m in config["MAP"] for s, _ in m[4]})
scene = bpy.context.scene
if mode == "shape-keys":
    mesh = bpy.data.meshes.new("face")
    mesh.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [], [(0, 1, 2)])
    target = bpy.data.objects.new(config["TARGET_OBJECT"], mesh)
    scene.collection.objects.link(target)
    target.shape_key_add(name="Basis")
    for c in controls:
        target.shape_key_add(name=c, from_mix=False)
else:
    target = bpy.data.objects.new(config["TARGET_OBJECT"], None)
    scene.collection.objects.link(target)
runpy.run_path(script, run_name="__main__")
source = bpy.data.objects[config["SOURCE_OBJECT"]]
graph = bpy.context.evaluated_depsgraph_get()
with open(take, newline="") as f:
    rows = list(csv.DictReader(f))
with open(out, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["frame"] + controls)
    for row in rows:
        for s in sources:
            source[s] = float(row[s])
        source.update_tag()
        graph.update()
        evaluated = target.evaluated_get(graph)
        if mode == "shape-keys":
            blocks = evaluated.data.shape_keys.key_blocks
            values = [blocks[c].value for c in controls]
        else:
            values = [evaluated[c] for c in controls]
        w.writerow([row["frame"]] + [repr(v) for v in values])
print("rigmap test: %d frames, %d controls" % (len(rows), len(controls)))
