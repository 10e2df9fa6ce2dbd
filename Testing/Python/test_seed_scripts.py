"""Python.SeedScripts: the seeds do what a pvpython script reads.

paraview.simple gives every new proxy that has an input property the active
source as its first input. The seeds are therefore two proxies each: Bubble
Seed and Foam Seed take no input (a circle, a sphere, disks: by hand,
whatever is active), Bubble Seed On Target and Foam Seed On Target are
filters on the target. This runs the scripts a user writes, in that order
(a reader and a field first, so they are the active source), and checks the
geometry each seed produces:
  - BubbleSeed(Center=[60, 60, 0], Radius=10) after the field: a circle of
    radius 10 about (60, 60), and a second one after it as well;
  - FoamSeed(Centers=..., Radii=...) after other sources: the two disks'
    double bubble (its extent and its bubbles' areas);
  - BubbleSeedOnTarget() with no arguments after the field: placed on the
    field (the active source), its TargetArea the target's area;
  - FoamSeedOnTarget(NumberOfBubbles=5) likewise fills the target;
  - the old spelling BubbleSeed(Target=field) fails loudly, never silently.
"""
import math
import os
import sys

from paraview import servermanager, simple
from vtkmodules.numpy_interface import dataset_adapter as dsa

import bubbleflow_pipeline as bf

failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)


def points(proxy):
    proxy.UpdatePipeline()
    data = dsa.WrapDataObject(servermanager.Fetch(proxy))
    return data, data.Points


bf.load_plugin()
target = os.path.join(bf.ROOT, "Data", "Targets", "heart.png")
reader = simple.TargetImageReader(FileName=target)
field = simple.ImageToDriverField(Input=reader)
field.UpdatePipeline()
target_area = servermanager.Fetch(field).GetFieldData().GetArray("TargetArea").GetValue(0)

# A circle by hand after the field: what the script reads.
check(simple.GetActiveSource() == field, "the field is the active source before the seed")
seed = simple.BubbleSeed(Center=[60, 60, 0], Radius=10)
data, pts = points(seed)
r = [math.hypot(p[0] - 60.0, p[1] - 60.0) for p in pts]
check(len(pts) >= 32 and max(abs(x - 10.0) for x in r) < 1e-9,
      "BubbleSeed(Center=[60, 60, 0], Radius=10) after the field is the circle asked for "
      "(%d points, radius %.6f .. %.6f)" % (len(pts), min(r), max(r)))
check(seed.ListProperties().count("Target") == 0 and seed.ListProperties().count("Input") == 0,
      "Bubble Seed has no input to be filled by the active source")

# A second one, with the first seed active.
seed2 = simple.BubbleSeed(Center=[30, 40, 0], Radius=5)
data2, pts2 = points(seed2)
r2 = [math.hypot(p[0] - 30.0, p[1] - 40.0) for p in pts2]
check(len(pts2) >= 32 and max(abs(x - 5.0) for x in r2) < 1e-9,
      "a second BubbleSeed after the first is its own circle (radius %.6f .. %.6f)"
      % (min(r2), max(r2)))

# Disks by hand after other sources.
foam = simple.FoamSeed(Centers=[100, 100, 0, 150, 100, 0], Radii=[30, 30],
                       OutputMode="Bubbles")
fdata, fpts = points(foam)
xs = [p[0] for p in fpts]
ys = [p[1] for p in fpts]
areas = fdata.CellData["TargetArea"]
# Two equal disks of radius 30 at distance 50: each bubble is the disk less
# the segment beyond the radical line x = 125, area r^2 (pi - acos(d/2r)) +
# (d/2) sqrt(r^2 - (d/2)^2).
h = 25.0
expect = 30.0 ** 2 * (math.pi - math.acos(h / 30.0)) + h * math.sqrt(30.0 ** 2 - h ** 2)
check(len(areas) == 2 and all(abs(a - expect) / expect < 0.01 for a in areas),
      "FoamSeed(Centers=..., Radii=...) after other sources is the two disks' double bubble "
      "(areas %s, expected %.1f each)" % ([round(float(a), 1) for a in areas], expect))
check(abs(min(xs) - 70.0) < 0.5 and abs(max(xs) - 180.0) < 0.5 and abs(min(ys) - 70.0) < 0.5
      and abs(max(ys) - 130.0) < 0.5,
      "the double bubble spans the disks (x %.1f .. %.1f, y %.1f .. %.1f)"
      % (min(xs), max(xs), min(ys), max(ys)))

# On the target: the active source is the target, and the name says so.
simple.SetActiveSource(field)
on_target = simple.BubbleSeedOnTarget()
check(on_target.Input.GetAddressAsString("") == field.GetAddressAsString(""),
      "BubbleSeedOnTarget() after the field takes the field as its Input")
odata, opts = points(on_target)
ota = odata.CellData["TargetArea"]
check(len(ota) == 1 and abs(ota[0] - target_area) < 1e-6 * target_area,
      "the seed on the target carries the target's area (%.1f, target %.1f)"
      % (ota[0] if len(ota) else float("nan"), target_area))
ox = [p[0] for p in opts]
check(max(ox) - min(ox) > 100.0, "the seed on the target spans the heart (%.1f px wide)"
      % (max(ox) - min(ox)))

simple.SetActiveSource(field)
foam_on = simple.FoamSeedOnTarget(NumberOfBubbles=5, OutputMode="Bubbles")
fodata, _ = points(foam_on)
fta = fodata.CellData["TargetArea"]
check(len(fta) == 5 and abs(sum(fta) - target_area) < 1e-6 * target_area,
      "FoamSeedOnTarget(NumberOfBubbles=5) after the field fills the target (%d bubbles, "
      "areas adding up to %.1f of %.1f)" % (len(fta), sum(fta), target_area))

# The old spelling is an error, not a silently different seed.
try:
    simple.BubbleSeed(Target=field)
    check(False, "BubbleSeed(Target=field) is refused")
except AttributeError as e:
    check("Target" in str(e), "BubbleSeed(Target=field) is refused: %s" % str(e).splitlines()[0])

sys.exit(1 if failures else 0)
