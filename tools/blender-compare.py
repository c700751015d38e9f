#!/usr/bin/env python3
"""Checks what Blender made of an export (tools/blender-check.py's JSON) against PoseMLS.

  blender-compare.py RESULT.json --bound B [--bones NAME=PARENT,...] [--shape-keys N] OBJ...

OBJ: PoseMLS's own mesh at each frame the JSON holds (posemls-cli sample), in order.
Fails (exit 1) unless Blender's evaluated mesh is within B (mesh units) of each OBJ,
with the armature's bones named and parented as listed (PARENT empty for a root) and a
vertex group per bone (when given), and
N shape keys, the basis included (when given). Prints one line per check.
"""
import argparse
import json
import math
import sys

parser = argparse.ArgumentParser()
parser.add_argument("result")
parser.add_argument("--bound", type=float, required=True)
parser.add_argument("--bones", default="")
parser.add_argument("--shape-keys", type=int)
parser.add_argument("objs", nargs="+")
args = parser.parse_args()

result = json.load(open(args.result))
failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


check("error" not in result, "imported" + ("" if "error" not in result else ": " + result["error"].splitlines()[-1]))
if args.bones:
    bones = dict(pair.split("=", 1) for pair in args.bones.split(","))
    armatures = result.get("armatures", [])
    check(len(armatures) == 1 and armatures[0]["bones"] == bones,
          f"one armature with the rig's {len(bones)} bones, each under its parent")
    check(sorted(result.get("vertex_groups", [])) == sorted(bones), "a vertex group per joint")
    check(result.get("armature_modifier", False), "the mesh has an armature modifier")
if args.shape_keys is not None:
    check(result.get("shape_keys") == args.shape_keys, f"{args.shape_keys} shape keys (got {result.get('shape_keys')})")
frames = result.get("frames", [])
check(len(frames) == len(args.objs), f"{len(args.objs)} frames evaluated")
for frame, obj in zip(frames, args.objs):
    expected = [list(map(float, line.split()[1:4])) for line in open(obj) if line.startswith("v ")]
    got = frame["positions"]
    if len(got) != 3 * len(expected):
        check(False, f"frame {frame['frame']:g}: {len(got) // 3} vertices, PoseMLS has {len(expected)}")
        continue
    largest = max(math.dist(expected[i], got[3 * i:3 * i + 3]) for i in range(len(expected)))
    check(largest <= args.bound, f"frame {frame['frame']:g}: largest distance {largest:.3g} (bound {args.bound:.3g})")
sys.exit(1 if failures else 0)
