"""pvpython: morphs from shapes with thin protrusions (star, letter_L) to
shapes that do not contain them (heart, circle) meet the keyframe goals at the
end of the second hold, with TargetInterpolation Hold and Linear, and the
vertex count stays bounded.

Where the first shape's tips stick out of the new target, the Region force
pushes both sides of a thin tip inward; they meet and the curve would pass
through itself, making a lobe of winding number -1 that the same force
inflates without bound (vertex count 900 -> 15000+, IoU 0.02 - 0.7 before the
fix). The solver's pinch-off (BubbleSolver.h, step 5) cuts the loop at its
self-crossings, keeps the piece of largest positive area and drops the rest.

Checks, for each morph and mode (hold 40, blend 10):
- at the end of the second hold, IoU >= 0.97 and Hausdorff <= 3 px against
  the second target;
- the vertex count at the end stays below 3 x its value at the end of the
  first hold;
- the output is one loop;
- a frame after the pinch-offs requested again out of order is bit-identical.
"""
import os
import shutil
import sys
import time

import bubbleflow_pipeline as bf
from paraview import simple
from vtk.util.numpy_support import vtk_to_numpy

failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)
    return cond


TARGETS = os.path.join(bf.ROOT, "Data", "Targets")
MORPHS = (("star", "heart"), ("star", "circle"), ("letter_L", "heart"))
GOAL_IOU = bf.KEYFRAME_GOALS["iou"]
GOAL_HD = bf.KEYFRAME_GOALS["hausdorff_px"]

tmp = os.path.join(os.environ.get("BUBBLEFLOW_TEST_TEMP_DIR", "/tmp"), "morph_pinch")
shutil.rmtree(tmp, ignore_errors=True)
os.makedirs(tmp)
bf.load_plugin()

start = time.time()
for blend in (10.0,):
    for a, b in MORPHS:
        for mode in ("Hold", "Linear"):
            name = "%s -> %s, %s, blend %g" % (a, b, mode, blend)
            series = os.path.join(tmp, "%s_%s_%s_%d.png.series" % (a, b, mode.lower(), int(blend)))
            imgs = [os.path.join(TARGETS, n + ".png") for n in (a, b)]
            p = bf.build_morph_pipeline(imgs, series, hold=40.0, blend=blend, interpolation=mode)
            kf0, kf1 = p.keyframes[0], p.keyframes[1]
            n0 = bf.fetch(p.flow, kf0["end"]).GetNumberOfPoints()
            # Intermediate frames in order (the flow caches snapshots), then the end.
            peak = n0
            t = kf0["end"]
            seen = {}
            while t < kf1["end"]:
                t = min(t + 5.0, kf1["end"])
                out = bf.fetch(p.flow, t)
                peak = max(peak, out.GetNumberOfPoints())
                seen[t] = vtk_to_numpy(out.GetPoints().GetData()).copy()
            poly = bf.fetch(p.flow, kf1["end"])
            n1 = poly.GetNumberOfPoints()
            r = bf.keyframe_result(bf.metrics_against(p.flow, kf1["target"], kf1["end"]))
            print("%s: N %d at t = %g, peak %d, %d at t = %g; IoU %.4f, Hausdorff %.2f px"
                  % (name, n0, kf0["end"], peak, n1, kf1["end"], r["iou"], r["hausdorff_px"]))
            check(r["iou"] >= GOAL_IOU, "%s: IoU %.4f >= %.2f" % (name, r["iou"], GOAL_IOU))
            check(r["hausdorff_px"] <= GOAL_HD, "%s: Hausdorff %.2f <= %g px" % (name, r["hausdorff_px"], GOAL_HD))
            check(peak < 3 * n0, "%s: vertex count stays below 3 x %d (peak %d)" % (name, n0, peak))
            check(poly.GetNumberOfCells() == 1, "%s: one loop at the end (%d cells)" % (name, poly.GetNumberOfCells()))
            tb = kf0["end"] + blend  # end of the blend: after the pinch-offs
            again = vtk_to_numpy(bf.fetch(p.flow, tb).GetPoints().GetData())
            check(tb in seen and again.shape == seen[tb].shape and (again == seen[tb]).all(),
                  "%s: t = %g requested again out of order is bit-identical" % (name, tb))

print("wall %.1f s" % (time.time() - start))
if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("all checks passed")
