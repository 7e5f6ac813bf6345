#!/usr/bin/env python3
"""Writes cases/meshes/hopper.stl: a conical hopper over a cylindrical silo, axis along z.

The cone runs from the orifice (radius R0 at z = 0) up to the silo's radius RT at the height
where its half-angle from the vertical is THETA; the silo goes on up to z = TOP. THETA = 90 is
a flat-bottomed silo (cases/meshes/silo.stl): the cone is then the floor's annulus. Each ring
is a polygon of SEGMENTS sides through the circle's points (the orifice's narrowest width is
2 R0 cos(pi / SEGMENTS), 0.2 % less than 2 R0).
Usage: scripts/hopper-mesh.py [OUT [THETA]]   (cases/meshes/silo.stl: OUT 90)
"""
import math
import sys

R0 = 0.007          # orifice radius, m (diameter 14 mm: 7 sphere diameters)
RT = 0.020          # silo radius, m
THETA = float(sys.argv[2]) if len(sys.argv) > 2 else 30.0  # cone half-angle, degrees
TOP = 0.070         # silo top, m
SEGMENTS = 48

H = 0.0 if THETA == 90.0 else (RT - R0) / math.tan(math.radians(THETA))


def ring(r, z):
    return [(r * math.cos(2 * math.pi * k / SEGMENTS), r * math.sin(2 * math.pi * k / SEGMENTS), z)
            for k in range(SEGMENTS)]


def facets(lower, upper):
    for k in range(SEGMENTS):
        a, b = lower[k], lower[(k + 1) % SEGMENTS]
        c, d = upper[k], upper[(k + 1) % SEGMENTS]
        yield (a, b, d)
        yield (a, d, c)


def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    u = (bx - ax, by - ay, bz - az)
    v = (cx - ax, cy - ay, cz - az)
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    length = math.sqrt(sum(c * c for c in n))
    return tuple(c / length for c in n)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "cases/meshes/hopper.stl"
    rings = [ring(R0, 0.0), ring(RT, H), ring(RT, TOP)]
    lines = ["solid hopper"]
    for lower, upper in zip(rings, rings[1:]):
        for t in facets(lower, upper):
            lines.append("  facet normal %.9e %.9e %.9e" % normal(t))
            lines.append("    outer loop")
            for p in t:
                lines.append("      vertex %.9e %.9e %.9e" % p)
            lines.append("    endloop")
            lines.append("  endfacet")
    lines.append("endsolid hopper")
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("%s: %d facets, cone height %.6f m" % (out, 4 * SEGMENTS, H))


main()
