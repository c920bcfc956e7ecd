#!/usr/bin/env python3
"""gen_mesh.py: benchmark inputs for osdm (not used by the build or the tests).

  gen_mesh.py torus NU NV OUT.off        torus of revolution, 2 NU NV triangles
  gen_mesh.py split IN.off K OUT.off     K rounds of 1-to-4 midpoint splits of an OFF triangle mesh
"""
import math
import sys


def write_off(path, verts, faces):
    with open(path, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(verts), len(faces)))
        for v in verts:
            f.write("%.17g %.17g %.17g\n" % v)
        for t in faces:
            f.write("3 %d %d %d\n" % t)


def read_off(path):
    tok = open(path).read().split()
    assert tok[0] == "OFF"
    nv, nf = int(tok[1]), int(tok[2])
    at = 4
    verts = []
    for _ in range(nv):
        verts.append(tuple(float(x) for x in tok[at:at + 3]))
        at += 3
    faces = []
    for _ in range(nf):
        k = int(tok[at])
        assert k == 3
        faces.append(tuple(int(x) for x in tok[at + 1:at + 4]))
        at += 4
    return verts, faces


def torus(nu, nv, R=2.0, r=0.7):
    verts = []
    for i in range(nu):
        for j in range(nv):
            a, b = 2 * math.pi * i / nu, 2 * math.pi * j / nv
            verts.append(((R + r * math.cos(b)) * math.cos(a), (R + r * math.cos(b)) * math.sin(a), r * math.sin(b)))
    faces = []
    for i in range(nu):
        for j in range(nv):
            i1, j1 = (i + 1) % nu, (j + 1) % nv
            a, b, c, d = i * nv + j, i1 * nv + j, i1 * nv + j1, i * nv + j1
            faces += [(a, b, c), (a, c, d)]
    return verts, faces


def split(verts, faces):
    verts = list(verts)
    mid = {}
    def m(a, b):
        key = (min(a, b), max(a, b))
        if key not in mid:
            pa, pb = verts[a], verts[b]
            mid[key] = len(verts)
            verts.append(tuple((x + y) / 2 for x, y in zip(pa, pb)))
        return mid[key]
    out = []
    for a, b, c in faces:
        ab, bc, ca = m(a, b), m(b, c), m(c, a)
        out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return verts, out


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "torus":
        write_off(sys.argv[4], *torus(int(sys.argv[2]), int(sys.argv[3])))
    elif len(sys.argv) == 5 and sys.argv[1] == "split":
        v, f = read_off(sys.argv[2])
        for _ in range(int(sys.argv[3])):
            v, f = split(v, f)
        write_off(sys.argv[4], v, f)
    else:
        sys.exit(__doc__)
