#!/usr/bin/env python3
"""Writes the meshes the scenes in scenes/ use (run from anywhere; plain Python 3, no packages).

glass.obj: a drinking glass turned on a lathe about the y axis through the origin: outer
radius 0.1 m, height 0.16 m, inner radius 0.08 m, a floor 0.02 m thick; 64 segments, closed,
faces counter-clockwise seen from outside. Placed by each scene's `transform`.

tub.obj: the mixer's vessel, the same lathe shape: outer radius 0.16 m, height 0.2 m, inner
radius 0.14 m, a floor 0.02 m thick; 96 segments.

ramp.obj: the obstacle course's ramp, a wedge: it rises from (0, 0) to a height of 0.1 m over
0.3 m along x and drops vertically there; 0.3 m deep along z from z = 0; closed.
"""
import math
import os


def lathe(profile, segments):
    """Vertices and quads of `profile` ((radius, y) pairs, in order) turned about y."""
    vertices, faces = [], []
    for j in range(segments):
        a = 2 * math.pi * j / segments
        for r, y in profile:
            vertices.append((r * math.cos(a), y, r * math.sin(a)))
    n = len(profile)
    for j in range(segments):
        k = (j + 1) % segments
        for i in range(n - 1):
            # Counter-clockwise seen from outside for a profile that runs outward along the
            # bottom and up the outer wall.
            faces.append((n * j + i, n * j + i + 1, n * k + i + 1, n * k + i))
    return vertices, faces


def write_obj(path, vertices, faces, comment):
    with open(path, "w") as f:
        f.write("# " + comment + "\n")
        for v in vertices:
            f.write("v %.6f %.6f %.6f\n" % v)
        for q in faces:
            a, b, c, d = (i + 1 for i in q)
            # Quads that touch the axis have two equal vertices there: write triangles.
            f.write("f %d %d %d\nf %d %d %d\n" % (a, b, c, a, c, d))


def write_triangles(path, vertices, triangles, comment):
    with open(path, "w") as f:
        f.write("# " + comment + "\n")
        for v in vertices:
            f.write("v %.6f %.6f %.6f\n" % v)
        for t in triangles:
            f.write("f %d %d %d\n" % tuple(i + 1 for i in t))


def ramp(length, height, depth):
    """A wedge, counter-clockwise seen from outside: the slope faces up and back (-x)."""
    v = [(0, 0, 0), (length, 0, 0), (length, height, 0),
         (0, 0, depth), (length, 0, depth), (length, height, depth)]
    a, b, c, a2, b2, c2 = range(6)
    t = [(a, c, b), (a2, b2, c2),             # the two ends (-z, +z)
         (a, b, b2), (a, b2, a2),             # the bottom (-y)
         (b, c, c2), (b, c2, b2),             # the drop (+x)
         (a, a2, c2), (a, c2, c)]             # the slope
    return v, t


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    # (name, outer radius, height, inner radius, floor, segments)
    for name, outer, height, inner, floor, segments in [("glass", 0.1, 0.16, 0.08, 0.02, 64),
                                                         ("tub", 0.16, 0.2, 0.14, 0.02, 96)]:
        profile = [(0.0, 0.0), (outer, 0.0), (outer, height), (inner, height), (inner, floor),
                   (0.0, floor)]
        v, f = lathe(profile, segments)
        write_obj(os.path.join(here, name + ".obj"), v, f,
                  "%s: outer radius %g, height %g, inner radius %g, floor %g (make_meshes.py)"
                  % (name, outer, height, inner, floor))
    v, t = ramp(0.3, 0.1, 0.3)
    write_triangles(os.path.join(here, "ramp.obj"), v, t,
                    "ramp: 0.3 long, 0.1 high, 0.3 deep, a wedge (make_meshes.py)")


if __name__ == "__main__":
    main()
