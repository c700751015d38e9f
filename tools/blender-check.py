# Imports a glTF with Blender's own importer (blender -b --python tools/blender-check.py --
# FILE.glb OUT.json FRAME...) and writes what Blender made of it as JSON: the armatures
# and their bones (each with its parent's name), the first mesh's vertex groups, shape keys and armature modifier, the
# actions, and the mesh as Blender evaluates it (modifiers and shape keys applied) at
# each FRAME, in glTF's axes (Y up) so that it compares with PoseMLS's own positions.
import json
import sys

import bpy
import numpy

if not hasattr(numpy, "bool"):
    numpy.bool = bool  # Debian 12: Blender 3.4's glTF importer uses the alias numpy 1.24 removed

args = sys.argv[sys.argv.index("--") + 1:]
path, out, frames = args[0], args[1], [float(f) for f in args[2:]]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = 30  # the importer turns seconds into frames at the scene's rate
scene.render.fps_base = 1.0
result = {"fps": scene.render.fps}
try:
    bpy.ops.import_scene.gltf(filepath=path)
except Exception as error:  # the importer's own message
    result["error"] = str(error)
armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
meshes = [o for o in bpy.data.objects if o.type == "MESH"]
result["armatures"] = [{"name": a.name, "bones": {b.name: b.parent.name if b.parent else "" for b in a.data.bones}}
                       for a in armatures]
result["actions"] = [{"name": a.name, "range": list(a.frame_range)} for a in bpy.data.actions]
result["frames"] = []
if meshes:
    mesh = meshes[0]
    result["vertices"] = len(mesh.data.vertices)
    result["vertex_groups"] = [g.name for g in mesh.vertex_groups]
    result["shape_keys"] = len(mesh.data.shape_keys.key_blocks) if mesh.data.shape_keys else 0
    result["armature_modifier"] = any(m.type == "ARMATURE" for m in mesh.modifiers)
    for frame in frames:
        whole = int(frame)
        scene.frame_set(whole, subframe=frame - whole)
        evaluated = mesh.evaluated_get(bpy.context.evaluated_depsgraph_get())
        data = evaluated.to_mesh()
        world = evaluated.matrix_world
        # Blender is Z up: glTF's (x, y, z) is Blender's (x, -z, y).
        positions = []
        for v in data.vertices:
            p = world @ v.co
            positions.extend([p.x, p.z, -p.y])
        evaluated.to_mesh_clear()
        result["frames"].append({"frame": frame, "positions": positions})
with open(out, "w") as f:
    json.dump(result, f)
