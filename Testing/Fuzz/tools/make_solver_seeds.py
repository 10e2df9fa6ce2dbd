#!/usr/bin/env python3
"""Writes the seed inputs of FuzzBubbleSolver (format: FuzzBubbleSolver.cxx).

Usage: make_solver_seeds.py <corpus dir>. Kept outside corpus/ because
libFuzzer reads every file of a corpus directory as an input.
"""
import math
import os
import struct
import sys

SPECIAL = {0.0: 0, 1.0: 2, -1.0: 3, 0.5: 4, 0.05: 5, 0.1: 6, 2.0: 7, 1e9: 8, -1e9: 9,
           1e-9: 10, 1e300: 11, -1e300: 12, 1e-300: 13, 100.0: 22, 1e6: 23}
NAN, INF = 20, 18


def wide(v):
    if isinstance(v, str):  # 'nan', 'inf', ...
        return bytes([{"nan": NAN, "inf": INF, "-inf": 19, "-0": 1, "denorm": 14}[v]])
    if v in SPECIAL:
        return bytes([SPECIAL[v]])
    return b"\xff" + struct.pack("<d", v)


def params(tension=0.5, drive=1.0, att=2.0, dt=0.1, edge=0.0, width=8.0, eps=1e-8, ramp=2.0):
    return b"".join(wide(v) for v in (tension, drive, att, dt, edge, width, eps, ramp))


def i8(v):
    return struct.pack("<b", max(-127, min(127, int(round(v)))))


def loop(points, scale=1.0, ox=0.0, oy=0.0, tol=1e-9, target=0.0):
    out = wide(scale) + wide(ox) + wide(oy) + wide(tol) + wide(target) + bytes([len(points)])
    for p in points:
        if isinstance(p[0], float) and (math.isnan(p[0]) or abs(p[0]) > 127):
            out += b"\x80" + struct.pack("<dd", p[0], p[1])
        else:
            out += i8(p[0]) + i8(p[1])
    return out


def circle(r, n, cx=0.0, cy=0.0):
    return [(cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n)) for k in range(n)]


def field(n=16, spacing=4.0, origin=-32.0, radius=16.0):
    out = bytes([n - 2, n - 2]) + wide(origin) + wide(origin) + wide(spacing) + wide(spacing)
    for j in range(n):
        for i in range(n):
            x, y = origin + i * spacing, origin + j * spacing
            d = math.hypot(x, y) - radius
            rho = max(0.0, 1.0 - abs(d) / 8.0)
            out += bytes([int(rho * 254)]) + i8(d * 4.0 / spacing)
    return out


def flags(model=3, normal=True, remesh=True, have_field=False):
    return bytes([model | (4 if normal else 0) | (8 if remesh else 0) | (16 if have_field else 0)])


seeds = {
    "circle_tension": flags() + bytes([20]) + params() + bytes([0]) + loop(circle(20, 32)),
    "circle_region_field": flags(have_field=True) + bytes([20]) + params() + field() + bytes([0])
        + loop(circle(10, 24, 5, 3)),
    "gradient_field": flags(model=0, have_field=True) + bytes([12]) + params(drive=5.0) + field() + bytes([0])
        + loop(circle(14, 20)),
    "logradient_field": flags(model=1, have_field=True) + bytes([12]) + params() + field() + bytes([0])
        + loop(circle(14, 20)),
    "figure_eight": flags() + bytes([16]) + params() + bytes([0])
        + loop([(40 * math.sin(2 * math.pi * k / 40), 20 * math.sin(4 * math.pi * k / 40)) for k in range(40)]),
    "two_loops_cw_and_duplicates": flags() + bytes([10]) + params() + bytes([1])
        + loop([(0, 0), (0, 20), (20, 20), (20, 0), (0, 0)])
        + loop([(30, 0), (30, 0), (50, 0), (50, 20), (50, 20), (30, 20)]),
    "huge_timestep_field": flags(have_field=True) + bytes([8]) + params(dt=1e9) + field() + bytes([0])
        + loop(circle(10, 24)),
    "nan_point": flags() + bytes([4]) + params() + bytes([0]) + loop([(0, 0), (10, 0), (float("nan"), 5.0)]),
    "zero_tension_tiny_edge": flags() + bytes([4]) + params(tension=0.0, edge=0.05) + bytes([0])
        + loop(circle(20, 16)),
    "collinear": flags() + bytes([2]) + params() + bytes([0]) + loop([(0, 0), (5, 0), (10, 0)]),
    "nan_parameters": flags() + bytes([2]) + b"".join(wide("nan") for _ in range(8)) + bytes([0])
        + loop(circle(20, 16)),
    "loop_outside_field": flags(have_field=True) + bytes([10]) + params() + field() + bytes([0])
        + loop(circle(10, 20), ox=500.0, oy=500.0),
    "huge_coordinates": flags() + bytes([6]) + params() + bytes([0]) + loop(circle(100, 12), scale=1e300),
}

os.makedirs(sys.argv[1], exist_ok=True)
for name, data in seeds.items():
    with open(os.path.join(sys.argv[1], name), "wb") as f:
        f.write(data)
