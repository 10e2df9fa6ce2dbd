"""A word with its counters open: the pieces ./scripts/demo --text and the
word rows of ./scripts/bench-quality share (bubbleflow_pipeline.build_text_pipeline).

A letter without holes is one bubble; a letter with holes (A, B, O, a, e,
...) a small foam around each hole, because one bubble cannot keep a hole
open (METHOD.md section 9). Both come from one Foam Seed On Target on the
whole word, asked for one bubble per part: its fill gives every part one
bubble and a part with holes three per hole (FoamSeed.h, BubblesPerHole).

Foam Seed's SeedScale shrinks the filled foam about the whole target's
centroid, which moves the letters at the ends of a long word off
themselves (BUBBLE at SeedScale 0.9: the flow stops at t = 16 with a bubble
run away); so the
word is filled at SeedScale 1 and each letter shrunk here about its own
area centroid (shrink_parts), what SeedScale does for a single shape.

HOLE_COVER_MAX is the goal of an open counter, and hole_cover judges them: each hole of the glyph mask
and the fraction of its pixel centres inside a bubble.
"""
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkIdList, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData

# A hole counts as open when bubbles cover at most this fraction of its
# pixels (issue 20; Cxx.FoamHoles holds the foams to the same).
HOLE_COVER_MAX = 0.02


def _films(poly):
    """(point ids, left, right) of every film (polyline) of a Films output."""
    regions = poly.GetCellData().GetArray("Regions")
    lines = poly.GetLines()
    ids = vtkIdList()
    out = []
    lines.InitTraversal()
    k = 0
    while lines.GetNextCell(ids):
        out.append(([ids.GetId(i) for i in range(ids.GetNumberOfIds())],
                    int(round(regions.GetComponent(k, 0))), int(round(regions.GetComponent(k, 1)))))
        k += 1
    return out


def _groups(films):
    """Bubble id -> group id: bubbles joined by a shared wall are one part."""
    parent = {}

    def find(a):
        parent.setdefault(a, a)
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for _, left, right in films:
        for r in (left, right):
            if r >= 0:
                find(r)
        if left >= 0 and right >= 0:
            parent[find(left)] = find(right)
    return {r: find(r) for r in parent}


def shrink_parts(poly, scale):
    """A copy of Foam Seed's Films output with each part (bubbles joined by
    walls) shrunk by `scale` about its own area centroid. The area integrals
    come from the films (Green's theorem: a film counts + for the bubble on
    its left, - for the one on its right), so walls inside a part cancel."""
    out = vtkPolyData()
    out.DeepCopy(poly)
    if poly.GetNumberOfPoints() == 0 or poly.GetCellData().GetArray("Regions") is None:
        return out  # Foam Seed failed (its error says why): nothing to shrink
    films = _films(poly)
    group = _groups(films)
    x = vtk_to_numpy(poly.GetPoints().GetData()).astype(float)
    twice_area, moment = {}, {}
    owner = np.full(len(x), -1, dtype=int)
    for ids, left, right in films:
        p = x[ids, :2]
        cross = p[:-1, 0] * p[1:, 1] - p[1:, 0] * p[:-1, 1]
        f = cross.sum()
        g = np.array([((p[:-1, 0] + p[1:, 0]) * cross).sum(), ((p[:-1, 1] + p[1:, 1]) * cross).sum()])
        for r, sign in ((left, 1.0), (right, -1.0)):
            if r >= 0:
                gid = group[r]
                twice_area[gid] = twice_area.get(gid, 0.0) + sign * f
                moment[gid] = moment.get(gid, 0.0) + sign * g
                owner[ids] = gid
    y = x.copy()
    for gid, f in twice_area.items():
        centre = moment[gid] / (3.0 * f)
        on = owner == gid
        y[on, :2] = centre + scale * (x[on, :2] - centre)
    points = vtkPoints()
    points.SetData(numpy_to_vtk(y, deep=True))
    out.SetPoints(points)
    return out


def _grow(seed, allowed):
    """The 4-connected part of `allowed` reached from `seed` (boolean arrays)."""
    reached = seed & allowed
    while True:
        grown = reached.copy()
        grown[1:, :] |= reached[:-1, :]
        grown[:-1, :] |= reached[1:, :]
        grown[:, 1:] |= reached[:, :-1]
        grown[:, :-1] |= reached[:, 1:]
        grown &= allowed
        if (grown == reached).all():
            return reached
        reached = grown


def holes_of(mask):
    """The holes of a 2D boolean mask (rows = image j): the 4-connected
    background parts that do not reach the border, as boolean arrays."""
    background = ~mask
    border = np.zeros_like(mask)
    border[0, :] = border[-1, :] = True
    border[:, 0] = border[:, -1] = True
    left = background & ~_grow(border, background)
    holes = []
    while left.any():
        j, i = np.argwhere(left)[0]
        seed = np.zeros_like(mask)
        seed[j, i] = True
        hole = _grow(seed, left)
        holes.append(hole)
        left &= ~hole
    return holes


def _inside(loops, px, py):
    """Even-odd point-in-loops for the points (px, py)."""
    inside = np.zeros(px.shape, dtype=bool)
    for loop in loops:
        p = np.asarray(loop, dtype=float)
        q = np.roll(p, -1, axis=0)
        for (x0, y0), (x1, y1) in zip(p, q):
            crosses = (y0 > py) != (y1 > py)
            with np.errstate(divide="ignore", invalid="ignore"):
                xc = x0 + (py - y0) * (x1 - x0) / (y1 - y0)
            inside ^= crosses & (px < xc)
    return inside


def hole_cover(image, loops):
    """Each hole of `image`'s TargetMask (a vtkImageData, one point per
    pixel): its pixel count and the fraction of its pixel centres inside
    the bubbles `loops` (world points)."""
    nx, ny, _ = image.GetDimensions()
    mask = vtk_to_numpy(image.GetPointData().GetArray("TargetMask")).reshape(ny, nx) > 0.5
    origin, spacing = image.GetOrigin(), image.GetSpacing()
    out = []
    for hole in holes_of(mask):
        j, i = np.nonzero(hole)
        px, py = origin[0] + i * spacing[0], origin[1] + j * spacing[1]
        covered = _inside(loops, px, py)
        out.append({"pixels": int(hole.sum()), "covered_fraction": float(covered.mean())})
    return out
