"""Blender's own import of a motion, for posemls_bench_import (issue 35): a BVH through
bpy.ops.import_anim.bvh or a glTF through bpy.ops.import_scene.gltf, timed, then every
pose bone's head in world space at the given times (seconds).

  blender -b --factory-startup --python tools/blender-import-joints.py -- FILE OUT.json TIME...

OUT.json: {"seconds": import time, "fps": the scene's, "bones": [names],
"frames": [[x, y, z per bone, flat] per time]}. The BVH is read with its Y up kept as the
file's (axis_up='Y', Blender turns it to +Z: the bench turns it back) and frame 1 as the
file's first; a glTF with the importer's defaults (its +Y up turned to +Z likewise).
"""
import builtins
import json
import sys
import time

import bpy
import numpy

# Debian 12's Blender 3.4 on Python 3.11 and numpy 1.24: its glTF importer uses the removed
# alias numpy.bool, and its BVH importer opens the file in the removed mode 'rU'.
if not hasattr(numpy, "bool"):
    numpy.bool = bool
import io_anim_bvh.import_bvh as bvh_importer  # noqa: E402

bvh_importer.open = lambda file, mode="r", *rest, **named: builtins.open(file, mode.replace("U", ""), *rest, **named)

argv = sys.argv[sys.argv.index("--") + 1:]
path, out, times = argv[0], argv[1], [float(t) for t in argv[2:]]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
start = time.perf_counter()
if path.lower().endswith(".bvh"):
    bpy.ops.import_anim.bvh(filepath=path, global_scale=1.0, frame_start=1, use_fps_scale=False,
                            update_scene_fps=True, update_scene_duration=True, rotate_mode="NATIVE",
                            axis_forward="-Z", axis_up="Y")
    first = 1
else:
    scene.render.fps, scene.render.fps_base = 30, 1.0
    bpy.ops.import_scene.gltf(filepath=path)
    first = 0
seconds = time.perf_counter() - start
fps = scene.render.fps / scene.render.fps_base
armature = next(o for o in scene.objects if o.type == "ARMATURE")
if armature.animation_data is None or armature.animation_data.action is None:
    actions = list(bpy.data.actions)
    if actions:
        armature.animation_data_create()
        armature.animation_data.action = actions[0]
result = {"seconds": seconds, "fps": fps, "bones": [b.name for b in armature.pose.bones], "frames": []}
for t in times:
    frame = first + t * fps
    whole = int(frame)
    scene.frame_set(whole, subframe=frame - whole)
    heads = []
    for bone in armature.pose.bones:
        head = armature.matrix_world @ bone.head
        heads.extend([head.x, head.y, head.z])
    result["frames"].append(heads)
json.dump(result, open(out, "w"))
