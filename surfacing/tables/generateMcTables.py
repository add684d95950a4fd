#!/usr/bin/env python3
"""Generate surfacing/McTables.cc: the 256-case marching-cubes tables.

Corner and edge numbering follow Lorensen and Cline (1987) as popularised by Bourke:
corners 0-3 go counter-clockwise round the bottom face (z = 0) starting at the origin,
corners 4-7 lie above them; edges 0-3 bottom, 4-7 top, 8-11 vertical. Bit k of the cube
index is set when corner k is inside (for a fog density: value > iso).

Instead of mirroring the published triangle lists (whose use of complementary symmetry
resolves the ambiguous faces differently on the two sides of a face and so leaves holes),
every case is built from one face rule that depends only on the face's four corners:

    on an ambiguous face (two diagonal corners inside, the other two outside), the inside
    corners are separated: each one is cut off by its own segment.

Both cells sharing a face apply the same rule to the same four values, so they produce the
same segments with opposite direction and the surface is closed. The segments of the six faces
join into closed loops on the cube's surface; each loop is oriented so that, seen from the
outside of the fluid, it runs counter-clockwise, then triangulated without any diagonal that
joins two crossing points on one face (such a diagonal would lie in the face, where the
neighbouring cell could use the same pair of points).

Run: python3 surfacing/tables/generateMcTables.py > surfacing/McTables.cc
"""

CORNERS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
           (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
EDGES = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
         (0, 4), (1, 5), (2, 6), (3, 7)]
# Faces as four corners in cyclic order, with the outward normal of the cube.
FACES = [([0, 3, 7, 4], (-1, 0, 0)), ([1, 2, 6, 5], (1, 0, 0)),
         ([0, 1, 5, 4], (0, -1, 0)), ([3, 2, 6, 7], (0, 1, 0)),
         ([0, 1, 2, 3], (0, 0, -1)), ([4, 5, 6, 7], (0, 0, 1))]


def edgeOf(a, b):
    for e, (p, q) in enumerate(EDGES):
        if {p, q} == {a, b}:
            return e
    raise ValueError((a, b))


def mid(e):
    p, q = EDGES[e]
    return tuple((CORNERS[p][i] + CORNERS[q][i]) / 2.0 for i in range(3))


def sub(a, b):
    return tuple(a[i] - b[i] for i in range(3))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def orientedSegment(ea, eb, insideCorner, normal):
    """Direct the segment ea -> eb so that the inside corner lies on its right, seen from
    outside the cube (this makes the triangles counter-clockwise seen from outside the fluid)."""
    d = sub(mid(eb), mid(ea))
    m = tuple((mid(ea)[i] + mid(eb)[i]) / 2.0 for i in range(3))
    s = dot(cross(d, sub(CORNERS[insideCorner], m)), normal)
    assert s != 0
    return (ea, eb) if s < 0 else (eb, ea)


def segments(case):
    inside = [(case >> c) & 1 for c in range(8)]
    segs = []
    for corners, normal in FACES:
        state = [inside[c] for c in corners]
        nIn = sum(state)
        if nIn in (0, 4):
            continue
        faceEdges = [edgeOf(corners[i], corners[(i + 1) % 4]) for i in range(4)]
        crossed = [faceEdges[i] for i in range(4) if state[i] != state[(i + 1) % 4]]
        if len(crossed) == 2:
            c = next(corners[i] for i in range(4) if state[i])
            segs.append(orientedSegment(crossed[0], crossed[1], c, normal))
        else:
            # Ambiguous face: cut off each inside corner by its own segment.
            for i in range(4):
                if state[i]:
                    ea = faceEdges[(i + 3) % 4]  # edge before corner i
                    eb = faceEdges[i]            # edge after corner i
                    segs.append(orientedSegment(ea, eb, corners[i], normal))
    return segs


def loops(case):
    segs = segments(case)
    nxt = {}
    for a, b in segs:
        assert a not in nxt, (case, segs)
        nxt[a] = b
    assert sorted(nxt.keys()) == sorted(nxt.values())
    result, seen = [], set()
    for start in sorted(nxt):
        if start in seen:
            continue
        loop, e = [], start
        while e not in seen:
            seen.add(e)
            loop.append(e)
            e = nxt[e]
        assert e == start
        result.append(loop)
    return result


def facesOfEdge(e):
    p, q = EDGES[e]
    return {f for f, (corners, _) in enumerate(FACES) if p in corners and q in corners}


def triangulate(loop):
    """Triangulate a loop so that no diagonal joins two crossing points on one cube face.

    Such a diagonal would lie in the face, where the neighbouring cell may use the same pair
    of points: an edge of four triangles. Returns None if the polygon has no such
    triangulation."""
    n = len(loop)
    if n == 3:
        return [tuple(loop)]

    def ok(a, b):  # a diagonal between non-neighbours a, b of the polygon
        return not (facesOfEdge(a) & facesOfEdge(b))

    # Split off the triangle (loop[0], loop[1], loop[k]) and recurse on the two remainders.
    for k in range(2, n):
        if k != 2 and not ok(loop[1], loop[k]):
            continue
        if k != n - 1 and not ok(loop[k], loop[0]):
            continue
        left = loop[1:k + 1]
        right = loop[k:] + loop[:1]
        tl = triangulate(left) if len(left) >= 3 else []
        tr = triangulate(right) if len(right) >= 3 else []
        if tl is None or tr is None:
            continue
        return [(loop[0], loop[1], loop[k])] + tl + tr
    return None


def triangles(case):
    tris = []
    for loop in loops(case):
        assert len(loop) >= 3
        # Try every rotation, so the first vertex can change.
        for r in range(len(loop)):
            t = triangulate(loop[r:] + loop[:r])
            if t is not None:
                break
        assert t is not None, (case, loop)
        tris.extend(t)
    return tris


def main():
    edgeTable, triTable = [], []
    maxTris = 0
    for case in range(256):
        mask = 0
        for e, (p, q) in enumerate(EDGES):
            if ((case >> p) & 1) != ((case >> q) & 1):
                mask |= 1 << e
        edgeTable.append(mask)
        tris = triangles(case)
        maxTris = max(maxTris, len(tris))
        triTable.append(tris)
    assert maxTris <= 5, maxTris
    out = []
    out.append("// Generated by surfacing/tables/generateMcTables.py; do not edit by hand.")
    out.append("// See that script for the corner/edge numbering and the ambiguous-face rule.")
    out.append('#include "McTables.h"')
    out.append("")
    out.append("// clang-format off")
    out.append("")
    out.append("namespace sph::surfacing::mc {")
    out.append("")
    out.append("const std::uint16_t kEdgeTable[256] = {")
    for r in range(0, 256, 8):
        out.append("    " + ", ".join("0x%03x" % v for v in edgeTable[r:r + 8]) + ",")
    out.append("};")
    out.append("")
    out.append("const std::int8_t kTriTable[256][16] = {")
    for case, tris in enumerate(triTable):
        flat = [e for t in tris for e in t]
        flat += [-1] * (16 - len(flat))
        out.append("    {" + ", ".join("%d" % v for v in flat) + "}, // %3d" % case)
    out.append("};")
    out.append("")
    out.append("int triangleCount(int cubeIndex)")
    out.append("{")
    out.append("    int n = 0;")
    out.append("    while (n < 5 && kTriTable[cubeIndex][3 * n] >= 0) ++n;")
    out.append("    return n;")
    out.append("}")
    out.append("")
    out.append("} // namespace sph::surfacing::mc")
    out.append("// clang-format on")
    print("\n".join(out))


if __name__ == "__main__":
    main()
