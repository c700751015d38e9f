# Compares PoseMLS's poses of an imported rigged glTF with Blender's own playback of the
# same file (tools/blender-check.py's JSON: the file's skin and weights, linear blend) at
# the same frames. PoseMLS samples in the file's vertex order and count, so vertices
# compare one for one. Prints a table (distances over the character's height) and fails
# when the mean or the 95th percentile is above its limit: a wrong bind pose, axis or
# sampling shows as tens of percent, while MLS against the file's own weights differs by
# about 1%.
#
#   python3 tools/blender-compare-pose.py BLENDER.json --mean 0.03 --p95 0.06 POSE_FRAME0.obj ...
import argparse
import json
import math
import sys


def obj_positions(path):
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                out.append(tuple(float(x) for x in line.split()[1:4]))
    return out


parser = argparse.ArgumentParser()
parser.add_argument("blender")
parser.add_argument("--mean", type=float, required=True)
parser.add_argument("--p95", type=float, required=True)
parser.add_argument("objs", nargs="+")
args = parser.parse_args()
blender = json.load(open(args.blender))
if "error" in blender:
    sys.exit("blender-compare-pose: Blender could not import the file: " + blender["error"])
frames = blender["frames"]
if len(frames) != len(args.objs):
    sys.exit("blender-compare-pose: %d Blender frames for %d poses" % (len(frames), len(args.objs)))
status = 0
print("| frame | vertices | mean / height | p95 / height | max / height |")
print("|---|---|---|---|---|")
for frame, path in zip(frames, args.objs):
    b = frame["positions"]
    ours = obj_positions(path)
    if len(b) != 3 * len(ours):
        sys.exit("blender-compare-pose: Blender has %d vertices, %s has %d" % (len(b) // 3, path, len(ours)))
    ys = [b[3 * i + 1] for i in range(len(ours))]
    height = max(ys) - min(ys)
    d = sorted(math.dist(p, b[3 * i:3 * i + 3]) / height for i, p in enumerate(ours))
    mean, p95 = sum(d) / len(d), d[int(0.95 * (len(d) - 1))]
    print("| %g | %d | %.4f | %.4f | %.4f |" % (frame["frame"], len(ours), mean, p95, d[-1]))
    if mean > args.mean or p95 > args.p95:
        print("blender-compare-pose: frame %g: mean %.4f (limit %g), p95 %.4f (limit %g)" % (frame["frame"], mean, args.mean, p95, args.p95))
        status = 1
sys.exit(status)
