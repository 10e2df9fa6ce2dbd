#!/usr/bin/env python3
"""Writes the seed inputs of FuzzSurfaceSolver (format: FuzzSurfaceSolver.cxx).

Usage: make_surface_seeds.py <corpus dir>. Kept outside corpus/ because
libFuzzer reads every file of a corpus directory as an input.
"""
import os
import struct
import sys

SPECIAL = {0.0: 0, 1.0: 2, -1.0: 3, 0.5: 4, 0.05: 5, 0.1: 6, 2.0: 7, 1e9: 8, -1e9: 9,
           1e-9: 10, 1e300: 11, -1e300: 12, 1e-300: 13, 100.0: 22, 1e6: 23}
NAN, INF = 20, 18


def wide(v):
    if isinstance(v, str):
        return bytes([{"nan": NAN, "inf": INF, "-inf": 19}[v]])
    if v in SPECIAL:
        return bytes([SPECIAL[v]])
    return b"\xff" + struct.pack("<d", v)


def header(flags, steps, tension=0.5, att=4.0, dt=0.1, edge=0.0, ramp=0.0, drive=0.0, target=0.0, g=None):
    out = bytes([flags, steps]) + b"".join(wide(v) for v in (tension, att, dt, edge, ramp, drive, target))
    if g is not None:
        out += b"".join(wide(v) for v in g)
    return out


def sphere(freq, radius=1.0, center=(0.0, 0.0, 0.0), moves=(), edits=()):
    out = bytes([freq - 1]) + wide(radius) + b"".join(wide(c) for c in center)
    out += bytes([len(moves)])
    for idx, d in moves:
        if d is None:
            out += bytes([idx]) + b"\x80" + struct.pack("<ddd", float("nan"), 0.0, 0.0)
        else:
            out += bytes([idx]) + struct.pack("<bbb", *d)
    out += bytes([len(edits)])
    for tri, corner, point in edits:
        out += bytes([tri, corner, point])
    return out


def tetra(scale=1.0, flip=False):
    pts = [(0, 0, 0), (40, 0, 0), (0, 40, 0), (0, 0, 40)]
    tris = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    if flip:
        tris[1] = (0, 3, 1)
    out = wide(scale) + bytes([len(pts)]) + b"".join(struct.pack("<bbb", *p) for p in pts)
    out += bytes([len(tris)]) + b"".join(bytes(t) for t in tris)
    return out


SEEDS = {
    "sphere_rest": header(0, 8) + sphere(4),
    "sphere_remesh": header(1, 8) + sphere(4),
    "sphere_fine_edges": header(1, 6, edge=0.05) + sphere(3),
    "sphere_dented": header(1, 8) + sphere(4, moves=[(5, (0, 0, -40)), (17, (10, 10, 10))]),
    "sphere_nan_point": header(1, 4) + sphere(3, moves=[(7, None)]),
    "sphere_broken_triangle": header(1, 4) + sphere(3, edits=[(3, 1, 9)]),
    "sphere_drive": header(1 | 4 | 8, 8, drive=2.0, g=(0.1, 0.0, 0.0)) + sphere(3),
    "sphere_runaway_drive": header(1 | 8, 4, drive=1.0, g=(1e300, 0.0, 0.0)) + sphere(3),
    "sphere_huge_step": header(1, 8, dt=100.0) + sphere(3),
    "sphere_target_volume": header(1, 8, target=2.0, ramp=0.5) + sphere(4),
    "sphere_two_threads": header(1 | 16, 4) + sphere(6),
    "sphere_far": header(1, 4) + sphere(3, radius=1e-9, center=(1e9, 0.0, 0.0)),
    "bad_timestep": header(1, 2, dt="nan") + sphere(2),
    "tetra": header(1, 6) + tetra(),
    "tetra_inconsistent": header(1, 6) + tetra(flip=True),
    "tetra_open": header(0, 2) + tetra()[:-3],
}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "corpus/FuzzSurfaceSolver"
    os.makedirs(out, exist_ok=True)
    for name, data in SEEDS.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
