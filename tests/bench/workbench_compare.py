#!/usr/bin/env python3
"""rigmap's studio and flat looks beside Blender's Workbench, on the same mesh, pose and camera.

    python3 tests/bench/workbench_compare.py [--rigmap build/cli/rigmap] [--rig builtin:ict-character]
        [--size 512] [--frames 24] [-o docs/images/look_workbench.png]

Poses the rig (a one-frame track), exports it as glTF (`rigmap export`), renders it with
Blender's Workbench (studio lighting, cavity and ambient occlusion: `blender -b --factory-startup
--python` this file) with rigmap's camera (the neutral's bounds, 25 degree vertical field of view,
front), and with `rigmap render --look studio` and `--look flat`; writes the three side by side
(oiiotool) and prints each one's render rate in frames per second:
  - Workbench: one `bpy.ops.render.render()` after a first (shader compiling) one, in Blender;
  - rigmap: (time of `rigmap render` of N frames - time of 1 frame) / (N - 1), PNG writing
    included, after a first run that baked the occlusion into a fresh cache folder.
Needs blender (Debian's 3.4) and oiiotool (openimageio-tools) on PATH.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

POSE = {"mouth_open": 0.35, "smile": 0.3}


def paint_tints(mesh):
    """Workbench shows a material colour or a colour attribute, not their product, and has no
    per-vertex transparency: writes material colour x COLOR_0 (rigmap's painted regions: the
    lips, the irises' pupils and rings) into a corner attribute Workbench shows, and deletes the
    faces that are mostly clear (material alpha x COLOR_0's alpha under 0.5 at every corner: the
    corneas over the irises, the lashes drawn at 0.3), which the occlusion bake lets through
    too."""
    import bmesh

    tint = None
    for attribute in mesh.color_attributes:
        if attribute.name != "rigmap_display":
            tint = attribute
            break
    n_loops = len(mesh.loops)
    corner_tint = [(1.0, 1.0, 1.0, 1.0)] * n_loops
    if tint is not None:
        values = [tuple(d.color) for d in tint.data]
        if tint.domain == "POINT":
            corner_tint = [values[loop.vertex_index] for loop in mesh.loops]
        else:
            corner_tint = values
    def alpha(p):
        m = mesh.materials[p.material_index] if p.material_index < len(mesh.materials) else None
        return m.diffuse_color[3] if m is not None else 1.0

    clear = [p.index for p in mesh.polygons
             if all(alpha(p) * corner_tint[i][3] < 0.5 for i in p.loop_indices)]
    display = mesh.color_attributes.new("rigmap_display", "FLOAT_COLOR", "CORNER")
    for p in mesh.polygons:
        m = mesh.materials[p.material_index] if p.material_index < len(mesh.materials) else None
        base = tuple(m.diffuse_color) if m is not None else (0.8, 0.8, 0.8, 1.0)
        for i in p.loop_indices:
            t = corner_tint[i]
            display.data[i].color = (base[0] * t[0], base[1] * t[1], base[2] * t[2], 1.0)
    mesh.color_attributes.active_color = display
    if clear:
        bm = bmesh.new()
        bm.from_mesh(mesh)
        bm.faces.ensure_lookup_table()
        bmesh.ops.delete(bm, geom=[bm.faces[i] for i in clear], context="FACES_ONLY")
        bm.to_mesh(mesh)
        bm.free()
    print(f"workbench: {mesh.name}: tint {tint.name if tint else None}, {len(clear)} clear faces")


def blender_side(argv):
    """Runs inside Blender: argv = [glb, out_png, size, frames, stats_json]."""
    import math

    import bpy
    import numpy
    from mathutils import Vector

    # Debian's Blender 3.4 glTF importer still names numpy.bool, which Debian's numpy removed.
    if not hasattr(numpy, "bool") or "bool" in getattr(numpy, "__former_attrs__", {}):
        numpy.bool = bool

    glb, out_png, size, frames, stats_path = argv[0], argv[1], int(argv[2]), int(argv[3]), argv[4]
    # Workbench's material colour is the viewport colour: the glTF's baseColorFactor (linear, as
    # rigmap's), read from the GLB's JSON chunk.
    with open(glb, "rb") as f:
        data = f.read()
    length = int.from_bytes(data[12:16], "little")
    gltf = json.loads(data[20:20 + length])
    colors = {m["name"]: tuple(m.get("pbrMetallicRoughness", {}).get("baseColorFactor", [0.8] * 4))
              for m in gltf.get("materials", [])}
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=glb)
    scene = bpy.context.scene
    scene.frame_set(scene.frame_start)
    meshes = [o for o in scene.objects if o.type == "MESH"]
    # rigmap's camera (render/camera.cpp): the neutral's bounds (the mesh's basis), front view.
    lo = Vector((math.inf,) * 3)
    hi = Vector((-math.inf,) * 3)
    for o in meshes:
        for v in o.data.vertices:
            p = o.matrix_world @ v.co
            lo = Vector(map(min, lo, p))
            hi = Vector(map(max, hi, p))
        for m in o.data.materials:
            if m is not None and m.name in colors:
                m.diffuse_color = colors[m.name]
        paint_tints(o.data)
    center = (lo + hi) / 2
    # Blender's Z is glTF's (rigmap's) Y; glTF's +Z (the face's front) is Blender's -Y.
    ext_x, ext_y, ext_z = (hi.x - lo.x) / 2, (hi.z - lo.z) / 2, (hi.y - lo.y) / 2
    fov = math.radians(25.0)
    half_h = max(ext_y, ext_x) * 1.08
    distance = ext_z + half_h / math.tan(fov / 2)
    cam_data = bpy.data.cameras.new("camera")
    cam_data.sensor_fit = "VERTICAL"
    cam_data.angle_y = fov
    camera = bpy.data.objects.new("camera", cam_data)
    scene.collection.objects.link(camera)
    camera.location = (center.x, center.y - distance, center.z)
    camera.rotation_euler = (math.pi / 2, 0.0, 0.0)
    scene.camera = camera

    scene.render.engine = "BLENDER_WORKBENCH"
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.display.render_aa = "8"
    shading = scene.display.shading
    shading.light = "STUDIO"
    shading.color_type = "VERTEX"  # the material colour times the painted tint (paint_tints)
    shading.show_cavity = True
    shading.cavity_type = "BOTH"
    shading.show_specular_highlight = True
    scene.display.shading.show_object_outline = False
    # Cavity "both": world space (Workbench's ambient occlusion) and screen space (ridges).
    scene.world = bpy.data.worlds.new("world")
    # rigmap's background (0.16, 0.17, 0.19) is a display colour; the world's is linear.
    scene.world.color = tuple(((c + 0.055) / 1.055) ** 2.4 for c in (0.16, 0.17, 0.19))
    scene.view_settings.view_transform = "Standard"  # plain sRGB, as rigmap's output
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = out_png
    bpy.ops.render.render(write_still=True)  # compiles the shaders
    t = time.perf_counter()
    for _ in range(frames):
        bpy.ops.render.render(write_still=False)
    seconds = (time.perf_counter() - t) / frames
    with open(stats_path, "w") as f:
        json.dump({"seconds_per_frame": seconds, "renderer": "Blender " + bpy.app.version_string}, f)


def run(cmd, **kw):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {r.returncode}\n{r.stdout[-3000:]}")
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rigmap", default="build/cli/rigmap")
    ap.add_argument("--rig", default="builtin:ict-character")
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--frames", type=int, default=24, help="frames timed for each renderer")
    ap.add_argument("--width", type=int, default=720, help="the figure's width in pixels")
    ap.add_argument("-o", "--output", default="docs/images/look_workbench.png")
    args = ap.parse_args()
    work = tempfile.mkdtemp(prefix="rigmap_workbench_")
    try:
        names = list(POSE)
        one = os.path.join(work, "pose.csv")
        many = os.path.join(work, "pose_many.csv")
        with open(one, "w") as f:
            f.write("frame," + ",".join(names) + "\n0," + ",".join(str(POSE[n]) for n in names) + "\n")
        with open(many, "w") as f:
            f.write("frame," + ",".join(names) + "\n")
            for i in range(args.frames + 1):
                f.write(f"{i}," + ",".join(str(POSE[n]) for n in names) + "\n")
        glb = os.path.join(work, "pose.glb")
        run([args.rigmap, "export", "--rig", args.rig, "--params", one, "-o", glb, "-q"])

        stats = os.path.join(work, "blender.json")
        wb_png = os.path.join(work, "workbench.png")
        run(["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python",
             os.path.abspath(__file__), "--",
             "--blender", glb, wb_png, str(args.size), str(args.frames), stats],
            env={k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "PYENV"))})
        with open(stats) as f:
            blender = json.load(f)

        env = dict(os.environ, RIGMAP_CACHE_DIR=os.path.join(work, "cache"))
        size = f"{args.size}x{args.size}"
        rates = {}
        for look in ("studio", "flat"):
            base = [args.rigmap, "render", "--rig", args.rig, "--size", size, "--look", look, "-q"]
            run(base + ["--params", one, "-o", os.path.join(work, look)], env=env)  # bakes
            t = time.perf_counter()
            run(base + ["--params", one, "-o", os.path.join(work, look + "_1")], env=env)
            single = time.perf_counter() - t
            t = time.perf_counter()
            run(base + ["--params", many, "-o", os.path.join(work, look + "_n")], env=env)
            whole = time.perf_counter() - t
            rates[look] = args.frames / max(whole - single, 1e-6)

        panels = [wb_png, os.path.join(work, "studio", "frame_00000.png"),
                  os.path.join(work, "flat", "frame_00000.png")]
        os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
        tile = args.width // 3
        cmd = ["oiiotool"]
        for p in panels:
            cmd += ["-i", p, "--ch", "R,G,B", "--resize", f"{tile}x{tile}"]
        cmd += ["--mosaic", "3x1", "-d", "uint8", "-o", args.output]
        run(cmd)
        wb_fps = 1.0 / blender["seconds_per_frame"]
        print(f"figure: {args.output} ({os.path.getsize(args.output)} bytes): "
              "Workbench | rigmap --look studio | rigmap --look flat")
        print(f"| renderer ({args.rig}, {size}) | frames/s |")
        print("| --- | ---: |")
        print(f"| {blender['renderer']} Workbench (studio light, cavity, AO, 8x AA) | {wb_fps:.2f} |")
        print(f"| rigmap render --look studio (4x MSAA, PNG written) | {rates['studio']:.1f} |")
        print(f"| rigmap render --look flat (4x MSAA, PNG written) | {rates['flat']:.1f} |")
        print(f"studio / flat: {rates['studio'] / rates['flat']:.3f}")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    if "--blender" in sys.argv:
        blender_side(sys.argv[sys.argv.index("--blender") + 1:])
    else:
        main()
