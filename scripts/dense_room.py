#!/usr/bin/env python3
"""A bench world: a 10 x 10 x 3 m room whose six faces are tessellated into 12 n^2 triangles, every
one of them within a depth camera's reach from inside. It finds where rasterising a world stops
paying against ray casting it (sensors/depth_camera/README.md):

    scripts/dense_room.py 289 /tmp/dense && mavex bench sensor --world /tmp/dense/dense_room.yaml
"""
import pathlib
import sys


def main():
    if len(sys.argv) != 3 or not sys.argv[1].isdigit() or int(sys.argv[1]) < 1:
        sys.exit("usage: dense_room.py N OUT_DIR   (N >= 1: quads along each face edge)")
    n, out = int(sys.argv[1]), pathlib.Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    size = (10.0, 10.0, 3.0)
    vertices, triangles = [], []

    def face(origin, du, dv):
        base = len(vertices)
        for i in range(n + 1):
            for j in range(n + 1):
                vertices.append([origin[k] + du[k] * i / n + dv[k] * j / n for k in range(3)])
        for i in range(n):
            for j in range(n):
                a = base + i * (n + 1) + j
                triangles.extend([(a, a + n + 1, a + n + 2), (a, a + n + 2, a + 1)])

    x, y, z = size
    for origin, du, dv in [((0, 0, 0), (x, 0, 0), (0, y, 0)), ((0, 0, z), (x, 0, 0), (0, y, 0)),
                           ((0, 0, 0), (x, 0, 0), (0, 0, z)), ((0, y, 0), (x, 0, 0), (0, 0, z)),
                           ((0, 0, 0), (0, y, 0), (0, 0, z)), ((x, 0, 0), (0, y, 0), (0, 0, z))]:
        face(origin, du, dv)
    with open(out / "dense_room.obj", "w") as f:
        f.writelines("v %.6f %.6f %.6f\n" % tuple(v) for v in vertices)
        f.writelines("f %d %d %d\n" % (a + 1, b + 1, c + 1) for a, b, c in triangles)
    (out / "dense_room.yaml").write_text(
        "format: mav-worlds/v1\n"
        "name: dense_room\n"
        f"description: 'a 10 x 10 x 3 m room of {len(triangles)} triangles (scripts/dense_room.py {n})'\n"
        "extent_m: {min: [0, 0, 0], max: [10, 10, 3], size: [10, 10, 3]}\n"
        "elements:\n"
        "  - {id: room, type: mesh, role: walls, pose: [0, 0, 0, 0, 0, 0], file: dense_room.obj, scale: [1, 1, 1]}\n")
    print(f"{out / 'dense_room.yaml'}: {len(triangles)} triangles")


if __name__ == "__main__":
    main()
