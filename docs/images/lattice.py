#!/usr/bin/env python3
"""Draws docs/images/lattice.svg, the lattice picture of docs/design.md.

    python3 docs/images/lattice.py > docs/images/lattice.svg

Three faces at resolution R = 4, colors marked by where they are stored: vertex (black),
edge (blue, R - 1 per edge), face (orange). Left: a quad and a triangle that share an edge,
which each traverse in its own direction; the arrow is the edge's canonical direction
(from its lower-index vertex) and t its canonical parameter. Right: a pentagon divided
into 5 quad sub-faces around its centroid (S = ceil(R / 2) = 2 per sub-face).
Standard library only, so that the picture can be remade anywhere.
"""
import math

R = 4
out = []


def svg(s):
    out.append(s)


def dot(p, kind):
    color = {"vertex": "#000", "edge": "#1f6fd0", "face": "#e07b00"}[kind]
    radius = 6 if kind == "vertex" else 4.5
    svg(f'<circle cx="{p[0]:.1f}" cy="{p[1]:.1f}" r="{radius}" fill="{color}"/>')


def line(a, b, style='stroke="#888" stroke-width="1"'):
    svg(f'<line x1="{a[0]:.1f}" y1="{a[1]:.1f}" x2="{b[0]:.1f}" y2="{b[1]:.1f}" {style}/>')


def text(p, s, size=14, anchor="middle"):
    svg(f'<text x="{p[0]:.1f}" y="{p[1]:.1f}" font-size="{size}" text-anchor="{anchor}" '
        f'font-family="sans-serif">{s}</text>')


def lerp(a, b, t):
    return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)


def bilinear(c, u, v):
    return lerp(lerp(c[0], c[1], u), lerp(c[3], c[2], u), v)


def quad(c, res, interior_kind="face"):
    """Lattice of a quad with corners c[0..3] ((0,0) (1,0) (1,1) (0,1))."""
    for i in range(res + 1):
        line(bilinear(c, i / res, 0), bilinear(c, i / res, 1))
        line(bilinear(c, 0, i / res), bilinear(c, 1, i / res))
    for i in range(1, res):
        for j in range(1, res):
            dot(bilinear(c, i / res, j / res), interior_kind)


# Left: quad (vertices 0 1 4 3) and triangle (vertices 1 2 4) sharing edge 1-4.
V = {0: (40, 300), 1: (240, 300), 3: (40, 100), 4: (240, 100), 2: (400, 200)}
quad([V[0], V[1], V[4], V[3]], R)
tri = (V[1], V[2], V[4])
for k in range(R + 1):
    line(lerp(tri[0], tri[1], k / R), lerp(tri[0], tri[2], k / R))
    line(lerp(tri[0], tri[1], k / R), lerp(tri[2], tri[1], k / R))
    line(lerp(tri[0], tri[2], k / R), lerp(tri[1], tri[2], k / R))
for i in range(1, R):
    for j in range(1, R - i):
        u, v = i / R, j / R
        p = tuple(tri[0][d] * (1 - u - v) + tri[1][d] * u + tri[2][d] * v for d in range(2))
        dot(p, "face")
for a, b in [(0, 1), (1, 4), (4, 3), (3, 0), (1, 2), (2, 4)]:
    line(V[a], V[b], 'stroke="#000" stroke-width="2"')
    for k in range(1, R):
        dot(lerp(V[a], V[b], k / R), "edge")
for i, p in V.items():
    dot(p, "vertex")
    dx = {0: -14, 3: -14, 1: 0, 4: 0, 2: 16}[i]
    dy = {0: 22, 1: 22, 3: -10, 4: -12, 2: 5}[i]
    text((p[0] + dx, p[1] + dy), f"v{i}")
# The shared edge's canonical direction: from v1 (lower index) to v4.
svg('<defs><marker id="arrow" markerWidth="10" markerHeight="8" refX="9" refY="4" '
    'orient="auto"><path d="M0,0 L10,4 L0,8 z" fill="#c00"/></marker></defs>')
line((252, 285), (252, 118), 'stroke="#c00" stroke-width="2.5" marker-end="url(#arrow)"')
text((262, 205), "t", 16, "start")
text((140, 190), "quad, its edge 1:", 12)
text((140, 206), "v1 → v4, s = t", 12)
text((330, 262), "triangle, its edge 2:", 12)
text((330, 278), "v4 → v1, s = 1 − t", 12)
text((215, 345), "quad and triangle at R = 4; shared edge v1–v4, canonical t from v1", 13)

# Right: a pentagon divided into 5 sub-faces, S = 2.
S = (R + 1) // 2
cx, cy, rad = 620, 200, 130
P = [(cx + rad * math.sin(2 * math.pi * k / 5), cy - rad * math.cos(2 * math.pi * k / 5))
     for k in range(5)]
centroid = (cx, cy)
mids = [lerp(P[k], P[(k + 1) % 5], 0.5) for k in range(5)]
for k in range(5):
    # Sub-face k: (0,0) at vertex k, (1,0) at the midpoint of edge k, (1,1) at the
    # centroid, (0,1) at the midpoint of edge k - 1.
    quad([P[k], mids[k], centroid, mids[k - 1]], S)
for k in range(5):
    line(P[k], P[(k + 1) % 5], 'stroke="#000" stroke-width="2"')
    line(mids[k], centroid, 'stroke="#555" stroke-width="1.5" stroke-dasharray="5,3"')
    for m in range(1, R):
        dot(lerp(P[k], P[(k + 1) % 5], m / R), "edge")
    for m in range(1, S):
        dot(lerp(mids[k], centroid, m / S), "face")  # spoke colors
    dot(P[k], "vertex")
dot(centroid, "face")
text((620, 345), "pentagon at R = 4: 5 sub-faces at S = 2", 13)

# Legend.
for n, (kind, label) in enumerate([("vertex", "vertex color"), ("edge", "edge color"),
                                   ("face", "face color")]):
    dot((790, 40 + 24 * n), kind)
    text((802, 45 + 24 * n), label, 13, "start")

print('<svg xmlns="http://www.w3.org/2000/svg" width="900" height="360" '
      'viewBox="0 0 900 360">')
print('<rect width="900" height="360" fill="#fff"/>')
print("\n".join(out))
print("</svg>")
