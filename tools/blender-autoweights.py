# Blender's automatic weights as the quality benchmark's anchor (issue 33):
#   blender -b --factory-startup --python tools/blender-autoweights.py -- IN.json OUT.json
# IN (written by posemls_bench_quality): the rest mesh ("vertices" flat xyz, "triangles"
# flat, wound outward), the rig's bones ("name", "head", "tail", "parent" index or -1),
# "scale" (the mesh and bones are scaled by it first: bone heat needs a mesh of some size)
# and "poses" ({"name", "globals": one 4x4 row-major matrix per bone, the bone's posed
# world transform as PoseMLS computes it}). Builds the armature, parents the mesh With
# Automatic Weights (bone heat), poses each bone exactly so and writes, per pose, the
# evaluated mesh in the input's vertex order (unscaled) with linear blending ("lbs") and
# dual quaternions ("dqs": the modifier's Preserve Volume), plus how many vertices bone
# heat left without any weight and how many bones got an empty group.
import json
import sys
import time

import bpy
import numpy
from mathutils import Matrix

args = sys.argv[sys.argv.index("--") + 1:]
source, target = args[0], args[1]
with open(source) as f:
    job = json.load(f)
scale = float(job["scale"])

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene

vertices = numpy.array(job["vertices"], dtype=numpy.float64).reshape(-1, 3) * scale
triangles = numpy.array(job["triangles"], dtype=numpy.int64).reshape(-1, 3)
mesh_data = bpy.data.meshes.new("character")
mesh_data.from_pydata(vertices.tolist(), [], triangles.tolist())
mesh_data.validate(clean_customdata=False)
character = bpy.data.objects.new("character", mesh_data)
scene.collection.objects.link(character)
if len(mesh_data.vertices) != len(vertices):
    raise SystemExit(f"blender-autoweights: Blender changed the vertex count ({len(vertices)} -> {len(mesh_data.vertices)})")

armature_data = bpy.data.armatures.new("rig")
armature = bpy.data.objects.new("rig", armature_data)
scene.collection.objects.link(armature)
bpy.context.view_layer.objects.active = armature
bpy.ops.object.mode_set(mode="EDIT")
bones = job["bones"]
edit_bones = []
for bone in bones:
    eb = armature_data.edit_bones.new(bone["name"])
    eb.head = [c * scale for c in bone["head"]]
    eb.tail = [c * scale for c in bone["tail"]]
    eb.use_connect = False
    edit_bones.append(eb)
for bone, eb in zip(bones, edit_bones):
    if bone["parent"] >= 0:
        eb.parent = edit_bones[bone["parent"]]
bpy.ops.object.mode_set(mode="OBJECT")

started = time.time()
bpy.ops.object.select_all(action="DESELECT")
character.select_set(True)
armature.select_set(True)
bpy.context.view_layer.objects.active = armature
bpy.ops.object.parent_set(type="ARMATURE_AUTO")
weigh_seconds = time.time() - started

weighted = numpy.zeros(len(mesh_data.vertices), dtype=bool)
group_sizes = {g.index: 0 for g in character.vertex_groups}
for v in mesh_data.vertices:
    for g in v.groups:
        if g.weight > 0.0:
            weighted[v.index] = True
            group_sizes[g.group] = group_sizes.get(g.group, 0) + 1
empty_groups = sum(1 for size in group_sizes.values() if size == 0) + max(0, len(bones) - len(group_sizes))
modifier = next(m for m in character.modifiers if m.type == "ARMATURE")

S = Matrix.Diagonal((scale, scale, scale, 1.0))
S_inv = Matrix.Diagonal((1.0 / scale, 1.0 / scale, 1.0 / scale, 1.0))


def pose_bones(globals_):
    # The posed armature-space matrix of bone c is G_c R_c (R_c its rest matrix); Blender's
    # is P_p R_p^-1 R_c B_c (P_p the parent's posed matrix), so B_c = R_c^-1 G_p^-1 G_c R_c.
    G = [S @ Matrix([m[0:4], m[4:8], m[8:12], m[12:16]]) @ S_inv for m in globals_]
    for i, bone in enumerate(bones):
        rest = armature_data.bones[bone["name"]].matrix_local
        parent = G[bone["parent"]] if bone["parent"] >= 0 else Matrix.Identity(4)
        armature.pose.bones[bone["name"]].matrix_basis = rest.inverted() @ parent.inverted() @ G[i] @ rest


def evaluated():
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated_object = character.evaluated_get(depsgraph)
    m = evaluated_object.to_mesh()
    coords = numpy.empty(len(m.vertices) * 3, dtype=numpy.float64)
    m.vertices.foreach_get("co", coords)
    evaluated_object.to_mesh_clear()
    return (coords / scale).tolist()


result = {"blender": bpy.app.version_string, "weighSeconds": weigh_seconds,
          "unweightedVertices": int((~weighted).sum()), "emptyGroups": int(empty_groups), "poses": []}
for pose in job["poses"]:
    pose_bones(pose["globals"])
    entry = {"name": pose["name"]}
    for key, preserve in (("lbs", False), ("dqs", True)):
        modifier.use_deform_preserve_volume = preserve
        entry[key] = evaluated()
    result["poses"].append(entry)
with open(target, "w") as f:
    json.dump(result, f)
print(f"blender-autoweights: {len(vertices)} vertices, {len(bones)} bones, weights in {weigh_seconds:.1f} s, "
      f"{result['unweightedVertices']} vertices without weight, {empty_groups} empty groups")
