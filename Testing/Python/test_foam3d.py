"""pvpython: 3D foams through the built plugin, as a user's script builds them
(issue 18): Foam Seed with Dimension 3 (its Centers as x, y, z triples), no
input given, after another source is active; Bubble Flow in both
OutputModes; SaveData of the Films output (.vtp, binary) read back by
ParaView's own reader and run again.

What is checked (the theory tests are Testing/Unit/TestFoamSurfaceSolver.cxx):
  (a) the seed is the double bubble asked for (two bubbles, the three
      films {0,-1}, {1,-1}, {0,1}, JunctionDegree 1 and 3), not the active
      source's data;
  (b) through Bubble Flow every frame keeps both volumes within 1e-9 of
      their targets, the smaller bubble has the higher pressure, and the
      wall's pressure jump matches its curvature within 5 % (Laplace:
      p_small - p_large = 2 sigma / r_wall, r_wall from a sphere fit of the
      wall's points);
  (c) Bubbles output: one closed surface per bubble (cell BubbleId), whose
      volumes are the field's Volume;
  (d) the saved Films file, read back, runs again with the same targets.
Runs in a working directory of its own and writes there with relative paths.
"""
import math
import os
import shutil
import sys

import bubbleflow_pipeline as bf
from paraview import simple, servermanager

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    return cond


def field_values(poly, name):
    a = poly.GetFieldData().GetArray(name)
    return [a.GetValue(i) for i in range(a.GetNumberOfTuples())] if a is not None else None


def region_pairs(poly):
    a = poly.GetCellData().GetArray("Regions")
    return [(int(a.GetComponent(i, 0)), int(a.GetComponent(i, 1))) for i in range(a.GetNumberOfTuples())]


def sphere_fit(points):
    """Least-squares sphere through points: (centre, radius)."""
    import numpy as np
    p = np.asarray(points)
    A = np.c_[2.0 * p, np.ones(len(p))]
    b = (p ** 2).sum(axis=1)
    s = np.linalg.lstsq(A, b, rcond=None)[0]
    centre = s[:3]
    return centre, math.sqrt(s[3] + centre.dot(centre))


def closed_volumes(poly):
    """Volume of each BubbleId's closed surface (divergence theorem)."""
    ids = poly.GetCellData().GetArray("BubbleId")
    vol = {}
    from vtkmodules.vtkCommonCore import vtkIdList
    cell = vtkIdList()
    for c in range(poly.GetNumberOfCells()):
        poly.GetCellPoints(c, cell)
        a, b, d = (poly.GetPoint(cell.GetId(k)) for k in range(3))
        v = (a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0])
             + a[2] * (b[0] * d[1] - b[1] * d[0])) / 6.0
        k = int(ids.GetValue(c))
        vol[k] = vol.get(k, 0.0) + v
    return [vol[k] for k in sorted(vol)]


def main():
    work = os.path.join(os.environ.get("BUBBLEFLOW_TEST_TEMP_DIR", "/tmp"), "foam3d")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    os.chdir(work)
    bf.load_plugin()

    # Another source is active: Foam Seed takes no input, so it must not
    # pick it up.
    simple.Sphere()
    seed = simple.FoamSeed(Dimension=3, Centers=[0, 0, 0, 1.2, 0, 0], Radii=[1, 0.75], EdgeLength=0.12)
    seed.UpdatePipeline()
    s = servermanager.Fetch(seed)
    pairs = set(region_pairs(s))
    check(pairs == {(0, -1), (1, -1), (0, 1)}, "(a) the seed has the double bubble's three films: %s" % pairs)
    jd = s.GetPointData().GetArray("JunctionDegree").GetRange()
    check(jd == (1.0, 3.0), "(a) JunctionDegree 1 inside films and 3 on the border: %s" % (jd,))
    targets = field_values(s, "TargetVolume")
    check(targets is not None and len(targets) == 2, "(a) two target volumes: %s" % targets)

    flow = simple.BubbleFlow(Input=seed, OutputMode="Films", NumberOfFrames=12)
    times = list(flow.TimestepValues)
    check(len(times) == 13, "(b) one time step per frame (%d)" % len(times))
    worst = 0.0
    for t in times:
        flow.UpdatePipeline(t)
        out = servermanager.Fetch(flow)
        v, tv = field_values(out, "Volume"), field_values(out, "TargetVolume")
        worst = max(worst, max(abs(v[k] / tv[k] - 1.0) for k in range(2)))
    check(worst < 1e-9, "(b) volumes on target at every frame (worst %.2e)" % worst)
    out = servermanager.Fetch(flow)
    p = field_values(out, "Pressure")
    check(p is not None and p[1] > p[0], "(b) the smaller bubble has the higher pressure: %s" % p)
    # The wall's points: cells with Regions (0, 1).
    regions = out.GetCellData().GetArray("Regions")
    from vtkmodules.vtkCommonCore import vtkIdList
    cell = vtkIdList()
    wall = set()
    for c in range(out.GetNumberOfCells()):
        if (int(regions.GetComponent(c, 0)), int(regions.GetComponent(c, 1))) in ((0, 1), (1, 0)):
            out.GetCellPoints(c, cell)
            wall.update(cell.GetId(k) for k in range(3))
    centre, r_wall = sphere_fit([out.GetPoint(i) for i in wall])
    sigma = flow.SurfaceTension
    laplace = 2.0 * sigma / r_wall
    jump = p[1] - p[0]
    check(abs(jump / laplace - 1.0) < 0.05,
          "(b) the wall's pressure jump %.4f is sigma H_wall %.4f (r_wall %.3f)" % (jump, laplace, r_wall))
    check(centre[0] > 0.6, "(b) the wall bulges into the larger bubble (its centre on the small side, x %.2f)"
          % centre[0])
    print("double bubble: volumes within %.1e, pressures %s, wall radius %.3f, jump %.4f vs %.4f"
          % (worst, p, r_wall, jump, laplace))

    flow.OutputMode = "Bubbles"
    flow.UpdatePipeline(times[-1])
    bubbles = servermanager.Fetch(flow)
    check(bubbles.GetCellData().GetArray("BubbleId") is not None, "(c) Bubbles output has BubbleId")
    vols = closed_volumes(bubbles)
    v = field_values(bubbles, "Volume")
    check(len(vols) == 2 and all(abs(vols[k] / v[k] - 1.0) < 1e-9 for k in range(2)),
          "(c) each closed surface encloses its bubble's Volume: %s vs %s" % (vols, v))

    flow.OutputMode = "Films"
    flow.UpdatePipeline(times[-1])
    simple.SaveData("foam.vtp", proxy=flow, DataMode="Binary")
    check(os.path.isfile("foam.vtp"), "(d) SaveData wrote foam.vtp in the working directory")
    reader = simple.XMLPolyDataReader(FileName=["foam.vtp"])
    again = simple.BubbleFlow(Input=reader, OutputMode="Films", NumberOfFrames=2)
    again.UpdatePipeline(list(again.TimestepValues)[-1])
    a = servermanager.Fetch(again)
    va, ta = field_values(a, "Volume"), field_values(a, "TargetVolume")
    check(ta is not None and all(abs(ta[k] / targets[k] - 1.0) < 1e-12 for k in range(2)),
          "(d) the file keeps the targets: %s vs %s" % (ta, targets))
    check(va is not None and all(abs(va[k] / ta[k] - 1.0) < 1e-9 for k in range(2)),
          "(d) the run from the file keeps the volumes: %s" % va)

    if failures:
        print("%d check(s) failed" % len(failures))
        sys.exit(1)
    print("all 3D foam checks passed")


main()
