#!/usr/bin/env python3
"""Writes the seed corpus (corpus/<target>/): small valid files of every format and
variant, and broken ones near them. Run from anywhere; rewrites the folder. The fuzz
runs add what they find to a copy in the build tree, never here."""
import base64, json, os, shutil, struct

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.join(here, "corpus")
data = os.path.join(here, "..", "data", "meshes")


def put(target, name, content):
    folder = os.path.join(root, target)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(content.encode() if isinstance(content, str) else content)


def copy(target, name, source):
    with open(os.path.join(data, source), "rb") as f:
        put(target, name, f.read())


shutil.rmtree(root, ignore_errors=True)

# OBJ
copy("obj", "cube_quads.obj", "cube_quads.obj")
copy("obj", "unused_vertex.obj", "unused_vertex.obj")
put("obj", "triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
put("obj", "forms.obj", "# all face forms\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
    "f 1/1 2/2 3/3\nf 1/1/1 3/3/1 4/2/1\nf 1//1 2//1 4//1\nf -4 -3 -2\ng part\ns off\nusemtl none\n")
put("obj", "crlf.obj", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n")
put("obj", "repeated.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 1 2\nf 1 2 3 3\n")
put("obj", "bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")
put("obj", "nan.obj", "v 0 nan 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
put("obj", "cut.obj", "v 0 0 0\nv 1 0 0\nv 0 1")
put("obj", "exponents.obj", "v 1e-50 1e38 -0.5e+1\nv 1. .5 +2\nv 3 4 5\nf 1 2 3\n")

# PLY, whole files
copy("ply", "cube_ascii.ply", "cube_quads.ply")
tetra = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
tfaces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def binary_ply(endian, list_type="uchar int", normals=False, extra=""):
    fmt = "<" if endian == "little" else ">"
    head = "ply\nformat binary_%s_endian 1.0\ncomment tetrahedron\nelement vertex 4\n" % endian
    head += "property float x\nproperty float y\nproperty float z\n"
    if normals:
        head += "property float nx\nproperty float ny\nproperty float nz\n"
    head += "element face 4\nproperty list %s vertex_indices\n%send_header\n" % (list_type, extra)
    body = b""
    for p in tetra:
        body += struct.pack(fmt + "3f", *p)
        if normals:
            body += struct.pack(fmt + "3f", 0, 0, 1)
    count, index = {"uchar int": ("B", "i"), "uchar uint": ("B", "I"), "int int": ("i", "i"),
                    "uint16 ushort": ("H", "H")}[list_type]
    for f in tfaces:
        body += struct.pack(fmt + count, 3) + struct.pack(fmt + "3" + index, *f)
    return head.encode() + body


put("ply", "tetra_le.ply", binary_ply("little"))
put("ply", "tetra_be.ply", binary_ply("big", "int int"))
put("ply", "tetra_normals.ply", binary_ply("little", "uint16 ushort", normals=True))
put("ply", "tetra_cut.ply", binary_ply("little")[:-7])
put("ply", "tetra_wrong_count.ply", binary_ply("little").replace(b"element face 4", b"element face 5"))
put("ply", "ascii_extra.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
    "property double z\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\n"
    "property list uchar float texcoord\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
    "0 0 0 255\n1 0 0 0\n0 1 0 9\n3 0 1 2 6 0 0 1 0 0 1\n0 1\n")
put("ply", "no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n")
put("ply", "huge_count.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
    "property float y\nproperty float z\nend_header\n")

# PLY binary records behind a chosen header (fuzz_loaders.h: plyBinaryFile): selector,
# vertex count, face count, then the data.
def records(selector, vertices, faces, body):
    return bytes([selector, vertices, faces]) + body


le_tetra = b"".join(struct.pack("<3f", *p) for p in tetra) + b"".join(
    struct.pack("<B3i", 3, *f) for f in tfaces)
be_tetra = b"".join(struct.pack(">3f", *p) for p in tetra) + b"".join(
    struct.pack(">B3i", 3, *f) for f in tfaces)
put("ply_binary", "le_float", records(0, 4, 4, le_tetra))
put("ply_binary", "be_float", records(1, 4, 4, be_tetra))
put("ply_binary", "le_double", records(2, 4, 1, b"".join(struct.pack("<3d", *p) for p in tetra) + struct.pack("<B3i", 3, 0, 1, 2)))
put("ply_binary", "le_int_int", records(16, 3, 1, b"".join(struct.pack("<3f", *p) for p in tetra[:3]) + struct.pack("<i3i", 3, 0, 1, 2)))
put("ply_binary", "le_uint16", records(24, 3, 1, b"".join(struct.pack("<3f", *p) for p in tetra[:3]) + struct.pack("<H3H", 3, 0, 1, 2)))
put("ply_binary", "le_extra_element", records(80, 3, 1, b"".join(struct.pack("<3f", *p) for p in tetra[:3]) + struct.pack("<B3i", 3, 0, 1, 2) + struct.pack("<2i", 0, 1)))
put("ply_binary", "short", records(0, 4, 4, le_tetra[:20]))

# OFF
copy("off", "cube_quads.off", "cube_quads.off")
put("off", "triangle.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
put("off", "coff.off", "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2 1 0 0\n")
put("off", "noff.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n")
put("off", "bad_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")
put("off", "huge_count.off", "OFF\n2000000000 1 0\n0 0 0\n")
put("off", "cut.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1")

# STL
copy("stl", "cube_ascii.stl", "cube_ascii.stl")


def binary_stl(triangles, declared=None):
    out = b"binary stl".ljust(80, b" ") + struct.pack("<I", len(triangles) if declared is None else declared)
    for t in triangles:
        out += struct.pack("<3f", 0, 0, 1) + b"".join(struct.pack("<3f", *p) for p in t) + b"\0\0"
    return out


put("stl", "two_triangles.stl", binary_stl([[(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(1, 0, 0), (1, 1, 0), (0, 1, 0)]]))
put("stl", "collapsed.stl", binary_stl([[(0, 0, 0), (0, 0, 0), (0, 1, 0)]]))
put("stl", "wrong_count.stl", binary_stl([[(0, 0, 0), (1, 0, 0), (0, 1, 0)]], declared=250000000))
put("stl", "ascii_cut.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n")
put("stl", "ascii_triangle.stl", "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
    "   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n")

# glTF and GLB
copy("gltf", "square_and_triangle.gltf", "square_and_triangle.gltf")
positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
indices = struct.pack("<3H", 0, 1, 2) + b"\0\0"


def gltf_doc(buffer, indexed=True, mode=None, count=3):
    primitive = {"attributes": {"POSITION": 0}}
    if indexed:
        primitive["indices"] = 1
    if mode is not None:
        primitive["mode"] = mode
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
           "nodes": [{"mesh": 0, "translation": [1, 2, 3]}], "meshes": [{"primitives": [primitive]}],
           "buffers": [buffer], "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                                                {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
           "accessors": [{"bufferView": 0, "componentType": 5126, "count": count, "type": "VEC3",
                          "min": [0, 0, 0], "max": [1, 1, 0]},
                         {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]}
    return doc


uri = "data:application/octet-stream;base64," + base64.b64encode(positions + indices).decode()
put("gltf", "embedded.gltf", json.dumps(gltf_doc({"byteLength": 44, "uri": uri})))
put("gltf", "strip.gltf", json.dumps(gltf_doc({"byteLength": 44, "uri": uri}, indexed=False, mode=5)))
put("gltf", "out_of_bounds.gltf", json.dumps(gltf_doc({"byteLength": 44, "uri": uri}, count=1000)))
put("gltf", "not_json.gltf", '{"asset": {"version": "2.0"}, "meshes": [')


def glb(doc, binary):
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


put("glb", "triangle.glb", glb(gltf_doc({"byteLength": 44}), positions + indices))
put("glb", "fan.glb", glb(gltf_doc({"byteLength": 44}, indexed=False, mode=6), positions + indices))
put("glb", "out_of_bounds.glb", glb(gltf_doc({"byteLength": 44}, count=1000), positions + indices))
put("glb", "truncated.glb", glb(gltf_doc({"byteLength": 44}), positions + indices)[:60])

# Rig, pose and project JSON
rig = {"format": "posemls-rig", "version": 1, "name": "seed",
       "symmetry": {"normal": [1, 0, 0], "offset": 0}, "settings": {"alpha": 2, "distance": "topological"},
       "handles": [
           {"name": "root", "type": "point", "position": [0, 0, 0], "radius": 0.1, "parent": None},
           {"name": "arm.L", "type": "ellipsoid", "head": [0.1, 1, 0], "tail": [1, 1, 0], "radius": 0.05,
            "parent": "root", "weight": {"size": 1.5, "alpha": 1}, "color": [0, 0, 1]},
           {"name": "arm.R", "type": "ellipsoid", "head": [-0.1, 1, 0], "tail": [-1, 1, 0], "radius": 0.05,
            "parent": "root", "mirror": "arm.L"}]}
put("rig", "seed.json", json.dumps(rig, indent=1))
put("rig", "cycle.json", json.dumps({**rig, "handles": [dict(rig["handles"][0], parent="arm.L")] + rig["handles"][1:]}))
put("rig", "missing_parent.json", json.dumps({**rig, "handles": rig["handles"][:1] + [dict(rig["handles"][1], parent="elbw")]}))
put("rig", "deep.json", "[" * 100 + "]" * 100)
with open(os.path.join(here, "..", "..", "rigs", "figure.json"), "rb") as f:
    put("rig", "figure.json", f.read())
pose = {"format": "posemls-pose", "version": 1, "handles": {
    "root": {"translation": [0, 0.1, 0], "rotation": [0, 0, 0, 1], "scale": 1.5},
    "arm.L": {"rotation": [0, 0, 0.3826834, 0.9238795], "scale": [1, 0.5]}}}
put("pose", "seed.json", json.dumps(pose, indent=1))
put("pose", "zero_quaternion.json", json.dumps({**pose, "handles": {"arm.R": {"rotation": [0, 0, 0, 0]}}}))
put("pose", "unknown_handle.json", json.dumps({**pose, "handles": {"leg": {}}}))
clip = {"name": "wave", "fps": 24, "start": 0, "end": 10, "loop": True, "tracks": {
    "arm.L": {"rotation": [{"frame": 0, "value": [0, 0, 0, 1], "interpolation": "bezier"},
                           {"frame": 10, "value": [0, 0, 0.38, 0.92], "interpolation": "linear"}],
              "translation": [{"frame": 5, "value": [0, 0.1, 0], "interpolation": "constant"}],
              "scale": [{"frame": 2, "value": [1, 1.2]}]}}}
project = {"format": "posemls-project", "version": 1, "mesh": {"builtin": "figure", "resolution": 64},
           "rig": rig, "deformation": {"mode": "rigid", "distance": "euclidean", "alpha": 2, "frameWeight": 1},
           "clips": [clip], "activeClip": 0, "currentFrame": 3,
           "view": {"yaw": 30, "pitch": 15, "distance": 0, "target": [0, 1, 0], "showHandles": True,
                    "wireframe": False, "influence": False}}
put("project", "seed.posemls", json.dumps(project, indent=1))
put("project", "file_mesh.posemls", json.dumps({**project, "mesh": {"path": "character.obj", "hash": "fnv1a64:0123456789abcdef", "vertices": 8}}))
put("project", "bad_clip.posemls", json.dumps({**project, "clips": [dict(clip, fps=-1)]}))
with open(os.path.join(here, "..", "..", "examples", "01_figure_wave", "figure_wave.posemls"), "rb") as f:
    put("project", "figure_wave.posemls", f.read())
