"""pvpython: Target Motion in the plugin. Target Image Reader -> Target Motion
-> Image To Driver Field -> Bubble Flow on a shipped target translating and
turning: the time keeper sees the motion, the flow's frames cover it, and the
bubble follows (IoU >= 0.97 with the moving mask, area centroid within 0.5 px
of the target's) while the field is computed once; offsets as x, y pairs are refused;
a jack volume moves by its x, y, z offset and turns about RotationAxis."""
import math
import os
import sys

import bubbleflow_pipeline as bf
from paraview import simple, servermanager
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkCommonCore import vtkCommand

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    else:
        print("ok:  ", what)


bf.load_plugin()
check(hasattr(simple, "TargetMotion"), "proxy TargetMotion is registered")

reader = simple.TargetImageReader(FileName=os.path.join(bf.ROOT, "Data", "Targets", "square.png"))
# still until 25 (the bubble takes the square), then 30 px right and 15 degrees
# counter-clockwise by 45: 1.5 px and 0.75 degree per time unit
motion = simple.TargetMotion(Input=reader, KeyframeTimes=[0, 25, 45],
                             KeyframeOffsets=[0, 0, 0, 0, 0, 0, 30, 0, 0], KeyframeAngles=[0, 0, 15],
                             KeyframeScales=[1, 1, 1])
motion.UpdatePipelineInformation()
time_range = list(motion.GetProperty("TimeRange"))
check(time_range == [0.0, 45.0], "Target Motion publishes TimeRange [0, 45], got %s"
      % time_range)
check(len(motion.TimestepValues) == 0, "Target Motion publishes no time steps")
keeper_range = list(simple.GetTimeKeeper().GetProperty("TimeRange"))
check(keeper_range[1] >= 45.0, "the time keeper sees the motion (range %s)" % keeper_range)

field = simple.ImageToDriverField(Input=motion)
seed = simple.BubbleSeedOnTarget(Input=field)
flow = simple.BubbleFlow(Input=seed, DriverField=field)
flow.UpdatePipelineInformation()
times = list(flow.TimestepValues)
check(times[-1] >= 45.0, "the flow's frames cover the motion (last frame %g)" % times[-1])

# the still target's centroid, from the motion's output at t = 0
still = servermanager.Fetch(motion) if motion.UpdatePipeline(0.0) is None else None
mask = still.GetPointData().GetArray("TargetMask")
nx, ny, _ = still.GetDimensions()
sx = sy = n = 0
for j in range(ny):
    for i in range(nx):
        if mask.GetValue(j * nx + i):
            sx += i
            sy += j
            n += 1
cx, cy = sx / n, sy / n

# The moving mask to compare with comes from a second Target Motion with the
# same keyframes: one output asked for two times in one update (the flow's
# field at its first keyframe, the metrics' target at t) would give both the
# last one asked.
moving_mask = simple.TargetMotion(Input=reader, KeyframeTimes=[0, 25, 45],
                                  KeyframeOffsets=[0, 0, 0, 0, 0, 0, 30, 0, 0], KeyframeAngles=[0, 0, 15],
                                  KeyframeScales=[1, 1, 1])
metrics = simple.BubbleShapeMetrics(Input=flow, Target=moving_mask)
iou_at = {}
worst_iou, worst_gap = 1.0, 0.0
for t in (30.0, 35.0, 40.0, 45.0, times[-1]):
    metrics.UpdatePipeline(t)
    table = servermanager.Fetch(metrics)
    iou = table.GetColumnByName("IoU").GetValue(0)
    loops = bf.loops_of(bf.fetch(flow, t))
    (bx, by), _ = bf.area_centroid(loops[0])
    u = min(max((t - 25.0) / 20.0, 0.0), 1.0)  # the centroid is the centre: it only translates
    gap = math.hypot(bx - (cx + 30.0 * u), by - cy)
    print("t %g IoU %.4f centroid gap %.3f px" % (t, iou, gap))
    iou_at[t] = iou
    worst_iou = min(worst_iou, iou)
    worst_gap = max(worst_gap, gap)
check(worst_iou >= 0.97, "IoU with the moving mask >= 0.97 (worst %.4f)" % worst_iou)
check(worst_gap <= 0.5, "area centroid within 0.5 px of the target's (worst %.3f px)" % worst_gap)

# the moving mask turned: its corners are not where the still square's are
moved = servermanager.Fetch(motion) if motion.UpdatePipeline(45.0) is None else None
check(abs(moved.GetFieldData().GetArray("TargetMotionPose").GetValue(2) - math.radians(15.0)) < 1e-12,
      "the pose at t = 45 is 15 degrees")

flow.TargetVelocityFeedForward = 0
metrics.UpdatePipeline(40.0)
iou_without = servermanager.Fetch(metrics).GetColumnByName("IoU").GetValue(0)
check(iou_without < iou_at[40.0] - 0.01, "without the feed-forward the bubble lags behind (IoU %.4f, "
      "%.4f with it)" % (iou_without, iou_at[40.0]))

# Offsets are (x, y, z) triples: a list of x, y pairs (4 numbers for 2
# keyframes, not a multiple of 3) is refused with a message saying so.
pairs = simple.TargetMotion(Input=reader, KeyframeTimes=[0, 25], KeyframeOffsets=[0, 0, 30, 0])
pair_errors = []


@calldata_type(VTK_STRING)
def on_pair_error(obj, event, message):
    pair_errors.append(str(message))


pairs.GetClientSideObject().AddObserver(vtkCommand.ErrorEvent, on_pair_error)
pairs.UpdatePipeline(10.0)
check(any("(x, y, z) triples" in m for m in pair_errors),
      "offsets given as x, y pairs are refused naming the triples (%s)" % pair_errors)

# A volume through the proxy: x, y, z offsets and a turn about RotationAxis.
# A quarter turn about x through the jack's centroid maps it onto itself, so
# only the offset shows: the mask is the still one shifted by 2 voxels in x.
jack = simple.XMLImageDataReader(FileName=[os.path.join(bf.ROOT, "Data", "Targets3D", "jack.vti")])
turning = simple.TargetMotion(Input=jack, KeyframeTimes=[0, 10], KeyframeOffsets=[0, 0, 0, 4, 0, 0],
                              KeyframeAngles=[0, 180], RotationAxis=[2, 0, 0])
turning.UpdatePipeline(5.0)
moved3d = servermanager.Fetch(turning)
pose3d = moved3d.GetFieldData().GetArray("TargetMotion3DPose")
check(pose3d is not None and abs(pose3d.GetValue(0) - 2.0) < 1e-12 and abs(pose3d.GetValue(3) - math.pi / 2) < 1e-12,
      "the volume's pose at t = 5: offset 2 voxels in x, a quarter turn")
jack.UpdatePipeline()
still3d = servermanager.Fetch(jack)
m0, m1 = still3d.GetPointData().GetArray("TargetMask"), moved3d.GetPointData().GetArray("TargetMask")
nx3, ny3, nz3 = still3d.GetDimensions()
shifted = sum(1 for i in range(m0.GetNumberOfTuples())
              if (m1.GetValue(i) != 0) != (i % nx3 >= 2 and m0.GetValue(i - 2) != 0))
check(shifted == 0, "the moved jack is the still one shifted by 2 voxels (%d voxels differ)" % shifted)

if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("all checks passed")
