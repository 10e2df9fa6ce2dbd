"""pvpython: the built plugin's proxies, reader -> field -> seed -> flow on a
shipped target, iterated over TimestepValues, written as a .pvd series with
ParaView's standard writers and read back."""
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


bf.load_plugin()
for name in ("TargetImageReader", "ImageToDriverField", "BubbleSeed", "BubbleSeedOnTarget",
             "FoamSeed", "FoamSeedOnTarget", "BubbleFlow", "BubbleShapeMetrics"):
    check(hasattr(simple, name), "proxy %s is registered" % name)

target = os.path.join(bf.ROOT, "Data", "Targets", "heart.png")
p = bf.build_pipeline(target)

# Reader and field arrays.
p.field.UpdatePipeline()
field = servermanager.Fetch(p.field)
dims = field.GetDimensions()
check(dims[0] == 256 and dims[1] == 256 and dims[2] == 1, "field is 256x256x1, got %s" % (dims,))
pd = field.GetPointData()
for name, comps in (("DriverField", 1), ("DriverGradient", 3), ("SignedDistance", 1), ("TargetMask", 1)):
    a = pd.GetArray(name)
    check(a is not None and a.GetNumberOfComponents() == comps, "field array %s with %d components" % (name, comps))
rng = pd.GetArray("DriverField").GetRange()
check(abs(rng[1] - 1.0) < 1e-6 and rng[0] >= 0.0, "DriverField normalised to max 1, got %s" % (rng,))
mask = pd.GetArray("TargetMask")
inside = sum(1 for i in range(mask.GetNumberOfTuples()) if mask.GetValue(i) > 0)
area = field.GetFieldData().GetArray("TargetArea").GetValue(0)
check(abs(area - inside) < 1e-9, "TargetArea %g equals the inside pixel count %d" % (area, inside))

# The flow over its time steps.
times = p.times
check(len(times) == p.flow.NumberOfFrames + 1, "one time step per frame")
areas = []
for t in times:
    poly = bf.fetch(p.flow, t)
    check(poly.GetNumberOfLines() == 1, "one bubble at t=%g" % t)
    dt = poly.GetFieldData().GetArray("SimulationTime").GetValue(0)
    check(abs(dt - t) < 1e-9, "SimulationTime %g matches the requested frame time %g" % (dt, t))
    areas.append(bf.area_centroid(bf.loops_of(poly)[0])[1])
check(abs(areas[-1] - area) / area < 1e-6, "final bubble area %g equals TargetArea %g" % (areas[-1], area))
m = bf.shape_metrics(p, times[-1])
check(m["IoU"] > 0.9, "the bubble takes the heart's shape (IoU %.3f > 0.9)" % m["IoU"])

# Write the series with ParaView's PVD writer and read it back.
out = os.path.join(os.environ.get("BUBBLEFLOW_TEST_TEMP_DIR", "/tmp"), "python_pvd")
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
simple.SaveData(os.path.join(out, "bubble.pvd"), proxy=p.flow, WriteTimeSteps=1,
                    DataMode="Binary")
back = simple.PVDReader(FileName=os.path.join(out, "bubble.pvd"))
back.UpdatePipelineInformation()
check(list(back.TimestepValues) == times, "the .pvd has every frame time")
for t in (times[0], times[len(times) // 2], times[-1]):
    a = bf.fetch(p.flow, t)
    b = bf.fetch(back, t)
    check(a.GetNumberOfPoints() == b.GetNumberOfPoints(), "same point count at t=%g" % t)
    worst = 0.0
    for i in range(a.GetNumberOfPoints()):
        pa, pb = a.GetPoint(i), b.GetPoint(i)
        worst = max(worst, abs(pa[0] - pb[0]), abs(pa[1] - pb[1]))
    check(worst == 0.0, "points round-trip exactly at t=%g (max diff %g)" % (t, worst))
    for name in ("Velocity", "Curvature", "DrivingForce"):
        check(b.GetPointData().GetArray(name) is not None, "point array %s read back" % name)
    for name in ("BubbleId", "Area", "TargetArea"):
        check(b.GetCellData().GetArray(name) is not None, "cell array %s read back" % name)
    ids_a = a.GetLines().GetNumberOfConnectivityIds()
    ids_b = b.GetLines().GetNumberOfConnectivityIds()
    check(ids_a == ids_b, "the closed polyline round-trips (%d vs %d ids)" % (ids_a, ids_b))

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
