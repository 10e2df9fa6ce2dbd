"""pvpython: 3D bubbles through the built plugin, as a user's script builds
them: ParaView's own sources (Sphere, Transform, Triangulate, Append) and
Bubble Seed with Dimension 3 into Bubble Flow, iterated over its time steps,
written with SaveData (.vtp and a .pvd series) and read back.

What is checked (METHOD.md section 7; the solver's theory tests are
Testing/Unit/TestSurfaceSolver.cxx, not repeated here):
  (a) an ellipsoid 1.3 x 1 x 0.77: one time step per frame, SimulationTime
      equal to the frame time, Volume within 1e-9 relative of the first
      frame's at every frame, the shape rounds up (the spread of the vertex
      radii shrinks) into a sphere of the same volume whose mean curvature is
      2/R, the documented arrays, .vtp and .pvd round trips;
  (b) Bubble Seed's icosphere stays a sphere (radius change < 1e-3 R);
  (c) two separate bubbles (Append Geometry of two Spheres) keep their own
      volumes (two Volume tuples);
  (d) the l = 2 oscillation through the filter on the 3D example state's
      set-up (Attenuation 0.3, TimeStep 0.05): the period of the x extent is
      2 pi / sqrt(omega^2 - gamma^2 / 4), omega^2 = sigma (l - 1)(l + 2) / R^2,
      within 5 %.
Runs in a working directory of its own and writes there with relative
paths, as a script started elsewhere would.
"""
import math
import os
import shutil
import sys

import bubbleflow_pipeline as bf
from paraview import simple

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    return cond


def field_values(poly, name):
    a = poly.GetFieldData().GetArray(name)
    return [a.GetValue(i) for i in range(a.GetNumberOfTuples())] if a is not None else None


def triangles_of(poly):
    """The triangles as a list of point-id triples (None if a cell is not one)."""
    from vtkmodules.vtkCommonCore import vtkIdList
    out = []
    ids = vtkIdList()
    polys = poly.GetPolys()
    polys.InitTraversal()
    while polys.GetNextCell(ids):
        if ids.GetNumberOfIds() != 3:
            return None
        out.append((ids.GetId(0), ids.GetId(1), ids.GetId(2)))
    return out


def radii(poly):
    """Distances of the vertices from their mean."""
    n = poly.GetNumberOfPoints()
    pts = [poly.GetPoint(i) for i in range(n)]
    c = [sum(p[k] for p in pts) / n for k in range(3)]
    return [math.sqrt(sum((p[k] - c[k]) ** 2 for k in range(3))) for p in pts]


def volume_radius(volume):
    return (3.0 * volume / (4.0 * math.pi)) ** (1.0 / 3.0)


def x_extent(poly):
    b = poly.GetBounds()
    return b[1] - b[0]


def same_geometry(a, b, what):
    """Points and triangles of b equal a's exactly (binary XML keeps doubles)."""
    check(a.GetNumberOfPoints() == b.GetNumberOfPoints(),
          "%s: same point count (%d vs %d)" % (what, a.GetNumberOfPoints(), b.GetNumberOfPoints()))
    worst = 0.0
    for i in range(min(a.GetNumberOfPoints(), b.GetNumberOfPoints())):
        pa, pb = a.GetPoint(i), b.GetPoint(i)
        worst = max(worst, max(abs(pa[k] - pb[k]) for k in range(3)))
    check(worst == 0.0, "%s: points round-trip exactly (max diff %g)" % (what, worst))
    ta, tb = triangles_of(a), triangles_of(b)
    check(ta is not None and ta == tb, "%s: the same triangles (%s vs %s)" %
          (what, len(ta) if ta else ta, len(tb) if tb else tb))


bf.load_plugin()
work = os.path.join(os.environ.get("BUBBLEFLOW_TEST_TEMP_DIR", "/tmp"), "python_bubble3d")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
os.chdir(work)

# --- (a) an ellipsoid from ParaView's sources rounds up ------------------------
sphere = simple.Sphere(Radius=1.0, ThetaResolution=48, PhiResolution=32)
squash = simple.Transform(Input=sphere)
squash.Transform = "Transform"
squash.Transform.Scale = [1.3, 1.0, 0.77]
tri = simple.Triangulate(Input=squash)
flow = simple.BubbleFlow(Input=tri)
flow.NumberOfFrames = 20  # 20 time units at the defaults (10 steps of 0.1 per frame)
flow.UpdatePipelineInformation()
times = list(flow.TimestepValues)
check(len(times) == 21, "(a) one time step per frame plus the initial one (%d)" % len(times))
volumes, spreads, steps = [], [], []
for t in times:
    poly = bf.fetch(flow, t)
    if not check(poly.GetNumberOfPolys() > 0, "(a) a surface at t=%g" % t):
        break
    st = field_values(poly, "SimulationTime")
    check(st is not None and abs(st[0] - t) < 1e-9, "(a) SimulationTime %s is the frame time %g" % (st, t))
    steps.append(field_values(poly, "StepCount")[0])
    v = field_values(poly, "Volume")
    check(v is not None and len(v) == 1, "(a) one Volume tuple at t=%g (%s)" % (t, v))
    volumes.append(v[0])
    r = radii(poly)
    spreads.append(max(r) - min(r))
vol_err = max(abs(v - volumes[0]) / volumes[0] for v in volumes)
print("(a) volume %.9f, worst relative change %.2e over %d frames" % (volumes[0], vol_err, len(volumes)))
check(vol_err < 1e-9, "(a) Volume within 1e-9 of the first frame's (worst %.2e)" % vol_err)
check(abs(volumes[0] - 4.0 / 3.0 * math.pi * 1.3 * 0.77) < 0.02 * volumes[0],
      "(a) the first frame's volume %.4f is the ellipsoid's (within the facets' 2 %%)" % volumes[0])
check(steps == [10 * k for k in range(len(steps))], "(a) StepCount 10 per frame (%s)" % steps[:4])
print("(a) radius spread %.4f -> %.4f -> %.2e" % (spreads[0], spreads[len(spreads) // 2], spreads[-1]))
check(spreads[-1] < 0.02 * spreads[0] and spreads[len(spreads) // 2] < spreads[0],
      "(a) the ellipsoid rounds up: radius spread %.4f -> %.2e (below 2 %%)" % (spreads[0], spreads[-1]))

last = bf.fetch(flow, times[-1])
pd, cd = last.GetPointData(), last.GetCellData()
for name, comps in (("Velocity", 3), ("Curvature", 1), ("DrivingForce", 3), ("Normals", 3)):
    a = pd.GetArray(name)
    check(a is not None and a.GetNumberOfComponents() == comps and a.GetNumberOfTuples() == last.GetNumberOfPoints(),
          "(a) point array %s with %d components, one per point" % (name, comps))
b = cd.GetArray("BubbleId")
check(b is not None and b.GetNumberOfTuples() == last.GetNumberOfPolys() and b.GetRange() == (0.0, 0.0),
      "(a) cell array BubbleId, 0 on every triangle")
for name in ("Volume", "TargetVolume", "SimulationTime", "StepCount"):
    check(last.GetFieldData().GetArray(name) is not None, "(a) field data %s" % name)
check(abs(field_values(last, "TargetVolume")[0] - volumes[0]) < 1e-9 * volumes[0],
      "(a) TargetVolume is the input's volume")
R = volume_radius(volumes[-1])
H = pd.GetArray("Curvature")
h_mean = sum(H.GetValue(i) for i in range(H.GetNumberOfTuples())) / H.GetNumberOfTuples()
print("(a) mean curvature %.5f against 2/R = %.5f" % (h_mean, 2.0 / R))
check(abs(h_mean - 2.0 / R) < 0.01 * 2.0 / R, "(a) Curvature is H = 2/R on the final sphere (%.5f vs %.5f)" %
      (h_mean, 2.0 / R))

# The last frame as .vtp (binary: Debian's expat mis-reads large ASCII
# attributes) and read back.
simple.UpdatePipeline(time=times[-1], proxy=flow)
simple.SaveData("last.vtp", proxy=flow, DataMode="Binary")
check(os.path.isfile(os.path.join(work, "last.vtp")), "(a) last.vtp written in the working directory")
back = simple.XMLPolyDataReader(FileName=[os.path.abspath("last.vtp")])
same_geometry(last, bf.fetch(back), "(a) last.vtp")
backpd = bf.fetch(back)
for name in ("Velocity", "Curvature", "DrivingForce", "Normals"):
    check(backpd.GetPointData().GetArray(name) is not None, "(a) .vtp: point array %s read back" % name)
check(backpd.GetCellData().GetArray("BubbleId") is not None, "(a) .vtp: cell array BubbleId read back")

# The whole series as .pvd.
simple.SaveData("ellipsoid.pvd", proxy=flow, WriteTimeSteps=1, DataMode="Binary")
series = simple.PVDReader(FileName=os.path.abspath("ellipsoid.pvd"))
series.UpdatePipelineInformation()
check(list(series.TimestepValues) == times, "(a) the .pvd has every frame time")
for t in (times[0], times[len(times) // 2], times[-1]):
    same_geometry(bf.fetch(flow, t), bf.fetch(series, t), "(a) .pvd at t=%g" % t)
    vb = field_values(bf.fetch(series, t), "Volume")
    check(vb is not None and abs(vb[0] - volumes[0]) < 1e-9 * volumes[0], "(a) .pvd Volume at t=%g" % t)

# --- (b) Bubble Seed's sphere stays a sphere -----------------------------------
# No active source: paraview.simple would connect it as the seed's Target.
simple.SetActiveSource(None)
seed = simple.BubbleSeed(Dimension=3, Radius=1.0, Center=[0.0, 0.0, 0.0])
still = simple.BubbleFlow(Input=seed)
still.NumberOfFrames = 10
still.UpdatePipelineInformation()
mean_r, vols = [], []
for t in still.TimestepValues:
    poly = bf.fetch(still, t)
    if not check(poly.GetNumberOfPolys() > 0, "(b) a surface at t=%g" % t):
        break
    r = radii(poly)
    mean_r.append(sum(r) / len(r))
    vols.append(field_values(poly, "Volume")[0])
first = bf.fetch(still, 0.0)
print("(b) seed: %d vertices, %d triangles" % (first.GetNumberOfPoints(), first.GetNumberOfPolys()))
edges = set()
for t3 in triangles_of(first) or []:
    for k in range(3):
        edges.add(tuple(sorted((t3[k], t3[(k + 1) % 3]))))
mean_edge = sum(math.dist(first.GetPoint(a), first.GetPoint(b)) for a, b in edges) / max(len(edges), 1)
# Counted as 2 pi R / mean edge length. The seed picks the icosphere
# frequency whose projected mean edge (1.18 R / f) gives 96 per circle
# (f = 18, 95.8); 5 % covers the rounding of f and the spread of edges.
per_circle = 2.0 * math.pi / mean_edge
print("(b) %.1f mean edges per great circle" % per_circle)
check(abs(per_circle - 96.0) < 0.05 * 96.0,
      "(b) Resolution 0 gives about 96 edges per great circle (%.1f)" % per_circle)
r0 = mean_r[0] if mean_r else float("nan")
drift = max(abs(r - r0) for r in mean_r) if mean_r else float("inf")
vdrift = max(abs(v - vols[0]) / vols[0] for v in vols) if vols else float("inf")
print("(b) radius %.6f, largest change %.2e R, volume change %.2e" % (r0, drift / r0, vdrift))
check(abs(r0 - 1.0) < 1e-3, "(b) the seed has Radius 1 (%.6f)" % r0)
check(drift < 1e-3 * r0, "(b) the sphere stays a sphere: radius change %.2e R < 1e-3 R" % (drift / r0))
check(vdrift < 1e-9, "(b) volume kept to 1e-9 (%.2e)" % vdrift)

# --- (c) two bubbles keep their own volumes ------------------------------------
big = simple.Sphere(Radius=1.0, ThetaResolution=32, PhiResolution=24)
small_src = simple.Sphere(Radius=0.6, ThetaResolution=24, PhiResolution=16, Center=[3.0, 0.0, 0.0])
small = simple.Transform(Input=small_src)
small.Transform = "Transform"
small.Transform.Scale = [1.0, 1.0, 0.7]  # the small one moves: an ellipsoid
pair = simple.BubbleFlow(Input=simple.AppendGeometry(Input=[big, small]))
pair.NumberOfFrames = 10
pair.UpdatePipelineInformation()
pv = []
for t in pair.TimestepValues:
    poly = bf.fetch(pair, t)
    v = field_values(poly, "Volume")
    if not check(v is not None and len(v) == 2, "(c) two Volume tuples at t=%g (%s)" % (t, v)):
        break
    pv.append(v)
    ids = poly.GetCellData().GetArray("BubbleId")
    check(ids is not None and ids.GetRange() == (0.0, 1.0), "(c) BubbleId 0 and 1 at t=%g" % t)
if len(pv) == len(pair.TimestepValues):
    for k in range(2):
        err = max(abs(v[k] - pv[0][k]) / pv[0][k] for v in pv)
        print("(c) bubble %d: volume %.6f, worst relative change %.2e" % (k, pv[0][k], err))
        check(err < 1e-9, "(c) bubble %d keeps its own volume (worst %.2e)" % (k, err))
    check(pv[0][0] > 2.5 * pv[0][1], "(c) the two volumes are each bubble's, not a shared total (%s)" % pv[0])

# --- (d) the l = 2 period through the filter, the 3D state's set-up ------------
# As Data/Examples/bubbleflow_3d.py (Sphere 48 x 32, Attenuation 0.3,
# TimeStep 0.05, 4 steps per frame) but a small squash, 1.05 x 1 x 1/1.05:
# the state's 1.3 x 1 x 0.77 is far from linear.
osc_sphere = simple.Sphere(Radius=1.0, ThetaResolution=48, PhiResolution=32)
osc_squash = simple.Transform(Input=osc_sphere)
osc_squash.Transform = "Transform"
osc_squash.Transform.Scale = [1.05, 1.0, 1.0 / 1.05]
osc = simple.BubbleFlow(Input=simple.Triangulate(Input=osc_squash))
osc.Attenuation = 0.3
osc.TimeStep = 0.05
osc.StepsPerFrame = 4
osc.NumberOfFrames = 75  # 15 time units, about 3.4 periods
osc.UpdatePipelineInformation()
ts = list(osc.TimestepValues)
ext = []
for t in ts:
    poly = bf.fetch(osc, t)
    ext.append(x_extent(poly))
vol = field_values(bf.fetch(osc, ts[0]), "Volume")[0]
sigma, gamma = osc.SurfaceTension, osc.Attenuation
R = volume_radius(vol)
omega2 = sigma * (2 - 1) * (2 + 2) / R ** 2
expected = 2.0 * math.pi / math.sqrt(omega2 - gamma ** 2 / 4.0)
# The extrema of a damped oscillation A e^(-gamma t/2) cos(w t) + c are
# spaced by exactly half the damped period; parabolas through the frames
# place them between frames.
extrema = []
for k in range(1, len(ext) - 1):
    a, b, c = ext[k - 1], ext[k], ext[k + 1]
    if (b - a) * (c - b) < 0.0:
        curv = a - 2.0 * b + c
        shift = 0.5 * (a - c) / curv if curv != 0.0 else 0.0
        extrema.append(ts[k] + shift * (ts[k + 1] - ts[k]))
print("(d) x extent %.4f -> %.4f; extrema at %s" % (ext[0], ext[-1], ", ".join("%.3f" % e for e in extrema)))
if check(len(extrema) >= 4, "(d) at least 4 extrema of the x extent (%d)" % len(extrema)):
    measured = 2.0 * (extrema[-1] - extrema[0]) / (len(extrema) - 1)
    print("(d) R %.5f, period %.4f measured against %.4f (%.2f %%)" %
          (R, measured, expected, 100.0 * (measured / expected - 1.0)))
    check(abs(measured - expected) < 0.05 * expected,
          "(d) l = 2 period %.4f within 5 %% of 2 pi / sqrt(omega^2 - gamma^2/4) = %.4f" % (measured, expected))

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
