"""pvpython: the Text Target proxy (vtkTextTargetSource) as a user meets it:
its pvpython name, the word sequence in TimestepValues and in the time
keeper, the word shown at a requested time with its counters open (and
filled with FillHoles), and a bubble taking a typed letter through the
plugin's own pipeline."""
import sys

import bubbleflow_pipeline as bf
from paraview import simple, servermanager

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


bf.load_plugin()
check(hasattr(simple, "TextTarget"), "label 'Text Target' gives paraview.simple.TextTarget")

# A word sequence: time steps 0, 10, 20 and the range to the end of the last word.
text = simple.TextTarget(Text="S|O|N", WordDuration=10, FontSize=120)
text.UpdatePipelineInformation()
check(list(text.TimestepValues) == [0.0, 10.0, 20.0],
      "TimestepValues 0, 10, 20, got %s" % list(text.TimestepValues))
# ParaView's TimeRange property comes from the time steps (vtkSITimeRangeProperty);
# the pipeline's TIME_RANGE runs to 30 (Cxx.TextTargetSource.WordsFollowTheRequestedTime).
prop = text.SMProxy.GetProperty("TimeRange")  # information only: not a Python attribute
time_range = [prop.GetElement(i) for i in range(prop.GetNumberOfElements())]
check(time_range == [0.0, 20.0], "TimeRange 0..20, got %s" % time_range)
keeper = simple.GetTimeKeeper()
check(all(t in list(keeper.TimestepValues) for t in (0.0, 10.0, 20.0)),
      "the time keeper sees the word times, got %s" % list(keeper.TimestepValues))

dims = set()
for t, word, holes in ((0.0, "S", 0), (15.0, "O", 1), (25.0, "N", 0), (99.0, "N", 0)):
    img = bf.fetch(text, t)
    fd = img.GetFieldData()
    shown = fd.GetAbstractArray("Word").GetValue(0)
    check(shown == word, "t=%g shows %s, got %s" % (t, word, shown))
    check(int(fd.GetArray("HoleCount").GetValue(0)) == holes and
          int(fd.GetArray("FilledHoleCount").GetValue(0)) == 0,
          "t=%g: %d open holes, none filled (FillHoles off, the default)" % (t, holes))
    mask = img.GetPointData().GetArray("TargetMask")
    inside = sum(1 for i in range(mask.GetNumberOfTuples()) if mask.GetValue(i) > 0)
    area = fd.GetArray("TargetArea").GetValue(0)
    check(abs(area - inside) < 1e-9, "t=%g: TargetArea %g = inside pixels %d" % (t, area, inside))
    dims.add(img.GetDimensions())
check(len(dims) == 1, "one extent for every word, got %s" % dims)
# FillHoles from pvpython: the O's counter filled, counted in TargetArea.
open_area = bf.fetch(text, 15.0).GetFieldData().GetArray("TargetArea").GetValue(0)
text.FillHoles = 1
fd = bf.fetch(text, 15.0).GetFieldData()
check(int(fd.GetArray("FilledHoleCount").GetValue(0)) == 1 and int(fd.GetArray("HoleCount").GetValue(0)) == 0
      and fd.GetArray("TargetArea").GetValue(0) > open_area,
      "FillHoles=1: the O's counter is filled and counted in TargetArea")
simple.Delete(text)

# A single word publishes no time.
single = simple.TextTarget(Text="L", FontSize=120)
single.UpdatePipelineInformation()
check(len(single.TimestepValues) == 0, "a single word has no TimestepValues")

# The plugin's pipeline on the typed letter.
field = simple.ImageToDriverField(Input=single)
seed = simple.BubbleSeedOnTarget(Input=field)
flow = simple.BubbleFlow(Input=seed, DriverField=field)
p = bf.Pipeline(single, field, seed, flow)
m = bf.shape_metrics(p, p.times[-1])
print("Text Target 'L' (FontSize 120): IoU %.4f, Hausdorff %.2f px" % (m["IoU"], m["HausdorffDistance"]))
check(m["IoU"] >= 0.97, "the bubble takes the letter L (IoU %.4f >= 0.97)" % m["IoU"])

# A bad input gives an error, not a crash, and no output.
bad = simple.TextTarget(Text="L", FontFile="/no/such/font.ttf")
bad.UpdatePipeline()
img = servermanager.Fetch(bad)
check(img.GetNumberOfPoints() == 0, "a missing font file gives no output")

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all Text Target checks passed")
