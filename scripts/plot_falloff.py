#!/usr/bin/env python3
"""docs/deformation_falloff.svg: the weight of the lower of two bones along a limb's skin,
focal against surface (capsule) falloff (the formulas of core/src/mls/weights.cpp, docs/DEFORMATION.md).

Two bones along x, 0..2 and 2..4, radius 0.2; the skin at distance 0.25 from the axis."""
import math
import sys

def elliptic(x, y, a, b, radius):
    c = (b - a) / 2
    size = math.sqrt(c * c + radius * radius)
    return (math.hypot(x - a, y) + math.hypot(x - b, y)) / (2 * size)

def capsule(x, y, a, b, radius):
    t = min(max(x, a), b)
    return math.hypot(x - t, y) - radius

def surface(outside, band):
    return 0.5 * (outside + math.sqrt(outside * outside + band * band))

def weight(x, alpha, band=None):
    if band is None:
        d = [elliptic(x, 0.25, 0, 2, 0.2), elliptic(x, 0.25, 2, 4, 0.2)]
    else:  # lengths over the rig's median handle size, here both bones' sqrt(1 + 0.04)
        scale = math.sqrt(1.04)
        d = [surface(capsule(x, 0.25, a, a + 2, 0.2) / scale, band) for a in (0, 2)]
    w = [max(v, 1e-6) ** (-2 * alpha) for v in d]
    return w[1] / sum(w)

curves = [("focal, alpha 1 (paper)", "#999999", lambda x: weight(x, 1)),
          ("focal, alpha 2 (old default)", "#4477aa", lambda x: weight(x, 2)),
          ("surface, alpha 4, band 1 (default)", "#cc3311", lambda x: weight(x, 4, 1.0)),
          ("surface, alpha 4, band 0.25", "#ee9944", lambda x: weight(x, 4, 0.25))]
W, H, L, B = 640, 320, 50, 40
def px(x): return L + (x + 0.5) / 5.0 * (W - L - 10)
def py(w): return H - B - w * (H - B - 20)
out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H + 20 * len(curves)}" font-family="sans-serif" font-size="12">',
       f'<rect width="100%" height="100%" fill="white"/>',
       f'<line x1="{L}" y1="{py(0)}" x2="{W - 10}" y2="{py(0)}" stroke="black"/>',
       f'<line x1="{L}" y1="{py(0)}" x2="{L}" y2="{py(1)}" stroke="black"/>']
for t in range(0, 5):
    out.append(f'<text x="{px(t) - 4}" y="{py(0) + 15}">{t}</text>')
out.append(f'<text x="{px(2) - 60}" y="{py(0) + 30}">x along the limb (joint at 2)</text>')
for w in (0, 0.5, 1):
    out.append(f'<text x="{L - 30}" y="{py(w) + 4}">{w}</text>')
out.append(f'<text x="{L + 5}" y="{py(1) - 5}">weight of the lower bone on the skin</text>')
for k, (label, colour, f) in enumerate(curves):
    pts = " ".join(f"{px(x):.1f},{py(f(x)):.1f}" for x in [i / 100 - 0.5 for i in range(501)])
    out.append(f'<polyline fill="none" stroke="{colour}" stroke-width="2" points="{pts}"/>')
    y = H + 20 * k
    out.append(f'<line x1="{L}" y1="{y}" x2="{L + 30}" y2="{y}" stroke="{colour}" stroke-width="2"/>')
    out.append(f'<text x="{L + 40}" y="{y + 4}">{label}</text>')
out.append("</svg>")
open(sys.argv[1] if len(sys.argv) > 1 else "docs/deformation_falloff.svg", "w").write("\n".join(out) + "\n")
for x in (1.0, 1.5, 1.8, 2.2, 3.0):
    print(x, " ".join(f"{f(x):.3f}" for _, _, f in curves))
